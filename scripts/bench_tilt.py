#!/usr/bin/env python
"""Lessons on the nominal board and on a tilted, nearer one: the robot's path uses only what it
perceived, so the same loop must draw as well on both.

    python scripts/bench_tilt.py [--shapes S bump-up cross iCub] [--tilt 5] [--offset 10] [--json OUT]

Each scene gets its own fresh home folder (calibration by babbling, empty long-term memory; the
shapes are taught in the order given). Printed per lesson: the ink's Eq. 7 score and the robot's
judgement, the score of the ink as the eyes see it, the ink's planarity against the TRUE paper
plane (simulator truth, evaluation only: RMS and largest distance of the ink's contact points from
the paper's rest surface, and the tip's RMS distance while drawing), the Frechet distance to the
demonstration, the perceived paper tilt, and the wall time.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time

import numpy as np


def lesson_row(shape: str, board, home) -> dict:
    from shapeshaper.lesson.teach import teach

    t0 = time.perf_counter()
    s = teach(shape, home=home, board=board)
    r = s.real
    pl = s.demonstration.placement  # the demonstration as placed on the true board (evaluation only)
    pts = np.concatenate([np.asarray(w) for w in r.ink_strokes_world]) if r.ink_strokes_world else np.zeros((0, 3))
    d_mm = 1000.0 * pl.distance(pts) if len(pts) else np.array([np.nan])
    n = np.asarray(s.observation.cmg.plane.normal)
    tilt_seen = math.degrees(math.atan2(-n[2], n[1]))
    return {
        "shape": shape, "scene": board.label(), "ink_score": r.ink_score, "ink_judgement": r.ink_judgement,
        "visual_score": r.visual_score, "ink_planarity_rms_mm": float(np.sqrt(np.mean(d_mm ** 2))),
        "ink_planarity_max_mm": float(np.max(np.abs(d_mm))), "tip_planarity_rms_mm": r.metrics["planarity_mm"],
        "frechet_mm": r.metrics["frechet_mm"], "coverage": r.metrics["coverage"],
        "perceived_tilt_deg": tilt_seen, "attempts": r.drawings_made, "wall_s": time.perf_counter() - t0,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shapes", nargs="+", default=["S", "bump-up", "cross", "iCub"])
    ap.add_argument("--tilt", type=float, default=5.0)
    ap.add_argument("--offset", type=float, default=10.0)
    ap.add_argument("--only", choices=["nominal", "tilted"], default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from shapeshaper.world.scene import BoardPose

    scenes = [("nominal", BoardPose()), ("tilted", BoardPose(args.tilt, args.offset))]
    rows = []
    print(f"{'shape':<9} {'scene':<28} {'ink S':>6} {'judge':>6} {'seen S':>6} {'ink RMS':>7} {'ink max':>7} "
          f"{'tip RMS':>7} {'Frechet':>7} {'tilt':>5} {'wall s':>6}", flush=True)
    for key, board in scenes:
        if args.only and key != args.only:
            continue
        with tempfile.TemporaryDirectory(prefix=f"tilt-{key}-") as home:
            for shape in args.shapes:
                row = lesson_row(shape, board, home)
                rows.append(row)
                vs = float("nan") if row["visual_score"] is None else row["visual_score"]
                print(f"{shape:<9} {row['scene']:<28} {row['ink_score']:6.3f} {row['ink_judgement']:6.3f} {vs:6.3f} "
                      f"{row['ink_planarity_rms_mm']:7.2f} {row['ink_planarity_max_mm']:7.2f} "
                      f"{row['tip_planarity_rms_mm']:7.2f} {row['frechet_mm']:7.2f} {row['perceived_tilt_deg']:5.1f} "
                      f"{row['wall_s']:6.0f}", flush=True)
    if args.json:
        from shapeshaper.atomic import write_json

        write_json(args.json, {"rows": rows})


if __name__ == "__main__":
    main()
