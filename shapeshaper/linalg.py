"""Damped least squares, linear and nonlinear.

:func:`damped_least_squares`: ``dq = W J^T (J W J^T + lambda I)^-1 e``, the joint step of least
weighted norm that moves the task by ``e``, with the damping ``lambda`` bounding the step near
singular postures (Nakamura and Hanafusa 1986; Wampler 1986). Used by the room's IK
(:mod:`shapeshaper.world.reach`), the dm_env tip control and the drawing's pen press.

:func:`levenberg_marquardt`: the nonlinear least-squares fit of a few parameters (the eyes' DLT
refinement and their square-pixel cameras, :mod:`shapeshaper.vision`), the same damping on the
normal equations of a residual's Jacobian (Levenberg 1944; Marquardt 1963), scaled by the
Jacobian's column norms (Moré 1978) and adapted by the gain ratio (Nielsen 1999).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

__all__ = ["damped_least_squares", "levenberg_marquardt", "LeastSquaresFit", "forward_difference_jacobian"]


def damped_least_squares(jac: np.ndarray, err: np.ndarray, damping: float,
                         weights: np.ndarray | None = None) -> np.ndarray:
    """``W J^T (J W J^T + damping I)^-1 err``.

    Args:
        jac: (m, n) task Jacobian (task units per joint unit).
        err: (m,) task error, or (m, k) several right-hand sides (e.g. ``jac`` itself, for the
            null-space projector ``I - J^T (J J^T + damping I)^-1 J``).
        damping: ``lambda`` added to the diagonal of ``J W J^T``, task units squared.
        weights: (n,) joint weights ``W`` (e.g. admittances), default 1.

    Returns:
        (n,) joint step, or (n, k) for a matrix ``err``.
    """
    jwt = jac.T if weights is None else weights[:, None] * jac.T
    return jwt @ np.linalg.solve(jac @ jwt + damping * np.eye(jac.shape[0]), err)


class LeastSquaresFit(NamedTuple):
    """The result of :func:`levenberg_marquardt`: the parameters ``x``, the residual ``fun`` at
    them, the iterations taken and whether a convergence test (not the iteration limit) ended it."""

    x: np.ndarray
    fun: np.ndarray
    iterations: int
    converged: bool


def forward_difference_jacobian(fun: Callable[[np.ndarray], np.ndarray]) -> Callable[[np.ndarray], np.ndarray]:
    """The Jacobian of ``fun`` by forward differences, each parameter stepped by ``sqrt(eps)``
    times its magnitude (at least ``sqrt(eps)``)."""
    h0 = float(np.sqrt(np.finfo(float).eps))

    def jac(x: np.ndarray) -> np.ndarray:
        f0 = fun(x)
        J = np.empty((len(f0), len(x)))
        for j in range(len(x)):
            xj = x.copy()
            xj[j] += h0 * max(1.0, abs(float(x[j])))
            J[:, j] = (fun(xj) - f0) / (xj[j] - x[j])
        return J

    return jac


def levenberg_marquardt(fun: Callable[[np.ndarray], np.ndarray], x0: np.ndarray,
                        jac: Callable[[np.ndarray], np.ndarray] | None = None, *, max_iterations: int = 200,
                        ftol: float = 1e-12, xtol: float = 1e-12) -> LeastSquaresFit:
    """Minimise ``|fun(x)|^2`` from ``x0`` by Levenberg-Marquardt.

    Each step solves ``(J^T J + mu D^2) dx = -J^T r`` as the least-squares problem
    ``[R; sqrt(mu) D] dx = [-Q^T r; 0]`` (``J = Q R`` once per Jacobian), ``D`` the largest column
    norms of ``J`` met so far, so the fit does not depend on the parameters'
    units. A step that lowers the cost is taken and ``mu`` shrinks by the gain ratio ``rho``
    (actual over predicted reduction) as ``max(1/3, 1 - (2 rho - 1)^3)``; a step that does not is
    refused and ``mu`` doubles, then quadruples, and so on.

    Args:
        fun: the residual vector (m,) of the parameters (n,), m >= n.
        x0: the start (n,).
        jac: the Jacobian (m, n) of ``fun``; forward differences if omitted.
        max_iterations: Jacobian evaluations at most.
        ftol: stop when a taken step lowers the cost by less than this fraction of it.
        xtol: stop when the scaled step is below this fraction of the scaled parameters.

    Returns:
        A :class:`LeastSquaresFit`; its ``x`` never costs more than ``x0``.
    """
    x = np.array(x0, dtype=float)
    jac = forward_difference_jacobian(fun) if jac is None else jac
    r = np.asarray(fun(x), float)
    cost = float(r @ r)
    J = np.asarray(jac(x), float)
    d = np.linalg.norm(J, axis=0)
    d[d == 0.0] = 1.0
    mu = 1e-3  # relative to the scaled normal matrix D^-1 J^T J D^-1, whose diagonal is 1
    nu = 2.0
    zeros = np.zeros(len(x))
    Q, R = np.linalg.qr(J)
    qtr = Q.T @ r
    for it in range(1, max_iterations + 1):
        g = R.T @ qtr
        if not np.any(g):
            return LeastSquaresFit(x, r, it, True)
        dx = np.linalg.lstsq(np.vstack([R, np.sqrt(mu) * np.diag(d)]), np.concatenate([-qtr, zeros]), rcond=None)[0]
        x_new = x + dx
        r_new = np.asarray(fun(x_new), float)
        cost_new = float(r_new @ r_new)
        Rdx = R @ dx
        predicted = -float(2.0 * (g @ dx) + Rdx @ Rdx)
        small_x = float(np.linalg.norm(d * dx)) <= xtol * float(np.linalg.norm(d * x))
        if np.isfinite(cost_new) and cost_new < cost and predicted > 0.0:
            rho = (cost - cost_new) / predicted
            # a small gain ends the fit only from a step near Gauss-Newton's, not a damped one
            small_f = cost - cost_new <= ftol * cost and mu <= 1.0
            x, r, cost = x_new, r_new, cost_new
            if small_f or small_x:
                return LeastSquaresFit(x, r, it, True)
            J = np.asarray(jac(x), float)
            d = np.maximum(d, np.linalg.norm(J, axis=0))
            Q, R = np.linalg.qr(J)
            qtr = Q.T @ r
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
        else:
            if small_x:
                return LeastSquaresFit(x, r, it, True)
            mu *= nu
            nu *= 2.0
    return LeastSquaresFit(x, r, max_iterations, False)
