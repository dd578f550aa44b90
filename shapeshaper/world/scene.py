"""Scene variants of the drawing room: where the board stands.

The nominal room (``scenes/drawing_room.xml``) has the paper upright, its front surface at
``y = BOARD_Y_M``. A :class:`BoardPose` moves the board (with its sponge and paper, rigidly):
tilted about the world x axis through the centre of the paper's front surface (positive: the top
edge away from the robot), then moved along world -y (toward the robot). The paper's texture,
its ink and the sponge's spring ride with the board, being parts of its body.

This is the world's side: the simulator knows its own board. The robot does not read it; it
perceives the paper plane from the demonstration (:class:`shapeshaper.goal.PaperPlane`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import UserError

__all__ = ["BoardPose", "MAX_BOARD_TILT_DEG", "MAX_BOARD_OFFSET_MM", "PAPER_CENTRE_NOMINAL_WORLD",
           "board_rotation"]

MAX_BOARD_TILT_DEG = 15.0
"""The largest board tilt a scene may have, deg (either way)."""
MAX_BOARD_OFFSET_MM = 50.0
"""The largest board move along y a scene may have, mm (either way)."""
PAPER_CENTRE_NOMINAL_WORLD = np.array([-0.20, 0.32, -0.06])
"""Centre of the paper's front surface in the nominal scene, world m: the tilt's pivot."""


def _bounded(name: str, value, bound: float) -> float:
    if isinstance(value, bool):
        raise UserError(f"{name} must be a number from {-bound:g} to {bound:g}, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise UserError(f"{name} must be a number from {-bound:g} to {bound:g}, got {value!r}") from None
    if not (math.isfinite(v) and -bound <= v <= bound):
        raise UserError(f"{name} must be a number from {-bound:g} to {bound:g}, got {value!r}")
    return v


@dataclass(frozen=True)
class BoardPose:
    """Where the board stands relative to the nominal scene.

    Attributes:
        tilt_deg: rotation about the world x axis through the paper's centre, deg (positive: the
            top edge away from the robot), at most :data:`MAX_BOARD_TILT_DEG` either way.
        offset_mm: move along world -y (toward the robot), mm, at most :data:`MAX_BOARD_OFFSET_MM`
            either way.
    """

    tilt_deg: float = 0.0
    offset_mm: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "tilt_deg", _bounded("the board tilt (deg)", self.tilt_deg, MAX_BOARD_TILT_DEG))
        object.__setattr__(self, "offset_mm", _bounded("the board offset (mm)", self.offset_mm,
                                                       MAX_BOARD_OFFSET_MM))

    @property
    def nominal(self) -> bool:
        """The scene as its file describes it (no tilt, no offset)."""
        return self.tilt_deg == 0.0 and self.offset_mm == 0.0

    def label(self) -> str:
        """A short name of the variant, e.g. ``"tilt 5 deg, 10 mm nearer"`` (``"nominal"``)."""
        if self.nominal:
            return "nominal"
        return f"tilt {self.tilt_deg:g} deg, {self.offset_mm:g} mm nearer"

    def to_json(self) -> dict:
        return {"tilt_deg": self.tilt_deg, "offset_mm": self.offset_mm}

    def transform(self, p_world: np.ndarray) -> np.ndarray:
        """Where points of the nominal board (world m, (3,) or (N, 3)) are with this pose, m."""
        p = np.atleast_2d(np.asarray(p_world, float))
        out = PAPER_CENTRE_NOMINAL_WORLD + (p - PAPER_CENTRE_NOMINAL_WORLD) @ board_rotation(self.tilt_deg).T
        out[:, 1] -= self.offset_mm / 1000.0
        return out[0] if np.ndim(p_world) == 1 else out


def board_rotation(tilt_deg: float) -> np.ndarray:
    """(3, 3) rotation of the board: about world x, the top edge (+z) turning toward +y for a
    positive tilt."""
    a = -math.radians(float(tilt_deg))
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
