"""A straightforward reference of the mental simulation: MuJoCo's kinematics every step, from Python.

Same equations and scheme as :func:`shapeshaper.motor.pmp.imagine` (see that module), written as
plain numpy matrix algebra around ``mj_kinematics`` + ``mj_jacSite`` instead of the compiled
chain. It is the benchmark's baseline and the tests' independent check of the kernels.
"""

from __future__ import annotations

import mujoco
import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.motor.kernels import ERR_FLOOR_M, GAIN_DOWN, GAIN_UP
from shapeshaper.motor.pmp import BodyModel, PmpConfig, ShapingParams, time_grid
from shapeshaper.motor.tbg import step_log_gain
from shapeshaper.motor.vtgs import vtgs_step

__all__ = ["imagine_reference"]


def _pmp_step_numpy(q, p, jac, x_target, h, rel_cur, body: BodyModel, pmp: PmpConfig, dq_prev):
    lo, hi = body.chain.q_lower, body.chain.q_upper
    adm = body.admittance.copy()
    b = np.zeros_like(q)
    frac = -np.expm1(-pmp.limit_repulsion * min(h, 1.0))
    finite = np.isfinite(lo) & np.isfinite(hi)
    m = np.where(finite, pmp.limit_margin * (hi - lo), 0.0)
    d_lo, d_hi = q - lo, hi - q
    near_lo = finite & (d_lo < m)
    near_hi = finite & ~near_lo & (d_hi < m)
    with np.errstate(divide="ignore", invalid="ignore"):
        w_lo = np.maximum(pmp.limit_weight_min, (d_lo / m) ** 2)
        w_hi = np.maximum(pmp.limit_weight_min, (d_hi / m) ** 2)
    adm = np.where(near_lo & (dq_prev < 0), adm * w_lo, adm)
    adm = np.where(near_hi & (dq_prev > 0), adm * w_hi, adm)
    b = np.where(near_lo, frac * (m - d_lo), np.where(near_hi, -frac * (m - d_hi), 0.0))
    ke = np.diag(np.asarray(pmp.ke_n_per_m, dtype=float))
    a = np.diag(adm)
    tr = float(np.trace(jac @ a @ jac.T @ ke))
    h = min(h, rel_cur / tr)
    # (I + h A J^T Ke J) dq = h A J^T Ke e + b, solved through the 3 x 3 system
    s = np.eye(3) + h * jac @ a @ jac.T @ ke
    y = np.linalg.solve(s, (x_target - p) - jac @ b)
    dq = b + h * a @ jac.T @ ke @ y
    big = np.max(np.abs(dq))
    if big > pmp.max_joint_step_rad:
        dq = dq * (pmp.max_joint_step_rad / big)
    q_new = np.clip(q + dq, lo, hi)
    return q_new, q_new - q


def imagine_reference(
    model,
    body: BodyModel,
    q0,
    p_cp_world,
    params: ShapingParams,
    *,
    n_samples: int,
    duration: float | None = None,
    pmp: PmpConfig = PmpConfig(),
):
    """One candidate (``params`` of batch size 1) with MuJoCo's Jacobian at every step.

    Returns:
        (t (n,), p_virtual_world (n, 3), p_tip_world (n, 3), q (n, nq)).
    """
    if params.n_candidates != 1:
        raise InvalidArgumentError("the reference runs one candidate")
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    chain = body.chain
    sid = model.site(chain.site_name).id
    p_cp = np.array(p_cp_world, dtype=float).reshape(-1, 3)
    if pmp.plane_constraint:
        p_cp[:, 1] = pmp.plane_y_m
    k = np.ascontiguousarray(params.stiffness[0])
    t0, tl = params.t_start[0], params.t_len[0]
    if duration is None:
        duration = float(np.max(t0 + tl))
    t = time_grid(n_samples, duration)
    jp = np.zeros((3, model.nv))

    def kinematics(q):
        data.qpos[chain.qpos_adr] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_jacSite(model, data, jp, None, sid)
        return data.site_xpos[sid].copy(), jp[:, chain.dof_adr].copy()

    q = chain.clip(np.asarray(q0, dtype=float))
    p, jac = kinematics(q)
    x = p.copy()
    n_cp = p_cp.shape[0]
    out_v = np.empty((t.size, 3))
    out_p = np.empty((t.size, 3))
    out_q = np.empty((t.size, q.size))
    out_v[0], out_p[0], out_q[0] = x, p, q
    g = np.empty(n_cp)
    dq = np.zeros_like(q)
    ke = np.asarray(pmp.ke_n_per_m, dtype=float)
    rel_cur = pmp.rel_gain_max
    for kk in range(t.size - 1):
        for i in range(n_cp):
            g[i] = step_log_gain(t[kk], t[kk + 1], t0[i], tl[i])
        vtgs_step(x, p_cp, k, g)
        dead = bool(np.any(np.isinf(g)))
        h = pmp.gate_max if dead else min(float(np.sum(g)), pmp.gate_max)
        if h > 0.0:
            e_old = float(np.sum(ke * (x - p) ** 2))
            q, dq = _pmp_step_numpy(q, p, jac, x, h, rel_cur, body, pmp, dq)
            p, jac = kinematics(q)
            if float(np.sum(ke * (x - p) ** 2)) > e_old * (1.0 + 1e-9) + ERR_FLOOR_M**2 * float(np.sum(ke)):
                rel_cur = max(rel_cur * GAIN_DOWN, pmp.rel_gain_min)
            else:
                rel_cur = min(rel_cur * GAIN_UP, pmp.rel_gain_max)
        out_v[kk + 1], out_p[kk + 1], out_q[kk + 1] = x, p, q
    return t, out_v, out_p, out_q
