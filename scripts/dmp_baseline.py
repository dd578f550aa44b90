#!/usr/bin/env python
"""The usual imitation baseline of the real-drawing benchmark: a DMP fitted to the demonstration.

A Dynamic Movement Primitive (Ijspeert et al. 2013; ``movement_primitives.dmp.DMP``, the optional
extra ``[baseline]``) is fitted to each demonstrated stroke in the paper plane and reproduced open
loop from the demonstration's start to its goal; the reproduced path is pressed into the paper,
turned into a joint trajectory by the robot's own inverse kinematics and drawn by the same
controller a lesson uses (:func:`shapeshaper.lesson.draw.draw_once`: the position servos, the
robot-time tip timing, the ink). Its ink is measured against the demonstration with
:func:`two_way_mm`, the distance the lessons' benchmark reports.

What the baseline is given, as the usual imitation setting does: the *true* demonstration as placed
on the paper (simulator truth, paper mm) with its recorded timing, not what the robot's eyes made
of it; no critical points, no learning, no judgement. The shape is placed exactly as a lesson places
it (:func:`shapeshaper.shapes.placement.place` on the scene's drawing area).

Pipeline, per stroke (paper plane: world y = the placement's ``y_paper_m``; paper mm = 1000 * world
(x, z)):

1. the demonstrated samples ``Y`` (N, 2), paper mm, at times ``T`` (s): a recorded trace (the LASA
   Handwriting Dataset's, ``trace.rate_hz``) keeps its samples and rate; another shape is given the
   teacher's timing (:func:`shapeshaper.shapes.timing.demonstrate`) at :data:`TEACHER_RATE_HZ`;
2. ``DMP(n_dims=2, execution_time=T[-1], dt=1/rate, n_weights_per_dim=...)``, ``imitate(T, Y)``
   (start and goal from the demonstration), ``open_loop()``: the reproduced path, paper mm;
3. the path pressed :data:`~shapeshaper.config.PRESS_DEPTH_M` into the paper (+y), as the lessons'
   PMP presses the brush (``PmpConfig.press_depth_m``), then damped least-squares IK on the brush tip
   (:func:`shapeshaper.world.reach.solve_tip_ik`) sample by sample, warm-started from the previous
   sample, the brush within :data:`AXIS_TOLERANCE_DEG` of the paper normal (the cone the lessons'
   reach check allows), no posture pull (the arm keeps the posture the reach brought it to);
4. a :class:`~shapeshaper.learning.MotorProgram`: the approach from the current posture to above
   the first start and down onto it, each stroke, pen-up / pen-down reaches between strokes and a
   final lift, the reaches built as a lesson builds them (:func:`shapeshaper.learning.compose.pen_reach`
   through the internal body model, :class:`~shapeshaper.learning.LearnConfig`'s ``pen_lift_m`` and
   ``reach_samples``); executed by :func:`~shapeshaper.lesson.draw.draw_once`. Its robot-time timing
   is the controller's (:func:`shapeshaper.world.tip_timing.sample_times`: one uniform period per
   sample for a 60 mm/s mean tip speed, slowed where the tip would pass 80 mm/s): the DMP's samples
   are uniform in its time, so the human's speed profile is kept, scaled to the robot's pace.

Usage: ``python scripts/dmp_baseline.py [--shapes Sshape,GShape|all] [--size 90] [--weights 50] [--json FILE]``
(a built-in name or ``SOURCE:NAME`` as ``--shape`` takes them, any other name a LASA shape: ``Sshape`` is
``lasa:Sshape``; ``all`` is the 30 LASA shapes, demonstration 1).
Prints a Markdown table: the DMP's own reproduction error and the ink's two-way distance from the
demonstration (mean and worst, paper mm), and the wall time per shape.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from shapeshaper.metrics import two_way_mm  # noqa: F401  (this benchmark's distance; bench_real imports it from here)

__all__ = ["AXIS_TOLERANCE_DEG", "DEFAULT_WEIGHTS_PER_DIM", "TEACHER_RATE_HZ", "two_way_mm", "demonstrated_strokes",
           "fit_dmp", "stroke_joints", "dmp_drawing", "main"]

DEFAULT_WEIGHTS_PER_DIM = 50
"""Basis functions of the DMP's forcing term per dimension. On the 30 LASA shapes at 90 mm
(demonstration 1) the open-loop reproduction's :func:`two_way_mm` from the demonstration has a
median mean / worst of 0.41 / 1.44 mm with 10 (the library's default), 0.029 / 0.14 mm with 30,
0.012 / 0.066 mm with 50 and 0.008 / 0.045 mm with 100 (2026-12-18, 2-core EPYC VM): at 50 the fit
is no longer what limits the ink. More weights do not help the few recordings that start or end
in motion (``CShape``, ``JShape_2``, ``Snake``: 2.7-4 mm at worst whatever the count): the
library's open loop starts and ends at rest."""

AXIS_TOLERANCE_DEG = 30.0
"""The brush axis may lie anywhere within this angle of the paper normal at no IK cost, deg (the
cone of the lessons' reach check, ``shapeshaper.lesson.teach._check_reach``)."""

TEACHER_RATE_HZ = 100.0
"""Sampling rate of the teacher's timing for a shape without recorded timing, Hz."""

IK_ITERATIONS = 100
"""IK iterations per sample (warm-started: a few suffice; the first sample gets 3x)."""


def demonstrated_strokes(trace, placement) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per stroke ``(T, Y)``: sample times (N,), s from the stroke's start, and the pen-down path
    (N, 2) in paper mm (1000 * world (x, z)) of ``trace`` as ``placement`` puts it on the paper.

    A trace with recorded timing (``trace.rate_hz``) keeps its samples, ``T = k / rate_hz``; another
    is given the teacher's timing (:func:`shapeshaper.shapes.timing.demonstrate` at
    :data:`TEACHER_RATE_HZ`, the pen-down samples of each stroke).
    """
    from shapeshaper.shapes.timing import demonstrate

    if trace.rate_hz:
        paths = [np.asarray(s, float) for s in trace.strokes]
        rate = float(trace.rate_hz)
    else:
        tl = demonstrate(trace, rate_hz=TEACHER_RATE_HZ)
        paths = [tl.stroke_samples(k) for k in range(len(trace.strokes))]
        rate = TEACHER_RATE_HZ
    out = []
    for p in paths:
        y = placement.to_world(p)[:, [0, 2]] * 1000.0
        out.append((np.arange(len(y)) / rate, y))
    return out


def fit_dmp(T: np.ndarray, Y: np.ndarray,
            n_weights_per_dim: int = DEFAULT_WEIGHTS_PER_DIM) -> tuple[np.ndarray, np.ndarray]:
    """The DMP's open-loop reproduction of the demonstration ``Y`` (N, 2) sampled at times ``T``
    (N,), s, uniform: fitted with ``imitate(T, Y)``, run from ``Y[0]`` to ``Y[-1]`` over ``T[-1]``
    at the demonstration's rate (the library's open loop starts at rest, whatever the recording's
    first speed).

    Returns:
        ``(t, y)``: the reproduction's times (M,), s, and points (M, 2), in ``Y``'s units (M is N,
        or N + 1 where the library rounds the duration up). A demonstration of under 3 samples, or
        of no duration, is reproduced as its first point (a dab).
    """
    from movement_primitives.dmp import DMP

    Y = np.asarray(Y, float)
    T = np.asarray(T, float)
    if len(Y) < 3 or not T[-1] > 0.0:
        return np.zeros(1), Y[:1].copy()
    dt = float(T[-1] / (len(T) - 1))
    dmp = DMP(n_dims=2, execution_time=float(T[-1]), dt=dt, n_weights_per_dim=int(n_weights_per_dim))
    dmp.imitate(T, Y)
    t_rep, y_rep = dmp.open_loop()
    return np.asarray(t_rep, float), np.asarray(y_rep, float)


def stroke_joints(model, p_world: np.ndarray, q_init: np.ndarray, *,
                  axis_world=(0.0, 1.0, 0.0)) -> tuple[np.ndarray, np.ndarray, float]:
    """Joint trajectory for a brush-tip path by the robot's own IK, warm-started sample to sample.

    Args:
        model: the drawing room's MuJoCo model.
        p_world: (M, 3) wanted tip positions, world m.
        q_init: (10,) the posture to start from (the end of the reach onto the stroke), rad.
        axis_world: the paper normal the brush stays within :data:`AXIS_TOLERANCE_DEG` of.

    Returns:
        ``(q, p_tip, worst_error)``: (M, 10) joint angles, rad; (M, 3) the tip they reach, m; the
        largest tip error, m.
    """
    from shapeshaper.world.reach import solve_tip_ik

    tol = math.radians(AXIS_TOLERANCE_DEG)
    q = np.asarray(q_init, float).copy()
    qs, ps, worst = [], [], 0.0
    for i, target in enumerate(np.asarray(p_world, float)):
        sol = solve_tip_ik(model, target, axis_world=axis_world, q_init=q, axis_tolerance_rad=tol,
                           iterations=IK_ITERATIONS * (3 if i == 0 else 1), posture_gain=0.0)
        q = sol.q
        qs.append(sol.q)
        ps.append(sol.p_tip_world)
        worst = max(worst, sol.position_error_m)
    return np.array(qs), np.array(ps), worst


def dmp_drawing(room, shape, *, size_mm: float | None = 90.0, n_weights_per_dim: int = DEFAULT_WEIGHTS_PER_DIM,
                seed: int = 0) -> dict[str, Any]:
    """The DMP baseline's real drawing of ``shape`` in ``room``.

    Args:
        room: a :class:`~shapeshaper.world.DrawingRoom` (reset to its home pose here; the sheet is
            fresh for the drawing).
        shape: a :class:`~shapeshaper.shapes.Shape` or a ``--shape`` name (``lasa:Sshape``).
        size_mm: the drawing's longest side on the paper, mm (None: the trace's own size), placed
            as a lesson places it.
        n_weights_per_dim: the DMP's basis functions per dimension.
        seed: recorded in the result; the fit, the IK and the execution are deterministic.

    Returns:
        A dict: ``name``, ``size_mm``, ``scale``, ``n_weights_per_dim``, ``seed``;
        ``demo_strokes_mm`` (the demonstration as placed, paper mm), ``dmp_strokes_mm`` (the DMP's
        reproduction, paper mm), ``dmp_mean_mm`` / ``dmp_worst_mm`` (its :func:`two_way_mm` from the
        demonstration); ``ik_worst_mm`` (the IK's largest tip error); ``ink_strokes_world`` (m),
        ``ink_strokes_mm`` (paper mm), ``ink_trace_mm`` (the shape's own mm,
        :func:`shapeshaper.lesson.draw.ink_trace_mm`), ``ink_mean_mm`` / ``ink_worst_mm`` (the ink's
        :func:`two_way_mm` from the demonstration, paper mm), ``ink_vs_dmp_mean_mm`` /
        ``ink_vs_dmp_worst_mm`` (from the DMP's path: what execution adds); ``program`` (the
        :class:`~shapeshaper.learning.MotorProgram`), ``execution``, ``ink``; ``robot_s`` (the
        drawing's robot time), ``wall_s``, ``press_depth_m``.

    Raises:
        UserError: an unknown shape name, a missing extra, a size out of bounds (as a lesson
            refuses them), or a path the IK cannot bring the tip within the lessons' reach
            tolerance (``shapeshaper.lesson.teach.REACH_TOL_M``) of.
    """
    from shapeshaper import config
    from shapeshaper.errors import UserError
    from shapeshaper.learning import LearnConfig
    from shapeshaper.learning.compose import pen_reach
    from shapeshaper.learning.program import assemble_program
    from shapeshaper.lesson.demonstration import drawing_area
    from shapeshaper.lesson.draw import draw_once, ink_trace_mm
    from shapeshaper.lesson.teach import REACH_TOL_M, resolve_shape
    from shapeshaper.motor import BodyModel, PmpConfig
    from shapeshaper.shapes.placement import place

    t0 = time.perf_counter()
    sh = resolve_shape(shape)
    placement = place(sh.trace, drawing_area(), size_mm=size_mm)
    demo = demonstrated_strokes(sh.trace, placement)
    fits = [fit_dmp(T, Y, n_weights_per_dim) for T, Y in demo]
    reps = [y for _, y in fits]
    demo_mm = [Y for _, Y in demo]

    pmp = PmpConfig(plane_constraint=True, board_y_m=placement.y_paper_m)
    normal = np.array([0.0, 1.0, 0.0])  # the paper's normal, into the board
    lift = LearnConfig().pen_lift_m * normal
    n_reach = LearnConfig().reach_samples
    room.reset()
    q = room.joint_readings()
    body = BodyModel.from_model(room.model)
    p_tip = body.chain.fk(q[None])[0]
    pieces: list[tuple[str, int, np.ndarray, np.ndarray, np.ndarray]] = []
    ik_worst = 0.0
    for k, (t_rep, rep) in enumerate(fits):
        p_stroke = np.column_stack([rep[:, 0] / 1000.0, np.full(len(rep), pmp.plane_y_m), rep[:, 1] / 1000.0])
        start = p_stroke[0]
        via = ([p_tip - lift] if k > 0 else []) + [start - lift, start]
        reach = pen_reach(body, q, np.array(via), n_samples=n_reach, pmp=pmp)
        assert reach.q is not None
        pieces.append(("reach", k, reach.t, reach.q[0], reach.p_tip_world[0]))
        q_s, p_s, err = stroke_joints(room.model, p_stroke, reach.q[0][-1], axis_world=normal)
        if err > REACH_TOL_M:
            raise UserError(f"the arm cannot reach the shape: stroke {k} stays {err * 1000:.0f} mm out of reach; "
                            "draw it smaller (--size)")
        ik_worst = max(ik_worst, err)
        # the piece's first sample repeats the reach's last (assemble_program drops it)
        pieces.append(("stroke", k, np.concatenate([[t_rep[0] - 1e-3], t_rep]),
                       np.vstack([reach.q[0][-1], q_s]), np.vstack([reach.p_tip_world[0][-1], p_s])))
        q, p_tip = q_s[-1], p_s[-1]
    up = pen_reach(body, q, (p_tip - lift)[None], n_samples=n_reach, pmp=pmp)
    assert up.q is not None
    pieces.append(("reach", len(demo) - 1, up.t, up.q[0], up.p_tip_world[0]))
    program = assemble_program(pieces)
    execution, ink = draw_once(room, program)

    ink_world = [np.asarray(s, float) for s in ink.strokes_world if len(s) >= 2]
    ink_mm = [s[:, [0, 2]] * 1000.0 for s in ink_world]
    dmp_mean, dmp_worst = two_way_mm(demo_mm, reps)
    ink_mean, ink_worst = two_way_mm(demo_mm, ink_mm)
    vs_dmp_mean, vs_dmp_worst = two_way_mm(reps, ink_mm)
    return {
        "name": sh.name, "size_mm": size_mm, "scale": float(placement.scale),
        "n_weights_per_dim": int(n_weights_per_dim), "seed": int(seed),
        "demo_strokes_mm": demo_mm, "dmp_strokes_mm": reps,
        "dmp_mean_mm": dmp_mean, "dmp_worst_mm": dmp_worst, "ik_worst_mm": 1000.0 * ik_worst,
        "ink_strokes_world": ink_world, "ink_strokes_mm": ink_mm, "ink_trace_mm": ink_trace_mm(ink_world, placement),
        "ink_mean_mm": ink_mean, "ink_worst_mm": ink_worst,
        "ink_vs_dmp_mean_mm": vs_dmp_mean, "ink_vs_dmp_worst_mm": vs_dmp_worst,
        "program": program, "execution": execution, "ink": ink,
        "robot_s": float(execution.t[-1]) if len(execution.t) else 0.0,
        "wall_s": time.perf_counter() - t0, "press_depth_m": float(config.PRESS_DEPTH_M),
    }


_NUMERIC = ("size_mm", "scale", "n_weights_per_dim", "dmp_mean_mm", "dmp_worst_mm", "ik_worst_mm", "ink_mean_mm",
            "ink_worst_mm", "ink_vs_dmp_mean_mm", "ink_vs_dmp_worst_mm", "robot_s", "wall_s")


def _row(r: dict) -> str:
    return (f"| {r['name']} | {r['dmp_mean_mm']:.2f} | {r['dmp_worst_mm']:.2f} | {r['ink_mean_mm']:.2f} | "
            f"{r['ink_worst_mm']:.2f} | {len(r['ink_strokes_mm'])} | {r['wall_s']:.1f} |")


def _names(arg: str | None) -> list[str]:
    from shapeshaper.shapes.datasets import shapes_from_source
    from shapeshaper.shapes.library import BUILTIN_NAMES

    if arg is None or arg == "all":
        return shapes_from_source("lasa")
    return [n if ":" in n or n in BUILTIN_NAMES else f"lasa:{n}" for n in (s.strip() for s in arg.split(",")) if n]


def main(argv: list[str] | None = None) -> int:
    """Run the baseline on the shapes asked for and print its table (and the median and worst)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shapes", default=None, help="comma-separated names (default / 'all': the 30 LASA shapes)")
    ap.add_argument("--size", type=float, default=90.0, help="the drawing's longest side on the paper, mm")
    ap.add_argument("--weights", type=int, default=DEFAULT_WEIGHTS_PER_DIM, help="DMP basis functions per dimension")
    ap.add_argument("--json", default=None, help="write the figures to this JSON file")
    args = ap.parse_args(argv)
    from shapeshaper.errors import UserError
    from shapeshaper.shapes import get_shape
    from shapeshaper.shapes.placement import check_size
    from shapeshaper.world.room import DrawingRoom

    try:  # every name and the size checked before any drawing
        names = _names(args.shapes)
        for name in names:
            get_shape(name)
        check_size(args.size)
    except UserError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rows = []
    print("| shape | DMP mean mm | DMP worst mm | ink mean mm | ink worst mm | ink strokes | wall s |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    with DrawingRoom() as room:
        for name in names:
            try:
                r = dmp_drawing(room, name, size_mm=args.size, n_weights_per_dim=args.weights)
            except UserError as e:
                print(f"error: {name}: {e}", file=sys.stderr)
                return 2
            rows.append(r)
            print(_row(r), flush=True)
    if rows:
        for label, f in (("median", np.median), ("worst", np.max)):
            print(f"| **{label}** | {f([r['dmp_mean_mm'] for r in rows]):.2f} | "
                  f"{f([r['dmp_worst_mm'] for r in rows]):.2f} | {f([r['ink_mean_mm'] for r in rows]):.2f} | "
                  f"{f([r['ink_worst_mm'] for r in rows]):.2f} | | {f([r['wall_s'] for r in rows]):.1f} |")
    if args.json:
        out = {r["name"]: {k: r[k] for k in _NUMERIC} for r in rows}
        Path(args.json).write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
