"""Wiggles (W) of one curve (Sect. 3, Eq. 3): U̇ = Ü = 0, an inflection with an axis-parallel tangent.

A W is a persistent extremum of the tangent angle at the shape's scale (``wiggle_smooth_frac`` of
the shape size) whose tangent (read also as the chord across it) is within ``wiggle_axis_deg`` of
an axis, where the stationary coordinate goes on the same way on both sides (``wiggle_move_frac``
within ``wiggle_reach_frac``), the path bends back on both sides, no persistent extremum of that
coordinate is beside it and no stroke end is near. A W perturbed one way becomes two B, the other
way nothing: the tolerances set where the unstable W is still W.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from shapeshaper.ct.extrema import Bump
from shapeshaper.ct.kernels import gradient_kernel, unwrap_kernel, wiggles_kernel
from shapeshaper.ct.params import CTParams
from shapeshaper.ct.stroke import gauss_smooth

__all__ = ["find_wiggles", "wiggle_tangent_angle", "wiggle_extra", "wiggle_args"]


def find_wiggles(
    q: np.ndarray,
    sigma: float,
    h: float,
    size: float,
    p: CTParams,
    bumps: list[Bump],
    cusps: list[int],
    merge_pts: float,
    inside: Callable[[float], bool],
    far_w: np.ndarray | None,
) -> list[int]:
    """Indices (in ``q``) of the wiggles of the smoothed curve ``q`` (``(n, 2)``, input units,
    smoothed by ``sigma``, resampled ``h`` apart; ``size``: the shape size).

    A wiggle is dropped within ``2 merge_pts`` resampled points of a bump on the coordinate it
    keeps stationary, within 15 % of ``size`` of a cusp (``cusps``: indices in ``q``), outside
    ``inside`` or where ``far_w`` (points far enough from the stroke's ends) is false.
    """
    mx = len(q)
    thw = unwrap_kernel(wiggle_tangent_angle(q, sigma, h, size, p))
    # the inflection exists at the shape's scale (thw); its tangent is read at the detail scale; a
    # sharp wiggle's peak is lowered by that smoothing: the tangent is read also as the chord
    # across it (odd symmetry of a wiggle keeps the chord along its tangent; averages tremor). The
    # stationary coordinate keeps going the same way through it, by wiggle_move_frac on both
    # sides (noise on a straight axis-parallel stretch has no such reach), and the path really
    # bends back on both sides (a straight stretch with noise does not).
    found = wiggles_kernel(
        np.ascontiguousarray(q, dtype=float), thw, *wiggle_args(h, size, p, merge_pts),
        np.ones(mx, dtype=bool) if far_w is None else np.ascontiguousarray(far_w, dtype=bool),
        np.array([b.axis for b in bumps], dtype=np.int64), np.array([b.index for b in bumps], dtype=np.int64),
        np.array(cusps, dtype=np.int64))
    return [i for i in found.tolist() if inside(i)]


def wiggle_tangent_angle(q: np.ndarray, sigma: float, h: float, size: float, p: CTParams) -> np.ndarray:
    """The tangent angle (rad, not unwrapped) of the curve ``q`` (smoothed by ``sigma``, resampled
    ``h`` apart) smoothed to the wiggles' scale, ``wiggle_smooth_frac`` of ``size``."""
    qw = gauss_smooth(q, wiggle_extra(sigma, size, p) / h)
    g = gradient_kernel(np.ascontiguousarray(qw, dtype=float))
    return np.arctan2(g[:, 1], g[:, 0])  # numpy's arctan2: its rounding is the reference


def wiggle_extra(sigma: float, size: float, p: CTParams) -> float:
    """The smoothing (input units) that takes a curve smoothed by ``sigma`` to the wiggles' scale."""
    return math.sqrt(max((p.wiggle_smooth_frac * size) ** 2 - sigma**2, 0.0))


def wiggle_args(h: float, size: float, p: CTParams, merge_pts: float) -> tuple[float, int, int, float, float, float,
                                                                              float]:
    """The tolerances of :func:`~shapeshaper.ct.kernels.wiggles_kernel` for a curve resampled ``h``
    apart: the turn (rad), the chord's and the reach's half lengths (points), the axis tolerance
    (rad), the move (input units), and the distances to a bump and to a cusp (points)."""
    kr = max(1, int(round(p.wiggle_read_frac * size / h)))
    reach = max(1, int(round(p.wiggle_reach_frac * size / h)))
    return (math.radians(p.wiggle_turn_deg), kr, reach, math.radians(p.wiggle_axis_deg),
            float(p.wiggle_move_frac * size), float(2.0 * merge_pts), float(0.15 * size / h))
