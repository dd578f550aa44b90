#!/usr/bin/env python
"""The teacher's demonstration watched from closer: every built-in watched from home, then drawn
again by the teacher while the robot watches leaning in, at the gaze the closer look would choose
for the region it perceived the first time (the drawing's bounding box, 10 mm wider, and 3 cm in
front of the paper where the pen lifts), and at the gaze for the whole drawing area. The pen is
tracked with the paper's DLTs as square-pixel pinholes carried along the robot's own head chain
(:mod:`shapeshaper.vision.gaze`), as the closer look reads the ink.

Per shape and gaze: the CMG's types against the analysis of the placed trace (simulator truth,
evaluation only) and, where they match, the CMG's RMS distance in the paper plane from where the
teacher drew its CPs; what the observation noted (frames where the pen was lost).

Usage: python scripts/bench_watch_closer.py [--shapes a,b] [--json FILE]
Not the lessons' way of watching (they watch from home): a measurement for issue 18.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tempfile
import time
from pathlib import Path

import numpy as np


def truth_and_error(shape, demo, obs) -> tuple[str, float | None, list[float]]:
    """(the placed trace's types, the CMG's RMS error in the paper plane in mm if the types
    match, the squared errors mm^2)."""
    from shapeshaper.ct import analyze

    truth = analyze([demo.placement.to_world(s)[:, [0, 2]] * 1000.0 for s in shape.trace.strokes])
    if obs.cmg.types != truth.types:
        return "".join(truth.types), None, []
    t = np.array([[cp.pos[0] / 1000.0, demo.placement.y_paper_m, cp.pos[1] / 1000.0] for cp in truth.points])
    d2 = list(1e6 * np.sum((obs.cmg.positions_world - t)[:, [0, 2]] ** 2, axis=1))
    return "".join(truth.types), float(np.sqrt(np.mean(d2))), d2


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", default=None, help="comma-separated built-ins (default: all)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()

    from shapeshaper.lesson.calibrate import felt_paper_plane, get_calibration, square_pixel_paper_dlt
    from shapeshaper.lesson.demonstration import drawing_area, record_demonstration
    from shapeshaper.lesson.look import LookConfig, choose_gaze, drawing_region
    from shapeshaper.lesson.observe import observe
    from shapeshaper.shapes import get_shape, list_shapes
    from shapeshaper.vision.gaze import dlt_at_gaze, resolution_on_plane
    from shapeshaper.world.gaze import head_pose_world, with_trunk
    from shapeshaper.world.poses import look_pose
    from shapeshaper.world.room import DrawingRoom

    names = args.shapes.split(",") if args.shapes else [s.name for s in list_shapes()]
    out: dict = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "shapes": {}}
    squares: dict[str, list[float]] = {"home": [], "region": [], "whole area": []}
    matches = dict.fromkeys(squares, 0)
    with DrawingRoom() as room:
        calib, _ = get_calibration(Path(tempfile.mkdtemp(prefix="ss_watch_")), room=room)
        paper = felt_paper_plane(calib)
        if paper is None:
            raise SystemExit("the calibration has no touches: no paper plane felt")
        look = look_pose(room.model)
        size = (room.renderer.width, room.renderer.height)
        L_sq = square_pixel_paper_dlt(calib, paper)
        T_home = head_pose_world(room.model, room.q_home)

        def gaze_over(region_on_paper: np.ndarray):
            region = np.vstack([region_on_paper, region_on_paper - 0.03 * paper.normal])
            return choose_gaze(room.model, *L_sq, paper, region, look, size, LookConfig())

        area = drawing_area(room.model)
        e1, e2 = paper.basis()
        centre = np.array([area.center_m[0], area.y_m, area.center_m[1]])
        centre = centre - float(paper.distance(centre)[0]) * paper.normal  # the area's centre on the felt paper
        hx, hz = 1000.0 * area.half_extents_m[0], 1000.0 * area.half_extents_m[1]
        whole = np.array([centre + (a * e1 + b * e2) / 1000.0
                          for a in np.linspace(-hx, hx, 3) for b in np.linspace(-hz, hz, 3)])
        g_whole = gaze_over(whole)
        for name in names:
            shape = get_shape(name)
            demo = record_demonstration(room, shape)
            obs = observe(demo, calib)
            strokes = [s for s in obs.cmg.strokes_world if len(s)]
            region = drawing_region(paper, strokes, 10.0)
            gazes = {"region": gaze_over(region), "whole area": g_whole}
            row: dict = {}
            truth, rms, d2 = truth_and_error(shape, demo, obs)
            row["home"] = {"cmg": "".join(obs.cmg.types), "rms_mm": rms, "notes": list(obs.notes)}
            squares["home"] += d2
            matches["home"] += rms is not None
            for label, g in gazes.items():
                if g.home:
                    row[label] = {"cmg": None, "note": "no gaze better than home"}
                    continue
                q = with_trunk(room.model, look, g.trunk)
                T_gaze = head_pose_world(room.model, q)
                cal = dataclasses.replace(calib, left=dlt_at_gaze(L_sq[0], T_home, T_gaze),
                                          right=dlt_at_gaze(L_sq[1], T_home, T_gaze))
                d = record_demonstration(room, shape, posture=q)
                o = observe(d, cal)
                _, rms, d2 = truth_and_error(shape, d, o)
                res = [resolution_on_plane(L, paper, region[4]) for L in (cal.left, cal.right)]
                row[label] = {"cmg": "".join(o.cmg.types), "rms_mm": rms, "notes": list(o.notes),
                              "trunk_rad": [round(float(v), 3) for v in g.trunk],
                              "mm_per_px": [[round(float(v), 2) for v in r] for r in res]}
                squares[label] += d2
                matches[label] += rms is not None
            row["truth"] = truth
            out["shapes"][name] = row
            cells = [f"{k}: {v['cmg']}" + (f" {v['rms_mm']:.2f} mm" if v.get("rms_mm") is not None else "")
                     + (" (" + "; ".join(v["notes"]) + ")" if v.get("notes") else "")
                     for k, v in row.items() if k != "truth"]
            print(f"{name} (truth {truth}) | " + " | ".join(cells), flush=True)
    for label in squares:
        rms_all = float(np.sqrt(np.mean(squares[label]))) if squares[label] else float("nan")
        out[label] = {"types_match": matches[label], "of": len(names), "rms_mm": rms_all, "cps": len(squares[label])}
        print(f"{label}: types match {matches[label]} of {len(names)}; RMS where they match "
              f"{rms_all:.3f} mm over {len(squares[label])} CPs")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
