"""Two arms, one trunk: the PMP network with a branching node (Mohan et al. 2009, Sect. 4.2.2).

Each hand has its own virtual trajectory (its VTGS, Eq. 6) and its own spring ``Ke`` pulling its
tip; the trunk joints are shared, so the torques of both hands add up on them:

    F_k = Ke (x_virtual_k - x_tip_k),     k = left, right                          (Eq. C.1)
    tau = J_L^T F_L + J_R^T F_R                                                      (Eq. C.2)
    q_dot = gamma(t) A tau                                                           (Eq. C.3)

with ``q`` = trunk, left arm, right arm (a hand's Jacobian has zero columns for the other arm's
joints) and ``gamma`` one TBG for both hands: the network has one clock, so both hands arrive at
each critical point at the same mental time. A hand cannot pull the trunk away from the other:
the trunk moves only as the sum of both hands' torques asks. The trunk's admittance is the
paper's ``A_T`` shared between the hands (``A_T / 2`` each: :data:`TRUNK_SHARE`), so that two
hands pressing and pulling alike move it as far as one hand alone does; mirrored pulls cancel on
its roll and yaw.

Integration: the same linearly implicit Euler step as :mod:`~shapeshaper.motor.pmp`, on the
stacked 6 x nq Jacobian ``J = [J_L; J_R]``:

    dq = h A J^T Ke (I + h J A J^T Ke)^-1 e,     e = (x_virtual - x_tip) of both hands (6,)

with the integrated gain ``h`` bounded by ``h trace(J A J^T Ke) <= rel`` (``rel`` adapting as in
:func:`~shapeshaper.motor.kernels.simulate_batch`), steps capped at ``max_joint_step_rad`` and
``q`` clamped to the joint limits. Units: m, rad, N/m, rad/s/Nm, mental time units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numba import njit

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.motor.chain import KinematicChain, chain_from_model
from shapeshaper.motor.kernels import ERR_FLOOR_M, GAIN_DOWN, GAIN_UP, carried_log_gain, fk_jac
from shapeshaper.motor.pmp import PmpConfig, ShapingParams, relaxed_samples, time_grid
from shapeshaper.motor.tbg import log_survival
from shapeshaper.motor.vtgs import vtgs_step

__all__ = ["TRUNK_SHARE", "CoupledBody", "CoupledSimulation", "imagine_coupled"]

TRUNK_SHARE = 0.5
"""Fraction of the paper's trunk admittance ``A_T`` each of the two hands' torques drives."""


@dataclass(frozen=True, eq=False)
class CoupledBody:
    """Two chains driven by one joint vector (a shared trunk, one arm each).

    Attributes:
        chains: (left, right) chains over the common ``q`` (their ``qindex`` point into it).
        joint_names: the common ``q``'s joints: the trunk, then each arm's own.
        admittance: (nq,) ``TRUNK_SHARE * A_T`` for the trunk joints, ``A_J`` for the arms', rad/s/Nm.
        q_lower, q_upper: (nq,) joint limits, rad.
    """

    chains: tuple[KinematicChain, KinematicChain]
    joint_names: tuple[str, ...]
    admittance: np.ndarray
    q_lower: np.ndarray
    q_upper: np.ndarray

    @classmethod
    def from_model(cls, model, sites: tuple[str, str], arms: tuple[tuple[str, ...], tuple[str, ...]],
                   trunk: tuple[str, ...] = config.TRUNK_JOINTS) -> CoupledBody:
        """Read both chains (world -> ``sites[k]`` through ``trunk + arms[k]``) from ``model``."""
        names = tuple(trunk) + tuple(arms[0]) + tuple(arms[1])
        chains = []
        lo, hi = np.full(len(names), -np.inf), np.full(len(names), np.inf)
        for site, arm in zip(sites, arms):
            c = chain_from_model(model, site=site, joints=tuple(trunk) + tuple(arm))
            to_full = np.array([names.index(n) for n in c.joint_names], dtype=np.int64)
            lo[to_full], hi[to_full] = c.q_lower, c.q_upper
            chains.append(replace(c, qindex=to_full[c.qindex]))
        adm = np.array([TRUNK_SHARE * config.A_TRUNK if n in trunk else config.A_ARM for n in names])
        return cls((chains[0], chains[1]), names, adm, lo, hi)

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    def fk(self, q) -> np.ndarray:
        """Both tips (2, 3) at ``q`` (nq,), m."""
        q = np.asarray(q, float)
        out = np.empty((2, 3))
        for k, c in enumerate(self.chains):
            jac = np.zeros((3, self.n_joints))
            n = c.rot.shape[0]
            fk_jac(q, c.rot, c.pos, c.jtype, c.qindex, c.qref, c.site_pos, out[k], jac, np.empty((n, 3)),
                   np.empty((n, 3)))
        return out

    def jacobians(self, q) -> np.ndarray:
        """Both tips' position Jacobians (2, 3, nq) at ``q`` (nq,), m/rad (zero columns off a chain)."""
        q = np.asarray(q, float)
        jac = np.zeros((2, 3, self.n_joints))
        for k, c in enumerate(self.chains):
            n = c.rot.shape[0]
            fk_jac(q, c.rot, c.pos, c.jtype, c.qindex, c.qref, c.site_pos, np.empty(3), jac[k], np.empty((n, 3)),
                   np.empty((n, 3)))
        return jac


@dataclass(frozen=True, eq=False)
class CoupledSimulation:
    """One mental simulation of both hands.

    Attributes:
        t: (n,) sample times, mental time units.
        p_virtual_world: (2, n, 3) each hand's virtual trajectory, m.
        p_tip_world: (2, n, 3) each tip as the forward model predicts it, m.
        q: (n, nq) joint trajectory (trunk, left arm, right arm), rad.
    """

    t: np.ndarray
    p_virtual_world: np.ndarray
    p_tip_world: np.ndarray
    q: np.ndarray

    @property
    def q_final(self) -> np.ndarray:
        return self.q[-1]

    def tracking_rms_m(self) -> np.ndarray:
        """(2,) RMS distance between each predicted tip and its virtual trajectory, m."""
        d = np.linalg.norm(self.p_tip_world - self.p_virtual_world, axis=-1)
        return np.sqrt(np.mean(d * d, axis=-1))


@njit(cache=True)
def _simulate_pair(ra, pa, ta, ia, qa, sa, rb, pb, tb_, ib, qb, sb, q0, x0, p_cp, stiffness, t_start, t_len, t,
                   out_index, adm, q_lo, q_hi, ke, rel_gain_max, rel_gain_min, gate_max, dq_max, out_tip,
                   out_virtual, out_q):
    nq = q0.shape[0]
    n_cp = p_cp.shape[1]
    q = q0.copy()
    x = x0.copy()  # (2, 3)
    p = np.empty((2, 3))
    jac = np.zeros((6, nq))
    wpa, waa = np.empty((ra.shape[0], 3)), np.empty((ra.shape[0], 3))
    wpb, wab = np.empty((rb.shape[0], 3)), np.empty((rb.shape[0], 3))
    ls_a = np.empty(n_cp)
    for i in range(n_cp):
        ls_a[i] = log_survival((t[0] - t_start[i]) / t_len[i])
    g = np.empty(n_cp)
    ke6 = np.empty(6)
    for r in range(6):
        ke6[r] = ke[r % 3]
    rel_cur = rel_gain_max
    err_floor = ERR_FLOOR_M * ERR_FLOOR_M * 2.0 * (ke[0] + ke[1] + ke[2])
    fk_jac(q, ra, pa, ta, ia, qa, sa, p[0], jac[0:3], wpa, waa)
    fk_jac(q, rb, pb, tb_, ib, qb, sb, p[1], jac[3:6], wpb, wab)
    out_tip[:, 0] = p
    out_virtual[:, 0] = x
    out_q[0] = q
    for k in range(out_index.shape[0] - 1):
        hsum = 0.0
        dead = False
        for f in range(out_index[k], out_index[k + 1]):
            for i in range(n_cp):
                s_a = (t[f] - t_start[i]) / t_len[i]
                s_b = (t[f + 1] - t_start[i]) / t_len[i]
                gi, ls_b = carried_log_gain(s_a, s_b, ls_a[i])
                ls_a[i] = ls_b
                g[i] = gi
                if gi == math.inf:
                    dead = True
                else:
                    hsum += gi
            vtgs_step(x[0], p_cp[0], stiffness, g)
            vtgs_step(x[1], p_cp[1], stiffness, g)
        steps = out_index[k + 1] - out_index[k]
        h = gate_max if dead else min(hsum, gate_max)
        if h > 0.0:
            e = np.empty(6)
            e_old = 0.0
            for r in range(6):
                e[r] = x[r // 3, r % 3] - p[r // 3, r % 3]
                e_old += ke6[r] * e[r] * e[r]
            M = np.zeros((6, 6))
            for a_ in range(6):
                for b_ in range(6):
                    s = 0.0
                    for j in range(nq):
                        s += jac[a_, j] * adm[j] * jac[b_, j]
                    M[a_, b_] = s
            tr = 0.0
            for r in range(6):
                tr += ke6[r] * M[r, r]
            hh = h
            if hh * tr > rel_cur:
                hh = rel_cur / tr
            S = np.eye(6)
            for a_ in range(6):
                for b_ in range(6):
                    S[a_, b_] += hh * M[a_, b_] * ke6[b_]
            y = np.linalg.solve(S, e)
            dq = np.zeros(nq)
            big = 0.0
            for j in range(nq):
                s = 0.0
                for r in range(6):
                    s += jac[r, j] * ke6[r] * y[r]
                dq[j] = hh * adm[j] * s
                big = max(big, abs(dq[j]))
            scale = dq_max * steps / big if big > dq_max * steps else 1.0
            for j in range(nq):
                q[j] = min(max(q[j] + dq[j] * scale, q_lo[j]), q_hi[j])
            fk_jac(q, ra, pa, ta, ia, qa, sa, p[0], jac[0:3], wpa, waa)
            fk_jac(q, rb, pb, tb_, ib, qb, sb, p[1], jac[3:6], wpb, wab)
            e_new = 0.0
            for r in range(6):
                d = x[r // 3, r % 3] - p[r // 3, r % 3]
                e_new += ke6[r] * d * d
            if e_new > e_old * (1.0 + 1e-9) + err_floor:
                rel_cur = max(rel_cur * GAIN_DOWN, rel_gain_min)
            else:
                rel_cur = min(rel_cur * GAIN_UP, rel_gain_max)
        out_tip[:, k + 1] = p
        out_virtual[:, k + 1] = x
        out_q[k + 1] = q


def imagine_coupled(body: CoupledBody, q0, p_cp_world, params: ShapingParams, *,
                    n_samples: int = config.N_SAMPLES_S, duration: float | None = None, p_start_world=None,
                    pmp: PmpConfig = PmpConfig()) -> CoupledSimulation:
    """Mentally simulate both hands drawing together (one candidate).

    Args:
        body: the two chains and their shared trunk.
        q0: start joints (nq,), rad (clamped to the limits).
        p_cp_world: (2, n_cp, 3) each hand's critical points, m.
        params: one candidate's stiffness and TBG timing, shared by both hands (one TBG).
        n_samples, duration: the VTGS's time grid (default duration: the latest TBG deadline); the
            PMP relaxes, and the outputs are, at every ``pmp.relax_every``-th sample and the last.
        p_start_world: (2, 3) each virtual trajectory's start (default: the tips at ``q0``).
        pmp: relaxation numbers (its limit-margin terms are not used here: ``q`` is clamped).
    """
    if params.n_candidates != 1:
        raise InvalidArgumentError(f"imagine_coupled simulates one candidate, got {params.n_candidates}")
    nq = body.n_joints
    q0 = np.clip(np.asarray(q0, float).reshape(nq), body.q_lower, body.q_upper)
    p_cp = np.ascontiguousarray(p_cp_world, dtype=float)
    if p_cp.shape != (2, params.n_cp, 3) or not np.all(np.isfinite(p_cp)):
        raise InvalidArgumentError(f"critical points must be finite (2, {params.n_cp}, 3), got {p_cp.shape}")
    if duration is None:
        duration = float(np.max(params.t_start + params.t_len))
    t_all = time_grid(n_samples, duration)
    out_index = relaxed_samples(t_all.size, pmp.relax_every)
    t = t_all[out_index]
    x0 = body.fk(q0) if p_start_world is None else np.array(p_start_world, dtype=float).reshape(2, 3)
    tip = np.empty((2, t.size, 3))
    virt = np.empty((2, t.size, 3))
    q_out = np.empty((t.size, nq))
    a, b = body.chains
    _simulate_pair(a.rot, a.pos, a.jtype, a.qindex, a.qref, a.site_pos, b.rot, b.pos, b.jtype, b.qindex, b.qref,
                   b.site_pos, q0, np.ascontiguousarray(x0), p_cp, np.ascontiguousarray(params.stiffness[0]),
                   np.ascontiguousarray(params.t_start[0]), np.ascontiguousarray(params.t_len[0]), t_all,
                   out_index, np.ascontiguousarray(body.admittance, dtype=float), body.q_lower, body.q_upper,
                   np.asarray(pmp.ke_n_per_m, dtype=float), float(pmp.rel_gain_max), float(pmp.rel_gain_min),
                   float(pmp.gate_max), float(pmp.max_joint_step_rad), tip, virt, q_out)
    return CoupledSimulation(t, virt, tip, q_out)
