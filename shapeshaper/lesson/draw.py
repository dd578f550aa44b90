"""Drawing for real: execute the learned motor program, ink the paper, look at it, score it.

The motor program (:class:`~shapeshaper.learning.MotorProgram`) drives the position actuators
(:func:`shapeshaper.world.execute`, 100 Hz, commands and encoders only); every physics step the
brush-paper contact leaves ink (:class:`shapeshaper.world.Ink`). Then the robot lifts the brush,
moves it out of sight and looks at the paper with both eyes (:func:`shapeshaper.vision.see_ink`).

Scores:

- ``ink_score``: the AMP of the ink (catastrophe-theory analysis in the paper plane, mm) against
  the CMG (Eq. 7) — what the paper would score had it seen the real drawing; the ink is analysed
  as the line the paper shows, its centre line at 1 mm detail (the brush's contact point jitters
  by hundredths of a millimetre while it slows, invisible in a 3.5 mm line, a cusp to the
  analysis);
- ``visual_score``: the same for the ink *as the eyes see it* (beyond the paper, which scored only
  the forward model's prediction);
- evaluation against the demonstration as placed on the paper (simulator truth, never used by
  the robot): discrete Fréchet distance, coverage and gaps of the ink, and planarity (the tip's
  distance from the paper while drawing).

Correction (beyond the paper): when the drawing the eyes see falls short of ``S_TG`` while the
mental one did not, the robot compares what it sees with what it imagined and re-plans once or
twice (not a second time when the first did not raise what it sees): where its imagined pen-down
path left no ink it presses deeper (a press-depth correction applied through its internal model's
Jacobian), and where the ink strayed from the imagined path it draws slower. What it did is
reported.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from shapeshaper import config
from shapeshaper.ct import analyze, score

__all__ = ["DrawingResult", "draw", "draw_once", "ink_amp", "ink_trace_mm"]

PRESS_STEP_M = 0.0015
"""Extra press depth per correction, m."""
SLOW_FACTOR = 0.7
"""Speed factor per timing correction."""
MAX_CORRECTIONS = 2
MIN_GAIN = 0.01
"""A correction that raised the seen score by less than this is not followed by another."""
UNSEEN_FRAC = 0.05
"""Press deeper when more than this fraction of the imagined pen-down path has no seen ink."""
END_SHORT_MM = 2.5
"""Missed ends up to this long are not missing ink, mm: the seen strokes end ~2 mm inside the
planned ends (measured on the built-ins), as the brush lands and lifts over its path's first and
last millimetres and the eyes, at ~1 mm per pixel, lose the thin end of a line."""
SLIVER_M = 0.005
"""A seen piece shorter than this lying on a longer stroke is a skeleton artefact, m."""
JOIN_M = 0.008
"""Seen pieces of one planned stroke closer than this end to start are one stroke, m."""
SWITCH_M = 0.001
"""A seen stroke passes to another planned stroke when that one is nearer by this much, m."""
MIN_RUN_M = 0.004
"""A stretch of a seen stroke nearer another planned stroke that is shorter than this (a crossing,
a junction's blur) is not a stroke of its own, m."""
BAND_M = 0.0035
"""Seen pieces of one planned stroke are also one stroke when, all along the plan between them,
the eyes see ink (a skeleton) within this distance, one line's width (the stroke ran inside
another's line: two lines touching over a stretch fuse into one band, whose skeleton is one of
them), m."""


@dataclass(frozen=True, eq=False)
class DrawingResult:
    """A real drawing and its scores.

    Attributes:
        ink: the :class:`~shapeshaper.world.Ink` on the paper (strokes, texture, PNG).
        ink_strokes_world: ink strokes in the world, m.
        ink_score: Eq. 7 of the ink's AMP against the CMG.
        visual_score: Eq. 7 of the ink as seen by the eyes against the CMG (None if not looked).
        amp_ink_types, amp_seen_types: the CP types of those AMPs.
        seen_strokes_world: the ink as reconstructed from the eyes, m.
        metrics: evaluation against the placed demonstration (simulator truth): ``frechet_mm``
            (largest over strokes), ``coverage``, ``longest_gap_mm``, ``planarity_mm`` (RMS
            distance of the tip from the paper while drawing), ``planarity_max_mm``.
        execution: the last :class:`~shapeshaper.world.Execution`.
        corrections: what the robot changed between attempts (empty: drawn once).
        attempts: drawings made (1 + corrections).
        seconds: wall time, s.
        left, right: the eyes' images of the inked paper (None if not looked).
    """

    ink: object
    ink_strokes_world: tuple[np.ndarray, ...]
    ink_score: float
    visual_score: float | None
    amp_ink_types: tuple[str, ...]
    amp_seen_types: tuple[str, ...]
    seen_strokes_world: tuple[np.ndarray, ...]
    metrics: dict
    execution: object
    corrections: tuple[str, ...] = ()
    attempts: int = 1
    seconds: float = 0.0
    left: np.ndarray | None = field(default=None, repr=False)
    right: np.ndarray | None = field(default=None, repr=False)


INK_DETAIL_MM = 1.0
"""Detail of the ink line the AMP of the ink is taken at (:func:`shapeshaper.metrics.centreline`),
mm: about a third of the painted line's width."""


def ink_amp(strokes_world, plane):
    """The AMP of ink strokes (world m; strokes under 2 points ignored): their centre lines at
    :data:`INK_DETAIL_MM` in the paper plane's mm, a stroke smaller than a dot collapsed to a dot,
    catastrophe-theory analysis (None when there is no ink)."""
    from shapeshaper.lesson.observe import dot_if_tiny
    from shapeshaper.metrics import centreline

    strokes = [dot_if_tiny(centreline(plane.to_mm(s), INK_DETAIL_MM)) for s in strokes_world if len(s) >= 2]
    if not strokes:
        return None
    return analyze(strokes, y_up=True, units="mm")


def _score(cmg, strokes_world) -> tuple[float, tuple[str, ...]]:
    amp = ink_amp(strokes_world, cmg.plane)
    if amp is None:
        return -float(len(cmg.critical_points)), ()
    return float(score(cmg.graph_mm(), amp)), amp.types


def ink_trace_mm(strokes_world, placement) -> list[np.ndarray]:
    """Ink strokes (world m) mapped back through the placement, so that they overlay the shape as
    given: world (X, y, Z) -> ((X - cx)·1000/s, (Z - cz)·1000/s)."""
    return [placement.to_trace_mm(s) for s in strokes_world]


COVERAGE_TOL_MM = 3.0
"""A point of the demonstration counts as drawn when ink lies within this distance, mm."""
GAP_TOL_MM = 3.0
"""Ink within this distance of the planned pen-down path is laid onto it to find the breaks in the
line of ink (:func:`~shapeshaper.metrics.ink_breaks`), mm."""


def _planned_strokes_mm(program) -> list[np.ndarray]:
    """The imagined pen-down path, one polyline per pen-down run, world x-z in mm."""
    down = np.asarray(program.pen_down, bool)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], down.astype(int), [0]])))
    return [program.p_tip_world[a:b][:, [0, 2]] * 1000.0 for a, b in zip(edges[::2], edges[1::2]) if b - a >= 2]


def _evaluate(execution, ink_world, placement, shape_trace, program=None) -> dict:
    """Metrics of a real drawing.

    Against the demonstration as placed on the paper (simulator truth, evaluation only):
    ``frechet_mm`` (largest over the demonstrated strokes, each against its nearest ink stroke),
    ``coverage`` (fraction of the demonstration with ink within 3 mm), ``planarity_mm`` (RMS of the
    tip's distance from the paper while drawing). Of the execution: ``longest_gap_mm``, the longest
    break in the line of ink inside a stroke, along the robot's own planned pen-down path (the brush
    lost the paper; missed stroke ends not counted), and ``ink_vs_plan_frechet_mm``.
    """
    from shapeshaper.metrics import coverage, frechet_distance, ink_breaks

    ref = [placement.to_world(s)[:, [0, 2]] * 1000.0 for s in shape_trace.strokes]
    ink = [s[:, [0, 2]] * 1000.0 for s in ink_world if len(s) >= 2]
    out: dict = {"ink_strokes": len(ink), "demo_strokes": len(ref)}
    planned = _planned_strokes_mm(program) if program is not None else []
    if ink:
        fr = []
        for r in ref:  # each demonstrated stroke against the ink stroke nearest to it
            if len(r) < 2:
                continue
            d = [np.mean(np.min(np.linalg.norm(r[:, None] - s[None, ::4], axis=2), axis=1)) for s in ink]
            fr.append(frechet_distance(r, ink[int(np.argmin(d))], resample=0.5))
        out["frechet_mm"] = float(max(fr)) if fr else float("nan")
        out["coverage"] = float(coverage(ref, ink, COVERAGE_TOL_MM))
        if planned:
            out["longest_gap_mm"] = float(ink_breaks(planned, ink, max_offset=GAP_TOL_MM).longest)
            out["ink_vs_plan_frechet_mm"] = float(max(frechet_distance(p, ink[int(np.argmin(
                [np.mean(np.min(np.linalg.norm(p[::8, None] - s[None, ::4], axis=2), axis=1)) for s in ink]))],
                resample=0.5) for p in planned))
    else:
        out.update({"frechet_mm": float("inf"), "coverage": 0.0, "longest_gap_mm": float("inf")})
    drawing = execution.drawing() & (execution.contact_force_n > 0.0)
    if drawing.any():
        d = (execution.p_tip_world[drawing][:, 1] - placement.y_paper_m) * 1000.0
        out["planarity_mm"] = float(np.sqrt(np.mean(d**2)))
        out["planarity_max_mm"] = float(np.max(np.abs(d)))
    else:
        out["planarity_mm"] = out["planarity_max_mm"] = float("nan")
    return out


def _look(room, ink, calib, cmg):
    """Lift, move the brush out of sight, look at the paper with both eyes, see the ink."""
    from shapeshaper.vision.ink_view import InkViewConfig, lift_pose, look_pose, see_ink
    from shapeshaper.world.execute import execute

    q = room.joint_readings()
    lift = lift_pose(room.model, q)
    look = look_pose(room.model)
    execute(room, np.vstack([q, lift, look]), np.array([0.0, 0.4, 1.4]), hold_s=0.2)
    ink.paint()
    ink.upload(room.renderer)
    left, right = room.render_pair()
    cfg = InkViewConfig(plane_y_m=float(cmg.plane.point[1]))
    seen = see_ink(left, right, calib.left, calib.right, cfg)
    return seen, left, right


def draw_once(room, program, *, speed_factor: float = 1.0, press_extra_m: float = 0.0, on_step=None):
    """Execute a motor program once on a fresh sheet; returns (execution, ink)."""
    from shapeshaper.world.execute import execute
    from shapeshaper.world.tip_timing import sample_times
    from shapeshaper.world.ink import Ink

    q = program.q
    if press_extra_m > 0.0:
        q = _press_deeper(room.model, q, program.pen_down, press_extra_m)
    t = sample_times(program.p_tip_world, q) / speed_factor
    room.reset()
    ink = Ink(room.model)
    ex = execute(room, q, t, ink=ink, on_step=on_step)
    return ex, ink


def _press_deeper(model, q: np.ndarray, pen_down: np.ndarray, extra_m: float, blend: int = 31) -> np.ndarray:
    """The joint trajectory with the pen-down samples' tip moved ``extra_m`` further into the
    paper (+y), through the internal model's Jacobian (damped least squares: the robot's own
    kinematics), blended in and out over ``blend`` samples so the press does not jump."""
    from shapeshaper.linalg import damped_least_squares
    from shapeshaper.motor.chain import chain_from_model

    w = np.convolve(np.asarray(pen_down, float), np.ones(blend) / blend, mode="same")
    idx = np.nonzero(w > 1e-9)[0]
    q = np.array(q, float)
    if not len(idx):
        return q
    _, J = chain_from_model(model).fk_jacobian(q[idx])
    dx = np.array([0.0, extra_m, 0.0])
    for k, i in enumerate(idx):
        q[i] += w[i] * damped_least_squares(J[k], dx, 1e-4)
    return q


def draw(room, program, cmg, placement, shape_trace, calib, *, mental_score: float | None = None,
         look: bool = True, correct: bool = True, on_step=None, log=None) -> DrawingResult:
    """Draw the learned program for real, look at the ink, score it, correct if needed.

    Args:
        room: the :class:`~shapeshaper.world.DrawingRoom`.
        program: the learned motor command set.
        cmg: the Concrete Motor Goal the drawing is scored against.
        placement, shape_trace: the demonstration as placed (evaluation only).
        calib: the eyes' calibration (to see the ink).
        mental_score: the mental simulation's score (corrections only when it reached S_TG).
        look: look at the drawing with the eyes (visual score).
        correct: allow the corrections described in the module docstring (only when looking:
            the ink record itself is the simulator's, which the robot does not have).
        on_step: called after every physics step (e.g. a recording).
        log: optional ``log(message)`` for progress.
    """
    t0 = time.perf_counter()
    speed, press = 1.0, 0.0
    corrections: list[str] = []
    best = None
    correct = correct and look  # the robot judges its drawing by what its eyes see, nothing else
    previous_seen = -np.inf
    for attempt in range(1 + (MAX_CORRECTIONS if correct else 0)):
        ex, ink = draw_once(room, program, speed_factor=speed, press_extra_m=press, on_step=on_step)
        ink_world = tuple(s for s in ink.strokes_world if len(s) >= 2)
        ink_score, ink_types = _score(cmg, ink_world)
        seen_world, seen_score, seen_types, left, right = (), None, (), None, None
        if look:
            seen, left, right = _look(room, ink, calib, cmg)
            seen_world = _order_like_plan([s for s in seen.strokes_world if len(s) >= 2], program)
            seen_score, seen_types = _score(cmg, seen_world)
        metrics = _evaluate(ex, ink_world, placement, shape_trace, program)
        result = DrawingResult(ink, ink_world, ink_score, seen_score, ink_types, seen_types, seen_world, metrics,
                               ex, tuple(corrections), attempt + 1, time.perf_counter() - t0, left, right)
        if best is None or (look and seen_score > best.visual_score):  # the best drawing the eyes saw
            best = result
        if not correct or seen_score >= config.S_TG or (mental_score is not None and mental_score < config.S_TG):
            break
        if attempt == MAX_CORRECTIONS:
            break
        if attempt > 0 and seen_score < previous_seen + MIN_GAIN:
            break  # the last correction did not help: another of the same kind will not either
        previous_seen = seen_score
        # what the robot can compare: its imagined pen-down path vs the ink it sees
        change = _diagnose(program, seen_world)
        if change == "press":
            press += PRESS_STEP_M
            corrections.append(f"pressed {press * 1000:.1f} mm deeper: part of the imagined path left no ink")
        else:
            speed *= SLOW_FACTOR
            corrections.append(f"drew at {speed:.2f}x speed: the ink strayed from the imagined path")
        if log:
            log(corrections[-1])
    return DrawingResult(best.ink, best.ink_strokes_world, best.ink_score, best.visual_score, best.amp_ink_types,
                         best.amp_seen_types, best.seen_strokes_world, best.metrics, best.execution,
                         tuple(corrections), len(corrections) + 1, time.perf_counter() - t0, best.left, best.right)


def _order_like_plan(seen_world: list[np.ndarray], program) -> tuple[np.ndarray, ...]:
    """Give the strokes seen on the paper the order and direction the robot drew them in.

    A picture of ink has no time: the robot knows its own plan, so each seen stroke is matched to
    the planned pen-down stroke it lies along (mean distance), put in that stroke's place, and
    turned to start at the end nearer the planned stroke's start.
    """
    planned = [p / 1000.0 for p in _planned_strokes_mm(program)]
    if not planned or not seen_world:
        return tuple(seen_world)
    from shapeshaper.shapes.geometry import path_length as length

    # a sliver of skeleton lying on another stroke (at a junction) is not a stroke of its own
    kept = []
    for i, sw in enumerate(seen_world):
        others = [o for j, o in enumerate(seen_world) if j != i and length(o) > length(sw)]
        if length(sw) < SLIVER_M and others:
            pts = np.concatenate(others)
            if np.min(np.linalg.norm(pts[None, :, :] - sw[:, None, :], axis=2), axis=1).max() < 0.003:
                continue
        kept.append(sw)
    seen_world = [piece for sw in kept for piece in _split_by_plan(sw, planned)]
    keyed = []
    for sw in seen_world:
        xz = sw[:, [0, 2]]
        d = [np.mean(np.min(np.linalg.norm(xz[::4, None] - p[None, ::8], axis=2), axis=1)) for p in planned]
        k = int(np.argmin(d))
        p = planned[k]
        # position along the planned stroke of the seen stroke's two ends
        ia = int(np.argmin(np.linalg.norm(p - xz[0], axis=1)))
        ib = int(np.argmin(np.linalg.norm(p - xz[-1], axis=1)))
        if ib < ia:
            sw, ia = sw[::-1], ib
        keyed.append((k, ia, sw))
    keyed.sort(key=lambda t: (t[0], t[1]))
    # a crossing can cut one drawn stroke in two in the picture: join pieces of the same planned
    # stroke that follow each other end to start
    seen_pts = np.concatenate(seen_world)
    out: list[list] = []
    for k, _, sw in keyed:
        if out and out[-1][0] == k and np.linalg.norm(out[-1][1][-1] - sw[0]) < JOIN_M:
            out[-1][1] = np.vstack([out[-1][1], sw])
            continue
        bridge = _inked_bridge(planned[k], out[-1][1][-1], sw[0], seen_pts) if out and out[-1][0] == k else None
        if bridge is not None:
            out[-1][1] = np.vstack([out[-1][1], bridge, sw])
        else:
            out.append([k, sw])
    return tuple(sw for _, sw in out)


def _split_by_plan(sw: np.ndarray, planned: list[np.ndarray]) -> list[np.ndarray]:
    """Cut a seen stroke where it passes from one planned stroke to another.

    Where two strokes meet (an angle, a stroke ending on another), their lines are one connected
    figure in the picture and its skeleton runs from one into the other; the robot knows it lifted
    the pen there. Each sample of the seen stroke belongs to the planned stroke nearest it, with
    hysteresis (it changes only when another is nearer by :data:`SWITCH_M`, so a stretch where two
    strokes run within a line of each other stays with one), then each cut is moved back to where
    the next stroke became the nearer; a run shorter than :data:`MIN_RUN_M` (a crossing) belongs to
    its neighbour.
    """
    from shapeshaper.metrics import distances_to_polylines
    from shapeshaper.shapes.geometry import arc_length

    if len(planned) < 2 or len(sw) < 4:
        return [sw]
    xz = sw[:, [0, 2]]
    d = np.column_stack([distances_to_polylines(xz, [p]) for p in planned])
    lab = np.empty(len(sw), int)
    cur = int(np.argmin(d[0]))
    for i in range(len(sw)):
        k = int(np.argmin(d[i]))
        if k != cur and d[i, k] + SWITCH_M < d[i, cur]:
            cur = k
        lab[i] = cur
    arc = arc_length(xz)
    while True:  # absorb the shortest run shorter than MIN_RUN_M into a neighbour until none is left
        cuts = np.flatnonzero(np.diff(lab)) + 1
        if not len(cuts):
            break
        starts, ends = np.r_[0, cuts], np.r_[cuts, len(lab)]
        lengths = arc[ends - 1] - arc[starts]
        r = int(np.argmin(lengths))
        if lengths[r] >= MIN_RUN_M:
            break
        lab[starts[r]:ends[r]] = lab[starts[r] - 1] if r > 0 else lab[ends[r]]
    cuts = np.flatnonzero(np.diff(lab)) + 1
    for n, c in enumerate(cuts):  # the hysteresis cuts late: move each cut back to where the next is nearer
        a, b, lo = lab[c - 1], lab[c], (cuts[n - 1] if n else 0) + 1
        while c - 1 > lo and d[c - 1, b] < d[c - 1, a]:
            c -= 1
        cuts[n] = c
    return [piece for piece in np.split(sw, cuts) if len(piece) >= 2]


def _inked_bridge(plan_xz: np.ndarray, p_from: np.ndarray, p_to: np.ndarray, seen_pts: np.ndarray):
    """The seen ink (world points) along a planned stroke (x, z, m) from where one seen piece ends
    to where the next begins, if the eyes see ink within :data:`BAND_M` all along it; else None."""
    ia = int(np.argmin(np.linalg.norm(plan_xz - p_from[[0, 2]], axis=1)))
    ib = int(np.argmin(np.linalg.norm(plan_xz - p_to[[0, 2]], axis=1)))
    if ib <= ia + 1:
        return None
    between = plan_xz[ia + 1: ib]
    between = between[:: max(1, len(between) // 200)]
    d = np.linalg.norm(between[:, None, :] - seen_pts[None, :, [0, 2]], axis=2)
    j = np.argmin(d, axis=1)
    if d[np.arange(len(j)), j].max() > BAND_M:
        return None
    keep = np.r_[True, np.diff(j) != 0]
    return seen_pts[j[keep]]


def _diagnose(program, ink_world) -> str:
    """``"press"`` if more than :data:`UNSEEN_FRAC` of the imagined pen-down path is seen with no
    line of ink along it, else ``"slow"``.

    The seen ink is laid along the imagined path (:func:`~shapeshaper.metrics.ink_breaks`, ink
    within :data:`GAP_TOL_MM` of it): its breaks count, and so do its missed stroke ends beyond
    :data:`END_SHORT_MM` each. Ink running beside the path, however far within the tolerance, is
    ink: that is the timing's fault, not the press depth's.
    """
    from shapeshaper.metrics import ink_breaks
    from shapeshaper.shapes.geometry import arc_length

    planned = _planned_strokes_mm(program)
    seen = [s[:, [0, 2]] * 1000.0 for s in ink_world if len(s) >= 2]
    if not planned or not seen:
        return "press"
    length = sum(float(arc_length(p)[-1]) for p in planned)
    gaps = ink_breaks(planned, seen, max_offset=GAP_TOL_MM)
    allowance = len(planned) * END_SHORT_MM
    unseen = gaps.total + max(0.0, gaps.start_miss - allowance) + max(0.0, gaps.end_miss - allowance)
    return "press" if unseen > UNSEEN_FRAC * length else "slow"
