"""Reaching with the simulator's own kinematics: damped least-squares IK on the brush tip.

Used to build and check the drawing room (the home pose, the reachability of the drawing area)
and for the execution's pen-down pose (:func:`lifted_pose`); the learner itself reaches through
the PMP internal body model (``shapeshaper.motor``).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from shapeshaper.linalg import damped_least_squares
from shapeshaper.world.body_info import body_info
from shapeshaper.world.model import joint_addresses

__all__ = ["ReachResult", "solve_tip_ik", "brush_axis_world", "tip_position", "lifted_pose", "FORWARD_WORLD"]

FORWARD_WORLD = np.array([0.0, 1.0, 0.0])
"""The robot's forward axis (world +y): its prior of where a board faces it from, before it has
perceived one (as the plane estimate's prior, :mod:`shapeshaper.lesson.observe`)."""


@dataclass(frozen=True)
class ReachResult:
    """Outcome of :func:`solve_tip_ik`.

    Attributes:
        q: driven joint angles (n,), rad, within the joint limits.
        p_tip_world: brush-tip position reached, m.
        position_error_m: distance from the target, m.
        axis_angle_rad: angle between the brush axis and the wanted direction, rad.
        iterations: iterations used.
    """

    q: np.ndarray
    p_tip_world: np.ndarray
    position_error_m: float
    axis_angle_rad: float
    iterations: int


def _ids(model: mujoco.MjModel, joints: tuple[str, ...] | None = None):
    info = body_info(model)
    joints = info.joints if joints is None else tuple(joints)
    adr = joint_addresses(model, joints)
    lo = model.jnt_range[adr.ids, 0].copy()
    hi = model.jnt_range[adr.ids, 1].copy()
    trunk = np.array([n in info.trunk_joints for n in joints], dtype=bool)
    return adr.qpos_adr, adr.dof_adr, lo, hi, trunk, info.brush_axis


def brush_axis_world(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Unit vector of the brush axis (handle toward bristles) in the world, from ``data.xmat``."""
    return data.body("brush").xmat.reshape(3, 3)[:, 2].copy()


def solve_tip_ik(
    model: mujoco.MjModel,
    target_world: np.ndarray,
    *,
    axis_world: ArrayLike | None = (0.0, 1.0, 0.0),
    q_init: np.ndarray | None = None,
    axis_weight: float = 0.05,
    trunk_weight: float = 0.3,
    iterations: int = 300,
    tol_m: float = 1e-4,
    damping: float = 1e-3,
    axis_tolerance_rad: float = 0.0,
    posture_gain: float = 0.1,
    q_posture: np.ndarray | None = None,
    site: str = "brush_tip",
    joints: tuple[str, ...] | None = None,
) -> ReachResult:
    """Damped least-squares IK of the ``brush_tip`` site over the drawing body's driven joints.

    Args:
        model: the drawing-room model.
        target_world: wanted tip position (3,), m.
        axis_world: wanted brush direction (handle to tip), or None to ignore orientation (a body
            whose tip has no approach axis, ``BodyInfo.brush_axis`` False, ignores it too).
        q_init: starting driven joint angles (n,), default the ``home`` keyframe.
        axis_weight: metres of tip error worth one radian of brush-axis error.
        trunk_weight: relative step size of the trunk joints (the trunk moves less).
        iterations, tol_m, damping: solver settings.
        axis_tolerance_rad: the brush axis may lie anywhere in a cone of this half angle around
            ``axis_world`` at no cost (the brush "roughly normal" to the paper).
        posture_gain: pull toward ``q_posture`` in the task's null space (per iteration).
        q_posture: preferred posture, default trunk upright and arm joints mid-range.
        site, joints: the tip site and the joints moved (default: the drawing body's tip and
            driven joints); with other joints, ``q_init`` and the result are theirs.
    """
    data = mujoco.MjData(model)
    qadr, dadr, lo, hi, trunk, has_axis = _ids(model, joints)
    key = model.key("home").id
    data.qpos[:] = model.key_qpos[key]
    if q_init is not None:
        data.qpos[qadr] = q_init
    site = model.site(site).id
    target = np.asarray(target_world, float)
    want = None if axis_world is None or not has_axis else np.asarray(axis_world, float) / np.linalg.norm(axis_world)
    brush = model.body("brush").id if want is not None else -1
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    scale = np.ones(len(qadr))
    scale[trunk] = trunk_weight
    if q_posture is None:
        q_posture = (lo + hi) / 2.0
        q_posture[trunk] = 0.0
    it = 0
    for it in range(1, iterations + 1):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        err_p = target - data.site_xpos[site]
        mujoco.mj_jacSite(model, data, jacp, None, site)
        rows = [jacp[:, dadr]]
        errs = [err_p]
        if want is not None:
            axis = data.xmat[brush].reshape(3, 3)[:, 2]
            err_r = np.cross(axis, want)  # rotation that turns the axis toward `want`
            ang = np.arccos(np.clip(axis @ want, -1.0, 1.0))
            if axis_tolerance_rad > 0.0:
                err_r *= max(0.0, ang - axis_tolerance_rad) / max(ang, 1e-9)
            mujoco.mj_jacBody(model, data, None, jacr, brush)
            rows.append(axis_weight * jacr[:, dadr])
            errs.append(axis_weight * err_r)
        J = np.vstack(rows) * scale
        e = np.concatenate(errs)
        if np.linalg.norm(err_p) < tol_m and (want is None or np.linalg.norm(errs[-1]) < tol_m):
            break
        dq_task = damped_least_squares(J, e, damping)
        null = np.eye(len(qadr)) - damped_least_squares(J, J, damping)
        # the posture pull fades out over the first 70 % of the iterations, then the task converges
        gain = posture_gain * max(0.0, 1.0 - it / (0.7 * iterations))
        dq = scale * (dq_task + gain * null @ (q_posture - data.qpos[qadr]))
        step = np.max(np.abs(dq))
        if step > 0.2:
            dq *= 0.2 / step
        data.qpos[qadr] = np.clip(data.qpos[qadr] + dq, lo, hi)
    mujoco.mj_kinematics(model, data)
    ang = 0.0 if want is None else float(np.arccos(np.clip(data.xmat[brush].reshape(3, 3)[:, 2] @ want, -1.0, 1.0)))
    p = data.site_xpos[site].copy()
    return ReachResult(data.qpos[qadr].copy(), p, float(np.linalg.norm(p - target)), ang, it)


def _home_data(model: mujoco.MjModel, q: np.ndarray) -> mujoco.MjData:
    """Kinematics of the ``home`` keyframe with the driven joints at ``q`` (n,), rad."""
    data = mujoco.MjData(model)
    data.qpos[:] = model.key_qpos[model.key("home").id]
    data.qpos[joint_addresses(model).qpos_adr] = q
    mujoco.mj_kinematics(model, data)
    return data


def tip_position(model: mujoco.MjModel, q: np.ndarray) -> np.ndarray:
    """The ``brush_tip`` site (3,) in the world with the driven joints at ``q`` (n,), m (the
    robot's own kinematics, the rest of the body at the ``home`` keyframe)."""
    return _home_data(model, q).site("brush_tip").xpos.copy()


def lifted_pose(model: mujoco.MjModel, q: np.ndarray, lift_m: float = 0.01,
                normal_world: ArrayLike | None = None) -> np.ndarray:
    """Driven joint angles (n,) with the brush tip ``lift_m`` off the paper from where it is at
    ``q``, trunk unchanged (damped least squares on the robot's own kinematics), rad.

    The tip moves against ``normal_world`` (the perceived paper normal, pointing into the board:
    a :class:`~shapeshaper.goal.PaperPlane`'s ``normal``); without one, against the robot's prior
    of a board in front of it, :data:`FORWARD_WORLD` (toward the robot).
    """
    qadr, _, _, _, trunk, _ = _ids(model)
    q = np.asarray(q, float).reshape(len(qadr))
    data = _home_data(model, q)
    away = FORWARD_WORLD if normal_world is None else np.asarray(normal_world, float).reshape(3)
    away = away / np.linalg.norm(away)
    target = data.site("brush_tip").xpos - float(lift_m) * away
    sol = solve_tip_ik(model, target, axis_world=None, q_init=q, trunk_weight=0.0, posture_gain=0.0)
    out = sol.q.copy()
    out[trunk] = q[trunk]
    return out
