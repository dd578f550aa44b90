#!/usr/bin/env python
"""Motor equivalence (issue 19): shapes learned by the iCub's left arm, drawn by other bodies.

For each shape (``bump-up``, ``S``, ``cross``, ``iCub`` and ``wave``, a sine wave made here), one
lesson with the left arm in a fresh home (it explores and stores the genes in long-term memory),
then one lesson per other body in a copy of that home: the iCub's right arm, the 3-DoF planar arm
with its pen lift (``planar3``) and a 6-DoF arm given as an MJCF file (``tests/assets/arm6.xml``,
tip site ``pen_tip``). Per lesson: explorative and line-following mental simulations, strokes
transferred, the ink's Eq. 7 and judgement, ink <-> demonstration two-way mean and worst distance
(paper mm, simulator truth: evaluation only), wall time.

Then both hands at once (``--arm both``) on the three symmetric drawings (``pair:heart``,
``pair:vase``, ``pair:arch``), each in a fresh home: the hands' timing mismatch per stroke pair
(first and last ink contact, ms), the ink's Eq. 7, ink <-> demonstration mean and worst (mm), and
the trunk's peak-to-peak motion (mental, deg) with both hands against the left arm drawing its
half alone.

Targets: 0 explorative simulations on every transfer, ink Eq. 7 >= 0.94 for ``S`` and >= 0.90
for the others, ink within 2 mm mean of the demonstration; with both hands, the hands within
20 ms of each other, ink within 2 mm mean, the trunk moving no more than with one arm.

Usage: python scripts/bench_bodies.py [--shapes S,wave] [--bodies right,planar3,arm6]
       [--pairs heart,vase,arch | --pairs none] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_real import lesson_row  # noqa: E402  (the real-drawing benchmark's distances)

ROOT = Path(__file__).resolve().parents[1]
SHAPES = ("bump-up", "S", "cross", "iCub", "wave")
BODIES = ("right", "planar3", "arm6")
TARGET_EQ7 = {"S": 0.94}
TARGET_EQ7_OTHER = 0.90
TARGET_MEAN_MM = 2.0


def wave_shape():
    """One and a half periods of a sine, 70 mm long, 12 mm amplitude, tilted 10 deg: E B B B E."""
    from shapeshaper.shapes import Shape
    from shapeshaper.shapes.geometry import densify, rotate
    from shapeshaper.shapes.trace import Trace

    x = np.linspace(-35.0, 35.0, 400)
    pts = rotate(np.column_stack([x, 12.0 * np.sin(3.0 * np.pi * (x + 35.0) / 70.0)]), 10.0)
    return Shape("wave", "a sine wave, 1.5 periods: E B B B E", Trace((densify(pts, 0.5),), name="wave"),
                 source="file")


def choice(body: str):
    from shapeshaper.world.bodies import BodyChoice

    if body in ("left", "right"):
        return BodyChoice(arm=body)
    if body == "arm6":
        return BodyChoice(body=str(ROOT / "tests" / "assets" / "arm6.xml"), tip="pen_tip")
    return BodyChoice(body=body)


def run(shape, body: str, home: Path) -> dict:
    from shapeshaper.lesson.teach import teach

    t = time.perf_counter()
    s = teach(shape, home=home, body=choice(body))
    r = lesson_row(shape.name, shape, s)
    j = s.to_json()
    r.update(body=body, explorative=int(sum(x["explorative_simulations"] for x in j["strokes"])),
             transferred=j["body"]["transferred_strokes"], n_strokes=len(j["strokes"]),
             learned_by=j["body"]["learned_by"], wall_s=round(time.perf_counter() - t, 1))
    return r


def run_both(pair: str, home: Path) -> dict:
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.bodies import BodyChoice

    t = time.perf_counter()
    s = teach(f"pair:{pair}", home=home, body=BodyChoice(arm="both"))
    return {"shape": f"pair:{pair}", **s.to_json()["both_hands"], "wall_s": round(time.perf_counter() - t, 1)}


def meets(r: dict) -> bool:
    eq7 = TARGET_EQ7.get(r["shape"], TARGET_EQ7_OTHER)
    return r["explorative"] == 0 and r["ink_eq7"] >= eq7 and r["mean_mm"] <= TARGET_MEAN_MM


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", default=",".join(SHAPES))
    ap.add_argument("--bodies", default=",".join(BODIES))
    ap.add_argument("--pairs", default="heart,vase,arch")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from shapeshaper.shapes import get_shape

    base = Path(tempfile.mkdtemp(prefix="ss_bodies_"))
    rows = []
    print("| shape | body | learned by | explorative sims | line sims | transferred strokes | ink Eq.7 | ink J | "
          "mean mm | worst mm | wall s | target |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for name in args.shapes.split(","):
        shape = wave_shape() if name == "wave" else get_shape(name)
        learned = base / f"{name}-left"
        r = run(shape, "left", learned)
        rows.append(r)
        print(_row(r, "learns"), flush=True)
        for body in args.bodies.split(","):
            home = base / f"{name}-{body}"
            shutil.copytree(learned, home)
            r = run(shape, body, home)
            rows.append(r)
            print(_row(r, "met" if meets(r) else "NOT met"), flush=True)
    transfers = [r for r in rows if r["body"] != "left"]
    print(f"\ntransfers meeting every target: {sum(meets(r) for r in transfers)} of {len(transfers)}")
    both = [] if args.pairs == "none" else [run_both(p, base / f"both-{p}") for p in args.pairs.split(",")]
    if both:
        print("\n| drawing | timing mismatch ms | ink Eq.7 | seen Eq.7 | mean mm | worst mm | trunk ptp deg "
              "(pitch, roll, yaw) both hands | one arm | wall s | target |")
        print("|---|---:|---:|---:|---:|---:|---|---|---:|---|")
        for r in both:
            ok = (max(r["timing_mismatch_ms"]) <= 20.0 and r["ink_vs_demo_mean_mm"] <= 2.0
                  and max(r["trunk_ptp_deg"]) <= max(r["trunk_ptp_one_arm_deg"]))
            print(f"| {r['shape']} | {max(r['timing_mismatch_ms']):.0f} | {r['ink_score']:.3f} | "
                  f"{r['visual_score']:.3f} | {r['ink_vs_demo_mean_mm']:.2f} | {r['ink_vs_demo_worst_mm']:.2f} | "
                  f"{', '.join(f'{v:.2f}' for v in r['trunk_ptp_deg'])} | "
                  f"{', '.join(f'{v:.2f}' for v in r['trunk_ptp_one_arm_deg'])} | {r['wall_s']:.1f} | "
                  f"{'met' if ok else 'NOT met'} |", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps({"transfers": rows, "both_hands": both}, indent=1))
    shutil.rmtree(base, ignore_errors=True)


def _row(r: dict, verdict: str) -> str:
    return (f"| {r['shape']} | {r['body']} | {', '.join(r['learned_by'])} | {r['explorative']} | {r['line_sims']} | "
            f"{r['transferred']} of {r['n_strokes']} | {r['ink_eq7']:.3f} | {_f(r['ink_judgement'])} | "
            f"{r['mean_mm']:.2f} | {r['worst_mm']:.2f} | {r['wall_s']:.1f} | {verdict} |")


def _f(v) -> str:
    return "n/a" if v is None else f"{v:.3f}"


if __name__ == "__main__":
    main()
