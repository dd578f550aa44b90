"""The benchmark: precision and recall per type over the labelled corpus (the issue's target)."""

from __future__ import annotations

import json

import pytest

from shapeshaper.ct.corpus.bench import corpus_benchmark, match_item
from shapeshaper.ct.corpus.generate import generate_corpus
from shapeshaper.ct.graph import CP_TYPES, CriticalPoint, ShapeGraph


def test_match_item_counts_types_and_distances():
    item = generate_corpus(n_per=1, seed=0, hershey=False)[0]
    perfect = ShapeGraph(tuple(CriticalPoint(c.type, c.pos, c.stroke, 0) for c in item.truth))
    tp, det, tru, errs = match_item(item, perfect)
    assert tp == tru == det and not errs
    far = ShapeGraph(tuple(CriticalPoint(c.type, (c.pos[0] + item.size, c.pos[1]), c.stroke, 0) for c in item.truth))
    tp, det, tru, errs = match_item(item, far)
    assert sum(tp.values()) == 0 and errs


def test_small_benchmark_is_json_and_complete():
    r = corpus_benchmark(n_per=1, seed=1)
    json.dumps(r)
    assert set(r["per_type"]) == set(CP_TYPES)
    assert r["corpus"]["items"] > 100 and r["corpus"]["hershey_glyphs"] >= 10
    for v in r["per_type"].values():  # the figures are the counts' ratios
        assert v["truth"] > 0 and v["tp"] <= min(v["truth"], v["detected"])
        assert v["recall"] == pytest.approx(v["tp"] / v["truth"])
        assert v["precision"] == pytest.approx(v["tp"] / v["detected"] if v["detected"] else 0.0)


# docs/benchmarks.md, "Shape analysis": the default corpus (seed 0, the one the tolerances were
# tuned on), precision and recall per type, %
DOCUMENTED_SEED_0 = {"E": (100.0, 100.0), "B": (99.5, 99.9), "W": (98.8, 100.0), "D": (100.0, 100.0),
                     "X": (100.0, 99.4), "C": (99.7, 97.6), "T": (100.0, 100.0), "S": (100.0, 100.0),
                     "Co": (97.6, 100.0), "P": (100.0, 100.0), "A": (100.0, 100.0)}


def _per_type_pct(r) -> dict:
    return {t: (100.0 * v["precision"], 100.0 * v["recall"]) for t, v in r["per_type"].items()}


@pytest.mark.slow
def test_default_corpus_gives_the_documented_figures():
    """Seed 0: every type at least as good as docs/benchmarks.md states (to its rounding)."""
    r = corpus_benchmark()
    assert r["corpus"]["items"] == 1350 and r["corpus"]["critical_points"] == 6258
    got = _per_type_pct(r)
    worse = {t: (round(got[t][0], 1), round(got[t][1], 1), want) for t, want in DOCUMENTED_SEED_0.items()
             if got[t][0] < want[0] - 0.05 or got[t][1] < want[1] - 0.05}
    assert not worse, worse


# docs/ct.md: corpora the tolerances were not tuned on, as measured: every type >= 97 % but on
# seed 2 the W recall (95.3 %, 81 of 85); overall precision / recall
NOT_TUNED = {1: ({}, (0.9985, 0.9985)), 2: ({"W": (97.0, 95.0)}, (0.9975, 0.9975))}


@pytest.mark.slow
@pytest.mark.parametrize("seed", sorted(NOT_TUNED))
def test_corpora_the_tolerances_were_not_tuned_on_give_the_documented_figures(seed):
    """Fresh shapes, positions and noise (seeds 1 and 2): precision and recall per type at least
    what docs/ct.md states (97 %, with the one shortfall stated), and the overall figures."""
    floors, (precision, recall) = NOT_TUNED[seed]
    r = corpus_benchmark(seed=seed)
    low = {t: (round(p, 1), round(q, 1)) for t, (p, q) in _per_type_pct(r).items()
           if p < floors.get(t, (97.0, 97.0))[0] or q < floors.get(t, (97.0, 97.0))[1]}
    assert not low, low
    assert r["overall"]["precision"] >= precision and r["overall"]["recall"] >= recall
