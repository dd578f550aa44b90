"""A scene variant whose neck moves: the iCub's three neck joints with position actuators.

The default robot (``assets/icub_mjcf/icub_upper_body.xml``) has its neck folded at a fixed bend
(``neck_pitch`` -0.52 rad, ``neck_yaw`` 0.10 rad, by ``scripts/import_icub.py``), looking down at
the drawing area; leaning the trunk in then makes the eyes look down ever more steeply, so the
closest view of the drawing it allows is still foreshortened (see docs/vision.md, looking
closer). This variant gives the neck back its joints, with the official URDF's names, axes and
limits, as hinges at the folded bend's frames: joint angle 0 is the folded posture, so at home
(neck at 0) the eyes are exactly where the default robot's are, and the eyes' calibration holds
for both. Each joint gets a position actuator (ctrl 0 at home). The lesson's driven joints (the
trunk and the left arm) are unchanged; the neck is commanded apart (:class:`NeckMove`) and only
when the robot looks at its drawing.

Build it with :func:`neck_model`; a model has a neck when :func:`has_neck` says so.
"""

from __future__ import annotations

import functools

import mujoco
import numpy as np

from shapeshaper.profiles import minimum_jerk
from shapeshaper.world.scene import BoardPose

__all__ = ["NECK_JOINTS", "NECK_FOLD_RAD", "NECK_URDF_RANGE_RAD", "neck_model", "has_neck", "neck_readings",
           "NeckMove"]

NECK_JOINTS = ("neck_pitch", "neck_roll", "neck_yaw")
"""The neck's joints (URDF names), base to head."""
NECK_FOLD_RAD = {"neck_pitch": -0.52, "neck_roll": 0.0, "neck_yaw": 0.10}
"""The bend the default robot's neck is folded at (``scripts/import_icub.py``), rad: URDF angles."""
NECK_URDF_RANGE_RAD = {"neck_pitch": (-0.6981317007977318, 0.3839724354387525),
                       "neck_roll": (-0.3490658503988659, 0.3490658503988659),
                       "neck_yaw": (-0.8726646259971648, 0.8726646259971648)}
"""The joints' limits in the official iCubGazeboV2_5 URDF, rad."""
_BODY_AXIS = {"neck_pitch": ("neck_1", (-1.0, 0.0, 0.0)), "neck_roll": ("neck_2", (0.0, 0.0, 1.0)),
              "neck_yaw": ("head", (0.0, 1.0, 0.0))}
"""Each joint's child body and its axis in that body's frame (the URDF's; a rotation about its own
axis leaves it unchanged, so the folded frames keep it)."""


@functools.lru_cache(maxsize=4)
def _compiled(board: BoardPose) -> mujoco.MjModel:
    from shapeshaper.world.model import load_model, load_spec

    base = load_model(board=board)
    spec = load_spec(board=board)
    for name in NECK_JOINTS:
        body_name, axis = _BODY_AXIS[name]
        body = spec.body(body_name)
        j = body.add_joint()
        j.name = name
        j.type = mujoco.mjtJoint.mjJNT_HINGE
        j.axis = axis
        lo, hi = NECK_URDF_RANGE_RAD[name]
        j.range = [lo - NECK_FOLD_RAD[name], hi - NECK_FOLD_RAD[name]]  # about the folded bend
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.damping = [1.0, 0.0, 0.0]
        j.armature = 0.05
        a = spec.add_actuator()
        a.name = name
        a.target = name
        a.trntype = mujoco.mjtTrn.mjTRN_JOINT
        a.set_to_position(kp=60.0, kv=4.0)
        a.ctrlrange = j.range
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.forcerange = [-20.0, 20.0]
        a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    # the home keyframe: every old joint and actuator as before, the neck at its folded bend (0)
    names_q = [base.joint(i).name for i in range(base.njnt)]
    names_u = [base.actuator(i).name for i in range(base.nu)]
    key = base.key("home").id
    qpos = {n: base.key_qpos[key][base.jnt_qposadr[base.joint(n).id]: base.jnt_qposadr[base.joint(n).id]
                                   + _qsize(base, n)] for n in names_q}
    ctrl = {n: base.key_ctrl[key][base.actuator(n).id] for n in names_u}
    for k in spec.keys:
        if k.name == "home":
            spec.delete(k)
    m0 = spec.compile()
    new_q = np.zeros(m0.nq)
    new_u = np.zeros(m0.nu)
    for n, v in qpos.items():
        a = m0.jnt_qposadr[m0.joint(n).id]
        new_q[a: a + len(v)] = v
    for n, v in ctrl.items():
        new_u[m0.actuator(n).id] = v
    k = spec.add_key()
    k.name = "home"
    k.qpos = new_q
    k.ctrl = new_u
    return spec.compile()


def _qsize(model: mujoco.MjModel, joint: str) -> int:
    t = model.jnt_type[model.joint(joint).id]
    return {mujoco.mjtJoint.mjJNT_FREE: 7, mujoco.mjtJoint.mjJNT_BALL: 4}.get(t, 1)


def neck_model(board: BoardPose = BoardPose()) -> mujoco.MjModel:
    """The drawing room (left arm drawing) with a moving neck (a fresh copy on every call)."""
    import copy

    return copy.copy(_compiled(board))


def has_neck(model: mujoco.MjModel) -> bool:
    """Whether the model's neck joints move (actuated)."""
    try:
        return all(model.actuator(n).id >= 0 for n in NECK_JOINTS)
    except KeyError:
        return False


def neck_readings(room) -> np.ndarray:
    """The neck's encoders (3,), rad from the folded bend (``room.data``: what the robot reads)."""
    return np.array([room.data.qpos[room.model.jnt_qposadr[room.model.joint(n).id]] for n in NECK_JOINTS])


class NeckMove:
    """An ``on_step`` callable moving the neck's position targets from where they are to
    ``target`` (3,) rad with a minimum-jerk profile over ``duration_s``, then holding them."""

    def __init__(self, room, target, duration_s: float):
        self.ids = np.array([room.model.actuator(n).id for n in NECK_JOINTS])
        self.start = room.data.ctrl[self.ids].copy()
        self.target = np.asarray(target, float).reshape(3)
        self.t0 = float(room.data.time)
        self.duration = float(duration_s)

    def __call__(self, room) -> None:
        s = min(1.0, max(0.0, (float(room.data.time) - self.t0) / self.duration))
        room.data.ctrl[self.ids] = self.start + float(minimum_jerk(s)) * (self.target - self.start)
