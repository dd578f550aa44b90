#!/usr/bin/env python
"""A curriculum at scale (issue 20): a 12-lesson, two-wave curriculum on Ray, measured.

1. speed-up: the curriculum (wave 1: eight primitives; wave 2: the composites ``S``, ``eight``,
   ``cross``, ``tee``) on a local Ray instance of 2 workers against 1 worker: wall time, and the
   merged long-term memory (SHA-256 of its file) and every lesson's result (its summary without
   wall times) identical;
2. reuse: wave 2's explorative mental simulations against the same shapes learned from an empty
   memory (a one-wave run of the composites alone);
3. a SIGKILLed lesson: a run whose Ray worker is killed mid-lesson completes, the lesson is
   retried or reported failed, the memory file loads;
4. a second Ray node: ``ray start --head`` and a second ``ray start --address`` on this machine
   (both started by this script, stopped by their process ids), the composites' plan run
   unchanged with ``--address``: the same memory as the local run of step 2.

Every run is ``shapeshaper curriculum PLAN --mental-only --json`` in a subprocess, in a fresh home
seeded with one calibration (learned once, first), so that the timings compare lessons only.

Usage: python scripts/bench_curriculum.py [--quick] [--skip speedup,reuse,kill,cluster] [--json FILE]
       [--png FILE] [--calibration FILE]
Needs Ray: pip install -e ".[scale]".
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PRIMITIVES = ("line", "bump-up", "bump-down", "bump-left", "bump-right", "cusp", "wiggle", "angle")
COMPOSITES = ("S", "eight", "cross", "tee")
QUICK_PRIMITIVES = ("line", "bump-up")
QUICK_COMPOSITES = ("S", "cross")


def plan_toml(waves: list[tuple[str, tuple[str, ...]]]) -> str:
    out = ["mental_only = true", ""]
    for name, shapes in waves:
        out += ["[[wave]]", f'name = "{name}"',
                "lessons = [" + ", ".join(f'{{shape = "{s}", seed = {i}}}' for i, s in enumerate(shapes)) + "]", ""]
    return "\n".join(out)


IN_PROCESS = ("import sys; sys.modules['ray'] = None; from shapeshaper.cli import entry; sys.exit(entry())")
"""The command with Ray hidden: the lessons one after another in its own process."""


def cli(*args: str, env=None, popen: bool = False, in_process: bool = False):
    cmd = [sys.executable, *(("-c", IN_PROCESS) if in_process else ("-m", "shapeshaper")), *args]
    if popen:
        return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return subprocess.run(cmd, env=env, capture_output=True, text=True)


def run_plan(plan: Path, run: Path, home: Path, *extra: str, in_process: bool = False) -> tuple[dict, float]:
    """One curriculum run; (its report, wall s of the whole command)."""
    t = time.perf_counter()
    p = cli("curriculum", str(plan), "--out", str(run), "--home", str(home), "--json", *extra, in_process=in_process)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        raise SystemExit(f"curriculum run failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    return json.loads(p.stdout), wall


def fresh_home(root: Path, name: str, calibration: Path) -> Path:
    h = root / name
    h.mkdir()
    shutil.copy(calibration, h / "calibration.json")
    return h


def lesson_results(run: Path) -> dict[str, dict]:
    """Every lesson's summary and new memory entries, without what depends on the machine (times,
    worker)."""
    out = {}
    for p in sorted((run / "lessons").glob("*.json")):
        rec = json.loads(p.read_text())
        s = dict(rec.get("summary") or {})
        s.pop("timings", None)
        s.pop("wall_s", None)
        for st in s.get("strokes", []):
            st.pop("seconds", None)
        out[p.stem] = {"status": rec["status"], "summary": s, "new_entries": rec.get("new_entries")}
    return out


def ideal_speedup(rows: list[dict], slots: int = 2) -> float:
    """The speed-up ``slots`` workers could reach at most with these lessons' own wall times: each
    wave's lessons handed in plan order to the first free worker, waves one after another (the
    merge waits for a wave's last lesson)."""
    total = makespan = 0.0
    for wave in sorted({r["wave"] for r in rows}):
        free = [0.0] * slots
        for r in (r for r in rows if r["wave"] == wave):
            i = free.index(min(free))
            free[i] += r["wall_s"]
            total += r["wall_s"]
        makespan += max(free)
    return total / makespan if makespan else 1.0


def ray_lesson_pids() -> list[int]:
    """Process ids of the Ray workers running a lesson now (their title is ``ray::run_lesson``)."""
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if cmd.startswith("ray::run_lesson"):
            pids.append(int(d.name))
    return pids


def kill_one_lesson(plan: Path, run: Path, home: Path, after_s: float) -> dict:
    """Run ``plan`` and SIGKILL the first Ray worker seen running a lesson ``after_s`` into it."""
    proc = cli("curriculum", str(plan), "--out", str(run), "--home", str(home), "--json", "--workers", "2",
               popen=True)
    killed, t0 = None, time.perf_counter()
    while proc.poll() is None and killed is None:
        time.sleep(0.5)
        pids = ray_lesson_pids()
        if pids and time.perf_counter() - t0 > after_s:
            killed = pids[0]
            os.kill(killed, signal.SIGKILL)
    out, err = proc.communicate()
    rep = json.loads(out) if proc.returncode == 0 else None
    from shapeshaper.learning.memory import LongTermMemory

    mem = len(LongTermMemory.open(home))
    return {"killed_pid": killed, "returncode": proc.returncode, "memory_entries": mem,
            "lessons": None if rep is None else [(r["shape"], r["status"], r["error"]) for r in rep["lessons"]],
            "stderr_tail": err.strip().splitlines()[-3:]}


def ray_cluster(port: int) -> list[subprocess.Popen]:
    """A head node and a second node on this machine (1 CPU each), started with ``--block`` so
    that each is one process group of ours to stop."""
    ray = shutil.which("ray") or str(Path(sys.executable).with_name("ray"))
    common = ["--block", "--num-cpus", "1", "--disable-usage-stats"]
    head = subprocess.Popen([ray, "start", "--head", "--port", str(port), "--include-dashboard", "false", *common],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    time.sleep(8)
    node = subprocess.Popen([ray, "start", "--address", f"127.0.0.1:{port}", *common],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    time.sleep(8)
    return [node, head]


def stop(procs: list[subprocess.Popen]) -> None:
    for p in procs:  # each was started in a session of its own: its group is ours alone
        try:
            os.killpg(p.pid, signal.SIGTERM)
            p.wait(timeout=30)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2 + 2 lessons instead of 8 + 4")
    ap.add_argument("--skip", default="", help="comma-separated steps to skip: speedup, reuse, kill, cluster")
    ap.add_argument("--calibration", type=Path, help="a calibration.json to start every home with")
    ap.add_argument("--port", type=int, default=6391, help="the head node's port for the cluster step")
    ap.add_argument("--json", type=Path, help="also write the figures here")
    ap.add_argument("--png", type=Path, help="copy the 2-worker run's report.png here")
    args = ap.parse_args()
    skip = set(filter(None, args.skip.split(",")))
    prims, comps = (QUICK_PRIMITIVES, QUICK_COMPOSITES) if args.quick else (PRIMITIVES, COMPOSITES)
    figures: dict = {"lessons": len(prims) + len(comps), "date": time.strftime("%Y-%m-%d"), "cpus": os.cpu_count()}
    with tempfile.TemporaryDirectory(prefix="bench-curriculum-") as tmp:
        root = Path(tmp)
        plan = root / "plan.toml"
        plan.write_text(plan_toml([("primitives", prims), ("composites", comps)]))
        scratch_plan = root / "composites.toml"
        scratch_plan.write_text(plan_toml([("composites", comps)]))  # the seeds wave 2 has
        calib = args.calibration
        if calib is None:  # learned once, then copied into every home
            h = root / "calib-home"
            p = cli("calibrate", "--home", str(h))
            if p.returncode != 0:
                raise SystemExit(f"calibration failed: {p.stderr.strip()}")
            calib = h / "calibration.json"
        print(f"curriculum: {len(prims)} primitives then {len(comps)} composites, --mental-only", flush=True)
        runs = {}
        if "speedup" not in skip:
            for w in (1, 2, 0):  # 0: in-process, Ray hidden (numba's loops on every core)
                extra = ("--workers", str(w)) if w else ()
                rep, wall = run_plan(plan, root / f"run{w}", fresh_home(root, f"home{w}", calib), *extra,
                                     in_process=not w)
                runs[w] = (rep, wall)
                print(f"  {f'{w} Ray worker(s)' if w else 'in-process'}: {wall:.1f} s command, "
                      f"{rep['totals']['wall_s']:.1f} s run ({rep['totals']['lesson_wall_s']:.1f} s of lessons), "
                      f"memory {rep['memory']['entries']} associations sha256 {rep['memory']['sha256'][:12]}",
                      flush=True)
            if args.png:
                shutil.copy(root / "run2" / "report.png", args.png)
            same_mem = runs[1][0]["memory"]["sha256"] == runs[2][0]["memory"]["sha256"]
            same_files = (root / "home1/memory.json").read_bytes() == (root / "home2/memory.json").read_bytes()
            same_lessons = lesson_results(root / "run1") == lesson_results(root / "run2")
            same_in_process = (root / "home0/memory.json").read_bytes() == (root / "home2/memory.json").read_bytes() \
                and lesson_results(root / "run0") == lesson_results(root / "run2")
            run_s = {w: runs[w][0]["totals"]["wall_s"] for w in runs}
            bound = ideal_speedup(runs[1][0]["lessons"])
            figures["speedup"] = {"command_s": {w: round(runs[w][1], 1) for w in runs}, "run_s": run_s,
                                  "speedup_command": round(runs[1][1] / runs[2][1], 2),
                                  "speedup_run": round(run_s[1] / run_s[2], 2),
                                  "speedup_vs_in_process": round(runs[0][1] / runs[2][1], 2),
                                  "ideal_speedup_from_lesson_times": round(bound, 2),
                                  "same_memory_file": same_files, "same_memory_sha": same_mem,
                                  "same_lesson_results": same_lessons, "in_process_same": same_in_process}
            print(f"  speed-up 2 vs 1 workers: {runs[1][1] / runs[2][1]:.2f}x command, {run_s[1] / run_s[2]:.2f}x "
                  f"run (without Ray's start; at most {bound:.2f}x with the 1-worker lesson times and the waves' "
                  f"barrier); 2 workers vs in-process: {runs[0][1] / runs[2][1]:.2f}x; merged memory "
                  f"identical: {same_files}; per-lesson results identical: {same_lessons}; in-process the same: "
                  f"{same_in_process}", flush=True)
        if "reuse" not in skip:
            rep0, _ = run_plan(scratch_plan, root / "scratch", fresh_home(root, "home-scratch", calib),
                               "--workers", "2")
            figures["scratch_memory_sha256"] = rep0["memory"]["sha256"]
            rows = []
            wave2 = {r["shape"]: r for r in (runs[2][0]["lessons"] if 2 in runs else []) if r["wave"] == 2}
            for r in rep0["lessons"]:
                w2 = wave2.get(r["shape"], {})
                rows.append({"shape": r["shape"], "scratch_sims": r["mental_simulations"],
                             "wave2_sims": w2.get("mental_simulations"), "wave2_recalled": w2.get("recalled_targets"),
                             "targets": r["targets"], "scratch_eq7": r["eq7"], "wave2_eq7": w2.get("eq7")})
            figures["reuse"] = rows
            print("  | shape | targets | explorative sims from empty memory | in wave 2 | recalled in wave 2 | "
                  "Eq. 7 empty / wave 2 |")
            for r in rows:
                print(f"  | {r['shape']} | {r['targets']} | {r['scratch_sims']} | {r['wave2_sims']} | "
                      f"{r['wave2_recalled']} | {r['scratch_eq7']} / {r['wave2_eq7']} |", flush=True)
        if "kill" not in skip:
            kplan = root / "kill.toml"
            kplan.write_text(plan_toml([("primitives", prims[:3])]))
            k = kill_one_lesson(kplan, root / "run-kill", fresh_home(root, "home-kill", calib), after_s=5.0)
            figures["kill"] = k
            print(f"  SIGKILL of worker {k['killed_pid']} mid-lesson: exit {k['returncode']}, lessons {k['lessons']}, "
                  f"memory loads with {k['memory_entries']} associations", flush=True)
        if "cluster" not in skip:
            procs = ray_cluster(args.port)
            try:
                repc, wallc = run_plan(scratch_plan, root / "run-cluster", fresh_home(root, "home-cluster", calib),
                                       "--address", f"127.0.0.1:{args.port}")
            finally:
                stop(procs)
            same = repc["memory"]["sha256"] == figures.get("scratch_memory_sha256")
            workers = sorted({r["worker"] for r in repc["lessons"]})
            figures["cluster"] = {"wall_s": round(wallc, 1), "slots": repc["engine"]["slots"], "workers": workers,
                                  "same_memory_as_local": same if "scratch_memory_sha256" in figures else None}
            print(f"  on a 2-node Ray cluster (--address): {wallc:.1f} s, {repc['engine']['slots']} CPUs, workers "
                  f"{workers}; memory as the local run: {figures['cluster']['same_memory_as_local']}", flush=True)
    if args.json:
        args.json.write_text(json.dumps(figures, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
