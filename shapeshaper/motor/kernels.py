"""Numba kernels: forward kinematics + 3 x n position Jacobian, and the batched mental simulation.

Everything here is compiled with ``cache=True``; the simulation runs ``prange`` over candidates,
each candidate on its own, so a batch gives bit-for-bit the results of one-at-a-time calls.
The equations live in their own modules (TBG: :mod:`~shapeshaper.motor.tbg`, VTGS:
:mod:`~shapeshaper.motor.vtgs`, PMP: :mod:`~shapeshaper.motor.pmp` documents the scheme coded in
:func:`pmp_step`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from shapeshaper.motor.tbg import log_survival
from shapeshaper.motor.vtgs import vtgs_step

__all__ = ["carried_log_gain", "fk_jac", "fk_jac_batch", "dls_track", "pmp_step", "simulate_batch", "GAIN_DOWN",
           "GAIN_UP", "ERR_FLOOR_M"]

GAIN_DOWN = 0.5
"""Factor on the PMP gain bound after a step that did not reduce the (Ke-weighted) tip error."""
GAIN_UP = 1.1
"""Factor on the PMP gain bound after a step that did (up to ``rel_gain_max``)."""
ERR_FLOOR_M = 1e-8
"""Tip-error changes below this (m) are round-off, not a failed step."""


@njit(cache=True, inline="always")
def _ke_err2(x, p, ke):
    d0 = x[0] - p[0]
    d1 = x[1] - p[1]
    d2 = x[2] - p[2]
    return ke[0] * d0 * d0 + ke[1] * d1 * d1 + ke[2] * d2 * d2


@njit(cache=True, inline="always")
def carried_log_gain(s_a: float, s_b: float, ls_a: float) -> tuple[float, float]:
    """:func:`~shapeshaper.motor.tbg.step_log_gain` over a step from phase ``s_a`` to ``s_b`` of one
    TBG, with ``ls_a`` = ln(1 - xi(s_a)) carried from the previous step (each step's end is the
    next one's start, so each value is computed once): (integrated gain, ln(1 - xi(s_b)))."""
    if s_b <= 0.0:
        return 0.0, 0.0
    if s_a >= 1.0:
        return 0.0, -math.inf
    if s_b >= 1.0:
        return math.inf, -math.inf
    ls_b = log_survival(s_b)
    return ls_a - ls_b, ls_b


@njit(cache=True)
def fk_jac(q, rot, pos, jtype, qindex, qref, site_pos, p_out, jac_out, wp, wa):
    """Site position ``p_out`` (3,) and position Jacobian ``jac_out`` (3, nq) at ``q`` (nq,).

    ``wp``, ``wa``: (n_chain, 3) work arrays (joint anchors and axes in the world).
    """
    r00 = 1.0
    r01 = 0.0
    r02 = 0.0
    r10 = 0.0
    r11 = 1.0
    r12 = 0.0
    r20 = 0.0
    r21 = 0.0
    r22 = 1.0
    px = 0.0
    py = 0.0
    pz = 0.0
    n = rot.shape[0]
    for k in range(n):
        tx = pos[k, 0]
        ty = pos[k, 1]
        tz = pos[k, 2]
        px += r00 * tx + r01 * ty + r02 * tz
        py += r10 * tx + r11 * ty + r12 * tz
        pz += r20 * tx + r21 * ty + r22 * tz
        a = rot[k]
        n00 = r00 * a[0, 0] + r01 * a[1, 0] + r02 * a[2, 0]
        n01 = r00 * a[0, 1] + r01 * a[1, 1] + r02 * a[2, 1]
        n02 = r00 * a[0, 2] + r01 * a[1, 2] + r02 * a[2, 2]
        n10 = r10 * a[0, 0] + r11 * a[1, 0] + r12 * a[2, 0]
        n11 = r10 * a[0, 1] + r11 * a[1, 1] + r12 * a[2, 1]
        n12 = r10 * a[0, 2] + r11 * a[1, 2] + r12 * a[2, 2]
        n20 = r20 * a[0, 0] + r21 * a[1, 0] + r22 * a[2, 0]
        n21 = r20 * a[0, 1] + r21 * a[1, 1] + r22 * a[2, 1]
        n22 = r20 * a[0, 2] + r21 * a[1, 2] + r22 * a[2, 2]
        wa[k, 0] = n02
        wa[k, 1] = n12
        wa[k, 2] = n22
        wp[k, 0] = px
        wp[k, 1] = py
        wp[k, 2] = pz
        th = q[qindex[k]] - qref[k]
        if jtype[k] == 0:  # hinge about local z: R <- R Rz(th)
            c = math.cos(th)
            s = math.sin(th)
            r00 = c * n00 + s * n01
            r01 = -s * n00 + c * n01
            r10 = c * n10 + s * n11
            r11 = -s * n10 + c * n11
            r20 = c * n20 + s * n21
            r21 = -s * n20 + c * n21
        else:  # slide along local z
            px += n02 * th
            py += n12 * th
            pz += n22 * th
            r00 = n00
            r01 = n01
            r10 = n10
            r11 = n11
            r20 = n20
            r21 = n21
        r02 = n02
        r12 = n12
        r22 = n22
    sx = site_pos[0]
    sy = site_pos[1]
    sz = site_pos[2]
    px += r00 * sx + r01 * sy + r02 * sz
    py += r10 * sx + r11 * sy + r12 * sz
    pz += r20 * sx + r21 * sy + r22 * sz
    p_out[0] = px
    p_out[1] = py
    p_out[2] = pz
    for k in range(n):
        c = qindex[k]
        ax = wa[k, 0]
        ay = wa[k, 1]
        az = wa[k, 2]
        if jtype[k] == 0:
            dx = px - wp[k, 0]
            dy = py - wp[k, 1]
            dz = pz - wp[k, 2]
            jac_out[0, c] = ay * dz - az * dy
            jac_out[1, c] = az * dx - ax * dz
            jac_out[2, c] = ax * dy - ay * dx
        else:
            jac_out[0, c] = ax
            jac_out[1, c] = ay
            jac_out[2, c] = az


@njit(cache=True)
def fk_jac_batch(q, rot, pos, jtype, qindex, qref, site_pos, p_out, jac_out):
    """:func:`fk_jac` over rows of ``q`` (m, nq) -> ``p_out`` (m, 3), ``jac_out`` (m, 3, nq)."""
    n = rot.shape[0]
    wp = np.empty((n, 3))
    wa = np.empty((n, 3))
    for i in range(q.shape[0]):
        fk_jac(q[i], rot, pos, jtype, qindex, qref, site_pos, p_out[i], jac_out[i], wp, wa)


@njit(cache=True)
def dls_track(q0, p_cmd, free, damping, tol, q_lo, q_hi, rot, pos, jtype, qindex, qref, site_pos, q_out):
    """Damped-least-squares steps of the site toward the points ``p_cmd`` (k, 3), one per row.

    Each step starts from the previous one's joints (the first from ``q0``), moves only the
    joints ``free`` (nq,) marks, by ``dq = J^T (J J^T + damping I)^-1 (p_cmd[i] - p(q))`` (``J``
    the site's position Jacobian with the other joints' columns zeroed), and clips to
    ``[q_lo, q_hi]``; rows go to ``q_out`` (k, nq). Stops before a step whose error is below
    ``tol`` (m; 0: never). Returns the number of steps taken.
    """
    nq = q0.shape[0]
    n = rot.shape[0]
    wp = np.empty((n, 3))
    wa = np.empty((n, 3))
    p = np.empty(3)
    jac = np.zeros((3, nq))
    q = q0.copy()
    for i in range(p_cmd.shape[0]):
        jac[:] = 0.0
        fk_jac(q, rot, pos, jtype, qindex, qref, site_pos, p, jac, wp, wa)
        e0 = p_cmd[i, 0] - p[0]
        e1 = p_cmd[i, 1] - p[1]
        e2 = p_cmd[i, 2] - p[2]
        if math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) < tol:
            return i
        for j in range(nq):
            if not free[j]:
                jac[0, j] = 0.0
                jac[1, j] = 0.0
                jac[2, j] = 0.0
        # A = J J^T + damping I (symmetric positive definite): Cholesky A = L L^T
        a00 = damping
        a10 = 0.0
        a11 = damping
        a20 = 0.0
        a21 = 0.0
        a22 = damping
        for j in range(nq):
            x = jac[0, j]
            y = jac[1, j]
            z = jac[2, j]
            a00 += x * x
            a10 += y * x
            a11 += y * y
            a20 += z * x
            a21 += z * y
            a22 += z * z
        l00 = math.sqrt(a00)
        l10 = a10 / l00
        l20 = a20 / l00
        l11 = math.sqrt(a11 - l10 * l10)
        l21 = (a21 - l20 * l10) / l11
        l22 = math.sqrt(a22 - l20 * l20 - l21 * l21)
        y0 = e0 / l00
        y1 = (e1 - l10 * y0) / l11
        y2 = (e2 - l20 * y0 - l21 * y1) / l22
        x2 = y2 / l22
        x1 = (y1 - l21 * x2) / l11
        x0 = (y0 - l10 * x1 - l20 * x2) / l00
        for j in range(nq):
            v = q[j] + jac[0, j] * x0 + jac[1, j] * x1 + jac[2, j] * x2
            q[j] = min(max(v, q_lo[j]), q_hi[j])
            q_out[i, j] = q[j]
    return p_cmd.shape[0]


@njit(cache=True)
def pmp_step(q, p, jac, x_target, h, adm, q_lo, q_hi, ke, rel_gain_max, margin, w_min, k_rep, dq_max, dq, aeff, bvec):
    """One linearly implicit PMP step (Appendix C) in the TBG's integrated time ``h``; in place.

    Solves ``(I + h A J^T Ke J) dq = h A (J^T Ke e) + b`` with ``e = x_target - p``, through the
    3 x 3 system ``(I + h J A J^T Ke) y = e - J b``, ``dq = b + h A J^T Ke y``. ``A`` is the
    admittance, lowered for joints moving into their limit margin (previous ``dq`` gives the
    direction); ``b`` a bounded repulsion out of the margin. ``dq`` (in: previous step, out: this
    step) is capped at ``dq_max`` per joint (uniform scaling); ``q`` ends clamped to the limits.
    """
    nq = q.shape[0]
    ex = x_target[0] - p[0]
    ey = x_target[1] - p[1]
    ez = x_target[2] - p[2]
    frac = -math.expm1(-k_rep * min(h, 1.0))
    for j in range(nq):
        aj = adm[j]
        bj = 0.0
        lo = q_lo[j]
        hi = q_hi[j]
        if math.isfinite(lo) and math.isfinite(hi) and margin > 0.0:
            m = margin * (hi - lo)
            d_lo = q[j] - lo
            d_hi = hi - q[j]
            if d_lo < m:
                if dq[j] < 0.0:
                    r = d_lo / m
                    aj *= max(w_min, r * r)
                bj = frac * (m - d_lo)
            elif d_hi < m:
                if dq[j] > 0.0:
                    r = d_hi / m
                    aj *= max(w_min, r * r)
                bj = -frac * (m - d_hi)
        aeff[j] = aj
        bvec[j] = bj
    # M = J A J^T (symmetric), rhs = e - J b
    m00 = 0.0
    m01 = 0.0
    m02 = 0.0
    m11 = 0.0
    m12 = 0.0
    m22 = 0.0
    for j in range(nq):
        a = aeff[j]
        j0 = jac[0, j]
        j1 = jac[1, j]
        j2 = jac[2, j]
        m00 += a * j0 * j0
        m01 += a * j0 * j1
        m02 += a * j0 * j2
        m11 += a * j1 * j1
        m12 += a * j1 * j2
        m22 += a * j2 * j2
        bj = bvec[j]
        ex -= j0 * bj
        ey -= j1 * bj
        ez -= j2 * bj
    # bounded gain: h Ke trace(J A J^T) <= rel_gain_max (a damping floor relative to the chain)
    tr = ke[0] * m00 + ke[1] * m11 + ke[2] * m22
    if h * tr > rel_gain_max:
        h = rel_gain_max / tr
    k0 = ke[0] * h
    k1 = ke[1] * h
    k2 = ke[2] * h
    s00 = 1.0 + m00 * k0
    s01 = m01 * k1
    s02 = m02 * k2
    s10 = m01 * k0
    s11 = 1.0 + m11 * k1
    s12 = m12 * k2
    s20 = m02 * k0
    s21 = m12 * k1
    s22 = 1.0 + m22 * k2
    c00 = s11 * s22 - s12 * s21
    c01 = s02 * s21 - s01 * s22
    c02 = s01 * s12 - s02 * s11
    c10 = s12 * s20 - s10 * s22
    c11 = s00 * s22 - s02 * s20
    c12 = s02 * s10 - s00 * s12
    c20 = s10 * s21 - s11 * s20
    c21 = s01 * s20 - s00 * s21
    c22 = s00 * s11 - s01 * s10
    det = s00 * c00 + s01 * c10 + s02 * c20
    y0 = (c00 * ex + c01 * ey + c02 * ez) / det
    y1 = (c10 * ex + c11 * ey + c12 * ez) / det
    y2 = (c20 * ex + c21 * ey + c22 * ez) / det
    f0 = k0 * y0
    f1 = k1 * y1
    f2 = k2 * y2
    big = 0.0
    for j in range(nq):
        d = bvec[j] + aeff[j] * (jac[0, j] * f0 + jac[1, j] * f1 + jac[2, j] * f2)
        dq[j] = d
        if abs(d) > big:
            big = abs(d)
    scale = 1.0
    if big > dq_max:
        scale = dq_max / big
    for j in range(nq):
        qn = q[j] + dq[j] * scale
        if qn < q_lo[j]:
            qn = q_lo[j]
        elif qn > q_hi[j]:
            qn = q_hi[j]
        dq[j] = qn - q[j]
        q[j] = qn


@njit(cache=True)
def _first_step(t, t_start, t_len, opening):
    """The first step ``f`` of the grid ``t`` on which a TBG window ``[t_start, t_start + t_len]``
    has opened (``opening``: its phase at the step's end is > 0) or closed (its phase at the
    step's start is >= 1), as :func:`carried_log_gain` decides it; ``t.size - 1`` if none."""
    lo = 0
    hi = t.shape[0] - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if opening:
            done = (t[mid + 1] - t_start) / t_len > 0.0
        else:
            done = (t[mid] - t_start) / t_len >= 1.0
        if done:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True, parallel=True)
def simulate_batch(
    rot,
    pos,
    jtype,
    qindex,
    qref,
    site_pos,
    q0,
    x_start,
    p_cp,
    stiffness,
    t_start,
    t_len,
    t,
    out_index,
    adm,
    q_lo,
    q_hi,
    ke,
    rel_gain_max,
    rel_gain_min,
    gate_max,
    margin,
    w_min,
    k_rep,
    dq_max,
    store_q,
    store_gain,
    out_tip,
    out_virtual,
    out_q,
    out_gain,
    out_q_final,
):
    """VTGS (master) and PMP (slave) together, for every candidate (prange), over ``t`` (n,).

    The VTGS advances on every step of ``t``; the PMP relaxes toward it at the samples
    ``out_index`` (increasing indices into ``t``, first 0, last ``n - 1``), once per interval,
    with the interval's integrated gain. Outputs are at those samples (m = ``out_index.size``).
    Shapes: ``q0`` (B, nq), ``x_start`` (B, 3), ``p_cp`` (B, n_cp, 3), ``stiffness`` (B, n_cp, 3),
    ``t_start``/``t_len`` (B, n_cp); outputs ``out_tip``/``out_virtual`` (B, m, 3), ``out_q``
    (B, m, nq) if ``store_q``, ``out_gain`` (B, m, n_cp) if ``store_gain`` (the bounded discrete
    TBG gain of the interval ending at each output sample), ``out_q_final`` (B, nq). ``dq_max`` is
    per step of ``t`` (an interval of ``r`` steps may move a joint ``r dq_max``).
    """
    n_batch = q0.shape[0]
    nq = q0.shape[1]
    n_cp = p_cp.shape[1]
    n_out = out_index.shape[0]
    n_chain = rot.shape[0]
    for b in prange(n_batch):
        q = q0[b].copy()
        x = x_start[b].copy()
        p = np.empty(3)
        jac = np.zeros((3, nq))
        wp = np.empty((n_chain, 3))
        wa = np.empty((n_chain, 3))
        g = np.empty(n_cp)
        g_sum = np.empty(n_cp)
        # ln(1 - xi) of every TBG at the step's start: each step's end is the next one's start,
        # so each value is computed once (what step_log_gain computes, without the repeat)
        ls_a = np.empty(n_cp)
        for i in range(n_cp):
            ls_a[i] = log_survival((t[0] - t_start[b, i]) / t_len[b, i])
        # each TBG's window in steps of ``t``: it pulls on the steps [first, end) (before them
        # its integrated gain is 0, after them too; carried_log_gain's own tests, found by
        # bisection since both phases grow with the step), so a step visits only those
        first = np.empty(n_cp, np.int64)
        end = np.empty(n_cp, np.int64)
        for i in range(n_cp):
            first[i] = _first_step(t, t_start[b, i], t_len[b, i], True)
            end[i] = _first_step(t, t_start[b, i], t_len[b, i], False)
        act = np.empty(n_cp, np.int64)
        dq = np.zeros(nq)
        aeff = np.empty(nq)
        bvec = np.empty(nq)
        pcp = p_cp[b]
        rel_cur = rel_gain_max
        err_floor = ERR_FLOOR_M * ERR_FLOOR_M * (ke[0] + ke[1] + ke[2])
        kk = stiffness[b]
        fk_jac(q, rot, pos, jtype, qindex, qref, site_pos, p, jac, wp, wa)
        out_tip[b, 0] = p
        out_virtual[b, 0] = x
        if store_q:
            out_q[b, 0] = q
        if store_gain:
            for i in range(n_cp):
                out_gain[b, 0, i] = 0.0
        for k in range(n_out - 1):
            f0 = out_index[k]
            f1 = out_index[k + 1]
            hsum = 0.0
            dead = False
            for i in range(n_cp):
                g_sum[i] = 0.0
            n_act = 0  # the TBGs whose window meets this interval's steps, in index order
            for i in range(n_cp):
                if first[i] < f1 and end[i] > f0:
                    act[n_act] = i
                    n_act += 1
            for f in range(f0, f1):
                ta = t[f]
                tb = t[f + 1]
                for a in range(n_act):
                    i = act[a]
                    if f < first[i] or f >= end[i]:
                        g[i] = 0.0
                        continue
                    t0 = t_start[b, i]
                    tl = t_len[b, i]
                    s_a = (ta - t0) / tl
                    s_b = (tb - t0) / tl
                    gi, ls_b = carried_log_gain(s_a, s_b, ls_a[i])
                    ls_a[i] = ls_b
                    g[i] = gi
                    g_sum[i] += gi
                    if gi == math.inf:
                        dead = True
                    else:
                        hsum += gi
                vtgs_step(x, pcp, kk, g, act, n_act)
            if store_gain:
                dt = t[f1] - t[f0]
                for i in range(n_cp):
                    out_gain[b, k + 1, i] = -math.expm1(-g_sum[i]) / dt
            h = gate_max if dead else min(hsum, gate_max)
            if h > 0.0:
                e_old = _ke_err2(x, p, ke)
                pmp_step(q, p, jac, x, h, adm, q_lo, q_hi, ke, rel_cur, margin, w_min, k_rep, dq_max * (f1 - f0),
                         dq, aeff, bvec)
                fk_jac(q, rot, pos, jtype, qindex, qref, site_pos, p, jac, wp, wa)
                # Levenberg-Marquardt-like trust: the step did not bring the tip closer to the
                # target it aimed at (large residual, curved chain) -> halve the gain bound.
                if _ke_err2(x, p, ke) > e_old * (1.0 + 1e-9) + err_floor:
                    rel_cur = max(rel_cur * GAIN_DOWN, rel_gain_min)
                else:
                    rel_cur = min(rel_cur * GAIN_UP, rel_gain_max)
            out_tip[b, k + 1] = p
            out_virtual[b, k + 1] = x
            if store_q:
                out_q[b, k + 1] = q
        out_q_final[b] = q
