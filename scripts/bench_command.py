#!/usr/bin/env python
"""Wall time of the command a user types: `shapeshaper teach --shape S`, from an empty home
(calibration and learning from scratch) and again with calibration and memory cached.

Each run is a new interpreter, as a user's. With ``--against DIR`` (another checkout of the
project, e.g. a `git worktree` of an older commit) the two trees run alternately, cold then warm,
``--repeats`` times each, so that both see the same hour of a machine whose speed drifts; the
numba caches of both trees should be warm (run once before). Prints min / median / max per tree.

Usage: python scripts/bench_command.py [--repeats 5] [--shape S] [--against DIR] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _run(tree: Path, home: Path, shape: str) -> float:
    env = dict(os.environ, PYTHONPATH=str(tree))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "shapeshaper", "teach", "--shape", shape, "--home", str(home)],
                   check=True, env=env, capture_output=True, cwd=str(tree))
    return time.perf_counter() - t


def _summary(xs: list[float]) -> dict:
    return {"min": min(xs), "median": statistics.median(xs), "max": max(xs), "runs": xs}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--shape", default="S")
    ap.add_argument("--against", default=None, help="another checkout, run alternately with this one")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    trees = {"this": ROOT}
    if args.against:
        trees["against"] = Path(args.against).resolve()
    times: dict[str, dict[str, list[float]]] = {k: {"cold_home": [], "warm_home": []} for k in trees}
    base = Path(tempfile.mkdtemp(prefix="ss_cmd_"))
    try:
        for i in range(args.repeats):
            for name, tree in trees.items():
                home = base / f"{name}-{i}"
                times[name]["cold_home"].append(_run(tree, home, args.shape))
                times[name]["warm_home"].append(_run(tree, home, args.shape))
                print(f"{name} run {i + 1}: cold {times[name]['cold_home'][-1]:.2f} s, "
                      f"warm {times[name]['warm_home'][-1]:.2f} s", flush=True)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    out = {name: {k: _summary(v) for k, v in t.items()} for name, t in times.items()}
    for name, tree in trees.items():
        for k in ("cold_home", "warm_home"):
            s = out[name][k]
            print(f"{name} ({tree}): teach --shape {args.shape} {k}: min {s['min']:.2f} / median "
                  f"{s['median']:.2f} / max {s['max']:.2f} s over {args.repeats}")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
