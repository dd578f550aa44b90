"""Kinematic chain of the internal body model, read from the compiled ``mujoco.MjModel``.

The chain runs from the world down to a site (the brush tip) through the bodies' own
``body_pos`` / ``body_quat``, the joints' ``jnt_pos`` / ``jnt_axis`` / ``jnt_range`` and the site's
``site_pos`` / ``site_quat`` - the same MJCF, and the same formulas, the simulator uses (MuJoCo
rotates a hinge by ``qpos - qpos0`` about its anchor; a slide translates by ``qpos - qpos0``).
The driven joints (the model's own, :func:`shapeshaper.world.bodies.body_info`, by default) form
the vector ``q`` in that order; every other joint on the chain (e.g. the brush's passive bristle slide) is held at its
``qpos0``, i.e. folded into the fixed transforms.

Representation: for chain joint ``k`` (base to tip) a fixed transform ``(rot[k], pos[k])`` from the
previous joint's rotated frame to a frame whose origin is the joint anchor and whose z axis is the
joint axis, then the joint motion (rotation about, or translation along, that z). The last frame
maps to the site by ``site_pos``. Positions in m, angles in rad, world frame = MuJoCo's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import InvalidArgumentError, ModelError

__all__ = ["KinematicChain", "chain_from_model", "HINGE", "SLIDE"]

HINGE = 0
SLIDE = 1


def _quat_to_mat(qw, qx, qy, qz):
    n = np.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    qw, qx, qy, qz = qw / n, qx / n, qy / n, qz / n
    return np.array(
        [
            [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
        ]
    )


def _tf(rot=None, pos=None):
    t = np.eye(4)
    if rot is not None:
        t[:3, :3] = rot
    if pos is not None:
        t[:3, 3] = pos
    return t


def _z_to_axis(axis):
    """Rotation whose third column is the unit ``axis`` (maps local z onto it)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(helper, a)
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    return np.column_stack([u, v, a])


@dataclass(frozen=True, eq=False)
class KinematicChain:
    """A serial chain from the world to a site, driven by ``len(joint_names)`` joints.

    Attributes:
        site_name: the end site (e.g. ``brush_tip``).
        joint_names: driven joints, in the order of the ``q`` vector.
        passive_joint_names: other joints on the chain, held at ``qpos0``.
        rot: (n, 3, 3) fixed rotation before each chain joint (base to tip order).
        pos: (n, 3) fixed translation before each chain joint, m.
        jtype: (n,) ``HINGE`` or ``SLIDE``.
        qindex: (n,) index of each chain joint in ``q``.
        qref: (n,) the joint's ``qpos0`` (MuJoCo measures motion from it).
        site_pos: (3,) site position in the last joint's frame, m.
        q_lower, q_upper: (nq,) joint limits in ``q`` order (rad or m; +-inf if unlimited).
        qpos_adr, dof_adr: (nq,) addresses of the driven joints in ``qpos`` / ``qvel``.
    """

    site_name: str
    joint_names: tuple[str, ...]
    passive_joint_names: tuple[str, ...]
    rot: np.ndarray
    pos: np.ndarray
    jtype: np.ndarray
    qindex: np.ndarray
    qref: np.ndarray
    site_pos: np.ndarray
    q_lower: np.ndarray
    q_upper: np.ndarray
    qpos_adr: np.ndarray
    dof_adr: np.ndarray

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    def fk(self, q) -> np.ndarray:
        """Site position in the world, m: (3,) for ``q`` (nq,), or (..., 3) for (..., nq)."""
        p, _ = self.fk_jacobian(q)
        return p

    def jacobian(self, q) -> np.ndarray:
        """3 x nq position Jacobian of the site (columns in ``q`` order), m/rad."""
        _, j = self.fk_jacobian(q)
        return j

    def fk_jacobian(self, q):
        """(site position (..., 3), position Jacobian (..., 3, nq)) for ``q`` (..., nq)."""
        from shapeshaper.motor.kernels import fk_jac_batch

        q = np.asarray(q, dtype=float)
        if q.shape[-1] != self.n_joints:
            raise InvalidArgumentError(f"q has {q.shape[-1]} joints, the chain has {self.n_joints}")
        flat = np.ascontiguousarray(q.reshape(-1, self.n_joints))
        p = np.empty((flat.shape[0], 3))
        j = np.empty((flat.shape[0], 3, self.n_joints))
        fk_jac_batch(flat, self.rot, self.pos, self.jtype, self.qindex, self.qref, self.site_pos, p, j)
        return p.reshape(q.shape[:-1] + (3,)), j.reshape(q.shape[:-1] + (3, self.n_joints))

    def track(self, q0, p_world, *, free=None, damping: float = 1e-6, tol_m: float = 0.0, q_min=None,
              q_max=None) -> np.ndarray:
        """Joint commands that move the site along the points ``p_world`` (k, 3), m: one damped
        least-squares step (:func:`shapeshaper.linalg.damped_least_squares`) per point from the
        previous command (the first from ``q0`` (nq,)), only the joints ``free`` marks (nq,
        bool; default all), each command clipped to ``[q_min, q_max]`` (default the chain's
        limits). With ``tol_m`` > 0 it stops before a step whose error is below it: given the same
        point ``k`` times, that is an IK of at most ``k`` iterations.

        Returns:
            (k', nq) the commands, rad; ``k' <= k`` rows (fewer when it stopped early).
        """
        from shapeshaper.motor.kernels import dls_track

        q0 = np.ascontiguousarray(q0, dtype=float).reshape(self.n_joints)
        pts = np.ascontiguousarray(p_world, dtype=float).reshape(-1, 3)
        mask = np.ones(self.n_joints, bool) if free is None else np.asarray(free, bool).reshape(self.n_joints)
        lo = self.q_lower if q_min is None else np.asarray(q_min, float)
        hi = self.q_upper if q_max is None else np.asarray(q_max, float)
        out = np.empty((len(pts), self.n_joints))
        k = dls_track(q0, pts, mask, float(damping), float(tol_m), np.ascontiguousarray(lo, dtype=float),
                      np.ascontiguousarray(hi, dtype=float), self.rot, self.pos, self.jtype, self.qindex,
                      self.qref, self.site_pos, out)
        return out[:k]

    def q_from_qpos(self, qpos) -> np.ndarray:
        """The driven joints' values (nq,) taken from a full MuJoCo ``qpos``."""
        return np.asarray(qpos, dtype=float)[self.qpos_adr].copy()

    def clip(self, q) -> np.ndarray:
        """``q`` clamped to the joint limits."""
        return np.clip(np.asarray(q, dtype=float), self.q_lower, self.q_upper)


def chain_from_model(model, site: str = "brush_tip", joints=None) -> KinematicChain:
    """Read the chain from the world to ``site`` out of a compiled ``mujoco.MjModel``; ``joints``
    default the model's driven joints (:func:`shapeshaper.world.bodies.body_info`).

    Raises:
        ModelError: unknown site or joint, a driven joint that is not on the chain or is neither
            a hinge nor a slide.
    """
    import mujoco

    from shapeshaper.world.model import joint_addresses

    if joints is None:
        from shapeshaper.world.bodies import body_info

        joints = body_info(model).joints
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site)
    if sid < 0:
        raise ModelError(f"site {site!r} not found in the model")
    adr = joint_addresses(model, tuple(joints))
    joint_ids = [int(j) for j in adr.ids]
    q_of_joint = {jid: i for i, jid in enumerate(joint_ids)}

    # Bodies from the world (excluded) down to the site's body.
    path = []
    b = int(model.site_bodyid[sid])
    while b != 0:
        path.append(b)
        b = int(model.body_parentid[b])
    path.reverse()

    rots, poss, types, qidx, qref = [], [], [], [], []
    passive = []
    seen = set()
    pending = np.eye(4)  # fixed transform accumulated since the last joint frame
    for b in path:
        pending = pending @ _tf(_quat_to_mat(*model.body_quat[b]), model.body_pos[b])
        for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
            if j not in q_of_joint:
                passive.append(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j))
                continue  # held at qpos0: identity motion, nothing to add
            jt = int(model.jnt_type[j])
            if jt == mujoco.mjtJoint.mjJNT_HINGE:
                q_frame = _z_to_axis(model.jnt_axis[j])
                pending = pending @ _tf(q_frame, model.jnt_pos[j])
                rots.append(pending[:3, :3].copy())
                poss.append(pending[:3, 3].copy())
                types.append(HINGE)
                pending = _tf(q_frame.T) @ _tf(pos=-np.asarray(model.jnt_pos[j]))
            elif jt == mujoco.mjtJoint.mjJNT_SLIDE:
                q_frame = _z_to_axis(model.jnt_axis[j])
                pending = pending @ _tf(q_frame)
                rots.append(pending[:3, :3].copy())
                poss.append(pending[:3, 3].copy())
                types.append(SLIDE)
                pending = _tf(q_frame.T)
            else:
                raise ModelError(
                    f"driven joint {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)!r} "
                    "must be a hinge or a slide"
                )
            qidx.append(q_of_joint[j])
            qref.append(float(model.qpos0[model.jnt_qposadr[j]]))
            seen.add(j)
    missing = [joints[i] for i, jid in enumerate(joint_ids) if jid not in seen]
    if missing:
        raise ModelError(f"driven joints not on the chain to site {site!r}: {', '.join(missing)}")
    site_tf = pending @ _tf(_quat_to_mat(*model.site_quat[sid]), model.site_pos[sid])

    lo = np.full(len(joints), -np.inf)
    hi = np.full(len(joints), np.inf)
    for i, jid in enumerate(joint_ids):
        if model.jnt_limited[jid]:
            lo[i], hi[i] = model.jnt_range[jid]
    return KinematicChain(
        site_name=site,
        joint_names=tuple(joints),
        passive_joint_names=tuple(passive),
        rot=np.ascontiguousarray(rots, dtype=np.float64),
        pos=np.ascontiguousarray(poss, dtype=np.float64),
        jtype=np.asarray(types, dtype=np.int64),
        qindex=np.asarray(qidx, dtype=np.int64),
        qref=np.asarray(qref, dtype=np.float64),
        site_pos=np.ascontiguousarray(site_tf[:3, 3], dtype=np.float64),
        q_lower=lo,
        q_upper=hi,
        qpos_adr=adr.qpos_adr,
        dof_adr=adr.dof_adr,
    )
