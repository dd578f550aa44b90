#!/usr/bin/env python
"""Drawings people bring: every LASA Handwriting shape and the first-grade kanji, each a whole
lesson (`teach`) in one shared home, measured against the demonstration as placed on the paper.

Per lesson: the demonstration's and the ink's stroke counts, whether the strokes come in the
demonstrated order and direction, the two-way mean and worst distance between the ink and the
demonstration (paper mm, simulator truth: evaluation only), Eq. 7 and the robot's judgement of its
imagined drawing and of its ink, mental simulations (exploration and line following), strokes whose
learning ended below S_TG (budget spent), the ink's free ends fused with another line's ink
(`fused_ends`: in a picture they meet it), wall time (the home's calibration is learned first and
timed apart, so each lesson runs with it cached, as every `teach` after the first). With `movement-primitives` installed
(`pip install -e ".[baseline]"`), the DMP imitation baseline on the same LASA demonstrations
(`scripts/dmp_baseline.py`) beside it.

Usage: python scripts/bench_real.py [--lasa all|N|A,B] [--kanji all|N|字字] [--lasa-size 90]
       [--kanji-size 70] [--no-dmp] [--seed 0] [--json FILE]
Needs the data sets: pip install -e ".[datasets]".
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from dmp_baseline import two_way_mm  # noqa: E402  (the one two-way distance of this benchmark)

TARGETS = {"lasa": (1.5, 4.0), "kanji": (1.0, 3.0)}
"""Issue 16's targets: (mean, worst) ink <-> demonstration, mm."""


def order_and_direction(demo_mm, ink_mm) -> tuple[bool, bool]:
    """(order right, direction right): ink stroke k lies nearest demonstrated stroke k, and starts
    nearer its start than its end (closed strokes: any direction)."""
    from shapeshaper.metrics import distances_to_polylines

    if len(demo_mm) != len(ink_mm):
        return False, False
    order = direction = True
    for k, ink in enumerate(ink_mm):
        d = [float(np.mean(distances_to_polylines(np.asarray(ink), [np.asarray(s)]))) for s in demo_mm]
        if int(np.argmin(d)) != k:
            order = False
        s = np.asarray(demo_mm[k])
        closed = np.linalg.norm(s[0] - s[-1]) < 0.1 * max(np.ptp(s, axis=0).max(), 1e-9)
        if not closed and np.linalg.norm(ink[0] - s[0]) > np.linalg.norm(ink[0] - s[-1]):
            direction = False
    return order, direction


def ink_paper_mm(ink_trace_mm, scale: float) -> list[np.ndarray]:
    """Ink strokes in the shape's own mm -> their centre lines on the paper (mm), as the lessons
    read their ink (:data:`shapeshaper.lesson.draw.INK_DETAIL_MM`)."""
    from shapeshaper.lesson.draw import INK_DETAIL_MM
    from shapeshaper.metrics import centreline

    return [centreline(np.asarray(s, float) * scale, INK_DETAIL_MM) for s in ink_trace_mm if len(s) >= 2]


def ink_vs_demo_mm(shape, scale: float, ink_trace) -> tuple[float, float]:
    """The DMP baseline's ink against the demonstration, measured as the lessons' ink is."""
    demo_mm = [np.asarray(s, float) * scale for s in shape.trace.strokes]
    return two_way_mm(demo_mm, ink_paper_mm(ink_trace, scale))


def fused_ends(ink_mm: list[np.ndarray], width_mm: float | None = None) -> int:
    """The ink's stroke ends that Eq. 7's analysis of its centre lines leaves free (an E: no other
    stroke within ``end_meet_frac`` of the two strokes' size, the diagonal of their joint bounding
    box) though their ink overlaps another stroke's (its centre line nearer than the line's width,
    ``width_mm``, default the brush's): in a picture of the ink the two lines are one blot, which
    the eyes can only read as the end meeting that stroke (a T or an A)."""
    from shapeshaper.ct.params import DEFAULT_PARAMS
    from shapeshaper.metrics import distances_to_polylines
    from shapeshaper.world.ink import InkConfig

    width = InkConfig().brush_width_mm if width_mm is None else width_mm
    strokes = [np.asarray(s, float) for s in ink_mm if len(s) >= 2]
    n = 0
    for i, s in enumerate(strokes):
        for end in (s[0], s[-1]):
            near = meets = False
            for j, o in enumerate(strokes):
                if j == i:
                    continue
                d = float(distances_to_polylines(end[None], [o])[0])
                pair = float(np.hypot(*np.ptp(np.vstack([s, o]), axis=0)))
                meets |= d < DEFAULT_PARAMS.end_meet_frac * pair
                near |= d < width
            n += near and not meets
    return n


def lesson_row(name: str, shape, summary) -> dict:
    """The figures of one lesson (``shape``: what the teacher drew, in its own mm)."""
    from shapeshaper.lesson.draw import ink_trace_mm

    pl = summary.demonstration.placement
    demo_mm = [np.asarray(s, float) * pl.scale for s in shape.trace.strokes]
    ink_mm = ink_paper_mm(ink_trace_mm(summary.real.ink_strokes_world, pl), pl.scale)
    mean, worst = two_way_mm(demo_mm, ink_mm)
    order, direction = order_and_direction(demo_mm, ink_mm)
    j = summary.to_json()
    return {"shape": name, "demo_strokes": len(demo_mm), "ink_strokes": len(ink_mm), "order": order,
            "direction": direction, "mean_mm": round(mean, 2), "worst_mm": round(worst, 2),
            "mental_eq7": j["best_mental_score"], "mental_judgement": j["mental_judgement"],
            "ink_eq7": j["ink_score"], "ink_judgement": j["ink_judgement"],
            "seen_eq7": j["visual_score"], "seen_judgement": j["visual_judgement"],
            "mental_sims": j["mental_simulations"], "line_sims": j["line_simulations"],
            "budget_hits": j["strokes_not_learned"], "wall_s": round(j["wall_s"], 1), "scale": round(pl.scale, 3),
            "fused_ends": fused_ends(ink_mm)}


def _names(arg: str | None, all_names, kind: str) -> list[str]:
    if arg is None or arg == "none":
        return []
    if arg == "all":
        return list(all_names)
    if arg.isdigit():
        return list(all_names)[: int(arg)]
    return arg.split(",") if kind == "lasa" else list(arg)


def _fmt(v, spec=".3f"):
    return "-" if v is None else format(v, spec)


def print_row(r: dict) -> None:
    dmp = r.get("dmp")
    dmp_cells = f"{dmp['mean_mm']:.2f} | {dmp['worst_mm']:.2f}" if dmp else "- | -"
    print(f"| {r['shape']} | {r['demo_strokes']}/{r['ink_strokes']} | {'yes' if r['order'] else 'NO'} | "
          f"{'yes' if r['direction'] else 'NO'} | {r['mean_mm']:.2f} | {r['worst_mm']:.2f} | "
          f"{_fmt(r['mental_eq7'])} | {_fmt(r['mental_judgement'])} | {_fmt(r['ink_eq7'])} | "
          f"{_fmt(r['ink_judgement'])} | {_fmt(r.get('seen_eq7'))} | {_fmt(r.get('seen_judgement'))} | "
          f"{r['mental_sims']} + {r['line_sims']} | {r['budget_hits']} | "
          f"{r['wall_s']:.1f} | {dmp_cells} |", flush=True)


def summarise(kind: str, rows: list[dict]) -> str:
    if not rows:
        return ""
    mean_t, worst_t = TARGETS[kind]
    within = [r for r in rows if r["mean_mm"] <= mean_t and r["worst_mm"] <= worst_t]
    judged = [r for r in within if (r["mental_judgement"] or -1) >= 0.86 and (r["ink_judgement"] or -1) >= 0.86]
    seen = [r for r in within if (r.get("seen_eq7") or -1) >= 0.86]
    seen_j = [r for r in within if (r.get("seen_judgement") or -1) >= 0.86]
    walls = [r["wall_s"] for r in rows]
    structure = sum(r["demo_strokes"] == r["ink_strokes"] and r["order"] and r["direction"] for r in rows)
    line = (f"{kind}: {len(rows)} lessons; ink within {mean_t} mm mean and {worst_t} mm worst: {len(within)}; "
            f"of those judged >= S_TG (mental and ink): {len(judged)}; of those seen by the eyes >= S_TG: "
            f"Eq. 7 {len(seen)}, judgement {len(seen_j)}; strokes, order and direction right: "
            f"{structure}; budget hits: {sum(r['budget_hits'] for r in rows)} strokes in "
            f"{sum(r['budget_hits'] > 0 for r in rows)} lessons; mean mm median "
            f"{statistics.median(r['mean_mm'] for r in rows):.2f} worst {max(r['mean_mm'] for r in rows):.2f}; "
            f"worst mm median "
            f"{statistics.median(r['worst_mm'] for r in rows):.2f} max {max(r['worst_mm'] for r in rows):.2f}; "
            f"wall s median {statistics.median(walls):.1f} max {max(walls):.1f}")
    good_ink = [r for r in within if (r["ink_eq7"] or -1) >= 0.86]
    for label, group in (("none", [r for r in good_ink if not r.get("fused_ends")]),
                         ("one or more", [r for r in good_ink if r.get("fused_ends")])):
        passed = sum((r.get("seen_eq7") or -1) >= 0.86 for r in group)
        line += (f"; of those with ink Eq. 7 >= S_TG and {label} of the ink's free ends fused with another "
                 f"line's ink: {len(group)}, seen Eq. 7 >= S_TG {passed}")
    dmps = [r["dmp"] for r in rows if r.get("dmp")]
    if dmps:
        line += (f"; DMP baseline: mean mm median {statistics.median(d['mean_mm'] for d in dmps):.2f}, worst mm "
                 f"median {statistics.median(d['worst_mm'] for d in dmps):.2f} "
                 f"max {max(d['worst_mm'] for d in dmps):.2f}")
    return line


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--lasa", default="all", help="all, a count, or names (comma-separated); none to skip")
    ap.add_argument("--kanji", default="all", help="all (the 80 first-grade kanji), a count, or characters; none")
    ap.add_argument("--lasa-size", type=float, default=90.0)
    ap.add_argument("--kanji-size", type=float, default=70.0)
    ap.add_argument("--home", default=None, help="the shared home (default: a new temporary folder)")
    ap.add_argument("--no-dmp", action="store_true", help="skip the DMP baseline")
    ap.add_argument("--seed", type=int, default=0, help="every lesson's seed (same seed, same tables)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()

    from shapeshaper.lesson.calibrate import get_calibration
    from shapeshaper.lesson.teach import teach
    from shapeshaper.shapes import get_shape
    from shapeshaper.shapes.datasets import KYOIKU_GRADE1, lasa_names
    from shapeshaper.world.room import DrawingRoom

    dmp_drawing = None
    if not args.no_dmp:
        try:
            import movement_primitives.dmp  # noqa: F401
            from dmp_baseline import dmp_drawing
        except ImportError as exc:
            print(f"(no DMP baseline: {exc}; pip install -e \".[baseline]\")", file=sys.stderr)
    home = Path(args.home or tempfile.mkdtemp(prefix="ss_real_"))
    plan = ([("lasa", f"lasa:{n}", args.lasa_size) for n in _names(args.lasa, lasa_names(), "lasa")]
            + [("kanji", f"kanji:{c}", args.kanji_size) for c in _names(args.kanji, KYOIKU_GRADE1, "kanji")])
    print(f"home {home}; {time.strftime('%Y-%m-%d')}; {len(plan)} lessons; seed {args.seed}", flush=True)
    print("| shape | strokes demo/ink | order | direction | mean mm | worst mm | mental Eq.7 | mental J | ink Eq.7 | "
          "ink J | seen Eq.7 | seen J | mental sims (+ line) | budget hits | wall s | DMP mean mm | DMP worst mm |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    rows: dict[str, list[dict]] = {"lasa": [], "kanji": []}
    with DrawingRoom() as room:
        # the home's calibration is learned once, before the first lesson, and timed apart: every
        # lesson's wall time is then a lesson with the calibration cached, as `teach` runs after the first
        t = time.perf_counter()
        _, cached = get_calibration(home, room=room)
        print(f"calibration: {'cached' if cached else 'learned'} in {time.perf_counter() - t:.1f} s, once for the home",
              flush=True)
        for kind, name, size in plan:
            shape = get_shape(name)
            summary = teach(shape, home=home, size_mm=size, room=room, seed=args.seed)
            r = lesson_row(name, shape, summary)
            if kind == "lasa" and dmp_drawing is not None:
                d = dmp_drawing(room, shape, size_mm=size)
                mean, worst = ink_vs_demo_mm(shape, d["scale"], d["ink_trace_mm"])
                r["dmp"] = {"mean_mm": round(mean, 2), "worst_mm": round(worst, 2)}
            rows[kind].append(r)
            print_row(r)
    for kind in rows:
        if rows[kind]:
            print(summarise(kind, rows[kind]))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
