"""The drawing room in MuJoCo: model loading, physics, the eyes, the teacher's pen.

Knows neither learning nor scoring.
"""

from shapeshaper.world.execute import (
    Execution,
    ServoCompensation,
    execute,
    lifted_pose,
    sample_period,
    sample_times,
)
from shapeshaper.world.ink import Ink, InkConfig
from shapeshaper.world.layout import (
    DRAWING_AREA_CENTER_WORLD,
    DRAWING_AREA_HALF_M,
    GAZE_TARGET_WORLD,
    GRASP_AXIS_HAND,
    GRASP_POS_HAND,
    HOME_STANDOFF_M,
)
from shapeshaper.world.model import data_root, load_model, load_spec, robot_path, scene_fingerprint, scene_path
from shapeshaper.world.poses import LOOK_TIP_WORLD, lift_pose, look_pose
from shapeshaper.world.reach import ReachResult, brush_axis_world, solve_tip_ik
from shapeshaper.world.render import EYES, EyeCamera, StereoRenderer, project, true_camera
from shapeshaper.world.room import DrawingRoom, check_warnings

__all__ = [
    "execute",
    "Execution",
    "ServoCompensation",
    "sample_period",
    "sample_times",
    "lifted_pose",
    "Ink",
    "InkConfig",
    "DRAWING_AREA_CENTER_WORLD",
    "DRAWING_AREA_HALF_M",
    "GAZE_TARGET_WORLD",
    "GRASP_AXIS_HAND",
    "GRASP_POS_HAND",
    "HOME_STANDOFF_M",
    "data_root",
    "load_model",
    "load_spec",
    "robot_path",
    "scene_fingerprint",
    "scene_path",
    "LOOK_TIP_WORLD",
    "look_pose",
    "lift_pose",
    "ReachResult",
    "brush_axis_world",
    "solve_tip_ik",
    "EYES",
    "EyeCamera",
    "StereoRenderer",
    "project",
    "true_camera",
    "DrawingRoom",
    "check_warnings",
]
