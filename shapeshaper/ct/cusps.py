"""Cusps (C) of one curve (Sect. 3, Eq. 4): U̇ = V̇ = 0 together, the path reverses.

A cusp is found three ways: the turn between two chords of fixed *length* (``cusp_window_frac`` of
the shape size, so tremor at a slow tip adds no false turns) is at least ``cusp_turn_deg``; or
smaller turns where the pen (nearly) stops (``cusp_turn_slow_deg`` / ``cusp_speed_ratio``, path per
sample over its median); or a U and a V extremum at one place. Bumps at a cusp are part of it; the
tip's sample is the one farthest along the cusp.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from shapeshaper.ct.extrema import Bump
from shapeshaper.ct.kernels import (
    cusp_chords_kernel,
    cusp_turns_kernel,
    merge_cusps_kernel,
    run_tips_kernel,
    slow_cusps_kernel,
)
from shapeshaper.ct.params import CTParams
from shapeshaper.ct.stroke import PenSpeed

__all__ = ["cusp_chords", "chord_args", "speed_tiers", "turn_cusps", "coincident_extrema_cusps", "merge_cusps"]


def cusp_chords(q_light: np.ndarray, h: float, size: float, p: CTParams,
                spacing: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The chords of :func:`turn_cusps` at its candidate points
    (:func:`~shapeshaper.ct.kernels.cusp_chords_kernel`), their turns in degrees in place of their
    cosines: ``(cand, ib, jf, ang, good, tip)``, or ``None`` where there are no candidates (or the
    curve is too short for the chords)."""
    args = chord_args(h, size, p, spacing)
    if len(q_light) <= 2 * args[0] + 1:
        return None
    cand, ib, jf, cosv, good, tip = cusp_chords_kernel(np.ascontiguousarray(q_light, dtype=float), *args)
    if not len(cand):
        return None
    return cand, ib, jf, np.degrees(np.arccos(cosv)), good, tip


def chord_args(h: float, size: float, p: CTParams, spacing: float) -> tuple[int, float, float, float, int]:
    """The chords of :func:`~shapeshaper.ct.kernels.cusp_chords_kernel` on a curve resampled ``h``
    apart: the pre-filter's half length (points; the curve must be longer than twice it) and the
    cosine below which it looks closer, the two chord lengths (input units) and how far (points)
    a chord end is looked for."""
    wlen = max(p.cusp_window_frac * size, 1.5 * spacing)
    k = max(2, int(round(wlen / h)))
    # cheap pre-filter on chords of a fixed arc length, then the turn between chords of a fixed
    # *length* (tremor while the pen is slow adds arc length without moving it); a weak cusp
    # (branches opening fast) shows its reversal on shorter chords, only trusted where the pen stops
    return k, math.cos(math.radians(p.cusp_prefilter_deg)), float(wlen), float(max(0.7 * wlen, 0.5 * spacing)), 8 * k


@functools.lru_cache(maxsize=16)
def speed_tiers(p: CTParams) -> np.ndarray:
    """The (turn in degrees, relative pen speed) tiers of a cusp where the pen slows (read-only,
    one array per ``p``)."""
    tiers = np.array([[p.cusp_turn_mid_deg, p.cusp_speed_mid_ratio], [p.cusp_turn_slow_deg, p.cusp_speed_ratio]],
                     dtype=float)
    tiers.setflags(write=False)
    return tiers


def turn_cusps(
    q_light: np.ndarray,
    speed: PenSpeed,
    idx: np.ndarray,
    h: float,
    size: float,
    p: CTParams,
    spacing: float,
    inside: Callable[[float], bool],
    off: int,
) -> tuple[list[int], dict[int, np.ndarray]]:
    """Cusps where the lightly smoothed curve ``q_light`` (``(n, 2)``, resampled ``h`` apart,
    input units) reverses: a turn of at least ``cusp_turn_deg`` between chords of
    ``cusp_window_frac`` of ``size``, or a smaller turn where the pen slows (``speed`` at input
    samples ``idx``).

    Returns:
        the indices of the cusp tips in ``q_light`` (the point of each run of turning points
        farthest along the direction the tip points to), and for each the unit-free direction the
        path points to at the tip, keyed by the index minus ``off``.
    """
    mx = len(q_light)
    cusps: list[int] = []
    cusp_dir: dict[int, np.ndarray] = {}
    chords = cusp_chords(q_light, h, size, p, spacing)
    if chords is None:
        return cusps, cusp_dir
    cand, ib, jf, ang, good, tip = chords
    q_light = np.ascontiguousarray(q_light, dtype=float)
    turn, ok, tipdir, slow_ang, ask, a0s, a1s = cusp_turns_kernel(
        mx, cand, ang, good, tip, ib, jf, np.ascontiguousarray(idx, dtype=float), float(p.cusp_turn_deg),
        float(p.cusp_turn_slow_deg))
    # where the turn is smaller, the pen's slowest speed between the chords' far ends decides
    if len(ask):
        slow_cusps_kernel(ok, cand, ask, slow_ang, np.array(speed.window_mins(a0s, a1s), dtype=float), speed_tiers(p))
    # the tip: the point of the run farthest along the cusp's direction
    for r0, r1, c, i in zip(*(a.tolist() for a in run_tips_kernel(q_light, ok, turn, tipdir))):
        if i < 0:  # too close to call without numpy's own sums
            i = int(r0 + (q_light[r0:r1] @ tipdir[c]).argmax())
        if inside(i):
            cusps.append(i)
            cusp_dir[i - off] = tipdir[c].copy()
    return cusps, cusp_dir


def coincident_extrema_cusps(bumps: list[Bump], merge_pts: float) -> tuple[list[int], set[int]]:
    """Cusps where a U and a V extremum lie within ``merge_pts`` resampled points of each other
    (both velocities vanish together): their middle indices, and the ``id`` of every bump used."""
    cusps: list[int] = []
    used: set[int] = set()
    ub = [b for b in bumps if b.axis == 0]
    vb = [b for b in bumps if b.axis == 1]
    for bu in ub:
        for bv in vb:
            if id(bv) in used:
                continue
            if abs(bu.index - bv.index) <= merge_pts:
                cusps.append((bu.index + bv.index) // 2)
                used.add(id(bu))
                used.add(id(bv))
                break
    return cusps, used


def merge_cusps(cusps: list[int], q_light: np.ndarray, merge_pts: float, merge_dist: float) -> list[int]:
    """The distinct cusps, sorted: one cusp where two are within ``merge_pts`` resampled points
    along the path, or within ``merge_dist`` (input units) in space (a pen resting at the tip
    with tremor)."""
    if not cusps:
        return []
    return merge_cusps_kernel(np.array(sorted(set(cusps)), dtype=np.int64), np.ascontiguousarray(q_light, dtype=float),
                              float(merge_pts), float(merge_dist)).tolist()
