"""The teacher's timing: how a human pen moves over a shape.

Within a stroke the pen makes one minimum-jerk movement (xi = 6s^5 - 15s^4 + 10s^3) between
consecutive *key points* (the stroke's ends and its sharp corners, where a hand stops: cusps,
pecks, the nose of a profile). Along each movement the progress variable is not the arc length
itself but a curvature-weighted length, dw = (1 + R0*kappa)^(1/3) ds, so the pen slows where the
path turns sharply (speed ~ kappa^(-1/3) at high curvature, the shape of the two-thirds power law
of human drawing). Between strokes the pen lifts off the paper towards the robot (-y) by a few
cm, travels at that height and comes down (three minimum-jerk movements); it also comes down
at the start and lifts at the end. A dot is a dab: down, a short rest, up.

A trace recorded with its own ``rate_hz`` keeps its timing inside strokes (linear interpolation
between its samples); only the lifts are added.

Output: a :class:`PenTimeline` sampled at ``rate_hz`` (default 30 Hz, the eyes' frame rate), in
trace mm (y up) plus the lift in m; :meth:`PenTimeline.p_world` maps it through a placement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapeshaper.config import DEMO_FPS, DEMO_MAX_S
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.profiles import minimum_jerk
from shapeshaper.shapes.geometry import arc_length, densify, is_dot, turning_angles
from shapeshaper.shapes.trace import Trace

__all__ = ["TeacherTiming", "PenTimeline", "demonstrate", "key_points"]


@dataclass(frozen=True)
class TeacherTiming:
    """Parameters of the teacher's movements (human-like defaults).

    Attributes:
        speed_mm_s: mean speed of a movement over its curvature-weighted length, mm/s.
        min_move_s: the shortest movement between two key points, s.
        corner_deg: a vertex turning more than this (measured over ``corner_window_mm``) is a
            key point, where the pen stops.
        corner_window_mm: arc length on either side used to measure a turn, mm.
        curvature_radius_mm: R0 of the slowing weight (1 + R0*kappa)^(1/3), mm.
        lift_m: height of the pen off the paper between strokes (towards the robot), m.
        lift_s: duration of lifting off (and of coming down), s.
        travel_speed_mm_s: mean speed of the pen-up travel between strokes, mm/s.
        min_travel_s: the shortest pen-up travel, s.
        dab_s: how long the pen rests on the paper for a dot, s.
        approach: come down onto the first stroke from ``lift_m`` and lift off after the last.
    """

    speed_mm_s: float = 70.0
    min_move_s: float = 0.3
    corner_deg: float = 60.0
    corner_window_mm: float = 2.0
    curvature_radius_mm: float = 60.0
    lift_m: float = 0.03
    lift_s: float = 0.25
    travel_speed_mm_s: float = 150.0
    min_travel_s: float = 0.3
    dab_s: float = 0.3
    approach: bool = True


@dataclass(frozen=True)
class PenTimeline:
    """The teacher's pen, sampled uniformly in time.

    Attributes:
        t_s: sample times (N,), s, from 0 at ``1/rate_hz`` spacing.
        xy_mm: the pen's position over the paper in trace coordinates (N, 2), mm, y up.
        lift_m: distance of the pen tip off the paper, towards the robot (N,), m (0 = touching).
        stroke: index of the stroke being drawn (N,), -1 while the pen is off the paper.
        rate_hz: the sampling rate, Hz.
    """

    t_s: np.ndarray
    xy_mm: np.ndarray
    lift_m: np.ndarray
    stroke: np.ndarray
    rate_hz: float

    @property
    def down(self) -> np.ndarray:
        """(N,) bool: the pen is on the paper (drawing)."""
        return self.stroke >= 0

    @property
    def n_frames(self) -> int:
        return len(self.t_s)

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1]) if len(self.t_s) else 0.0

    def p_world(self, placement) -> np.ndarray:
        """(N, 3) world positions of the pen tip, m, through a :class:`~.placement.Placement`."""
        return placement.to_world(self.xy_mm, self.lift_m)

    def stroke_samples(self, k: int) -> np.ndarray:
        """The (M, 2) mm samples of stroke ``k`` while the pen is down."""
        return self.xy_mm[self.stroke == k]


def key_points(stroke: np.ndarray, timing: TeacherTiming = TeacherTiming()) -> np.ndarray:
    """Indices of a stroke's key points: its two ends and its sharp corners (local maxima of
    the turning angle above ``corner_deg``, at least ``corner_window_mm`` apart)."""
    p = np.asarray(stroke, dtype=float)
    n = len(p)
    if n < 3:
        return np.arange(n) if n < 2 else np.array([0, n - 1])
    ang = turning_angles(p, timing.corner_window_mm)
    s = arc_length(p)
    thr = math.radians(timing.corner_deg)
    cand = [i for i in np.argsort(-ang) if ang[i] > thr]
    chosen: list[int] = []
    for i in cand:  # non-maximum suppression by arc length
        if all(abs(s[i] - s[j]) > timing.corner_window_mm for j in chosen):
            chosen.append(int(i))
    return np.array(sorted({0, n - 1, *chosen}))


class _Segment:
    """One movement: duration and an evaluator tau in [0, 1] -> (xy (M,2), lift (M,), stroke)."""

    __slots__ = ("duration", "fn", "stroke")

    def __init__(self, duration: float, fn, stroke: int):
        self.duration, self.fn, self.stroke = float(duration), fn, int(stroke)


def _stroke_moves(p: np.ndarray, k: int, timing: TeacherTiming) -> list[_Segment]:
    """Minimum-jerk movements between key points, slowed by curvature."""
    p = densify(p, 0.5)
    keys = key_points(p, timing)
    segs = []
    for a, b in zip(keys[:-1], keys[1:]):
        piece = p[a : b + 1]
        s = arc_length(piece)
        window = min(timing.corner_window_mm, 0.25 * s[-1])
        ang = turning_angles(piece, window)
        ds = np.diff(s)
        # curvature at the vertices: the chords to +-window differ in direction by ~kappa*window
        kappa = ang / max(window, 1e-9)
        g = (1.0 + timing.curvature_radius_mm * kappa) ** (1.0 / 3.0)
        w = np.concatenate([[0.0], np.cumsum(0.5 * (g[:-1] + g[1:]) * ds)])
        duration = max(timing.min_move_s, w[-1] / timing.speed_mm_s)

        def fn(tau, piece=piece, s=s, w=w):
            wq = w[-1] * minimum_jerk(tau)
            sq = np.interp(wq, w, s)
            xy = np.column_stack([np.interp(sq, s, piece[:, 0]), np.interp(sq, s, piece[:, 1])])
            return xy, np.zeros(len(tau))

        segs.append(_Segment(duration, fn, k))
    return segs


def _recorded_moves(p: np.ndarray, k: int, rate_hz: float) -> list[_Segment]:
    n = len(p)
    duration = (n - 1) / rate_hz
    t = np.linspace(0.0, 1.0, n)

    def fn(tau, p=p, t=t):
        xy = np.column_stack([np.interp(tau, t, p[:, 0]), np.interp(tau, t, p[:, 1])])
        return xy, np.zeros(len(tau))

    return [_Segment(duration, fn, k)]


def _hold(xy, lift: float, duration: float, stroke: int) -> _Segment:
    xy = np.asarray(xy, dtype=float)

    def fn(tau):
        return np.broadcast_to(xy, (len(tau), 2)).copy(), np.full(len(tau), lift)

    return _Segment(duration, fn, stroke)


def _vertical(xy, lift0: float, lift1: float, duration: float) -> _Segment:
    xy = np.asarray(xy, dtype=float)

    def fn(tau):
        return np.broadcast_to(xy, (len(tau), 2)).copy(), lift0 + (lift1 - lift0) * minimum_jerk(tau)

    return _Segment(duration, fn, -1)


def _travel(a, b, lift: float, timing: TeacherTiming) -> _Segment:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = float(np.linalg.norm(b - a))
    duration = max(timing.min_travel_s, d / timing.travel_speed_mm_s)

    def fn(tau):
        x = minimum_jerk(tau)[:, None]
        return a + x * (b - a), np.full(len(tau), lift)

    return _Segment(duration, fn, -1)


def demonstrate(trace: Trace, rate_hz: float = DEMO_FPS, timing: TeacherTiming = TeacherTiming()) -> PenTimeline:
    """The teacher drawing ``trace``, sampled at ``rate_hz``.

    Args:
        trace: strokes in mm (y up). With ``trace.rate_hz`` set, each stroke keeps that timing.
        rate_hz: output sampling rate, Hz (the eyes' frame rate).
        timing: the teacher's movement parameters.

    Returns:
        A :class:`PenTimeline`; its last sample is the end of the demonstration (the duration is
        rounded up to a whole frame by resting at the final pose).

    Raises:
        InvalidArgumentError: a trace not in mm, no strokes, a non-positive rate.
    """
    if not (isinstance(rate_hz, (int, float)) and math.isfinite(rate_hz) and rate_hz > 0):
        raise InvalidArgumentError(f"the sampling rate must be a positive number of Hz, got {rate_hz}")
    if trace.units != "mm":
        raise InvalidArgumentError(f"a demonstration needs a trace in mm, got units {trace.units!r}")
    if not trace.strokes:
        raise InvalidArgumentError("the shape has no strokes")
    lift = float(timing.lift_m)
    segs: list[_Segment] = []
    prev_end = None
    for k, stroke in enumerate(trace.strokes):
        p = np.asarray(stroke, dtype=float)
        start = p[0]
        if prev_end is None:
            if timing.approach:
                segs.append(_vertical(start, lift, 0.0, timing.lift_s))
        else:
            segs.append(_vertical(prev_end, 0.0, lift, timing.lift_s))
            segs.append(_travel(prev_end, start, lift, timing))
            segs.append(_vertical(start, lift, 0.0, timing.lift_s))
        if is_dot(p):
            segs.append(_hold(start, 0.0, timing.dab_s, k))
        elif trace.rate_hz is not None:
            segs.extend(_recorded_moves(p, k, float(trace.rate_hz)))
        else:
            segs.extend(_stroke_moves(p, k, timing))
        prev_end = p[-1]
    if timing.approach:
        segs.append(_vertical(prev_end, 0.0, lift, timing.lift_s))
    total = float(sum(s.duration for s in segs))
    if not total <= DEMO_MAX_S:  # also NaN / inf
        raise InvalidArgumentError(f"the teacher would take {total:.3g} s to draw this shape "
                                   f"(at most {DEMO_MAX_S:g} s): give fewer or shorter strokes, or a shorter text")
    return _sample(segs, float(rate_hz))


def _sample(segs: list[_Segment], rate_hz: float) -> PenTimeline:
    starts = np.concatenate([[0.0], np.cumsum([s.duration for s in segs])])
    total = float(starts[-1])
    n = int(math.ceil(total * rate_hz - 1e-9)) + 1
    t = np.arange(n) / rate_hz
    xy = np.empty((n, 2))
    lift = np.empty(n)
    stroke = np.empty(n, dtype=int)
    seg_idx = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(segs) - 1)
    for i, seg in enumerate(segs):
        m = seg_idx == i
        if not np.any(m):
            continue
        tau = (t[m] - starts[i]) / seg.duration if seg.duration > 0 else np.ones(int(m.sum()))
        a, b = seg.fn(np.clip(tau, 0.0, 1.0))
        xy[m], lift[m], stroke[m] = a, b, seg.stroke
    # a pen at (or within a micron of) the paper inside a vertical move is not drawing
    stroke[lift > 1e-6] = -1
    return PenTimeline(t_s=t, xy_mm=xy, lift_m=lift, stroke=stroke, rate_hz=rate_hz)
