"""Can a body's tip reach its drawing area? Damped least-squares IK over any driven joints.

Independent of which body draws: the joints are the model's own (:func:`shapeshaper.world.bodies.body_info`),
the tip is site ``brush_tip``, the area is site ``drawing_area`` (a box whose local x runs along
the paper's rows, z up the paper and y into the board; its centre lies on the paper's face).
Used when a body is built (the home posture of an arm from a file) and to refuse a body that
cannot draw before it learns anything.
"""

from __future__ import annotations

import mujoco
import numpy as np

from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.linalg import damped_least_squares
from shapeshaper.world.model import joint_addresses

__all__ = ["tip_ik", "area_grid_world", "check_area_reach", "AREA_GRID", "AREA_LIFT_M", "AREA_TOL_M"]

AREA_GRID = (5, 4)
"""Points checked across the drawing area: along its rows (x) and up it (z)."""
AREA_LIFT_M = 0.01
"""The pen-down approach's height off the paper (the execution's ``pen_down_lift_m``), m: each grid
point is checked pressed (``config.PRESS_DEPTH_M`` past the paper's face) and lifted by this."""
AREA_TOL_M = 1e-3
"""Largest tip error of a reachable point, m."""


def tip_ik(model: mujoco.MjModel, target_world: np.ndarray, joints: tuple[str, ...], *,
           q_init: np.ndarray | None = None, site: str = "brush_tip", iterations: int = 200,
           tol_m: float = 1e-5, damping: float = 1e-5) -> tuple[np.ndarray, float]:
    """Driven joint values that put ``site`` at ``target_world`` (the rest of the model at its
    ``home`` keyframe, or qpos0 without one), within the joint limits.

    Damped least squares on the position Jacobian (``mj_jacSite``), steps of at most 0.2 rad
    (or m), clipped to the joints' ranges.

    Args:
        model: a compiled model.
        target_world: (3,) wanted site position, m.
        joints: the joints that move, in the order of the returned ``q``.
        q_init: (n,) starting values, default the keyframe's.
        damping: ``lambda`` of the damped least squares, m^2.

    Returns:
        (q (n,), distance of the site from the target, m).
    """
    data = mujoco.MjData(model)
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
    if key >= 0:
        data.qpos[:] = model.key_qpos[key]
    adr = joint_addresses(model, joints)
    if q_init is not None:
        data.qpos[adr.qpos_adr] = q_init
    limited = model.jnt_limited[adr.ids].astype(bool)
    lo = np.where(limited, model.jnt_range[adr.ids, 0], -np.inf)
    hi = np.where(limited, model.jnt_range[adr.ids, 1], np.inf)
    data.qpos[adr.qpos_adr] = np.clip(data.qpos[adr.qpos_adr], lo, hi)
    sid = model.site(site).id
    target = np.asarray(target_world, float).reshape(3)
    jac = np.zeros((3, model.nv))
    err = np.zeros(3)
    for _ in range(iterations):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        err = target - data.site_xpos[sid]
        if np.linalg.norm(err) < tol_m:
            break
        mujoco.mj_jacSite(model, data, jac, None, sid)
        q = data.qpos[adr.qpos_adr]
        J = jac[:, adr.dof_adr].copy()
        dq = damped_least_squares(J, err, damping)
        # joints at a limit that the step pushes further out drop out of the step (active set)
        blocked = ((q <= lo) & (dq < 0)) | ((q >= hi) & (dq > 0))
        if blocked.any():
            J[:, blocked] = 0.0
            dq = damped_least_squares(J, err, damping)
        step = np.max(np.abs(dq))
        if step > 0.2:
            dq *= 0.2 / step
        data.qpos[adr.qpos_adr] = np.clip(q + dq, lo, hi)
    mujoco.mj_kinematics(model, data)
    return data.qpos[adr.qpos_adr].copy(), float(np.linalg.norm(target - data.site_xpos[sid]))


def area_grid_world(model: mujoco.MjModel, depth_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The :data:`AREA_GRID` points over site ``drawing_area`` of ``model`` (at its ``home``
    keyframe), ``depth_m`` past the paper's face (negative: off it), world m.

    Returns:
        (points (nx * nz, 3), their (x, z) in the area's frame (nx * nz, 2), m), row by row from
        the bottom.
    """
    data = mujoco.MjData(model)
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
    if key >= 0:
        data.qpos[:] = model.key_qpos[key]
    mujoco.mj_kinematics(model, data)
    site = model.site("drawing_area")
    half_x, half_z = float(model.site_size[site.id][0]), float(model.site_size[site.id][2])
    nx, nz = AREA_GRID
    xz = np.array([(x, z) for z in np.linspace(-half_z, half_z, nz) for x in np.linspace(-half_x, half_x, nx)])
    local = np.column_stack([xz[:, 0], np.full(len(xz), depth_m), xz[:, 1]])
    R = data.site_xmat[site.id].reshape(3, 3)
    return data.site_xpos[site.id] + local @ R.T, xz


def _starts(model: mujoco.MjModel, joints: tuple[str, ...], n_random: int = 6) -> list[np.ndarray | None]:
    """Where :func:`check_area_reach` starts the IK again when a point is missed: the ``home``
    keyframe (None), the joints' mid-ranges and ``n_random`` postures drawn (seed 0) within the
    ranges (an unlimited joint within +-pi, or +-0.1 m for a slide)."""
    adr = joint_addresses(model, joints)
    limited = model.jnt_limited[adr.ids].astype(bool)
    slide = model.jnt_type[adr.ids] == int(mujoco.mjtJoint.mjJNT_SLIDE)
    span = np.where(slide, 0.1, np.pi)
    lo = np.where(limited, model.jnt_range[adr.ids, 0], -span)
    hi = np.where(limited, model.jnt_range[adr.ids, 1], span)
    rng = np.random.default_rng(0)
    return [None, (lo + hi) / 2.0, *(rng.uniform(lo, hi) for _ in range(n_random))]


def _where(xz: np.ndarray, half: tuple[float, float]) -> str:
    sx, sz = np.sign(np.round(xz / np.asarray(half), 6))
    if sx and sz:
        return f"{'top' if sz > 0 else 'bottom'} {'right' if sx > 0 else 'left'} corner"
    return f"point ({xz[0] * 1000:+.0f}, {xz[1] * 1000:+.0f}) mm from its centre"


def check_area_reach(model: mujoco.MjModel, *, tol_m: float = AREA_TOL_M) -> None:
    """Refuse a body whose tip cannot reach its drawing area.

    Every point of an :data:`AREA_GRID` grid over site ``drawing_area``, pressed
    ``config.PRESS_DEPTH_M`` into the paper and lifted :data:`AREA_LIFT_M` off it, must be reached
    by site ``brush_tip`` within ``tol_m`` (:func:`tip_ik` over the model's driven joints, from the
    neighbouring point's solution and, failing that, from the ``home`` keyframe, the mid-ranges
    and a few postures drawn with a fixed seed; once a point is missed, the body is refused and
    the points after it are tried from the neighbour and ``home`` only, to name the farthest).

    Raises:
        UserError: one line naming the body and the farthest point it misses (a corner by name).
    """
    from shapeshaper.world.body_info import body_info

    info = body_info(model)
    site = model.site("drawing_area").id
    half = (float(model.site_size[site][0]), float(model.site_size[site][2]))
    starts = _starts(model, info.joints)
    worst: tuple[float, np.ndarray, np.ndarray] | None = None
    for depth in (config.PRESS_DEPTH_M, -AREA_LIFT_M):
        points, xz = area_grid_world(model, depth)
        q = None
        for p, where in zip(points, xz):
            q_next, err = tip_ik(model, p, info.joints, q_init=q)
            for start in starts if worst is None else starts[:1]:  # refused anyway: only the worst to name
                if err <= tol_m:
                    break
                q_next, err = min((q_next, err), tip_ik(model, p, info.joints, q_init=start), key=lambda r: r[1])
            q = q_next if err <= tol_m else None
            if err > tol_m and (worst is None or err > worst[0]):
                worst = (err, p, where)
    if worst is not None:
        err, p, where = worst
        raise UserError(f"body {info.name!r} cannot reach its drawing area: its tip stays {err * 1000:.0f} mm from the "
                        f"area's {_where(where, half)} at ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m")
