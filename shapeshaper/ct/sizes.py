"""The sizes every tolerance of the analysis is a fraction of (see :class:`~shapeshaper.ct.params.CTParams`).

Nothing in the analysis is in pixels or mm: a tolerance is a fraction of the *shape size* (the
diagonal of the bounding box of all strokes), or, where two parts of the drawing meet, of the size
of the two strokes that meet.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from shapeshaper.ct.kernels import bbox_kernel, pair_sizes_kernel
from shapeshaper.ct.stroke import ResampledStroke

__all__ = ["shape_size", "pair_sizes"]


def shape_size(strokes: Sequence[np.ndarray], boxes: Sequence[tuple[np.ndarray, np.ndarray]] | None = None) -> float:
    """Size of a drawing: the diagonal of the bounding box of all its points (its units);
    ``boxes``: each stroke's bounding box (lower, upper corner) if known."""
    if boxes is None:
        boxes = [bbox_kernel(np.ascontiguousarray(s, dtype=float).reshape(-1, 2)) for s in strokes]
    x0 = min(float(lo[0]) for lo, _ in boxes)
    x1 = max(float(hi[0]) for _, hi in boxes)
    y0 = min(float(lo[1]) for lo, _ in boxes)
    y1 = max(float(hi[1]) for _, hi in boxes)
    return float(math.hypot(x1 - x0, y1 - y0))


def pair_sizes(live: list[ResampledStroke]) -> dict[int, np.ndarray]:
    """``size[k][j]``: the size of strokes ``k`` and ``j`` together (the diagonal of the bounding
    box of both; of stroke ``k`` alone when ``j == k``), input units, indexed by stroke number
    (0 for dots, which have no parts to meet).

    The scale of an end meeting another part (T, A). Whether an end point and an interior point
    are unified (Sect. 3: a T, valence counted on an infinitesimal circle round the point) is a
    property of the two parts that meet, so its margins scale with them, not with the whole
    drawing: drawing a letter elsewhere on the page must not turn a stroke end from E into T or A.
    """
    boxes = [st.box if st.box is not None else bbox_kernel(np.ascontiguousarray(st.raw)) for st in live]
    ks = [st.k for st in live]
    rows = pair_sizes_kernel(np.array([b[0] for b in boxes]), np.array([b[1] for b in boxes]),
                             np.array(ks, dtype=np.int64), max(ks) + 1)
    return {k: rows[a] for a, k in enumerate(ks)}
