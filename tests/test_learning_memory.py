"""Long-term memory: versioned atomic file, crash-safe, corrupt refused, symmetry recall."""

import json
import multiprocessing as mp
import os
import signal

import numpy as np
import pytest

from shapeshaper.ct import CriticalPoint, ShapeGraph
from shapeshaper.errors import UserError
from shapeshaper.learning import memory as memmod
from shapeshaper.learning.memory import MEMORY_FILE, SYMMETRIES, LineMemory, LongTermMemory


def _graph(items):
    return ShapeGraph(tuple(CriticalPoint(t, p, 0, i, o) for i, (t, p, o) in enumerate(items)), units="mm")


BUMP_UP = _graph([("E", (-30, -10), None), ("B", (0, 20), "Vmax"), ("E", (30, -10), None)])
GENES = np.array([[np.log(1.0), np.log(5.0), 0.0, 1.0], [np.log(4.0), np.log(0.5), 0.3, 1.1]])


def test_missing_file_is_empty_and_roundtrip(tmp_path):
    m = LongTermMemory.open(tmp_path)
    assert len(m) == 0
    m.learn(BUMP_UP, GENES, 0.97, "bump-up")
    obj = json.loads((tmp_path / MEMORY_FILE).read_text())
    assert obj["format"] == "shapeshaper-motor-memory" and obj["version"] == 1
    m2 = LongTermMemory.open(tmp_path)
    assert len(m2) == 3  # one stroke + two CP associations
    r = m2.recall_stroke(BUMP_UP)
    assert r is not None and np.allclose(r.genes, GENES)


LINE = LineMemory((1,), np.array([0.4]), np.vstack([GENES[:1], GENES]), 0.57, 0.996, 0.999)


def test_a_followed_line_is_kept_recalled_and_mapped_by_symmetry(tmp_path):
    m = LongTermMemory.open(tmp_path)
    m.learn(BUMP_UP, GENES, 0.97, "bump-up", line=LINE)
    r = LongTermMemory.open(tmp_path).recall_stroke(BUMP_UP)
    assert r is not None and r.line is not None
    assert r.line.before_cp == (1,) and np.allclose(r.line.time_frac, [0.4])
    assert np.allclose(r.line.genes, LINE.genes) and r.line.error_mm == pytest.approx(0.57)
    assert r.line.score == pytest.approx(0.996) and r.line.judgement == pytest.approx(0.999)
    assert LongTermMemory.open(tmp_path).recall_cp(BUMP_UP, 1) is not None  # CP entries keep no line
    # the bump seen as a bump-left: the line's genes swap Kxx and Kzz as the stroke's do
    left = _graph([("E", (10, -30), None), ("B", (-20, 0), "Umin"), ("E", (10, 30), None)])
    r = LongTermMemory.open(tmp_path).recall_stroke(left)
    assert r is not None and r.line is not None
    assert np.allclose(r.line.genes[:, [1, 0]], LINE.genes[:, :2])
    assert np.allclose(r.line.genes[:, 2:], LINE.genes[:, 2:])


def test_a_line_that_does_not_fit_its_stroke_is_refused(tmp_path):
    m = LongTermMemory.open(tmp_path)
    m.learn(BUMP_UP, GENES, 0.97, line=LINE)
    path = tmp_path / MEMORY_FILE
    obj = json.loads(path.read_text())
    stroke = next(e for e in obj["entries"] if e["kind"] == "stroke")
    stroke["line"]["genes"] = stroke["line"]["genes"][:2]  # 2 targets + 1 via point need 3 genes
    path.write_text(json.dumps(obj))
    with pytest.raises(UserError, match="corrupt"):
        LongTermMemory.open(tmp_path)


def test_recall_bump_left_from_bump_up_swaps_stiffness(tmp_path):
    m = LongTermMemory.open(tmp_path)
    m.learn(BUMP_UP, GENES, 0.97)
    # bump-left: the bump-up rotated by 90 degrees, a minimum of U: Kxx and Kzz must swap
    left = _graph([("E", (10, -30), None), ("B", (-20, 0), "Umin"), ("E", (10, 30), None)])
    r = m.recall_cp(left, 1)
    assert r is not None
    assert r.genes[0, 0] == pytest.approx(GENES[0, 1]) and r.genes[0, 1] == pytest.approx(GENES[0, 0])


def test_symmetries_form_the_square_group():
    p = np.array([[1.0, 2.0]])
    images = {tuple(g.points(p)[0]) for g in SYMMETRIES}
    assert len(images) == 8
    assert {g.orientation("Vmax") for g in SYMMETRIES} == {"Umax", "Umin", "Vmax", "Vmin"}


def test_corrupt_and_wrong_version_are_refused(tmp_path):
    (tmp_path / MEMORY_FILE).write_text('{"format": "shapeshaper-motor-memory", "version": 1, "entr')
    with pytest.raises(UserError, match="unreadable"):
        LongTermMemory.open(tmp_path)
    (tmp_path / MEMORY_FILE).write_text(json.dumps({"format": "shapeshaper-motor-memory", "version": 99,
                                                    "entries": []}))
    with pytest.raises(UserError, match="version"):
        LongTermMemory.open(tmp_path)


def test_failed_write_leaves_previous_memory_intact(tmp_path, monkeypatch):
    m = LongTermMemory.open(tmp_path)
    m.learn(BUMP_UP, GENES, 0.97)
    before = (tmp_path / MEMORY_FILE).read_bytes()

    def half_write(path, obj):  # write half of the file to the temporary file, then crash
        from shapeshaper import atomic

        text = json.dumps(obj)
        real = atomic.os.replace
        monkeypatch.setattr(atomic.os, "replace", lambda *a: (_ for _ in ()).throw(OSError(5, "crash")))
        try:
            atomic.write_text(path, text[: len(text) // 2])
        finally:
            monkeypatch.setattr(atomic.os, "replace", real)

    monkeypatch.setattr(memmod, "write_json", half_write)
    other = _graph([("E", (0, 0), None), ("E", (30, 20), None)])
    with pytest.raises(UserError):
        m.learn(other, GENES[:1], 0.99)
    assert (tmp_path / MEMORY_FILE).read_bytes() == before
    assert len(LongTermMemory.open(tmp_path)) == 3
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def _writer(home):  # writes big memories forever (killed by the parent)
    m = LongTermMemory.open(home)
    k = 0
    while True:
        k += 1
        g = _graph([("E", (0, 0), None)] + [("B", (i * 3.0 + k % 7, (i % 2) * 5.0), "Vmax") for i in range(1, 60)]
                   + [("E", (200, 0), None)])
        m.learn(g, np.tile(GENES[:1], (60, 1)), 0.9 + (k % 10) / 100)


def test_sigkill_mid_write_never_corrupts(tmp_path):
    LongTermMemory.open(tmp_path).learn(BUMP_UP, GENES, 0.97)
    ctx = mp.get_context("fork")
    for delay in (0.15, 0.3, 0.45):
        p = ctx.Process(target=_writer, args=(str(tmp_path),))
        p.start()
        p.join(delay)
        os.kill(p.pid, signal.SIGKILL)
        p.join()
        m = LongTermMemory.open(tmp_path)  # loads: old or new, never half
        assert m.recall_stroke(BUMP_UP) is not None
