"""Arm poses for looking at the paper and for lifting the brush off it.

At the home pose the hand and brush hide part of the lower-left drawing area from the eyes (and
the dark bristles would read as ink). :func:`look_pose` gives an arm posture (trunk at home, so
the eyes are where they were calibrated) with the brush 0.25 m to the left of the sheet's centre
and 0.2 m in front of the paper, out of both eyes' view of the drawing area. From a pose with the
brush on the paper, go through :func:`lift_pose` first (a pen-up), or the move drags the brush
across the sheet.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.world import reach
from shapeshaper.world.body_info import body_info
from shapeshaper.world.model import joint_addresses
from shapeshaper.world.reach import lifted_pose

__all__ = ["LOOK_TIP_WORLD", "look_pose", "lift_pose"]

LOOK_TIP_WORLD = np.array([-0.45, 0.10, -0.10])
"""Where :func:`look_pose` puts the brush tip: out of the eyes' view of the drawing area, world m."""


def look_pose(model) -> np.ndarray:
    """Driven joint angles (n,) with the brush out of the eyes' view of the drawing area and the
    trunk at the home posture - where the eyes were calibrated (the trunk carries the head: a
    drawing that moved the trunk would otherwise leave the eyes where their DLT does not hold), rad.

    Uses the robot's own kinematic model (damped least squares on the brush tip from the home
    pose, trunk frozen) to put the tip at :data:`LOOK_TIP_WORLD` (the right arm: its mirror about
    the robot's mid-plane); a body that is not an iCub arm looks from its ``home`` posture, which is
    out of the eyes' view.
    """
    info = body_info(model)
    home = model.key_qpos[model.key("home").id]
    q_home = home[joint_addresses(model, info.joints).qpos_adr]
    if info.name == "both":  # each arm to its own side
        return _look_both(model, info, q_home)
    if not info.is_icub_arm:  # another body's home is out of the eyes' view (world.foreign)
        return q_home.copy()
    target = LOOK_TIP_WORLD if info.name == "left" else LOOK_TIP_WORLD * np.array([-1.0, 1.0, 1.0])
    sol = reach.solve_tip_ik(model, target, axis_world=None, q_init=q_home, iterations=500, trunk_weight=0.0)
    q = sol.q.copy()
    trunk = np.array([n in info.trunk_joints for n in info.joints], dtype=bool)
    q[trunk] = q_home[trunk]
    return q


def _look_both(model, info, q_home: np.ndarray) -> np.ndarray:
    """Both arms out of the eyes' view: the left brush at :data:`LOOK_TIP_WORLD`, the right one at
    its mirror image, the trunk at home."""
    from shapeshaper import config

    q = q_home.copy()
    for arm, site, sign in ((config.ARM_JOINTS, "brush_tip", 1.0), (config.RIGHT_ARM_JOINTS, "r_brush_tip", -1.0)):
        idx = np.array([info.joints.index(n) for n in arm])
        sol = reach.solve_tip_ik(model, LOOK_TIP_WORLD * np.array([sign, 1.0, 1.0]), axis_world=None,
                                 q_init=q_home[idx], iterations=500, site=site, joints=arm)
        q[idx] = sol.q
    return q


def lift_pose(model, q_from: np.ndarray, lift_m: float = 0.03, normal_world=None) -> np.ndarray:
    """Driven joint angles (n,) with the brush tip ``lift_m`` off the paper from where it is at
    ``q_from`` (against the perceived paper normal ``normal_world``; without one, toward the robot
    along its forward axis), trunk unchanged: the pen-up before moving away, rad."""
    return lifted_pose(model, q_from, lift_m, normal_world)
