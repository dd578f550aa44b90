"""Levenberg-Marquardt (:func:`shapeshaper.linalg.levenberg_marquardt`) against scipy's MINPACK
fit and against known minima; the square-pixel camera's decomposition helpers against scipy."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from shapeshaper.linalg import forward_difference_jacobian, levenberg_marquardt
from shapeshaper.vision.dlt import project, solve_dlt
from shapeshaper.vision.gaze import _rotation, _rq


def _rosenbrock(x):
    return np.array([10.0 * (x[1] - x[0] ** 2), 1.0 - x[0]])


def test_the_rosenbrock_valley_is_followed_to_its_minimum():
    fit = levenberg_marquardt(_rosenbrock, np.array([-1.2, 1.0]))
    assert fit.converged
    assert np.allclose(fit.x, [1.0, 1.0], atol=1e-10)


def test_an_exponential_fit_recovers_its_parameters_from_exact_data():
    t = np.linspace(0.0, 3.0, 40)
    truth = np.array([2.5, -1.3, 0.4])

    def residual(x):
        return x[0] * np.exp(x[1] * t) + x[2] - (truth[0] * np.exp(truth[1] * t) + truth[2])

    fit = levenberg_marquardt(residual, np.array([1.0, 0.0, 0.0]))
    assert np.allclose(fit.x, truth, atol=1e-9)
    assert np.abs(fit.fun).max() < 1e-9


def test_the_forward_difference_jacobian_matches_the_analytic_one():
    x = np.array([0.3, -0.7])
    J = forward_difference_jacobian(_rosenbrock)(x)
    analytic = np.array([[-20.0 * x[0], 10.0], [-1.0, 0.0]])
    assert np.allclose(J, analytic, atol=1e-6)


def _dlt_data(seed: int):
    rng = np.random.default_rng(seed)
    L_true = np.array([-550.0, 120.0, -40.0, 60.0, -30.0, -90.0, 560.0, 20.0, 0.2, -3.1, 0.3])
    X = rng.uniform([-0.3, 0.1, -0.15], [0.0, 0.3, 0.05], (120, 3))
    uv = project(L_true, X) + rng.normal(0.0, 0.4, (120, 2))
    return X, uv


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_dlt_refinement_reaches_scipys_minimum_or_lower(seed):
    """The same reprojection problem solved by MINPACK's LM (scipy, its default tolerances): our
    parameters reproject within 1e-6 px of its and cost no more."""
    X, uv = _dlt_data(seed)
    L0 = solve_dlt(X, uv, refine=False).L

    def residual(L):
        return (project(L, X) - uv).ravel()

    ours = levenberg_marquardt(residual, L0)
    ref = least_squares(residual, L0, method="lm", x_scale="jac")
    assert ours.converged
    assert np.abs(project(ours.x, X) - project(ref.x, X)).max() < 1e-6
    assert ours.fun @ ours.fun <= ref.fun @ ref.fun * (1.0 + 1e-10)  # MINPACK stops at ftol = 1e-8
    assert ours.fun @ ours.fun < residual(L0) @ residual(L0)


def test_a_fit_from_its_minimum_stays_there():
    X, uv = _dlt_data(3)
    L = solve_dlt(X, uv).L

    def residual(p):
        return (project(p, X) - uv).ravel()

    fit = levenberg_marquardt(residual, L)
    assert fit.fun @ fit.fun <= residual(L) @ residual(L)
    assert np.abs(project(fit.x, X) - project(L, X)).max() < 1e-6


def test_rq_gives_an_upper_triangular_and_an_orthogonal_factor_like_scipys():
    from scipy.linalg import rq

    M = np.random.default_rng(4).normal(size=(3, 3))
    K, R = _rq(M)
    assert np.allclose(K @ R, M, atol=1e-12)
    assert np.allclose(np.tril(K, -1), 0.0, atol=1e-12)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    K_ref, R_ref = rq(M)
    # unique up to the signs of K's diagonal
    S = np.diag(np.sign(np.diag(K)) * np.sign(np.diag(K_ref)))
    assert np.allclose(K @ S, K_ref, atol=1e-12) and np.allclose(S @ R, R_ref, atol=1e-12)


@pytest.mark.parametrize("w", [[0.0, 0.0, 0.0], [1e-10, -2e-10, 3e-10], [0.3, -1.2, 0.5], [0.0, 3.1, 0.0]])
def test_a_rotation_vector_gives_scipys_rotation(w):
    w = np.array(w)
    assert np.allclose(_rotation(w), Rotation.from_rotvec(w).as_matrix(), atol=1e-14)
