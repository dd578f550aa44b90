"""The drawing room in MuJoCo: model loading, physics, the eyes, the teacher's pen.

Knows neither learning nor scoring.
"""

from shapeshaper.world.execute import Execution, execute
from shapeshaper.world.gaze import head_clearance, head_pose_world
from shapeshaper.world.ink import Ink, InkConfig
from shapeshaper.world.layout import (
    DRAWING_AREA_CENTER_WORLD,
    DRAWING_AREA_HALF_M,
    GAZE_TARGET_WORLD,
    GRASP_AXIS_HAND,
    GRASP_POS_HAND,
    HOME_STANDOFF_M,
)
from shapeshaper.world.model import (
    JointAddresses,
    data_root,
    joint_addresses,
    load_model,
    load_spec,
    model_files_fingerprint,
    robot_path,
    scene_path,
)
from shapeshaper.world.neck import NECK_JOINTS, NeckMove, has_neck, neck_model, neck_readings
from shapeshaper.world.poses import LOOK_TIP_WORLD, lift_pose, look_pose
from shapeshaper.world.reach import ReachResult, brush_axis_world, lifted_pose, solve_tip_ik, tip_position
from shapeshaper.world.render import EYES, EyeCamera, StereoRenderer, true_camera, world_to_pixel
from shapeshaper.world.room import DrawingRoom, check_warnings
from shapeshaper.world.scene import BoardPose
from shapeshaper.world.servo import ServoCompensation
from shapeshaper.world.tip_timing import sample_period, sample_times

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
    "model_files_fingerprint",
    "scene_path",
    "LOOK_TIP_WORLD",
    "look_pose",
    "lift_pose",
    "JointAddresses",
    "joint_addresses",
    "ReachResult",
    "brush_axis_world",
    "solve_tip_ik",
    "tip_position",
    "EYES",
    "EyeCamera",
    "StereoRenderer",
    "world_to_pixel",
    "true_camera",
    "DrawingRoom",
    "check_warnings",
    "BoardPose",
    "head_pose_world",
    "head_clearance",
    "NECK_JOINTS",
    "NeckMove",
    "has_neck",
    "neck_model",
    "neck_readings",
]
