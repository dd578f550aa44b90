"""A curriculum run: waves merged into the home folder's memory, resume, failures, the fallback
without Ray. The lessons here are stand-ins (``_fake_lesson``) so that the run's bookkeeping is
tested in milliseconds; tests/test_curriculum_ray.py runs real lessons."""

from __future__ import annotations

import csv
import json
import sys

import numpy as np
import pytest

from shapeshaper.cli import main
from shapeshaper.curriculum import engine as engine_mod
from shapeshaper.curriculum import runner
from shapeshaper.curriculum.engine import SequentialEngine, make_engine
from shapeshaper.curriculum.plan import parse_plan
from shapeshaper.errors import UserError
from shapeshaper.learning.memory import LongTermMemory, MemoryEntry

PLAN = {"wave": [{"name": "primitives", "lessons": [{"shape": "line"}, {"shape": "bump-up", "seed": 2},
                                                    {"shape": "cusp"}]},
                 {"name": "composites", "lessons": [{"shape": "S"}, {"shape": "eight", "seed": 1}]}]}


def _fake_lesson(spec, calibration, memory, options):
    """A stand-in for :func:`shapeshaper.curriculum.task.run_lesson`: learns one association per
    lesson (its types from the shape's name, its geometry from the seed) and recalls as many targets as the memory
    it was given holds entries; fails for a shape named ``cusp`` if ``options['fail_cusp']``."""
    assert calibration == b"calibration-bytes"
    if spec["shape"] == "cusp" and options.get("fail_cusp"):
        return {"key": "", "status": "failed", "error": "the arm cannot reach the shape", "worker": "w:1",
                "wall_s": 0.1}
    e = MemoryEntry("cp", ("E", spec["shape"], "E"), (None, "Vmax", None),
                    np.array([[-1.0, -spec["seed"] / 10.0], [0.0, 0.0], [1.0, 0.3]]), np.array([[0.1, 0.2, 0.0, 1.0]]),
                    0.9, spec["shape"]).to_json()
    e.pop("stamp")
    held = len((memory or {}).get("entries", []))
    summary = {"shape": spec["shape"], "avp": ["E", "B", "E"], "mental_simulations": 40 - 10 * min(held, 3),
               "line_simulations": 5, "best_mental_score": 0.99, "mental_judgement": 0.98,
               "strokes": [{"recalled": [held > 0, held > 1]}],
               "memory": {"path": "memory.json", "recalled_targets": min(held, 2)}}
    return {"key": "", "status": "done", "summary": summary, "new_entries": [e], "ink_demo_mean_mm": None,
            "rrd": b"recording of " + spec["shape"].encode() if options.get("rrd") else None, "worker": "w:1",
            "wall_s": 0.1}


def _fake_calibration(calibration):
    return {"status": "done", "calibration": b"calibration-bytes", "cached": calibration is not None, "worker": "w:1"}


@pytest.fixture
def fakes(monkeypatch):
    calls = []

    def lesson(*args):
        calls.append(args[0]["shape"])
        return _fake_lesson(*args)

    monkeypatch.setattr(runner, "run_lesson", lesson)
    monkeypatch.setattr(runner, "calibrate_home", _fake_calibration)
    return calls


def _run(tmp_path, name: str, plan=PLAN, **kw):
    return runner.run_curriculum(parse_plan(plan), tmp_path / f"run-{name}", tmp_path / f"home-{name}",
                                 engine=SequentialEngine(), **kw)


def test_each_wave_starts_from_the_memory_the_previous_one_left(tmp_path, fakes):
    rep = _run(tmp_path, "a")
    rows = {r["shape"]: r for r in rep["lessons"]}
    assert [rows[s]["recalled_targets"] for s in ("line", "bump-up", "cusp")] == [0, 0, 0]  # empty memory
    assert [rows[s]["recalled_targets"] for s in ("S", "eight")] == [2, 2]  # wave 1's three entries
    mem = LongTermMemory.open(tmp_path / "home-a")
    assert len(mem) == 5 and mem.n_writes == 5  # one write stamp per lesson
    assert [w["entries_after"] for w in rep["waves"]] == [3, 5]
    assert (tmp_path / "home-a" / "calibration.json").read_bytes() == b"calibration-bytes"
    with open(tmp_path / "run-a" / "report.csv") as f:
        table = list(csv.DictReader(f))
    assert [r["shape"] for r in table] == ["line", "bump-up", "cusp", "S", "eight"]
    assert table[3]["recalled_targets"] == "2" and table[3]["wave"] == "2"
    assert (tmp_path / "run-a" / "report.png").stat().st_size > 1000
    assert json.loads((tmp_path / "run-a" / "report.json").read_text())["totals"]["done"] == 5


def test_an_interrupted_run_resumes_where_it_stopped_with_the_same_memory(tmp_path, fakes, monkeypatch):
    _run(tmp_path, "whole")
    reference = (tmp_path / "home-whole" / "memory.json").read_bytes()
    fakes.clear()

    def dies_on_the_fourth(*args):  # the coordinator is stopped (Ctrl-C) during wave 2's first lesson
        if len(fakes) == 3:
            raise KeyboardInterrupt
        fakes.append(args[0]["shape"])
        return _fake_lesson(*args)

    monkeypatch.setattr(runner, "run_lesson", dies_on_the_fourth)
    with pytest.raises(KeyboardInterrupt):
        _run(tmp_path, "b")
    assert len(list((tmp_path / "run-b" / "lessons").glob("*.json"))) == 3
    assert len(LongTermMemory.open(tmp_path / "home-b")) == 3  # wave 1 merged whole, nothing of wave 2
    calls: list = []
    monkeypatch.setattr(runner, "run_lesson", lambda *a: calls.append(a[0]["shape"]) or _fake_lesson(*a))
    rep = _run(tmp_path, "b")
    assert calls == ["S", "eight"]  # only what had not run
    assert (tmp_path / "home-b" / "memory.json").read_bytes() == reference
    assert rep["totals"]["done"] == 5
    calls.clear()
    _run(tmp_path, "b")  # a finished run: nothing to do, nothing changes
    assert calls == [] and (tmp_path / "home-b" / "memory.json").read_bytes() == reference


def test_a_failed_lesson_is_reported_and_the_run_goes_on(tmp_path, fakes):
    plan = parse_plan(PLAN)
    rep = runner.run_curriculum(plan, tmp_path / "run-f", tmp_path / "home-f", engine=_FailingCusp())
    rows = {r["shape"]: r for r in rep["lessons"]}
    assert rows["cusp"]["status"] == "failed" and "cannot reach" in rows["cusp"]["error"]
    assert all(rows[s]["status"] == "done" for s in ("line", "bump-up", "S", "eight"))
    assert rep["totals"] == {**rep["totals"], "done": 4, "failed": 1}
    assert len(LongTermMemory.open(tmp_path / "home-f")) == 4  # the others' entries, merged


class _FailingCusp(SequentialEngine):
    """The sequential engine, telling the stand-in lesson to fail the ``cusp``."""

    def run(self, jobs, on_done, on_start=None, on_tick=None):
        jobs = [(k, fn, args[:3] + ({**args[3], "fail_cusp": True},)) if len(args) == 4 else (k, fn, args)
                for k, fn, args in jobs]
        super().run(jobs, on_done, on_start, on_tick)


def test_rrd_writes_one_recording_per_lesson_in_the_run_folder(tmp_path, fakes):
    rep = _run(tmp_path, "r", rrd=True)
    files = sorted(p.name for p in (tmp_path / "run-r" / "rrd").glob("*.rrd"))
    assert len(files) == 5 and all(r["status"] == "done" for r in rep["lessons"])
    rec = json.loads((tmp_path / "run-r" / "lessons" / files[0].replace(".rrd", ".json")).read_text())
    assert open(rec["rrd"], "rb").read() == b"recording of line"  # the record points at its file, not the bytes


def test_a_run_folder_belongs_to_its_plan(tmp_path, fakes):
    _run(tmp_path, "p")
    other = {"wave": [{"lessons": [{"shape": "S", "seed": 9}]}]}
    with pytest.raises(UserError, match="another plan"):
        runner.run_curriculum(parse_plan(other), tmp_path / "run-p", tmp_path / "home-p", engine=SequentialEngine())
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    with pytest.raises(UserError, match="other files"):
        runner.run_curriculum(parse_plan(other), tmp_path / "full", tmp_path / "home-p", engine=SequentialEngine())


def test_without_ray_the_lessons_run_in_process_and_say_how_to_parallelise(tmp_path, fakes, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` fails as it does without the extra
    assert not engine_mod.ray_available()
    lines: list = []
    assert isinstance(make_engine(2, None, say=lines.append), SequentialEngine)
    assert len(lines) == 1 and "pip install shapeshaper[scale]" in lines[0]
    rc = main(["curriculum", "--shapes", "line,S", "--out", str(tmp_path / "run"), "--home", str(tmp_path / "h"),
               "--json"])
    out, err = capsys.readouterr()
    assert rc == 0
    assert "pip install shapeshaper[scale]" in err
    report = json.loads(out)
    assert report["engine"]["name"] == "in-process" and report["totals"]["done"] == 2
    assert fakes == ["line", "S"]


def test_joining_a_cluster_without_ray_is_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)
    rc = main(["curriculum", "--shapes", "line", "--out", str(tmp_path / "run"), "--address", "127.0.0.1:6379"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "--address needs Ray" in err and len(err.splitlines()) == 1


def test_entries_another_process_writes_during_a_wave_are_kept(tmp_path, fakes, monkeypatch):
    home = tmp_path / "home-c"
    foreign = MemoryEntry("cp", ("E", "foreign", "E"), (None, "Vmax", None), np.array([[-1.0, 0.0], [0.0, 0.0]]),
                          np.array([[0.1, 0.2, 0.0, 1.0]]), 0.9, "teach")

    def with_a_concurrent_teach(*args):
        if args[0]["shape"] == "line":  # a `shapeshaper teach` on the same home, during wave 1
            LongTermMemory.open(home).merge([foreign])
        return _fake_lesson(*args)

    monkeypatch.setattr(runner, "run_lesson", with_a_concurrent_teach)
    _run(tmp_path, "c")
    shapes = sorted(e.shape for e in LongTermMemory.open(home).entries)
    assert shapes == sorted(["teach", "line", "bump-up", "cusp", "S", "eight"])
    note = json.loads((tmp_path / "run-c" / "waves" / "0.merged.json").read_text())["note"]
    assert "another process" in note


def test_an_address_nothing_answers_on_is_one_line(tmp_path, capsys):
    pytest.importorskip("ray")
    import socket

    s = socket.socket()
    s.bind(("127.0.0.1", 0))  # a port of ours that nothing listens on
    port = s.getsockname()[1]
    s.close()
    rc = main(["curriculum", "--shapes", "line", "--out", str(tmp_path / "run"), "--address", f"127.0.0.1:{port}"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "no Ray cluster answers at" in err and len(err.splitlines()) == 1
