"""Two references of the mental simulation, from Python, on MuJoCo's own kinematics.

* :func:`imagine_continuous` - the paper's equations as written, integrated by a general-purpose
  stiff ODE solver (``scipy.integrate.solve_ivp``, Radau): the TBGs of Eq. B.1 (gain
  ``gamma = xi_dot / (1 - xi)`` formed directly), the VTGS of Eq. 6 and the PMP of Eqs. C.1-C.5
  (``F = Ke (x_v - x_tip)``, ``tau = J^T F``, ``q_dot = gamma A tau``), with MuJoCo's
  ``mj_kinematics`` + ``mj_jacSite`` for the forward model and Jacobian. It shares no code with
  the package's simulator (no TBG step, VTGS step, gain control or chain of
  :mod:`shapeshaper.motor`): the tests' independent check of :func:`~shapeshaper.motor.pmp.imagine`.
  It has no joint-limit terms: compare where the limits do not act.
* :func:`imagine_reference` - the package's own discrete scheme (same TBG step, VTGS step and gain
  control as :func:`~shapeshaper.motor.pmp.imagine`) written as plain numpy algebra around MuJoCo's
  kinematics instead of the compiled chain: the benchmark's baseline (per-step MuJoCo calls from
  Python), and a check of the compiled chain and kernels against the same scheme, not of the
  scheme itself.
"""

from __future__ import annotations

import mujoco
import numpy as np

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.motor.kernels import ERR_FLOOR_M, GAIN_DOWN, GAIN_UP
from shapeshaper.motor.pmp import BodyModel, PmpConfig, ShapingParams, relaxed_samples, time_grid
from shapeshaper.motor.tbg import step_log_gain
from shapeshaper.motor.vtgs import vtgs_step

__all__ = ["imagine_continuous", "imagine_continuous_pair", "imagine_reference"]


def _pmp_step_numpy(q, p, jac, x_target, h, rel_cur, body: BodyModel, pmp: PmpConfig, dq_prev, steps: int = 1):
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
    dq_max = pmp.max_joint_step_rad * steps
    if big > dq_max:
        dq = dq * (dq_max / big)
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
    """One candidate (``params`` of batch size 1) with MuJoCo's Jacobian at every PMP step (the
    VTGS on ``n_samples``, the PMP relaxing at every ``pmp.relax_every``-th sample and the last).

    Returns:
        (t (m,), p_virtual_world (m, 3), p_tip_world (m, 3), q (m, nq)) at the relaxed samples.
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
    idx = relaxed_samples(t.size, pmp.relax_every)
    out_v = np.empty((idx.size, 3))
    out_p = np.empty((idx.size, 3))
    out_q = np.empty((idx.size, q.size))
    out_v[0], out_p[0], out_q[0] = x, p, q
    g = np.empty(n_cp)
    dq = np.zeros_like(q)
    ke = np.asarray(pmp.ke_n_per_m, dtype=float)
    rel_cur = pmp.rel_gain_max
    for kk in range(idx.size - 1):
        hsum, dead = 0.0, False
        for f in range(idx[kk], idx[kk + 1]):
            for i in range(n_cp):
                g[i] = step_log_gain(t[f], t[f + 1], t0[i], tl[i])
            vtgs_step(x, p_cp, k, g)
            dead = dead or bool(np.any(np.isinf(g)))
            hsum += float(np.sum(g[np.isfinite(g)]))
        h = pmp.gate_max if dead else min(hsum, pmp.gate_max)
        if h > 0.0:
            e_old = float(np.sum(ke * (x - p) ** 2))
            q, dq = _pmp_step_numpy(q, p, jac, x, h, rel_cur, body, pmp, dq, steps=int(idx[kk + 1] - idx[kk]))
            p, jac = kinematics(q)
            if float(np.sum(ke * (x - p) ** 2)) > e_old * (1.0 + 1e-9) + ERR_FLOOR_M**2 * float(np.sum(ke)):
                rel_cur = max(rel_cur * GAIN_DOWN, pmp.rel_gain_min)
            else:
                rel_cur = min(rel_cur * GAIN_UP, pmp.rel_gain_max)
        out_v[kk + 1], out_p[kk + 1], out_q[kk + 1] = x, p, q
    t = t[idx]
    return t, out_v, out_p, out_q


def _tbg_gain(t: float, t_start: float, t_len: float, cut: float) -> float:
    """Eq. B.1's terminal-attractor gain ``gamma = xi_dot / (1 - xi)`` of one TBG at time ``t``,
    with ``xi = 10 s^3 - 15 s^4 + 6 s^5``, ``s = (t - t_start) / t_len``: 0 outside the window and
    from ``s = 1 - cut`` on (the gain diverges at the deadline; the solver stops short of it)."""
    s = (t - t_start) / t_len
    if s <= 0.0 or s >= 1.0 - cut:
        return 0.0
    xi_dot = 30.0 * s * s * (1.0 - s) ** 2 / t_len
    one_minus_xi = (1.0 - s) ** 3 * (1.0 + 3.0 * s + 6.0 * s * s)  # 1 - xi, factored (exact algebra)
    return xi_dot / one_minus_xi


def _site_kinematics(model, joints, sites):
    """``f(q)``: [(position (3,), Jacobian (3, nq))] of each site with ``joints`` at ``q`` and the
    other joints at ``qpos0``, by MuJoCo's own kinematics (``mj_kinematics`` + ``mj_jacSite``)."""
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    sids = [model.site(s).id for s in sites]
    qadr = np.array([model.joint(j).qposadr[0] for j in joints])
    dadr = np.array([model.joint(j).dofadr[0] for j in joints])
    jp = np.zeros((3, model.nv))

    def fk_jac(q):
        data.qpos[qadr] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        out = []
        for sid in sids:
            mujoco.mj_jacSite(model, data, jp, None, sid)
            out.append((data.site_xpos[sid].copy(), jp[:, dadr].copy()))
        return out

    return fk_jac


def _windows(stiffness, t_start, t_len, t):
    """The candidate's (n_cp, 3) stiffness, (n_cp,) TBG starts and lengths, and the output times."""
    return (np.asarray(stiffness, dtype=float).reshape(-1, 3), np.asarray(t_start, dtype=float).reshape(-1),
            np.asarray(t_len, dtype=float).reshape(-1), np.asarray(t, dtype=float))


def _integrate_pieces(rhs, z, t, t0, tl, cut: float, rtol: float, atol: float, jac=None) -> np.ndarray:
    """Integrate ``dz/dt = rhs(t, z)`` (Radau) piecewise between the TBG windows' starts and (just
    short of) their deadlines, where the gains jump; the state (len(t), len(z)) at times ``t``."""
    from scipy.integrate import solve_ivp

    cuts = np.unique(np.concatenate([[t[0], t[-1]], t0, t0 + tl * (1.0 - cut)]))
    cuts = cuts[(cuts >= t[0]) & (cuts <= t[-1])]
    out = np.empty((t.size, z.size))
    out[0] = z
    for a, b in zip(cuts[:-1], cuts[1:]):
        inside = (t > a) & (t <= b)
        t_eval = np.unique(np.r_[t[inside], b])  # the piece's samples and its end
        sol = solve_ivp(rhs, (a, b), z, method="Radau", t_eval=t_eval, jac=jac, rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"the reference integration failed on [{a}, {b}]: {sol.message}")
        out[inside] = sol.y.T[: int(inside.sum())]
        z = sol.y[:, -1]
    return out


def imagine_continuous(model, q0, p_cp_world, stiffness, t_start, t_len, t, *, ke_n_per_m=None,
                       site: str = "brush_tip", joints=config.DRIVEN_JOINTS, p_start_world=None,
                       cut: float = 1e-6, rtol: float = 1e-9, atol: float = 1e-12):
    """Integrate the paper's VTGS and PMP equations for one candidate (see the module docstring).

    State ``(x_v, q)``:

        dx_v/dt = sum_i gamma_i(t) K_i (x_CPi - x_v)                          (Eq. 6)
        dq/dt   = Gamma(t) A J(q)^T Ke (x_v - fk(q)),  Gamma = sum_i gamma_i   (Eqs. C.1-C.3)
        x_tip   = fk(q)                                                        (Eqs. C.4-C.5)

    with ``A`` the paper's admittances (``config.A_TRUNK`` for the trunk joints, ``config.A_ARM``
    for the arm), piecewise between the windows' starts and (just short of) their deadlines.

    Args:
        model: the MuJoCo model (its ``qpos0`` for the joints not driven).
        q0: (nq,) start joint configuration of ``joints``, rad.
        p_cp_world: (n_cp, 3) critical points, m.
        stiffness: (n_cp, 3) diagonal (Kxx, Kyy, Kzz).
        t_start, t_len: (n_cp,) TBG windows, mental time units.
        t: (n,) increasing output times, from 0.
        ke_n_per_m: (3,) diagonal Ke, N/m (default ``config.PMP_KE_N_PER_M`` on each axis).
        site: the tip site; joints: the driven joints (hinges), in ``q``'s order.
        p_start_world: start of the virtual point (default: the tip at ``q0``).
        cut: each gain is switched off at ``s = 1 - cut`` (what the virtual point still had to
            travel there is ``(1 - xi)^K`` of its distance: ~1e-17^K for the default).
        rtol, atol: the solver's tolerances.

    Returns:
        (p_virtual_world (n, 3), p_tip_world (n, 3), q (n, nq)).
    """

    tips = _site_kinematics(model, joints, (site,))
    adm = np.array([config.A_TRUNK if j in config.TRUNK_JOINTS else config.A_ARM for j in joints])
    ke = np.full(3, config.PMP_KE_N_PER_M) if ke_n_per_m is None else np.asarray(ke_n_per_m, dtype=float)
    p_cp = np.asarray(p_cp_world, dtype=float).reshape(-1, 3)
    k, t0, tl, t = _windows(stiffness, t_start, t_len, t)
    nq = len(joints)

    def fk_jac(q):
        return tips(q)[0]

    def gains(tt):
        return np.array([_tbg_gain(tt, t0[i], tl[i], cut) for i in range(len(t0))])

    def rhs(tt, z):
        x, q = z[:3], z[3:]
        g = gains(tt)
        p, jac = fk_jac(q)
        dx = (g[:, None] * k * (p_cp - x)).sum(axis=0)
        dq = g.sum() * adm * (jac.T @ (ke * (x - p)))
        return np.concatenate([dx, dq])

    def jacobian(tt, z):  # Gauss-Newton: the curvature term of fk, which is O(|x_v - x_tip|), left out
        q = z[3:]
        g = gains(tt)
        _, jac = fk_jac(q)
        out = np.zeros((3 + nq, 3 + nq))
        out[:3, :3] = -np.diag((g[:, None] * k).sum(axis=0))
        a_jt_ke = g.sum() * adm[:, None] * jac.T * ke[None, :]
        out[3:, :3] = a_jt_ke
        out[3:, 3:] = -a_jt_ke @ jac
        return out

    q = np.asarray(q0, dtype=float).reshape(nq)
    x = fk_jac(q)[0] if p_start_world is None else np.asarray(p_start_world, dtype=float).reshape(3)
    z = np.concatenate([x, q])
    out = _integrate_pieces(rhs, z, t, t0, tl, cut, rtol, atol, jac=jacobian)
    p_tip = np.array([fk_jac(row[3:])[0] for row in out])
    return out[:, :3], p_tip, out[:, 3:]


def imagine_continuous_pair(model, q0, p_cp_world, stiffness, t_start, t_len, t, *, sites=("brush_tip", "r_brush_tip"),
                            joints, trunk=config.TRUNK_JOINTS, trunk_share: float = 0.5, cut: float = 1e-6,
                            rtol: float = 1e-9, atol: float = 1e-12):
    """The two-handed PMP network's equations (:mod:`shapeshaper.motor.coupled`) as written,
    integrated like :func:`imagine_continuous`: one TBG gating both hands' VTGS and the joints,

        dx_k/dt = sum_i gamma_i(t) K_i (x_CPi,k - x_k)                     (Eq. 6, each hand k)
        dq/dt   = Gamma(t) A sum_k J_k(q)^T Ke (x_k - fk_k(q))             (Eqs. C.1-C.3, summed)

    on MuJoCo's own kinematics (``mj_jacSite`` of each tip site over ``joints``).

    Args:
        p_cp_world: (2, n_cp, 3) each hand's critical points, m.
        sites: the two tip sites; joints: the driven joints (hinges) in ``q``'s order; trunk: those
            with the trunk's admittance, ``trunk_share * config.A_TRUNK``.
        The rest as :func:`imagine_continuous`.

    Returns:
        (p_virtual_world (2, n, 3), p_tip_world (2, n, 3), q (n, nq)).
    """

    fk_jac = _site_kinematics(model, joints, sites)
    adm = np.array([trunk_share * config.A_TRUNK if j in trunk else config.A_ARM for j in joints])
    ke = np.full(3, config.PMP_KE_N_PER_M)
    p_cp = np.asarray(p_cp_world, dtype=float).reshape(2, -1, 3)
    k, t0, tl, t = _windows(stiffness, t_start, t_len, t)
    nq = len(joints)

    def rhs(tt, z):
        x, q = z[:6].reshape(2, 3), z[6:]
        g = np.array([_tbg_gain(tt, t0[i], tl[i], cut) for i in range(len(t0))])
        dx = np.stack([(g[:, None] * k * (p_cp[h] - x[h])).sum(axis=0) for h in range(2)])
        tau = sum(jac.T @ (ke * (x[h] - p)) for h, (p, jac) in enumerate(fk_jac(q)))
        return np.concatenate([dx.ravel(), g.sum() * adm * tau])

    q = np.asarray(q0, dtype=float).reshape(nq)
    z = np.concatenate([np.concatenate([p for p, _ in fk_jac(q)]), q])
    out = _integrate_pieces(rhs, z, t, t0, tl, cut, rtol, atol)
    tips = np.array([[p for p, _ in fk_jac(row[6:])] for row in out])  # (n, 2, 3)
    return np.swapaxes(out[:, :6].reshape(-1, 2, 3), 0, 1), np.swapaxes(tips, 0, 1), out[:, 6:]
