"""Damped least squares: the step of a redundant chain toward a task-space error.

``dq = W J^T (J W J^T + lambda I)^-1 e``: the joint step of least weighted norm that moves the
task by ``e``, with the damping ``lambda`` bounding the step near singular postures
(Nakamura and Hanafusa 1986; Wampler 1986). Used by the room's IK (:mod:`shapeshaper.world.reach`),
the dm_env tip control and the drawing's pen press.
"""

from __future__ import annotations

import numpy as np

__all__ = ["damped_least_squares"]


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
