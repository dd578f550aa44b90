#!/usr/bin/env python
"""How far the ink runs from the robot's own imagined path, in line following's path-error measure:
what execution adds, within which imagining a finer path is waste
(:data:`shapeshaper.learning.line_following.GOOD_ENOUGH_MM`).

    python scripts/ink_vs_plan.py [--shapes line,bump-up,...] [--json OUT]

Each built-in is taught (and drawn) in a fresh home, the eyes' calibration shared. Per pen-down
stroke of the plan, against the ink stroke nearest it (both on the nominal board, world x-z mm):
the two-way mean distance, the largest distance either way, line following's path error (the
mean plus ``LineFollowingConfig.max_weight`` times the largest) and the discrete Fréchet distance;
then the median and the range of each over all strokes.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

import numpy as np

SHAPES = ("line", "bump-up", "bump-down", "bump-left", "wiggle", "cusp", "cross", "tee", "star", "peck", "angle",
          "S", "eight")


def stroke_rows(name: str, summary, max_weight: float) -> list[dict]:
    from shapeshaper.lesson.seen_vs_plan import planned_strokes_mm
    from shapeshaper.metrics import distances_to_polylines, frechet_distance

    plan = planned_strokes_mm(summary.motor_program)
    ink = [np.asarray(w)[:, [0, 2]] * 1000.0 for w in summary.real.ink_strokes_world if len(w) >= 2]
    rows = []
    for p in plan:
        q = ink[int(np.argmin([np.mean(distances_to_polylines(p[::8], [s])) for s in ink]))]
        d1, d2 = distances_to_polylines(p[::4], [q]), distances_to_polylines(q, [p])
        mean, largest = 0.5 * (float(d1.mean()) + float(d2.mean())), max(float(d1.max()), float(d2.max()))
        rows.append({"shape": name, "mean_mm": round(mean, 3), "largest_mm": round(largest, 3),
                     "path_error_mm": round(mean + max_weight * largest, 3),
                     "frechet_mm": round(float(frechet_distance(p, q, resample=0.5)), 3)})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", default=",".join(SHAPES))
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from shapeshaper.learning.line_following import LineFollowingConfig
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.room import DrawingRoom

    w = LineFollowingConfig().max_weight
    base = Path(tempfile.mkdtemp(prefix="ss_ink_plan_"))
    calib = base / "calibration.json"
    rows: list[dict] = []
    print(f"| shape | mean mm | largest mm | mean + {w:g} x largest mm | Fréchet mm |")
    print("|---|---:|---:|---:|---:|")
    with DrawingRoom() as room:
        for name in args.shapes.split(","):
            home = base / name
            home.mkdir()
            if calib.exists():
                shutil.copy(calib, home / "calibration.json")
            s = teach(name, home=home, room=room)
            if not calib.exists():
                shutil.copy(home / "calibration.json", calib)
            for r in stroke_rows(name, s, w):
                rows.append(r)
                print(f"| {name} | {r['mean_mm']:.2f} | {r['largest_mm']:.2f} | {r['path_error_mm']:.2f} | "
                      f"{r['frechet_mm']:.2f} |", flush=True)
    keys = ("mean_mm", "largest_mm", "path_error_mm", "frechet_mm")
    stats = {k: [round(float(f(np.array([r[k] for r in rows]))), 2) for f in (np.median, np.min, np.max)]
             for k in keys}
    print(f"{len(rows)} strokes; median [min, max]: " +
          "; ".join(f"{k} {v[0]} [{v[1]}, {v[2]}]" for k, v in stats.items()))
    shutil.rmtree(base, ignore_errors=True)
    if args.json:
        from shapeshaper.atomic import write_json

        write_json(args.json, {"rows": rows, "median_min_max": stats})


if __name__ == "__main__":
    main()
