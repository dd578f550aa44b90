"""The eyes' DLT at another gaze: one learned calibration carried along the body's head chain.

The eyes are calibrated at the home posture (Appendix A, :mod:`shapeshaper.lesson.calibrate`).
When the trunk moves, the head and both eyes move rigidly with it. If ``T_world_head`` (4x4) is
the head's pose in the world at home and ``T'`` at the new posture (both from the robot's own
body model, forward kinematics of its MJCF: :func:`shapeshaper.world.gaze.head_pose_world`),
the eye's rigid motion in the world is ``M = T' T^-1``, and a world point X seen at the new
posture projects as the point ``M^-1 X`` did at home::

    P_gaze = P_home M^-1         (P the 3x4 DLT matrix, :func:`~shapeshaper.vision.dlt.dlt_matrix`)

so the eye's intrinsics and its place in the head are never needed: only the learned DLT and the
head chain. Any frame rigidly attached to the eyes serves (the head body's frame is used).

:func:`resolution_on_plane` states what a DLT resolves on a plane: millimetres of the plane per
pixel of the image along the plane's two in-plane axes (the inverse of the image's stretch).
"""

from __future__ import annotations

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.goal import PaperPlane
from shapeshaper.linalg import levenberg_marquardt
from shapeshaper.vision.dlt import _from_matrix, dlt_matrix, project

__all__ = ["dlt_at_gaze", "dlts_at_gaze", "rigid_motion", "resolution_on_plane", "in_view", "square_pixel_dlt"]


def _pose(T) -> np.ndarray:
    T = np.asarray(T, float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise InvalidArgumentError(f"a pose must be a finite 4x4 matrix, got shape {T.shape}")
    return T


def rigid_motion(T_world_head_home, T_world_head_gaze) -> np.ndarray:
    """The rigid motion M (4x4) in the world that takes the head (and eyes) from home to the gaze:
    ``T_gaze = M T_home``."""
    return _pose(T_world_head_gaze) @ np.linalg.inv(_pose(T_world_head_home))


def dlt_at_gaze(L_home, T_world_head_home, T_world_head_gaze) -> np.ndarray:
    """An eye's 11 DLT parameters at the gaze posture from its learned ones at home (module
    docstring): ``P_gaze = P_home M^-1``, renormalised to a 12th element of 1."""
    M = rigid_motion(T_world_head_home, T_world_head_gaze)
    return _from_matrix(dlt_matrix(L_home) @ np.linalg.inv(M))


def dlts_at_gaze(Ls_home, T_world_head_home, T_world_head_gaze) -> list[np.ndarray]:
    """:func:`dlt_at_gaze` of each of several eyes riding on one head (the same values, with the
    head's motion inverted once for all of them)."""
    M_inv = np.linalg.inv(rigid_motion(T_world_head_home, T_world_head_gaze))
    return [_from_matrix(dlt_matrix(L) @ M_inv) for L in Ls_home]


def resolution_on_plane(L, plane: PaperPlane, p_world, step_m: float = 1e-3) -> tuple[float, float]:
    """What one eye resolves on ``plane`` at the point ``p_world`` (3,): (mm per px along the
    plane's e1, mm per px along e2) (:meth:`PaperPlane.basis`: on an upright sheet x and z), from
    the image displacement of a ``step_m`` move along each axis."""
    e1, e2 = plane.basis()
    p = np.asarray(p_world, float).reshape(3)
    uv = project(L, np.vstack([p, p + step_m * e1, p + step_m * e2]))
    d1, d2 = np.linalg.norm(uv[1] - uv[0]), np.linalg.norm(uv[2] - uv[0])
    return 1000.0 * step_m / d1, 1000.0 * step_m / d2


def in_view(L, p_world, width: int, height: int, margin_px: float = 0.0) -> np.ndarray:
    """Whether world points (N, 3) project inside an eye's image (with ``margin_px`` to spare) and
    in front of it (N,) bool."""
    P = dlt_matrix(L)
    X = np.atleast_2d(np.asarray(p_world, float)).reshape(-1, 3)
    # in front of the camera: w of the homogeneous image point has the sign of det(P[:, :3])
    # (Hartley and Zisserman, the depth of a point through a projection matrix)
    w = X @ P[2, :3] + P[2, 3]
    front = w * np.sign(np.linalg.det(P[:, :3])) > 0
    uv = project(L, X)
    inside = ((uv[:, 0] >= margin_px) & (uv[:, 0] <= width - 1 - margin_px)
              & (uv[:, 1] >= margin_px) & (uv[:, 1] <= height - 1 - margin_px))
    return inside & front


def _rq(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``M = K R`` (3x3), ``K`` upper triangular and ``R`` orthogonal: the QR decomposition of
    ``M``'s rows taken in reverse order and transposed, reversed back."""
    Q, U = np.linalg.qr(M[::-1].T)
    return U.T[::-1, ::-1], Q.T[::-1]


def _rotation(w: np.ndarray) -> np.ndarray:
    """The rotation matrix of the rotation vector ``w`` (axis times angle, rad; Rodrigues)."""
    theta = float(np.linalg.norm(w))
    W = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if theta < 1e-8:
        return np.eye(3) + W + 0.5 * W @ W
    return np.eye(3) + (np.sin(theta) / theta) * W + ((1.0 - np.cos(theta)) / theta**2) * W @ W


def square_pixel_dlt(L, p_fit_world) -> np.ndarray:
    """The DLT of the pinhole camera with square pixels and no skew (focal length, principal point,
    rotation, centre: 10 parameters) that best reproduces ``L``'s projections of the world points
    ``p_fit_world`` (N, 3) (where ``L`` was calibrated), as 11 DLT parameters.

    A DLT has 11 free parameters, a camera of this kind 10: fitted to data, the extra ones (skew,
    aspect) absorb the data's errors with errors of the camera's centre and orientation that cancel
    where the data were, and no longer cancel when the camera has moved (a new gaze). The fit
    starts from ``L``'s own decomposition (``P = K [R | -R C]``, the mean of its two focal lengths)
    and rotates ``R`` by a rotation vector, so no parameter wraps.
    """
    X = np.asarray(p_fit_world, float).reshape(-1, 3)
    Xh = np.column_stack([X, np.ones(len(X))])
    uv = project(L, X)
    P = dlt_matrix(L)
    K, R = _rq(P[:, :3])
    S = np.diag(np.sign(np.diag(K)))
    K, R = K @ S, S @ R
    if np.linalg.det(R) < 0:
        R = -R
    K = K / K[2, 2]
    C = -np.linalg.solve(P[:, :3], P[:, 3])
    x0 = np.concatenate([[0.5 * (K[0, 0] + K[1, 1]), K[0, 2], K[1, 2]], np.zeros(3), C])

    def matrix(x):
        Kx = np.array([[x[0], 0.0, x[1]], [0.0, x[0], x[2]], [0.0, 0.0, 1.0]])
        Rx = _rotation(x[3:6]) @ R
        return Kx @ np.column_stack([Rx, -Rx @ x[6:9]])

    def residual(x):
        h = Xh @ matrix(x).T
        return (h[:, :2] / h[:, 2:3] - uv).ravel()

    return _from_matrix(matrix(levenberg_marquardt(residual, x0).x))
