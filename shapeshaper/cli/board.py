"""The scene-variant options shared by ``teach``, ``demo`` and ``calibrate``: where the board stands
and which body draws."""

from __future__ import annotations

__all__ = ["TILT_HELP", "OFFSET_HELP", "ARM_HELP", "BODY_HELP", "TIP_HELP", "board_pose", "body_choice"]

TILT_HELP = ("Tilt the board about the world x axis, deg (positive: its top edge away from the robot; "
             "at most 15 either way).")
OFFSET_HELP = "Move the board toward the robot (along world -y), mm (at most 50 either way)."
ARM_HELP = "The iCub arm that draws: left or right (one calibration of the eyes serves both)."
BODY_HELP = ("The body that draws: icub (its --arm), planar3 (a 3-DoF planar arm with a pen lift), or an MJCF "
             "file of an arm (with --tip).")
TIP_HELP = "With --body FILE.xml: the name of the file's site at the drawing tip."


def board_pose(tilt_deg: float, offset_mm: float):
    """The :class:`~shapeshaper.world.scene.BoardPose` of the options (UserError when out of bounds)."""
    from shapeshaper.world.scene import BoardPose

    return BoardPose(tilt_deg=tilt_deg, offset_mm=offset_mm)


def body_choice(arm: str, body: str, tip: str | None):
    """The :class:`~shapeshaper.world.bodies.BodyChoice` of the options (UserError when invalid)."""
    from shapeshaper.world.bodies import BodyChoice

    return BodyChoice(arm=arm, body=body, tip=tip)
