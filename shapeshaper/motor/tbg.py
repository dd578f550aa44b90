"""Time base generator (TBG) and terminal-attractor gain (Appendix B, Eq. B.1).

A minimum-jerk time base ``xi(t) = 6 s^5 - 15 s^4 + 10 s^3`` (:func:`shapeshaper.profiles.minimum_jerk`)
with ``s = (t - t_i) / T_i`` and the gain ``gamma(t) = xi_dot / (1 - xi)``, gated to the window
``[t_i, t_i + T_i]`` (zero outside).
Times are in the imagined movement's time unit (seconds of mental time); gains in 1/time unit.

Numerically safe scheme
-----------------------
``gamma`` diverges at the deadline (about ``3 / (T - t)``; at 7500 samples ``gamma * dt`` reaches 1
at the second-to-last sample and 3 at the last), so no integrator in this package ever multiplies
``gamma`` by ``dt``. Instead the integral of the gain over a step is used in closed form:

    G_k = integral_{t_k}^{t_{k+1}} gamma dt = ln(1 - xi(t_k)) - ln(1 - xi(t_{k+1})),

with the survival ``1 - xi`` evaluated in its factored form ``(1 - s)^3 (1 + 3 s + 6 s^2)`` (no
cancellation near ``s = 1``). For an attractor ``dx/dt = gamma K (x* - x)`` the exact step is
``x* - x_{k+1} = (x* - x_k) exp(-K G_k) = (x* - x_k) r_k^K`` with the survival ratio
``r_k = (1 - xi(t_{k+1})) / (1 - xi(t_k))`` in ``[0, 1]``: at the deadline step ``r_k = 0`` and the
state lands exactly on the target (Eq. B.8, ``z = z0 (1 - xi)^lambda``), with no NaN and no blow-up.
:func:`tbg_step_gain` reports the bounded discrete gain ``(1 - r_k) / dt`` (the gain an explicit
Euler step would need to reproduce that exact unit-stiffness flow; at most ``1 / dt``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from shapeshaper.errors import InvalidArgumentError

__all__ = [
    "tbg_xi",
    "tbg_gamma",
    "tbg_survival",
    "tbg_step_log_gain",
    "tbg_step_gain",
    "survival",
    "log_survival",
    "step_log_gain",
]


# --- scalar kernels (used by the numba simulator and by the numpy wrappers below) -------------


@njit(cache=True, inline="always")
def survival(s: float) -> float:
    """``1 - xi(s)`` of the minimum-jerk TBG (Eq. B.1), factored: ``(1-s)^3 (1 + 3s + 6s^2)``.

    1 before the window (``s <= 0``), 0 after it (``s >= 1``).
    """
    if s <= 0.0:
        return 1.0
    if s >= 1.0:
        return 0.0
    u = 1.0 - s
    return u * u * u * (1.0 + 3.0 * s + 6.0 * s * s)


@njit(cache=True, inline="always")
def log_survival(s: float) -> float:
    """``ln(1 - xi(s))``; ``-inf`` from the deadline on (``s >= 1``), 0 before the window."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return -math.inf
    return 3.0 * math.log1p(-s) + math.log(1.0 + 3.0 * s + 6.0 * s * s)


@njit(cache=True, inline="always")
def step_log_gain(t_a: float, t_b: float, t_start: float, t_len: float) -> float:
    """Integral of ``gamma`` over ``[t_a, t_b]`` for the TBG window ``[t_start, t_start + t_len]``.

    Returns ``ln(1 - xi(t_a)) - ln(1 - xi(t_b))`` >= 0; ``+inf`` when the deadline falls in
    ``(t_a, t_b]``; 0 when the step does not overlap the window (or the deadline already passed).
    """
    s_a = (t_a - t_start) / t_len
    s_b = (t_b - t_start) / t_len
    if s_b <= 0.0 or s_a >= 1.0:
        return 0.0
    if s_b >= 1.0:
        return math.inf
    return log_survival(s_a) - log_survival(s_b)


# --- numpy API ------------------------------------------------------------------------------


def _s(t, t_start, t_len):
    t_len = np.asarray(t_len, dtype=float)
    if np.any(t_len <= 0.0):
        raise InvalidArgumentError("TBG duration T must be > 0")
    return (np.asarray(t, dtype=float) - t_start) / t_len


def tbg_survival(t, t_start, t_len):
    """``1 - xi(t)`` (Eq. B.1), accurate near the deadline; 1 before the window, 0 after."""
    s = np.clip(_s(t, t_start, t_len), 0.0, 1.0)
    u = 1.0 - s
    return u * u * u * (1.0 + 3.0 * s + 6.0 * s * s)


def tbg_xi(t, t_start, t_len):
    """TBG ``xi(t)`` in [0, 1] (Eq. B.1): 0 before ``t_start``, 1 from the deadline on."""
    return 1.0 - tbg_survival(t, t_start, t_len)


def tbg_gamma(t, t_start, t_len):
    """Terminal-attractor gain ``gamma = xi_dot / (1 - xi)`` (Eq. B.1), 1/time unit.

    Simplified exactly to ``30 s^2 / (T (1 - s)(1 + 3 s + 6 s^2))`` inside the window; 0 outside
    ``[t_start, t_start + T]``; ``+inf`` exactly at the deadline (the continuous gain diverges there:
    integrate with :func:`tbg_step_log_gain`, never with ``gamma * dt``).
    """
    s = _s(t, t_start, t_len)
    t_len = np.asarray(t_len, dtype=float)
    inside = (s >= 0.0) & (s < 1.0)
    sc = np.where(inside, s, 0.5)
    g = 30.0 * sc * sc / (t_len * (1.0 - sc) * (1.0 + 3.0 * sc + 6.0 * sc * sc))
    return np.where(inside, g, np.where(s == 1.0, np.inf, 0.0))


def tbg_step_log_gain(t, t_start, t_len):
    """Integrated gains ``G_k`` over the steps of the time grid ``t`` (n,) -> (n - 1,).

    ``G_k = ln(1 - xi(t_k)) - ln(1 - xi(t_{k+1}))``; ``+inf`` on the step that contains the deadline.
    """
    t = np.asarray(t, dtype=float)
    if float(t_len) <= 0.0:
        raise InvalidArgumentError("TBG duration T must be > 0")
    return np.array(
        [step_log_gain(t[k], t[k + 1], float(t_start), float(t_len)) for k in range(t.size - 1)]
    )


def tbg_step_gain(t, t_start, t_len):
    """Bounded discrete gains ``(1 - r_k) / dt_k`` over the steps of ``t`` (n,) -> (n - 1,).

    ``r_k = exp(-G_k)`` is the survival ratio of the step; the result is finite everywhere,
    at most ``1 / dt_k``, and equals ``1 / dt_k`` on the step that reaches the deadline.
    """
    t = np.asarray(t, dtype=float)
    g = tbg_step_log_gain(t, t_start, t_len)
    return -np.expm1(-g) / np.diff(t)
