"""The shape analysis gives exactly the results frozen in tests/data/ (its compiled passes change
nothing).

The golden files were written by ``python scripts/ct_golden.py`` from the analysis as it was
before its passes were compiled (commit "tests: golden shape-analysis results"):

* ``ct_golden_corpus.json.gz``: the graph of every drawing of the default labelled corpus
  (``generate_corpus(n_per=16, seed=0)``, 1,350 drawings: every family under every condition,
  7,500-sample strokes among them, and the Hershey glyphs);
* ``ct_golden_imagined.npz`` / ``.json.gz``: analyses made while the built-in lessons ``S``,
  ``cusp``, ``wiggle``, ``cross`` and ``contact`` learn in mental space (evenly spread over every
  call of ``analyze`` in :mod:`shapeshaper.learning.rehearsal`): the strokes handed over (the
  imagined path in paper mm, with the other strokes of the drawing where there are any; some are
  the perceived strokes the goal is built from) and their graphs.

Each graph is compared whole: types, strokes, orientations, edges and stroke count exactly;
positions and size to 1e-9 of their value; sample indices (of each CP and of its further visits)
exactly or to one sample. Bit for bit on the EPYC VM the files were written on, where the JSON
floats round-trip. A CPU whose numpy or LLVM rounds ``exp``, ``hypot`` or ``arctan2`` in another
last bit moves positions by ~1e-15 of their value, and a visit whose interpolated sample index is
a half (a crossing midway between two samples: ``hershey-x-dense`` on a Zen 3 EPYC without
AVX-512) then rounds to its neighbour: one sample, at the same position to 1e-9.
"""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import numpy as np
import pytest

from shapeshaper.ct import analyze

DATA = Path(__file__).parent / "data"


def _graph(g) -> dict:
    """The golden files' compact form of a ShapeGraph (as scripts/ct_golden.py writes it)."""
    cps = [[cp.type, float(cp.pos[0]), float(cp.pos[1]), cp.stroke, cp.index, cp.orientation,
            [list(v) for v in cp.others]] for cp in g.points]
    return {"size": float(g.size), "n": g.n_strokes, "cps": cps, "edges": [[e.src, e.dst, e.kind] for e in g.edges]}


def _same(a, b) -> bool:
    """Equal structure and values, floats to 1e-9 of their size."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, (int, float)) and isinstance(b, (int, float)) and abs(a - b) <= 1e-9 * max(1.0, abs(b))
    return a == b


def _same_graph(a: dict, b: dict) -> bool:
    """Two graphs in the golden files' form alike (module docstring): sample indices to one sample,
    the rest as :func:`_same`."""
    if a.keys() != b.keys() or len(a["cps"]) != len(b["cps"]):
        return False
    if not all(_same(a[k], b[k]) for k in a if k != "cps"):
        return False
    for (t, x, y, k, i, o, vis), (t2, x2, y2, k2, i2, o2, vis2) in zip(a["cps"], b["cps"]):
        if (t, k, o) != (t2, k2, o2) or not _same([x, y], [x2, y2]) or abs(i - i2) > 1 or len(vis) != len(vis2):
            return False
        if any(s1 != s2 or abs(j1 - j2) > 1 for (s1, j1), (s2, j2) in zip(vis, vis2)):
            return False
    return True


def _load(name: str):
    return json.loads(gzip.decompress((DATA / name).read_bytes()))


@pytest.fixture(scope="module")
def corpus_items():
    from shapeshaper.ct.corpus import generate_corpus

    doc = _load("ct_golden_corpus.json.gz")
    n_per, seed = 16, 0
    assert doc["corpus"] == f"generate_corpus(n_per={n_per}, seed={seed})"
    items = generate_corpus(n_per=n_per, seed=seed)
    assert [it.name for it in items] == [name for name, _ in doc["items"]]
    return items, [g for _, g in doc["items"]]


def test_golden_corpus_is_the_corpus_analysed(corpus_items):
    items, golden = corpus_items
    assert len(items) == 1350
    assert {it.condition for it in items} >= {"dense", "camera", "clean"}
    assert any(len(s) == 7500 for it in items for s in it.strokes)
    types = {cp[0] for g in golden for cp in g["cps"]}
    assert types == {"E", "B", "W", "D", "X", "C", "T", "S", "Co", "P", "A"}


def test_corpus_graphs_are_identical_to_the_golden_ones(corpus_items):
    items, golden = corpus_items
    differ = [it.name for it, want in zip(items, golden)
              if not _same_graph(_graph(analyze(it.strokes, y_up=it.y_up, units=it.units)), want)]
    assert not differ, f"{len(differ)} drawings differ, e.g. {differ[:5]}"


def test_imagined_paths_graphs_are_identical_to_the_golden_ones():
    doc = _load("ct_golden_imagined.json.gz")
    with np.load(DATA / "ct_golden_imagined.npz") as arrays:
        cases = [(lesson, [arrays[k] for k in keys], want) for lesson, keys, want in doc["cases"]]
    assert {lesson for lesson, _, _ in cases} == set(doc["lessons"])
    assert any(len(s) > 900 for _, strokes, _ in cases for s in strokes)  # the imagined paths
    differ = [(n, lesson) for n, (lesson, strokes, want) in enumerate(cases)
              if not _same_graph(_graph(analyze(strokes, y_up=True, units="mm")), want)]
    assert not differ, differ


def test_a_changed_result_is_caught(corpus_items):
    """The comparison can fail: a path moved by a millionth of its size gives other positions."""
    items, golden = corpus_items
    it = next(i for i in items if i.condition == "dense")
    moved = [s + 1e-6 * np.hypot(*np.ptp(s, axis=0)) for s in it.strokes]
    assert not _same_graph(_graph(analyze(moved, y_up=it.y_up, units=it.units)), golden[items.index(it)])


def test_a_sample_index_two_samples_off_is_caught(corpus_items):
    """Indices are compared to one sample (a half-sample tie), not more."""
    items, golden = corpus_items
    want = next(g for g in golden if g["cps"])
    moved = json.loads(json.dumps(want))
    moved["cps"][0][4] += 2
    assert _same_graph(want, json.loads(json.dumps(want))) and not _same_graph(moved, want)
    moved["cps"][0][4] -= 1
    assert _same_graph(moved, want)
