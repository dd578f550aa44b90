"""Virtual trajectory generation system, VTGS (Sect. 4.2.1, Eq. 6).

Each critical point ``i`` pulls the virtual point ``x`` with an elastic field of diagonal stiffness
``K_i = diag(Kxx, Kyy, Kzz)``, gated by its own TBG (``t_i``, ``T_i``):

    dx/dt = sum_i gamma_i(t) K_i (x_CPi - x)                                          (Eq. 6)

Integration: per axis the field is linear in ``x``, ``dx/dt = b(t) - a(t) x``. Over a step the
integrated gains ``G_i`` (:func:`shapeshaper.motor.tbg.step_log_gain`) give the exponential update

    a = sum_i G_i K_i,   x_bar = sum_i G_i K_i x_CPi / a,   x' = x_bar + (x - x_bar) exp(-a),

exact for one active critical point (and whenever the active gains stay proportional within the
step). On the step that holds a deadline (``G_i = +inf``) the axis lands on that critical point
(``K``-weighted mean if several deadlines share the step). No ``gamma * dt`` is ever formed.
Positions in m (world frame), stiffness dimensionless (1/time-unit per unit gain), times in the
mental time unit.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from shapeshaper.motor.tbg import step_log_gain

__all__ = ["vtgs_step", "virtual_trajectory"]


@njit(cache=True)
def vtgs_step(x, p_cp, stiffness, log_gain, idx=None, n_idx=0):
    """Advance the virtual point ``x`` (3,) in place by one step of Eq. 6.

    Args:
        x: virtual point, m (3,), updated in place.
        p_cp: critical points, m (n_cp, 3).
        stiffness: per-CP diagonal stiffness (Kxx, Kyy, Kzz) (n_cp, 3), >= 0.
        log_gain: integrated TBG gains of the step ``G_i`` (n_cp,), ``+inf`` at a deadline.
        idx, n_idx: the critical points ``idx[:n_idx]`` (increasing) alone, when the others' gains
            are 0 on this step (the same sums in the same order, so the same result); default all.
    """
    n = p_cp.shape[0] if idx is None else n_idx
    for ax in range(3):
        a = 0.0
        ab = 0.0
        k_dead = 0.0
        kx_dead = 0.0
        for j in range(n):
            i = j if idx is None else idx[j]
            g = log_gain[i]
            if g <= 0.0:
                continue
            k = stiffness[i, ax]
            if k <= 0.0:
                continue
            if g == math.inf:
                k_dead += k
                kx_dead += k * p_cp[i, ax]
            else:
                a += g * k
                ab += g * k * p_cp[i, ax]
        if k_dead > 0.0:
            x[ax] = kx_dead / k_dead
        elif a > 0.0:
            xb = ab / a
            x[ax] = xb + (x[ax] - xb) * math.exp(-a)


def virtual_trajectory(p_start_world, p_cp_world, stiffness, t_start, t_len, t):
    """Integrate Eq. 6 from ``p_start_world`` over the time grid ``t`` (one candidate).

    Args:
        p_start_world: start of the virtual trajectory, m (3,).
        p_cp_world: critical points, m (n_cp, 3).
        stiffness: (n_cp, 3) diagonal stiffness per critical point.
        t_start, t_len: (n_cp,) TBG activation times and durations.
        t: (n,) sample times (increasing).

    Returns:
        (n, 3) virtual trajectory, m; row 0 is the start point.
    """
    p_cp = np.ascontiguousarray(p_cp_world, dtype=float).reshape(-1, 3)
    k = np.ascontiguousarray(stiffness, dtype=float).reshape(-1, 3)
    t0 = np.asarray(t_start, dtype=float).reshape(-1)
    tl = np.asarray(t_len, dtype=float).reshape(-1)
    t = np.asarray(t, dtype=float)
    x = np.array(p_start_world, dtype=float).reshape(3).copy()
    out = np.empty((t.size, 3))
    out[0] = x
    g = np.empty(p_cp.shape[0])
    for kk in range(t.size - 1):
        for i in range(p_cp.shape[0]):
            g[i] = step_log_gain(t[kk], t[kk + 1], t0[i], tl[i])
        vtgs_step(x, p_cp, k, g)
        out[kk + 1] = x
    return out
