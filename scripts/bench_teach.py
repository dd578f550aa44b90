#!/usr/bin/env python
"""End-to-end benchmark of `teach` over every built-in shape (issue 7's results table).

For each shape: a fresh long-term memory (calibration cached in a shared home), the whole lesson —
demonstration, perception, learning, execution on the actuators, ink, the eyes looking at the
drawing — and its figures: mental simulations and score, ink score (AMP of the ink vs the CMG,
Eq. 7), visual score and judgement (the ink as the eyes see it), which attempt was kept of the
drawings made, and against the demonstration as placed on the paper (simulator truth): discrete
Fréchet distance, coverage, longest gap, planarity (the tip's RMS and largest distance from the
paper plane while drawing); and the
ink's Fréchet distance from the robot's own imagined path (what execution adds). Then the
`S` at 100 mm tall, and `teach --shape S` wall times from a cold and a warm home.

Usage: python scripts/bench_teach.py [--shapes S,line,...] [--json FILE] [--look closer|home] [--no-cli]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _f3(v):
    return "n/a" if v is None else format(v, ".3f")


def row(name, j):
    return (f"| {name} | {' '.join(j['avp'])} | {j['mental_simulations']} | {j['line_simulations']} | "
            f"{j['best_mental_score']:.3f} | "
            f"{j['ink_score']:.3f} | {_f3(j['visual_score'])} | {_f3(j['visual_judgement'])} | "
            f"{j['kept_attempt']} of {j['drawings_made']} | "
            f"{j['ink_strokes']} | {j['frechet_mm']} | {j['ink_vs_plan_frechet_mm']} | {j['coverage']} | "
            f"{j['longest_gap_mm']} | {j['planarity_mm']} / {j['planarity_max_mm']} | "
            f"{j['wall_s']:.1f} |")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", default=None)
    ap.add_argument("--json", default=None)
    ap.add_argument("--look", choices=("closer", "home"), default="closer",
                    help="how the eyes read the drawing: leaning in closer (default) or the single home view")
    ap.add_argument("--no-cli", action="store_true", help="skip the command's cold and warm wall times")
    args = ap.parse_args()
    from shapeshaper.lesson.look import LookConfig, set_default_look

    set_default_look(LookConfig(closer=args.look == "closer"))
    from shapeshaper.lesson.teach import teach
    from shapeshaper.shapes import get_shape, list_shapes
    from shapeshaper.world.room import DrawingRoom

    names = args.shapes.split(",") if args.shapes else [s.name for s in list_shapes()]
    base = Path(tempfile.mkdtemp(prefix="ss_bench_"))
    calib_home = base / "calib"
    results = {}
    print("| shape | CMG | mental sims | line sims | mental S | ink S | visual S | visual J | kept | ink strokes | "
          "Fréchet mm | ink vs plan mm | coverage | longest gap mm | planarity mm (RMS / max) | wall s |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    with DrawingRoom() as room:
        for name in names + ["S@100mm"]:
            home = base / name.replace("@", "_")
            home.mkdir()
            if (calib_home / "calibration.json").exists():
                shutil.copy(calib_home / "calibration.json", home / "calibration.json")
            if name == "S@100mm":
                lo, hi = get_shape("S").trace.bbox()
                s = teach("S", home=home, room=room, scale=100.0 / float(hi[1] - lo[1]))
            else:
                s = teach(name, home=home, room=room)
            if not (calib_home / "calibration.json").exists():
                calib_home.mkdir(exist_ok=True)
                shutil.copy(home / "calibration.json", calib_home / "calibration.json")
            j = s.to_json()
            results[name] = j
            print(row(name, j), flush=True)
    if args.no_cli:
        if args.json:
            Path(args.json).write_text(json.dumps(results, indent=1))
        shutil.rmtree(base, ignore_errors=True)
        return
    # wall time of the command itself, cold (empty home, empty mesh/numba caches kept) and warm
    env = dict(os.environ)
    cold_home = base / "cold"
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "shapeshaper", "teach", "--shape", "S", "--home", str(cold_home)],
                   check=True, env=env, capture_output=True)
    cold = time.perf_counter() - t
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "shapeshaper", "teach", "--shape", "S", "--home", str(cold_home)],
                   check=True, env=env, capture_output=True)
    warm = time.perf_counter() - t
    print(f"\nteach --shape S wall time: {cold:.1f} s with an empty home (calibration, learning from "
          f"scratch), {warm:.1f} s with calibration and memory cached")
    results["wall_s"] = {"cold_home": cold, "warm_home": warm}
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    main()
