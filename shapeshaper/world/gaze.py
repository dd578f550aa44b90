"""The head chain of the robot's own body model: where its eyes are when the trunk moves.

The iCub's neck is fixed in the default model; the eyes ride on the chest, which the three trunk
joints (``torso_pitch``, ``torso_roll``, ``torso_yaw``) turn and lean; in the scene variant of
:mod:`shapeshaper.world.neck` the neck's three joints turn the head on the chest too. Everything here is forward
kinematics of the robot's own MJCF (``mujoco.mj_kinematics`` on a fresh ``MjData`` of the model,
the rest of the body at the ``home`` keyframe), what the robot knows of its body, never the
simulator's state: :func:`head_pose_world` gives the head's frame, which carries both eyes
rigidly (:mod:`shapeshaper.vision.gaze` turns it into the eyes' DLT at that posture), and
:func:`head_clearance` how far the head's collision capsule is from a plane (the paper: the head
must not touch the board when it leans in).
"""

from __future__ import annotations

import mujoco
import numpy as np

from shapeshaper.errors import ModelError
from shapeshaper.world.bodies import body_info
from shapeshaper.world.model import joint_addresses
from shapeshaper.world.neck import NECK_JOINTS, has_neck

__all__ = ["HEAD_BODY", "head_pose_world", "head_clearance", "trunk_index", "with_trunk"]

HEAD_BODY = "head"
"""The body that carries both eye cameras."""


class _Kinematics:
    """Forward kinematics of the driven joints on the model's ``home`` keyframe (one MjData)."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = mujoco.MjData(model)
        self.home = model.key_qpos[model.key("home").id].copy()
        self.qadr = joint_addresses(model, body_info(model).joints).qpos_adr
        self.head = model.body(HEAD_BODY).id
        self.neck_adr = None
        if has_neck(model):
            self.neck_adr = np.array([model.jnt_qposadr[model.joint(n).id] for n in NECK_JOINTS])
        self._qpos: np.ndarray | None = None
        # the head's collision geoms (not the visual ones): (geom id, radius, half-length of a
        # capsule's segment, 0 for a sphere), m
        self.head_geoms = [
            (int(g), float(model.geom_size[g, 0]),
             float(model.geom_size[g, 1]) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE else 0.0)
            for g in np.nonzero(model.geom_bodyid == self.head)[0]
            if not (model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0)
        ]
        self.trunk = trunk_index(model)

    def at(self, q: np.ndarray, neck=None) -> mujoco.MjData:
        """The kinematics at ``q`` (and ``neck``); the same posture twice in a row is computed once."""
        qpos = self.home.copy()
        qpos[self.qadr] = np.asarray(q, float).reshape(len(self.qadr))
        if neck is not None:
            if self.neck_adr is None:
                raise ModelError("this model's neck does not move (world.neck.neck_model has one that does)")
            qpos[self.neck_adr] = np.asarray(neck, float).reshape(3)
        if self._qpos is None or not np.array_equal(qpos, self._qpos):
            self.data.qpos[:] = qpos
            mujoco.mj_kinematics(self.model, self.data)
            self._qpos = qpos
        return self.data


_CACHE: dict[int, _Kinematics] = {}


def _kin(model: mujoco.MjModel) -> _Kinematics:
    k = _CACHE.get(id(model))
    if k is None or k.model is not model:
        k = _CACHE[id(model)] = _Kinematics(model)
    return k


def head_pose_world(model: mujoco.MjModel, q: np.ndarray, neck=None) -> np.ndarray:
    """T_world_head (4x4, m) with the driven joints at ``q`` (n,) and, in a model whose neck moves,
    the neck at ``neck`` (3,; None: its home bend), rad: the robot's own model."""
    k = _kin(model)
    d = k.at(q, neck)
    T = np.eye(4)
    T[:3, :3] = d.xmat[k.head].reshape(3, 3)
    T[:3, 3] = d.xpos[k.head]
    return T


def head_clearance(model: mujoco.MjModel, q: np.ndarray, point_world, normal_world, neck=None) -> float:
    """Distance (m) from the plane (``point_world``, ``normal_world`` pointing away from the robot)
    to the nearest point of the head's collision geoms at ``q`` (and ``neck``), toward the robot
    (negative: the head would pass the plane)."""
    k = _kin(model)
    d = k.at(q, neck)
    n = np.asarray(normal_world, float) / np.linalg.norm(normal_world)
    p0 = np.asarray(point_world, float)
    best = np.inf
    for g, r, half in k.head_geoms:
        c = d.geom_xpos[g]
        axis = d.geom_xmat[g, 2::3]  # the geom's z axis: the third column of its rotation
        for end in (c - half * axis, c + half * axis):
            best = min(best, float((p0 - end) @ n) - r)
    return best


def trunk_index(model: mujoco.MjModel) -> np.ndarray:
    """Indices of the trunk joints in the driven joints' ``q`` order."""
    info = body_info(model)
    return np.array([info.joints.index(n) for n in info.trunk_joints], dtype=int)


def with_trunk(model: mujoco.MjModel, q: np.ndarray, trunk: np.ndarray) -> np.ndarray:
    """``q`` (n,) with its trunk joints set to ``trunk``, rad."""
    out = np.array(q, float)
    out[_kin(model).trunk] = trunk
    return out
