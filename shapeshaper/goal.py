"""The types every stage shares: the perceived paper plane, the Concrete Motor Goal and its
points, and the dot rule.

Perception (:func:`shapeshaper.lesson.observe.observe`) makes a :class:`MotorGoal` (the paper's
CMG, Sect. 4.1) on a :class:`PaperPlane`; learning, drawing, the environments and inspection read
it. This module sits on the ground floor: it imports only :mod:`shapeshaper.config`, numpy and
the critical-point types of :mod:`shapeshaper.ct.graph`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from shapeshaper import config
from shapeshaper.ct.graph import CriticalPoint, ShapeGraph

__all__ = ["DOT_MM", "PaperPlane", "MotorGoalPoint", "MotorGoal", "dot_if_tiny"]

DOT_MM = 3.0
"""A pen-down stroke shorter than this on the paper is a dot (D), mm."""


@dataclass(frozen=True)
class PaperPlane:
    """The paper's front surface as the robot estimated it: a point and a unit normal (toward
    the board, away from the robot), world m."""

    point: np.ndarray
    normal: np.ndarray

    def distance(self, p: np.ndarray) -> np.ndarray:
        """Signed distance of points from the plane, m (negative: in front, toward the robot)."""
        return (np.atleast_2d(p) - self.point) @ self.normal

    @cached_property
    def _basis(self) -> np.ndarray:
        e1 = np.array([1.0, 0.0, 0.0]) - self.normal[0] * self.normal
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(self.normal, e1)
        if e2[2] < 0:
            e2 = -e2
        return np.vstack([e1, e2])

    def basis(self) -> np.ndarray:
        """(2, 3) in-plane axes: e1 along the world x made perpendicular to the normal, e2 up."""
        return self._basis.copy()

    def to_mm(self, p_world: np.ndarray) -> np.ndarray:
        """In-plane coordinates (N, 2), mm (x right, y up), of world points."""
        return 1000.0 * (np.atleast_2d(p_world) - self.point) @ self._basis.T

    def to_json(self) -> dict:
        return {"point": [float(v) for v in self.point], "normal": [float(v) for v in self.normal]}


@dataclass(frozen=True)
class MotorGoalPoint:
    """One critical point of the CMG: type (unchanged from the AVP), world position (m) on the
    paper, stroke and frame index, and bump orientation if any."""

    type: str
    pos: np.ndarray
    stroke: int
    frame: int
    orientation: str | None = None

    def to_json(self) -> dict:
        out = {"type": self.type, "pos": [float(v) for v in self.pos], "stroke": int(self.stroke),
               "frame": int(self.frame)}
        if self.orientation:
            out["orientation"] = self.orientation
        return out


@dataclass(frozen=True)
class MotorGoal:
    """The Concrete Motor Goal (Sect. 4.1): the AVP's critical points in the robot's frame, plus
    the task's details.

    Attributes:
        critical_points: in temporal order, positions in world m on the paper plane.
        strokes_world: the demonstrated pen-down paths, reconstructed on the paper plane, m.
        plane: the paper plane as estimated from the demonstration.
        chain: the body chain to use (trunk + left arm joint names, J0-J9).
        tool: the tool's geometry (the brush).
        scale: size factor to draw at (1 = as demonstrated).
        joint_limits: (10, 2) rad, from the robot's own model; mid-range is preferred.
    """

    critical_points: tuple[MotorGoalPoint, ...]
    strokes_world: tuple[np.ndarray, ...]
    plane: PaperPlane
    chain: tuple[str, ...] = config.DRIVEN_JOINTS
    tool: dict = field(default_factory=lambda: {"name": "brush", "length_m": config.BRUSH_LENGTH_M,
                                                "tip_site": "brush_tip"})
    scale: float = 1.0
    joint_limits: np.ndarray | None = None

    @property
    def types(self) -> tuple[str, ...]:
        return tuple(cp.type for cp in self.critical_points)

    @property
    def positions_world(self) -> np.ndarray:
        return np.array([cp.pos for cp in self.critical_points]).reshape(-1, 3)

    def graph_mm(self) -> ShapeGraph:
        """The CMG as a ShapeGraph in paper-plane mm (for the score, Eq. 7)."""
        mm = self.plane.to_mm(self.positions_world)
        cps = tuple(CriticalPoint(cp.type, mm[i], cp.stroke, cp.frame, cp.orientation)
                    for i, cp in enumerate(self.critical_points))
        size = float(np.hypot(*np.ptp(self.plane.to_mm(np.concatenate(self.strokes_world)), axis=0))) \
            if self.strokes_world else 0.0
        return ShapeGraph(cps, units="mm", y_up=True, size=size, n_strokes=len(self.strokes_world))

    def to_json(self) -> dict:
        out = {
            "critical_points": [cp.to_json() for cp in self.critical_points],
            "plane": self.plane.to_json(),
            "chain": list(self.chain),
            "tool": self.tool,
            "scale": float(self.scale),
        }
        if self.joint_limits is not None:
            out["joint_limits"] = [[float(a), float(b)] for a, b in self.joint_limits]
        return out


def dot_if_tiny(stroke_mm: np.ndarray, dot_mm: float = DOT_MM) -> np.ndarray:
    """A stroke whose extent on the paper is below ``dot_mm`` is a dot: its points collapse to their
    mean (the stereo reconstruction knows the metric size; shape analysis alone is scale-free and
    cannot tell a dot drawn alone from a tiny shape)."""
    # the extent per axis from the contiguous columns (numpy reduces a (N, 2) array along its
    # first axis ~10 times slower than a row; the same maxima and minima)
    cols = np.ascontiguousarray(np.asarray(stroke_mm).T)
    if np.hypot(*(cols.max(axis=1) - cols.min(axis=1))) < dot_mm:
        return np.repeat(stroke_mm.mean(axis=0, keepdims=True), len(stroke_mm), axis=0)
    return stroke_mm
