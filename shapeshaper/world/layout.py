"""Geometry of the drawing room: where the drawing area is and how the brush is held.

World frame = the paper's egocentric frame: origin at the waist, x medio-lateral (to the robot's
right), y antero-posterior (forward), z up; metres and radians. The scene file
(``scenes/drawing_room.xml``) holds the same numbers; tests check they agree.
"""

from __future__ import annotations

import numpy as np

from shapeshaper import config

__all__ = [
    "DRAWING_AREA_CENTER_WORLD",
    "DRAWING_AREA_HALF_M",
    "GRASP_POS_HAND",
    "GRASP_AXIS_HAND",
    "HOME_STANDOFF_M",
    "GAZE_TARGET_WORLD",
]

DRAWING_AREA_CENTER_WORLD = np.array([-0.20, config.BOARD_Y_M, -0.06])
"""Centre of the drawing area on the paper of the nominal scene, m: in front of the left hip: the
upper arm hanging, the forearm forward, as a child draws on an easel at its waist. The robot's
set-up was made for it (home pose, gaze); in its own path the robot uses it only as the origin of
its mm frame, moved onto the paper plane it perceives. Where the board of a scene variant truly
is, the world's side reads from the model (site ``drawing_area``,
:func:`shapeshaper.lesson.demonstration.drawing_area`)."""
DRAWING_AREA_HALF_M = np.array([0.10, 0.075])
"""Half width (along x) and half height (along z) of the drawing area, m (200 x 150 mm)."""
GRASP_POS_HAND = np.array([0.06, 0.0, 0.03])
"""Where the brush handle passes through the closed hand, in the ``l_hand`` frame, m."""
GRASP_AXIS_HAND = np.array([1.0, 0.0, 1.0]) / np.sqrt(2.0)
"""Brush axis (handle to bristles) in the ``l_hand`` frame: a pen grip, leaving the fist between
the fingers' direction (+x) and the thumb side (+z)."""
HOME_STANDOFF_M = 0.03
"""At the home pose the brush tip is this far in front of the drawing-area centre, m."""
GAZE_TARGET_WORLD = DRAWING_AREA_CENTER_WORLD.copy()
"""Both eyes verge on the drawing-area centre."""
