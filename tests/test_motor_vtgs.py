"""VTGS (Eq. 6): elastic fields of the critical points gated by their own TBGs."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from shapeshaper.motor.tbg import tbg_gamma
from shapeshaper.motor.vtgs import virtual_trajectory


def _eq6_rhs(p_cp, k, t0, tl):
    def rhs(t, x):
        dx = np.zeros(3)
        for i in range(len(p_cp)):
            g = float(tbg_gamma(t, t0[i], tl[i]))
            if np.isfinite(g):  # a segment starts on a deadline: that field is done
                dx += g * k[i] * (p_cp[i] - x)
        return dx

    return rhs


def test_single_cp_reached_exactly_at_deadline_on_every_axis():
    t = np.linspace(0, 1.2, 3000)
    start = np.array([0.0, 0.32, 0.0])
    cp = np.array([[0.05, 0.30, -0.04]])
    v = virtual_trajectory(start, cp, [[2.0, 0.5, 7.0]], [0.2], [1.0], t)
    assert np.all(np.isfinite(v))
    k_dead = int(np.searchsorted(t, 1.2 - 1e-12))
    np.testing.assert_array_equal(v[k_dead:], np.broadcast_to(cp[0], v[k_dead:].shape))
    assert np.all(v[t <= 0.2] == start)  # gated: nothing moves before t_1
    d = np.abs(v - cp[0])
    assert np.all(np.diff(d, axis=0) <= 1e-15)  # monotone approach per axis


def test_equal_stiffness_gives_a_straight_line_and_unequal_bends_it():
    t = np.linspace(0, 1.0, 2000)
    start = np.zeros(3)
    cp = np.array([[0.1, 0.0, 0.06]])
    straight = virtual_trajectory(start, cp, [[3.0, 3.0, 3.0]], [0.0], [1.0], t)
    u = cp[0] / np.linalg.norm(cp[0])
    off_line = straight - np.outer(straight @ u, u)
    assert np.abs(off_line).max() < 1e-12
    bent = virtual_trajectory(start, cp, [[9.0, 1.0, 1.0]], [0.0], [1.0], t)
    off_line = bent - np.outer(bent @ u, u)
    assert np.abs(off_line).max() > 0.01
    np.testing.assert_allclose(bent[-1], cp[0], atol=1e-15)


def test_overlapping_fields_match_an_ode_solver():
    p_cp = np.array([[0.05, 0.0, 0.05], [0.1, 0.0, -0.02], [0.0, 0.0, -0.06]])
    k = np.array([[2.0, 1.0, 6.0], [5.0, 1.0, 1.5], [1.0, 1.0, 3.0]])
    t0 = np.array([0.0, 0.3, 0.6])
    tl = np.array([0.6, 0.6, 0.6])
    t = np.linspace(0, 1.2, 24001)
    v = virtual_trajectory(np.zeros(3), p_cp, k, t0, tl, t)
    # the solver cannot pass a deadline (gamma = inf): restart it there, on the deadline's CP,
    # where the terminal attractor puts the virtual point (t = 0.6 and 0.9)
    segments = [(0.0, 0.58, np.zeros(3), (0.2, 0.45, 0.55)), (0.6, 0.88, p_cp[0], (0.7, 0.85)),
                (0.9, 1.18, p_cp[1], (1.0, 1.1))]  # fmt: skip
    for t_a, t_b, x_a, t_eval in segments:
        ka = int(np.searchsorted(t, t_a))  # first sample at or after the deadline
        np.testing.assert_allclose(v[ka], x_a, atol=1e-15)
        sol = solve_ivp(_eq6_rhs(p_cp, k, t0, tl), (t[ka], t_b), x_a, method="Radau",
                        rtol=1e-10, atol=1e-13, dense_output=True)  # fmt: skip
        for te in t_eval:
            kk = int(np.argmin(np.abs(t - te)))
            np.testing.assert_allclose(v[kk], sol.sol(t[kk]), atol=2e-5)
    np.testing.assert_allclose(v[-1], p_cp[-1], atol=1e-15)


def test_any_number_of_cps_ends_on_the_last_one():
    rng = np.random.default_rng(3)
    n_cp = 9
    p_cp = rng.uniform(-0.1, 0.1, (n_cp, 3))
    k = rng.uniform(0.5, 9.0, (n_cp, 3))
    t0 = 0.2 * np.arange(n_cp)
    tl = np.full(n_cp, 0.35)
    t = np.linspace(0, t0[-1] + tl[-1], 5000)
    v = virtual_trajectory(np.zeros(3), p_cp, k, t0, tl, t)
    assert np.all(np.isfinite(v))
    np.testing.assert_allclose(v[-1], p_cp[-1], atol=1e-15)
    # each CP is passed close by around its deadline (the next field is then only starting)
    for i in range(n_cp - 1):
        kk = int(np.searchsorted(t, t0[i] + tl[i]))
        assert np.linalg.norm(v[kk] - p_cp[i]) < 0.04


def test_zero_stiffness_axis_does_not_move():
    t = np.linspace(0, 1, 500)
    v = virtual_trajectory([0.0, 0.32, 0.0], [[0.1, 0.5, 0.1]], [[1.0, 0.0, 1.0]], [0.0], [1.0], t)
    assert np.all(v[:, 1] == 0.32)
