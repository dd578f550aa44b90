"""Freeze the shape analysis' results as golden files for tests/test_ct_golden.py.

    python scripts/ct_golden.py corpus      # tests/data/ct_golden_corpus.json.gz
    python scripts/ct_golden.py imagined    # tests/data/ct_golden_imagined.npz + .json.gz

``corpus``: every drawing of the default labelled corpus (``generate_corpus(DEFAULT_N_PER, seed=0)``: 16
per family and condition, the Hershey glyphs) analysed as ``corpus_benchmark`` does; per drawing its
name and graph (types, positions, strokes, sample indices, orientations, further visits, edges,
size). ``imagined``: the inputs and results of the analyses made while some built-in lessons learn
in mental space (every call of ``analyze`` inside :mod:`shapeshaper.learning.rehearsal`, a fixed
subset of them): the imagined paths (paper mm, as ``path_mm`` hands them over, with the other
strokes of the drawing where there are any) and their graphs.

Positions are written with ``repr`` precision (JSON floats round-trip exactly), so a comparison
against these files checks the analysis bit for bit. Regenerate only when the analysis is meant
to change, and say so in the commit.
"""

from __future__ import annotations

import gzip
import io
import json
import os
import sys
import tempfile

import numpy as np

from shapeshaper.atomic import write_bytes

DATA = os.path.join(os.path.dirname(__file__), "..", "tests", "data")
LESSONS = ("S", "cusp", "wiggle", "cross", "contact")
PER_LESSON = 5


def _graph(g) -> dict:
    """A compact form of a ShapeGraph: one list per CP, then the edges."""
    cps = [[cp.type, float(cp.pos[0]), float(cp.pos[1]), cp.stroke, cp.index, cp.orientation,
            [list(v) for v in cp.others]] for cp in g.points]
    return {"size": float(g.size), "n": g.n_strokes, "cps": cps, "edges": [[e.src, e.dst, e.kind] for e in g.edges]}


def _write_json_gz(path: str, doc) -> None:
    write_bytes(path, gzip.compress(json.dumps(doc, separators=(",", ":")).encode(), mtime=0))


def corpus() -> None:
    from shapeshaper.ct import analyze
    from shapeshaper.ct.corpus import DEFAULT_N_PER, generate_corpus

    items = generate_corpus(n_per=DEFAULT_N_PER, seed=0)
    doc = {"corpus": f"generate_corpus(n_per={DEFAULT_N_PER}, seed=0)",
           "items": [[it.name, _graph(analyze(it.strokes, y_up=it.y_up, units=it.units))] for it in items]}
    _write_json_gz(os.path.join(DATA, "ct_golden_corpus.json.gz"), doc)
    print(f"{len(items)} drawings")


def imagined() -> None:
    import shapeshaper.learning.rehearsal as reh
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.room import DrawingRoom

    calls: list[tuple[str, list[np.ndarray]]] = []
    real = reh.analyze

    def recorder(strokes, **kw):
        calls.append((lesson, [np.array(s, dtype=float) for s in strokes]))
        return real(strokes, **kw)

    reh.analyze = recorder
    try:
        with tempfile.TemporaryDirectory() as home, DrawingRoom() as room:
            for lesson in LESSONS:
                teach(lesson, home=home, mental_only=True, room=room)
    finally:
        reh.analyze = real
    chosen = []
    for lesson in LESSONS:
        mine = [c for c in calls if c[0] == lesson]
        # the imagined paths only (the other analyses are of demonstrated strokes): evenly spread
        picks = np.linspace(0, len(mine) - 1, min(PER_LESSON, len(mine))).round().astype(int)
        chosen.extend(mine[i] for i in sorted(set(picks.tolist())))
    arrays = {}
    doc = {"lessons": list(LESSONS), "cases": []}
    for n, (lesson, strokes) in enumerate(chosen):
        keys = []
        for j, s in enumerate(strokes):
            arrays[f"c{n}_s{j}"] = s
            keys.append(f"c{n}_s{j}")
        doc["cases"].append([lesson, keys, _graph(real(strokes, y_up=True, units="mm"))])
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    write_bytes(os.path.join(DATA, "ct_golden_imagined.npz"), buf.getvalue())
    _write_json_gz(os.path.join(DATA, "ct_golden_imagined.json.gz"), doc)
    print(f"{len(chosen)} analyses of {len(calls)} recorded")


if __name__ == "__main__":
    what = sys.argv[1:] or ["corpus", "imagined"]
    os.makedirs(DATA, exist_ok=True)
    for w in what:
        {"corpus": corpus, "imagined": imagined}[w]()
