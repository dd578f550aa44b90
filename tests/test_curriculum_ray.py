"""Real lessons on Ray: a worker SIGKILLed mid-lesson loses only that lesson (retried), and the
run's memory and lesson results are those of the same plan run one lesson after another in-process."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("ray")

PLAN = """mental_only = true
[[wave]]
lessons = [{shape = "line"}, {shape = "bump-up", seed = 1}]
[[wave]]
lessons = [{shape = "bump-down"}]
"""


def _lesson_workers() -> list[int]:
    """Ray workers running a lesson now (their process title is ``ray::run_lesson``)."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if (d / "cmdline").read_bytes().startswith(b"ray::run_lesson"):
                    pids.append(int(d.name))
            except OSError:
                pass
    return pids


def _results(run: Path) -> dict:
    out = {}
    for p in sorted((run / "lessons").glob("*.json")):
        rec = json.loads(p.read_text())
        s = {k: v for k, v in rec["summary"].items() if k not in ("timings", "wall_s")}
        s["strokes"] = [{k: v for k, v in st.items() if k != "seconds"} for st in s["strokes"]]
        out[p.stem] = (rec["status"], s, rec["new_entries"])
    return out


@pytest.mark.slow
def test_a_killed_worker_is_retried_and_the_run_matches_the_in_process_one(tmp_path, monkeypatch, capsys):
    from shapeshaper.cli import main
    from shapeshaper.learning.memory import LongTermMemory

    plan = tmp_path / "plan.toml"
    plan.write_text(PLAN)
    # the same plan one lesson after another in this process (Ray hidden)
    with monkeypatch.context() as m:
        m.setitem(sys.modules, "ray", None)
        rc = main(["curriculum", str(plan), "--out", str(tmp_path / "run-seq"), "--home", str(tmp_path / "home-seq"),
                   "--json"])
    assert rc == 0, capsys.readouterr().err
    capsys.readouterr()
    home = tmp_path / "home-ray"
    home.mkdir()
    shutil.copy(tmp_path / "home-seq" / "calibration.json", home)
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    proc = subprocess.Popen([sys.executable, "-m", "shapeshaper", "curriculum", str(plan), "--out",
                             str(tmp_path / "run-ray"), "--home", str(home), "--workers", "2", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    killed, seen = None, None
    deadline = time.monotonic() + 600
    while proc.poll() is None and killed is None and time.monotonic() < deadline:
        time.sleep(0.2)
        pids = _lesson_workers()
        if pids and seen is None:
            seen = time.monotonic()
        if pids and seen is not None and time.monotonic() - seen > 1.0:
            killed = pids[0]
            os.kill(killed, signal.SIGKILL)
    out, err = proc.communicate(timeout=900)
    assert killed is not None, "no lesson was seen running"
    assert proc.returncode == 0, err
    report = json.loads(out)
    assert [r["status"] for r in report["lessons"]] == ["done", "done", "done"]  # the killed one was retried
    assert "retr" in err or "died" in err or "killed" in err  # Ray said so (on stderr, not in the report)
    assert (home / "memory.json").read_bytes() == (tmp_path / "home-seq" / "memory.json").read_bytes()
    assert _results(tmp_path / "run-ray") == _results(tmp_path / "run-seq")
    assert len(LongTermMemory.open(home)) == report["memory"]["entries"]
