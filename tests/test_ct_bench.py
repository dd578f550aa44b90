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
    for v in r["per_type"].values():
        assert v["truth"] > 0 and 0.0 <= v["precision"] <= 1.0 and 0.0 <= v["recall"] <= 1.0


@pytest.mark.slow
def test_default_corpus_meets_97_percent_per_type():
    r = corpus_benchmark()
    low = {t: (round(v["precision"], 3), round(v["recall"], 3))
           for t, v in r["per_type"].items() if min(v["precision"], v["recall"]) < 0.97}
    assert not low, low
