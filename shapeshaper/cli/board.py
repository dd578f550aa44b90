"""The scene-variant options shared by ``teach``, ``demo`` and ``calibrate``: where the board stands."""

from __future__ import annotations

__all__ = ["TILT_HELP", "OFFSET_HELP", "board_pose"]

TILT_HELP = ("Tilt the board about the world x axis, deg (positive: its top edge away from the robot; "
             "at most 15 either way).")
OFFSET_HELP = "Move the board toward the robot (along world -y), mm (at most 50 either way)."


def board_pose(tilt_deg: float, offset_mm: float):
    """The :class:`~shapeshaper.world.scene.BoardPose` of the options (UserError when out of bounds)."""
    from shapeshaper.world.scene import BoardPose

    return BoardPose(tilt_deg=tilt_deg, offset_mm=offset_mm)
