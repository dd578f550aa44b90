"""The trace: strokes of 2-D points sampled uniformly in time.

A trace is what flows from the teacher's repertoire (and from the eyes) into shape analysis.
Units are ``"mm"`` (x right, y up: as written on the paper) or ``"px"`` (image coordinates,
u right, v down: pixel (column i, row j) has its centre at (u, v) = (i, j)).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Trace", "UNITS"]

UNITS = ("mm", "px")


@dataclass(frozen=True)
class Trace:
    """Strokes of 2-D points, each an ``(N_i, 2)`` float array, sampled at ``rate_hz``.

    Attributes:
        strokes: the strokes in drawing order.
        units: ``"mm"`` (y up) or ``"px"`` (v down).
        rate_hz: sampling rate of the points, Hz; ``None`` when unknown (uniform in time assumed).
    """

    strokes: tuple[np.ndarray, ...]
    units: str = "mm"
    rate_hz: float | None = None
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        strokes = tuple(np.ascontiguousarray(np.asarray(s, dtype=float).reshape(-1, 2)) for s in self.strokes)
        object.__setattr__(self, "strokes", strokes)

    @property
    def points(self) -> np.ndarray:
        """All points of all strokes, ``(N, 2)``."""
        return np.concatenate(self.strokes) if self.strokes else np.zeros((0, 2))

    def bbox(self) -> tuple[np.ndarray, np.ndarray]:
        """(min corner, max corner) of all points."""
        pts = self.points
        return pts.min(axis=0), pts.max(axis=0)
