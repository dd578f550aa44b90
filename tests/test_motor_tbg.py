"""TBG (Eq. B.1): minimum jerk, the terminal-attractor gain, and the safe integrated gains."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

from shapeshaper.motor.tbg import (
    step_log_gain,
    tbg_gamma,
    tbg_step_gain,
    tbg_step_log_gain,
    tbg_survival,
    tbg_xi,
)
from shapeshaper.profiles import minimum_jerk


def test_minimum_jerk_endpoints_and_symmetry():
    assert minimum_jerk(0.0) == 0.0 and minimum_jerk(1.0) == 1.0
    assert minimum_jerk(0.5) == pytest.approx(0.5)
    s = np.linspace(0, 1, 101)
    np.testing.assert_allclose(minimum_jerk(s) + minimum_jerk(1 - s), 1.0, atol=1e-14)
    assert np.all(np.diff(minimum_jerk(s)) >= 0)


@given(st.floats(0.0, 1.0), st.floats(0.05, 5.0), st.floats(-2.0, 2.0))
@settings(max_examples=200, deadline=None)
def test_survival_factored_equals_one_minus_polynomial(s, t_len, t_start):
    t = t_start + s * t_len
    poly = 1.0 - (6 * s**5 - 15 * s**4 + 10 * s**3)
    assert tbg_survival(t, t_start, t_len) == pytest.approx(poly, abs=1e-12)
    assert tbg_xi(t, t_start, t_len) == pytest.approx(1.0 - poly, abs=1e-12)


def test_gamma_matches_xi_dot_over_one_minus_xi_by_finite_differences():
    t0, tl = 0.3, 1.7
    t = np.linspace(t0 + 0.01, t0 + tl - 0.05, 50)
    h = 1e-6
    xi_dot = (tbg_xi(t + h, t0, tl) - tbg_xi(t - h, t0, tl)) / (2 * h)
    np.testing.assert_allclose(tbg_gamma(t, t0, tl), xi_dot / (1 - tbg_xi(t, t0, tl)), rtol=1e-6)
    # near the deadline gamma ~ 3 / (T - t)
    assert tbg_gamma(t0 + tl - 1e-6, t0, tl) == pytest.approx(3.0 / 1e-6, rel=1e-4)


def test_gamma_gated_outside_window_and_infinite_only_at_deadline():
    t0, tl = 1.0, 0.5
    assert tbg_gamma(0.99, t0, tl) == 0.0
    assert tbg_gamma(1.51, t0, tl) == 0.0
    assert tbg_gamma(1.0, t0, tl) == 0.0
    assert math.isinf(tbg_gamma(1.5, t0, tl))
    g = tbg_gamma(np.linspace(0, 3, 3001), t0, tl)  # no RuntimeWarning (errors in this suite)
    assert np.sum(~np.isfinite(g)) == 1


def test_integrated_gain_equals_quadrature_of_gamma():
    t0, tl = 0.2, 1.0
    for a, b in [(0.1, 0.5), (0.3, 0.9), (0.5, 1.15)]:
        ref, _ = quad(lambda t: float(tbg_gamma(t, t0, tl)), max(a, t0), b, epsabs=1e-13, epsrel=1e-12)
        assert step_log_gain(a, b, t0, tl) == pytest.approx(ref, rel=1e-9)
    assert step_log_gain(0.0, 0.1, t0, tl) == 0.0  # before the window
    assert step_log_gain(1.3, 1.4, t0, tl) == 0.0  # after the deadline
    assert math.isinf(step_log_gain(1.1, 1.25, t0, tl))  # the deadline step


@pytest.mark.parametrize("stiffness", [0.3, 1.0, 4.0])
def test_exact_flow_follows_eq_b8_and_an_ode_solver(stiffness):
    """z(t) = z0 (1 - xi)^K (Eq. B.8): our steps reproduce it and a tight ODE solve."""
    t0, tl, n = 0.0, 1.0, 7500
    t = np.linspace(0, tl, n)
    g = tbg_step_log_gain(t, t0, tl)
    z = np.empty(n)
    z[0] = 0.1
    for k in range(n - 1):
        z[k + 1] = z[k] * math.exp(-stiffness * g[k])
    assert np.all(np.isfinite(z)) and z[-1] == 0.0
    np.testing.assert_allclose(z[:-1], 0.1 * tbg_survival(t[:-1], t0, tl) ** stiffness, rtol=1e-9, atol=1e-15)
    t_end = 0.95
    sol = solve_ivp(
        lambda tt, y: -stiffness * float(tbg_gamma(tt, t0, tl)) * y, (0, t_end), [0.1],
        method="Radau", rtol=1e-11, atol=1e-14, dense_output=True,
    )  # fmt: skip
    k = int(np.searchsorted(t, t_end)) - 1
    assert z[k] == pytest.approx(sol.sol(t[k])[0], rel=1e-6)


def test_discrete_gains_finite_bounded_and_reach_one_over_dt_at_deadline():
    n = 7500
    t = np.linspace(0, 1.0, n)
    dt = t[1] - t[0]
    gd = tbg_step_gain(t, 0.0, 1.0)
    assert np.all(np.isfinite(gd)) and np.all(gd >= 0) and np.all(gd <= 1.0 / dt * (1 + 1e-12))
    assert gd[-1] == pytest.approx(1.0 / dt)
    # the continuous gain times dt reaches ~1 and beyond at the last samples: explicit Euler unsafe
    assert float(tbg_gamma(t[-2], 0.0, 1.0)) * dt > 0.9


def test_nonpositive_duration_rejected():
    with pytest.raises(ValueError):
        tbg_xi(0.5, 0.0, 0.0)
