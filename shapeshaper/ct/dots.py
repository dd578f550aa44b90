"""Dots (D): a stroke whose extent is small next to the drawing (Sect. 3: a stroke of zero length)."""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.graph import CriticalPoint
from shapeshaper.ct.kernels import bbox_kernel
from shapeshaper.ct.params import CTParams

__all__ = ["is_dot", "dot_cp"]


def is_dot(raw: np.ndarray, size: float, p: CTParams, box: tuple[np.ndarray, np.ndarray] | None = None) -> bool:
    """Whether the stroke ``raw`` (``(N, 2)``) is a dot: its extent (the diagonal of its bounding
    box, ``box`` = (lower, upper corner) if known) is at most ``dot_frac`` of the shape size
    ``size`` (same units), it has a single point, or the whole drawing has no size."""
    lo, hi = box if box is not None else bbox_kernel(np.ascontiguousarray(raw, dtype=float))
    ext = float(np.hypot(hi[0] - lo[0], hi[1] - lo[1]))
    return size == 0 or ext <= p.dot_frac * size or len(raw) < 2


def dot_cp(k: int, raw: np.ndarray) -> CriticalPoint:
    """The D of stroke ``k``: at the mean of its points, visited at its middle sample."""
    return CriticalPoint._trusted("D", raw.mean(axis=0), k, (len(raw) - 1) // 2)
