"""The Direct Linear Transform: stereo calibration and 3-D reconstruction (paper, Appendix A).

Convention of the 11 parameters L = [L1..L11] of one eye (Eq. A.2)::

    u = (L1 x + L2 y + L3 z + L4) / (L9 x + L10 y + L11 z + 1)
    v = (L5 x + L6 y + L7 z + L8) / (L9 x + L10 y + L11 z + 1)

with (x, y, z) in metres in the world frame and (u, v) in the drawing room's pixel convention
(pixel (column i, row j) has its centre at (u, v) = (i, j), v down).

Calibration (Eq. A.3) is solved in Hartley-normalised coordinates (3-D points centred and scaled
to a mean distance of sqrt(3), pixels to sqrt(2)) as a homogeneous least-squares problem (SVD of the
2N x 12 design), denormalised and divided by its 12th element to give the 11 parameters; an
optional Levenberg-Marquardt step then minimises the reprojection error itself. Malformed
arrays (wrong shapes, non-finite values) are refused with an
:class:`~shapeshaper.errors.InvalidArgumentError`, data that cannot determine a camera with a
:class:`~shapeshaper.errors.CalibrationError` naming the problem: fewer than 6 points, (nearly)
coplanar or collinear 3-D points, a design whose null space is not one-dimensional.
Reconstruction (Eq. A.4) solves the four linear equations of the two eyes for (x, y, z) by least
squares, vectorised over points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import CalibrationError, InvalidArgumentError
from shapeshaper.linalg import levenberg_marquardt

__all__ = [
    "DltFit",
    "back_project_to_plane",
    "MIN_POINTS",
    "solve_dlt",
    "project",
    "reprojection_errors",
    "reconstruct",
    "reconstruct_in_plane",
    "dlt_from_pinhole",
    "dlt_matrix",
    "camera_center",
]

MIN_POINTS = 6
"""Fewest calibration points: 11 unknowns need 2N >= 11 equations, and 6 make it over-determined."""

PLANARITY_MIN = 1e-2
"""Smallest accepted ratio of the 3-D point cloud's third to first principal spread."""

_NULLSPACE_MIN = 1e-9


@dataclass(frozen=True)
class DltFit:
    """The 11 DLT parameters of one eye and how well they explain their data.

    Attributes:
        L: (11,) parameters in the convention of the module docstring.
        rms_px: root-mean-square reprojection error over the calibration points, px.
        max_px: largest reprojection error, px.
        n_points: number of calibration points.
        spread_ratio: the 3-D cloud's smallest / largest principal spread (0 = coplanar).
    """

    L: np.ndarray
    rms_px: float
    max_px: float
    n_points: int
    spread_ratio: float


def _check_points(xyz, uv) -> tuple[np.ndarray, np.ndarray]:
    X = np.asarray(xyz, dtype=float)
    U = np.asarray(uv, dtype=float)
    if X.ndim != 2 or X.shape[1] != 3:
        raise InvalidArgumentError(f"calibration 3-D points must be an (N, 3) array, got shape {X.shape}")
    if U.shape != (len(X), 2):
        raise InvalidArgumentError(f"calibration pixels must be an (N, 2) array matching the {len(X)} 3-D points, "
                                   f"got {U.shape}")
    if len(X) < MIN_POINTS:
        raise CalibrationError(f"DLT calibration needs at least {MIN_POINTS} points, got {len(X)}")
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(U))):
        raise InvalidArgumentError("DLT calibration points contain NaN or infinite values")
    return X, U


def _normaliser(P: np.ndarray, target: float) -> np.ndarray:
    """Similarity T (d+1 x d+1): centroid to 0, mean distance to ``target``."""
    d = P.shape[1]
    c = P.mean(axis=0)
    mean_dist = float(np.mean(np.linalg.norm(P - c, axis=1)))
    s = target / mean_dist if mean_dist > 0 else 1.0
    T = np.eye(d + 1)
    T[:d, :d] *= s
    T[:d, d] = -s * c
    return T


def dlt_matrix(L: np.ndarray) -> np.ndarray:
    """The 3x4 projection matrix of 11 DLT parameters (its 12th element is 1)."""
    L = np.asarray(L, dtype=float).reshape(11)
    return np.array([L[0:4], L[4:8], [L[8], L[9], L[10], 1.0]])


def _from_matrix(P: np.ndarray) -> np.ndarray:
    scale = P[2, 3]
    if abs(scale) < 1e-12 * np.abs(P).max():
        raise CalibrationError("the world origin lies on a camera's principal plane: its 11 DLT parameters "
                        "(12th fixed to 1) cannot represent this camera; move the world origin")
    Pn = P / scale
    return np.concatenate([Pn[0], Pn[1], Pn[2, :3]])


def project(L: np.ndarray, xyz: np.ndarray) -> np.ndarray:
    """Pixels (N, 2) of world points ``xyz`` (N, 3), m, through DLT parameters ``L`` (Eq. A.2)."""
    L = np.asarray(L, dtype=float).reshape(11)
    X = np.asarray(xyz, dtype=float).reshape(-1, 3)
    den = X @ L[8:11] + 1.0
    u = (X @ L[0:3] + L[3]) / den
    v = (X @ L[4:7] + L[7]) / den
    return np.column_stack([u, v])


def reprojection_errors(L: np.ndarray, xyz: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Euclidean reprojection error of each point (N,), px."""
    return np.linalg.norm(project(L, xyz) - np.asarray(uv, dtype=float).reshape(-1, 2), axis=1)


def solve_dlt(xyz: np.ndarray, uv: np.ndarray, *, refine: bool = True) -> DltFit:
    """Calibrate one eye from N >= 6 non-coplanar points with known world position and pixel.

    Args:
        xyz: (N, 3) world points, m.
        uv: (N, 2) their pixels in this eye.
        refine: after the linear solution, minimise the reprojection error (Levenberg-Marquardt).

    Raises:
        InvalidArgumentError: malformed or non-finite arrays.
        CalibrationError: too few points, coplanar / collinear / degenerate data.
    """
    X, U = _check_points(xyz, uv)
    n = len(X)
    centred = X - X.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    ratio = float(sv[2] / sv[0]) if sv[0] > 0 else 0.0
    if sv[0] <= 0 or sv[1] / sv[0] < PLANARITY_MIN:
        raise CalibrationError(f"the {n} calibration points are (nearly) collinear or coincident: "
                        "babble through a volume, not along a line")
    if ratio < PLANARITY_MIN:
        raise CalibrationError(f"the {n} calibration points are (nearly) coplanar (spread ratio {ratio:.1e} < "
                        f"{PLANARITY_MIN:g}): the 11-parameter DLT is singular; babble in depth too")
    T3 = _normaliser(X, np.sqrt(3.0))
    T2 = _normaliser(U, np.sqrt(2.0))
    if np.ptp(U, axis=0).min() <= 0:
        raise CalibrationError("the calibration pixels do not spread in both u and v")
    Xn = (np.column_stack([X, np.ones(n)]) @ T3.T)[:, :3]
    Un = (np.column_stack([U, np.ones(n)]) @ T2.T)[:, :2]
    A = np.zeros((2 * n, 12))
    Xh = np.column_stack([Xn, np.ones(n)])
    A[0::2, 0:4] = Xh
    A[0::2, 8:12] = -Un[:, :1] * Xh
    A[1::2, 4:8] = Xh
    A[1::2, 8:12] = -Un[:, 1:2] * Xh
    _, s, Vt = np.linalg.svd(A, full_matrices=False)
    if s[-2] / s[0] < _NULLSPACE_MIN:
        raise CalibrationError("the normalised DLT design has more than one null direction: the calibration "
                        "points do not determine the camera (degenerate configuration)")
    Pn = Vt[-1].reshape(3, 4)
    P = np.linalg.inv(T2) @ Pn @ T3
    L = _from_matrix(P)
    if refine:
        L = _refine(L, X, U)
    err = reprojection_errors(L, X, U)
    return DltFit(L=L, rms_px=float(np.sqrt(np.mean(err**2))), max_px=float(err.max()), n_points=n,
                  spread_ratio=ratio)


def _refine(L0: np.ndarray, X: np.ndarray, U: np.ndarray) -> np.ndarray:
    def residual(L):
        return (project(L, X) - U).ravel()

    def jac(L):
        den = X @ L[8:11] + 1.0
        uv = project(L, X)
        J = np.zeros((2 * len(X), 11))
        Xh = np.column_stack([X, np.ones(len(X))]) / den[:, None]
        J[0::2, 0:4] = Xh
        J[1::2, 4:8] = Xh
        J[0::2, 8:11] = -uv[:, :1] * X / den[:, None]
        J[1::2, 8:11] = -uv[:, 1:2] * X / den[:, None]
        return J

    res = levenberg_marquardt(residual, L0, jac)
    L = res.x
    # keep the linear solution if (improbably) the refinement did not improve it
    return L if np.sum(res.fun**2) <= np.sum(residual(L0) ** 2) else L0


def reconstruct(L_left: np.ndarray, L_right: np.ndarray, uv_left: np.ndarray, uv_right: np.ndarray) -> np.ndarray:
    """World points (N, 3), m, from their pixels in both eyes (Eq. A.4, least squares).

    For each eye and point the two equations
    (L1 - u L9) x + (L2 - u L10) y + (L3 - u L11) z = u - L4 and
    (L5 - v L9) x + (L6 - v L10) y + (L7 - v L11) z = v - L8
    give four equations in (x, y, z), solved by least squares (normal equations, batched).
    """
    A, b = _stereo_system(L_left, L_right, uv_left, uv_right)
    AtA = np.einsum("nki,nkj->nij", A, A)
    Atb = np.einsum("nki,nk->ni", A, b)
    return np.linalg.solve(AtA, Atb[..., None])[..., 0]


def reconstruct_in_plane(L_left: np.ndarray, L_right: np.ndarray, uv_left: np.ndarray, uv_right: np.ndarray,
                         point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Like :func:`reconstruct`, constrained to the plane through ``point`` with ``normal``:
    x = point + B a with B an orthonormal basis of the plane; the four equations of Eq. A.4 are
    solved for the two plane coordinates a. Depth (the stereo's weak axis) then comes from the
    known plane instead of from the disparity."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    p0 = np.asarray(point, dtype=float)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    b1 = np.cross(n, helper)
    b1 /= np.linalg.norm(b1)
    b2 = np.cross(n, b1)
    B = np.column_stack([b1, b2])
    A, b = _stereo_system(L_left, L_right, uv_left, uv_right)
    b = b - A @ p0
    AB = A @ B
    AtA = np.einsum("nki,nkj->nij", AB, AB)
    Atb = np.einsum("nki,nk->ni", AB, b)
    a = np.linalg.solve(AtA, Atb[..., None])[..., 0]
    return p0 + a @ B.T


def back_project_to_plane(L: np.ndarray, uv: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """World points (N, 3), m, where one eye's rays through pixels ``uv`` (N, 2) meet the plane
    through ``point`` (m) with ``normal``: the eye's two equations of Eq. A.4 and the plane's."""
    L = np.asarray(L, dtype=float).reshape(11)
    uv = np.atleast_2d(np.asarray(uv, dtype=float))
    n = np.asarray(normal, dtype=float)
    u, v = uv[:, :1], uv[:, 1:2]
    A = np.stack([L[0:3] - u * L[8:11], L[4:7] - v * L[8:11], np.broadcast_to(n, (len(uv), 3))], axis=1)
    b = np.stack([u[:, 0] - L[3], v[:, 0] - L[7], np.full(len(uv), float(n @ np.asarray(point, float)))], axis=1)
    return np.linalg.solve(A, b[..., None])[..., 0]


def _stereo_system(L_left, L_right, uv_left, uv_right) -> tuple[np.ndarray, np.ndarray]:
    uvl = np.asarray(uv_left, dtype=float).reshape(-1, 2)
    uvr = np.asarray(uv_right, dtype=float).reshape(-1, 2)
    if uvl.shape != uvr.shape:
        raise InvalidArgumentError(f"left and right pixels differ in shape: {uvl.shape} vs {uvr.shape}")
    if not (np.all(np.isfinite(uvl)) and np.all(np.isfinite(uvr))):
        raise InvalidArgumentError("pixels to reconstruct contain NaN or infinite values (lost frames?)")
    rows, rhs = [], []
    for L, uv in ((np.asarray(L_left, float).reshape(11), uvl), (np.asarray(L_right, float).reshape(11), uvr)):
        u, v = uv[:, :1], uv[:, 1:2]
        rows.append(L[0:3] - u * L[8:11])
        rows.append(L[4:7] - v * L[8:11])
        rhs.append(u[:, 0] - L[3])
        rhs.append(v[:, 0] - L[7])
    return np.stack(rows, axis=1), np.stack(rhs, axis=1)


def dlt_from_pinhole(fx: float, fy: float, cx: float, cy: float, R_world_cam: np.ndarray,
                     p_cam_world: np.ndarray) -> np.ndarray:
    """The 11 DLT parameters of an ideal pinhole camera in MuJoCo's convention (the camera looks
    along its -z axis, y up; pixel v grows downwards), at ``p_cam_world`` with orientation
    ``R_world_cam`` (columns = camera axes in the world). For tests and evaluation."""
    R = np.asarray(R_world_cam, dtype=float).reshape(3, 3)
    c = np.asarray(p_cam_world, dtype=float).reshape(3)
    K = np.array([[fx, 0.0, -cx], [0.0, -fy, -cy], [0.0, 0.0, -1.0]])
    P = K @ np.column_stack([R.T, -R.T @ c])
    return _from_matrix(P)


def camera_center(L: np.ndarray) -> np.ndarray:
    """The optical centre (3,) of a DLT camera, world m: the null vector of its 3x4 matrix."""
    P = dlt_matrix(L)
    return -np.linalg.solve(P[:, :3], P[:, 3])
