"""Precision and recall of the critical-point analysis, per type, over the labelled corpus.

A detected CP is a true positive when a ground-truth CP of the same type lies within
``match_frac`` of the shape size (one-to-one, nearest first). Precision = TP / detected,
recall = TP / truth, per type, over the whole corpus.
"""

from __future__ import annotations

import time
from collections import Counter

import numpy as np

from shapeshaper.ct.analysis import analyze
from shapeshaper.ct.corpus.drawing import CorpusItem
from shapeshaper.ct.corpus.generate import generate_corpus
from shapeshaper.ct.graph import CP_TYPES, ShapeGraph
from shapeshaper.ct.params import CTParams

__all__ = ["MATCH_FRAC", "DEFAULT_N_PER", "match_item", "corpus_benchmark"]

MATCH_FRAC = 0.1
"""A detection matches a ground-truth CP of its type within this fraction of the shape size."""


def match_item(item: CorpusItem, graph: ShapeGraph,
               match_frac: float = MATCH_FRAC) -> tuple[Counter, Counter, Counter, list]:
    """(true positives, detections, truths) per type for one item, and the mismatches."""
    tol = match_frac * item.size
    tp: Counter[str] = Counter()
    det: Counter[str] = Counter()
    tru: Counter[str] = Counter()
    errors = []
    for typ in CP_TYPES:
        d = [cp.pos for cp in graph.points if cp.type == typ]
        t = [np.asarray(c.pos) for c in item.truth if c.type == typ]
        det[typ] += len(d)
        tru[typ] += len(t)
        if not d or not t:
            if d or t:
                errors.append((typ, len(d), len(t)))
            continue
        dist = np.hypot(*(np.asarray(d)[:, None, :] - np.asarray(t)[None, :, :]).transpose(2, 0, 1))
        pairs = sorted((dist[i, j], i, j) for i in range(len(d)) for j in range(len(t)) if dist[i, j] <= tol)
        ud, ut = set(), set()
        for _, i, j in pairs:
            if i in ud or j in ut:
                continue
            ud.add(i)
            ut.add(j)
        tp[typ] += len(ud)
        if len(ud) != len(d) or len(ud) != len(t):
            errors.append((typ, len(d), len(t)))
    return tp, det, tru, errors


DEFAULT_N_PER = 16
"""Drawings per family and condition in the default corpus."""


def corpus_benchmark(
    n_per: int = DEFAULT_N_PER,
    seed: int = 0,
    params: CTParams | None = None,
    match_frac: float = MATCH_FRAC,
    *,
    details: bool = False,
) -> dict:
    """Analyse the whole corpus and report precision/recall per type (JSON-able).

    Returns:
        ``{"corpus": {"items": .., "critical_points": .., "families": .., "conditions": ..},
        "per_type": {type: {"truth": n, "detected": n, "tp": n, "precision": p, "recall": r}},
        "overall": {...}, "ms_per_item": t, "failures": [names] (with ``details``)}``.
    """
    items = generate_corpus(n_per=n_per, seed=seed)
    TP: Counter[str] = Counter()
    DET: Counter[str] = Counter()
    TRU: Counter[str] = Counter()
    failures = []
    t0 = time.perf_counter()
    for it in items:
        g = analyze(it.strokes, y_up=it.y_up, units=it.units, params=params)
        tp, det, tru, errs = match_item(it, g, match_frac)
        TP.update(tp)
        DET.update(det)
        TRU.update(tru)
        if errs:
            failures.append({"name": it.name, "errors": errs, "got": str(g),
                             "want": "-".join(c.type for c in it.truth)})
    dt = (time.perf_counter() - t0) / max(len(items), 1)
    per = {}
    for typ in CP_TYPES:
        per[typ] = {
            "truth": TRU[typ],
            "detected": DET[typ],
            "tp": TP[typ],
            "precision": TP[typ] / DET[typ] if DET[typ] else (1.0 if TRU[typ] == 0 else 0.0),
            "recall": TP[typ] / TRU[typ] if TRU[typ] else 1.0,
        }
    tot_tp, tot_det, tot_tru = sum(TP.values()), sum(DET.values()), sum(TRU.values())
    out = {
        "corpus": {
            "items": len(items),
            "critical_points": tot_tru,
            "families": sorted({it.family.split(":")[0] for it in items}),
            "hershey_glyphs": len({it.family for it in items if it.family.startswith("hershey")}),
            "conditions": sorted({it.condition for it in items}),
            "seed": seed,
        },
        "per_type": per,
        "overall": {"precision": tot_tp / tot_det if tot_det else 1.0, "recall": tot_tp / tot_tru if tot_tru else 1.0},
        "match_frac": match_frac,
        "ms_per_item": 1e3 * dt,
    }
    if details:
        out["failures"] = failures
    return out
