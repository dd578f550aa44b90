"""Soak test: ``teach`` over many shapes in a row in one process; the memory use must stay flat.

Each lesson is a full ``shapeshaper.lesson.teach.teach`` call (its own room: physics, eyes'
renderer, demonstration, learning with the shared long-term memory, the real drawing and the
robot looking at it). After each lesson the resident set size (RSS, from ``/proc/self/status``)
is read; the table shows it, and the growth is summarised as the slope of a line fitted to the
second half of the lessons (after the caches have warmed up: numba, meshes, fonts).

    python scripts/soak.py                      # 20 lessons over the built-in shapes
    python scripts/soak.py --lessons 40 --mental-only --json
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import sys
import tempfile
import time

os.environ.setdefault("MUJOCO_GL", "egl")

SHAPES = ("line", "bump-up", "bump-down", "bump-left", "bump-right", "cusp", "wiggle", "dot", "cross", "tee",
          "star", "peck", "angle", "S", "eight")
"""The built-ins cycled through (``iCub`` and ``gandhi`` take 20-35 s of learning each; ``contact``, left out
when the soak was measured, now about 3 s)."""


def rss_mb() -> float:
    """The process's resident set size, MB (``VmRSS`` of ``/proc/self/status``)."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status")


def soak(lessons: int = 20, *, mental_only: bool = False, home: str | None = None, shapes=SHAPES,
         log=print) -> dict:
    """Run ``lessons`` lessons in a row; returns per-lesson rows and the RSS growth."""
    import numpy as np

    from shapeshaper.lesson.teach import teach

    home = home or tempfile.mkdtemp(prefix="shapeshaper-soak-")
    rows = []
    start = rss_mb()
    log(f"{'#':>3} {'shape':<10} {'wall s':>7} {'score':>6} {'ink':>6} {'RSS MB':>8} {'delta':>7}")
    for i in range(lessons):
        shape = shapes[i % len(shapes)]
        t = time.perf_counter()
        s = teach(shape, home=home, seed=i, mental_only=mental_only)
        ink = None if s.real is None else float(s.real.ink_score)
        del s
        gc.collect()
        r = rss_mb()
        rows.append({"lesson": i + 1, "shape": shape, "wall_s": round(time.perf_counter() - t, 2),
                     "rss_mb": round(r, 1)})
        log(f"{i + 1:>3} {shape:<10} {rows[-1]['wall_s']:>7.2f} {'':>6} {'-' if ink is None else f'{ink:.3f}':>6} "
            f"{r:>8.1f} {r - (rows[-2]['rss_mb'] if len(rows) > 1 else start):>+7.1f}")
    rss = np.array([row["rss_mb"] for row in rows])
    half = rss[len(rss) // 2:]
    slope = float(np.polyfit(np.arange(len(half)), half, 1)[0]) if len(half) >= 2 else 0.0
    out = {"lessons": lessons, "mental_only": mental_only, "rss_start_mb": round(start, 1),
           "rss_after_first_mb": float(rss[0]), "rss_end_mb": float(rss[-1]), "rss_max_mb": float(rss.max()),
           "growth_after_first_mb": round(float(rss[-1] - rss[0]), 1),
           "slope_second_half_mb_per_lesson": round(slope, 2), "rows": rows}
    log(f"RSS: {start:.0f} MB at start, {rss[0]:.0f} MB after the first lesson, {rss[-1]:.0f} MB after "
        f"{lessons} (max {rss.max():.0f}); growth after the first lesson {rss[-1] - rss[0]:+.1f} MB, "
        f"second-half slope {slope:+.2f} MB/lesson")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lessons", type=int, default=20)
    ap.add_argument("--mental-only", action="store_true")
    ap.add_argument("--home", default=None, help="home folder (default: a fresh temporary one)")
    ap.add_argument("--json", action="store_true", help="print the result as JSON at the end")
    args = ap.parse_args(argv)
    if args.lessons < 1:
        print("soak: --lessons must be >= 1", file=sys.stderr)
        return 2
    out = soak(args.lessons, mental_only=args.mental_only, home=args.home,
               log=(lambda s: print(s, file=sys.stderr)) if args.json else print)
    if args.json:
        print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
