"""Persistent extrema of a sampled function, and the bumps (B) they make (Sect. 3, Eq. 2).

**B**: U̇ = 0 with V̇ ≠ 0 means U has an extremum along the path (likewise V). Extrema of each
coordinate count only when they persist: the coordinate rises and falls by ``prominence_frac`` of
the shape size around them (hysteresis by cancelling the least prominent pairs first, which removes
tremor and pixel steps). A B sits at the middle of its plateau (``plateau_frac``); extrema whose
plateau reaches a stroke end belong to the end point.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from shapeshaper.ct.kernels import persistent_extrema_kernel, plateaus_kernel
from shapeshaper.ct.params import CTParams

__all__ = ["Bump", "BUMP_NAMES", "persistent_extrema", "plateau", "find_bumps"]


@dataclass(eq=False)
class Bump:
    """A persistent extremum of one coordinate: resampled ``index`` (of the curve analysed),
    ``axis`` (0 = U, 1 = V) and ``orientation`` (``"Umax"``, ...). Compared by identity."""

    index: int
    axis: int
    orientation: str


def persistent_extrema(f: np.ndarray, eps: float) -> list[tuple[int, int]]:
    """Interior extrema of ``f`` that persist above ``eps`` (units of ``f``): list of
    (index, +1 max / -1 min)."""
    ii, kk = persistent_extrema_kernel(np.ascontiguousarray(f, dtype=float), float(eps))
    return list(zip(ii.tolist(), kk.tolist()))


def plateau(f: np.ndarray, i: int, kind: int, tol: float) -> tuple[int, int]:
    """Contiguous index range around ``i`` within ``tol`` (units of ``f``) of the extremal value
    ``f[i]`` (``kind``: +1 maximum, -1 minimum)."""
    g = kind * (f - f[i]) >= -tol
    bad_left = np.flatnonzero(~g[:i])
    lo = int(bad_left[-1] + 1) if len(bad_left) else 0
    bad_right = np.flatnonzero(~g[i + 1 :])
    hi = int(i + bad_right[0]) if len(bad_right) else len(f) - 1
    return lo, hi


BUMP_NAMES = (("Umin", "Umax"), ("Vmin", "Vmax"))
"""The orientation of a bump by its axis (0 = U, 1 = V) and whether it is a maximum."""


def find_bumps(q: np.ndarray, size: float, p: CTParams, inside: Callable[[float], bool]) -> list[Bump]:
    """The bumps of the smoothed curve ``q`` (``(n, 2)``, input units; ``size``: the shape size):
    persistent extrema of U, then of V, each at the middle of its plateau, kept when the whole
    plateau is ``inside`` (away from the stroke's ends)."""
    eps = p.prominence_frac * size
    tol = p.plateau_frac * size
    bumps: list[Bump] = []
    for ax in (0, 1):
        _, kinds, los, his = plateaus_kernel(np.ascontiguousarray(q[:, ax], dtype=float), float(eps), float(tol))
        for kind, lo, hi in zip(kinds.tolist(), los.tolist(), his.tolist()):
            if not (inside(lo) and inside(hi)):
                continue
            bumps.append(Bump((lo + hi) // 2, ax, BUMP_NAMES[ax][kind > 0]))
    return bumps
