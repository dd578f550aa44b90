"""DLT against an independent pinhole camera (fx 343.12, 320x240, an eye 0.3 m from a board)."""

import numpy as np
import pytest

from shapeshaper.config import EYE_FX_PX, EYE_FY_PX
from shapeshaper.errors import CalibrationError, InvalidArgumentError
from shapeshaper.vision.dlt import (
    camera_center,
    dlt_from_pinhole,
    project,
    reconstruct,
    reconstruct_in_plane,
    reprojection_errors,
    solve_dlt,
)

CX, CY = 159.5, 119.5


def look_at(eye, target, up=(0, 0, 1)):
    """R_world_cam for a MuJoCo camera (looks along -z, y up) at ``eye`` looking at ``target``."""
    eye, target, up = map(np.asarray, (eye, target, up))
    back = eye - target
    z = back / np.linalg.norm(back)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def pinhole_pixels(eye, R, X):
    """Independent projection: world -> camera frame -> pixels (v down)."""
    Xc = (X - eye) @ R  # camera coordinates (x right, y up, z back)
    d = -Xc[:, 2]
    return np.column_stack([CX + EYE_FX_PX * Xc[:, 0] / d, CY - EYE_FY_PX * Xc[:, 1] / d])


EYE_L = np.array([-0.034, 0.02, 0.35])
EYE_R = np.array([0.034, 0.02, 0.35])
TARGET = np.array([0.0, 0.32, 0.15])
R_L, R_R = look_at(EYE_L, TARGET), look_at(EYE_R, TARGET)


def babble(n, rng):
    """Points in a box in front of the board (non-coplanar), all in view."""
    return TARGET + rng.uniform([-0.07, -0.08, -0.05], [0.07, 0.0, 0.05], size=(n, 3))


def test_pinhole_helper_matches_independent_projection():
    rng = np.random.default_rng(0)
    X = babble(50, rng)
    L = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_L, EYE_L)
    assert np.allclose(project(L, X), pinhole_pixels(EYE_L, R_L, X), atol=1e-9)
    assert np.allclose(camera_center(L), EYE_L, atol=1e-12)
    uv = pinhole_pixels(EYE_L, R_L, X)
    assert np.all((uv > 0) & (uv < [320, 240]))


def test_recover_camera_exactly_without_noise():
    rng = np.random.default_rng(1)
    X = babble(30, rng)
    uv = pinhole_pixels(EYE_L, R_L, X)
    fit = solve_dlt(X, uv, refine=False)
    L_true = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_L, EYE_L)
    assert fit.rms_px < 1e-8 and fit.n_points == 30
    X_test = babble(200, rng)
    assert np.max(np.abs(project(fit.L, X_test) - project(L_true, X_test))) < 1e-7
    assert np.allclose(camera_center(fit.L), EYE_L, atol=1e-8)


def test_recover_camera_with_pixel_noise():
    rng = np.random.default_rng(2)
    X = babble(60, rng)
    uv = pinhole_pixels(EYE_L, R_L, X) + rng.normal(0, 0.2, size=(60, 2))
    fit = solve_dlt(X, uv)
    # residual ~ the noise, and a fresh set projects within a fraction of a pixel of the truth
    assert 0.15 < fit.rms_px < 0.4  # ~ sqrt(2) * 0.2 px per point
    X_test = babble(200, rng)
    err = np.linalg.norm(project(fit.L, X_test) - pinhole_pixels(EYE_L, R_L, X_test), axis=1)
    assert np.sqrt(np.mean(err**2)) < 0.15
    assert np.linalg.norm(camera_center(fit.L) - EYE_L) < 0.01
    # refinement never makes the reprojection error worse than the linear solution
    lin = solve_dlt(X, uv, refine=False)
    assert fit.rms_px <= lin.rms_px + 1e-12


def test_world_origin_far_from_the_data_is_handled_by_normalisation():
    rng = np.random.default_rng(3)
    X = babble(40, rng)
    uv = pinhole_pixels(EYE_L, R_L, X) + rng.normal(0, 0.1, size=(40, 2))
    fit = solve_dlt(X, uv, refine=False)
    assert fit.rms_px < 0.2


def test_stereo_reconstruction_of_known_points():
    rng = np.random.default_rng(4)
    X = babble(80, rng)
    Ll = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_L, EYE_L)
    Lr = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_R, EYE_R)
    Xr = reconstruct(Ll, Lr, project(Ll, X), project(Lr, X))
    assert np.max(np.linalg.norm(Xr - X, axis=1)) < 1e-9
    # with 0.1 px noise: depth (y) is the weak axis, the board plane is not
    ul = project(Ll, X) + rng.normal(0, 0.1, (80, 2))
    ur = project(Lr, X) + rng.normal(0, 0.1, (80, 2))
    err = reconstruct(Ll, Lr, ul, ur) - X
    rms = np.sqrt(np.mean(err**2, axis=0))
    assert rms[1] > rms[0] and rms[1] > rms[2] and np.max(rms) < 0.004


def test_reconstruction_in_the_board_plane():
    rng = np.random.default_rng(5)
    P = np.column_stack([rng.uniform(-0.07, 0.07, 50), np.full(50, 0.32), rng.uniform(0.1, 0.2, 50)])
    Ll = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_L, EYE_L)
    Lr = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_R, EYE_R)
    ul = project(Ll, P) + rng.normal(0, 0.2, (50, 2))
    ur = project(Lr, P) + rng.normal(0, 0.2, (50, 2))
    free = reconstruct(Ll, Lr, ul, ur)
    onp = reconstruct_in_plane(Ll, Lr, ul, ur, point=[0, 0.32, 0], normal=[0, 1, 0])
    assert np.allclose(onp[:, 1], 0.32)
    assert np.sqrt(np.mean(np.sum((onp - P) ** 2, 1))) < 0.5 * np.sqrt(np.mean(np.sum((free - P) ** 2, 1)))


def test_too_few_points_refused():
    rng = np.random.default_rng(6)
    X = babble(5, rng)
    with pytest.raises(CalibrationError, match="at least 6 points, got 5"):
        solve_dlt(X, pinhole_pixels(EYE_L, R_L, X))


def test_coplanar_refused():
    rng = np.random.default_rng(7)
    X = np.column_stack([rng.uniform(-0.07, 0.07, 40), np.full(40, 0.32), rng.uniform(0.1, 0.2, 40)])
    with pytest.raises(CalibrationError, match="coplanar"):
        solve_dlt(X, pinhole_pixels(EYE_L, R_L, X))
    # tilted plane with a tiny out-of-plane jitter is still refused
    n = np.array([0.3, 1.0, 0.2]) / np.linalg.norm([0.3, 1.0, 0.2])
    Y = babble(40, rng)
    Y = Y - np.outer((Y - TARGET) @ n, n) + 1e-5 * rng.normal(size=(40, 1)) * n
    with pytest.raises(CalibrationError, match="coplanar"):
        solve_dlt(Y, pinhole_pixels(EYE_L, R_L, Y))


def test_collinear_and_nonfinite_refused():
    t = np.linspace(0, 1, 10)[:, None]
    X = TARGET + t * np.array([0.05, -0.05, 0.02])
    with pytest.raises(CalibrationError, match="collinear"):
        solve_dlt(X, pinhole_pixels(EYE_L, R_L, X))
    rng = np.random.default_rng(8)
    X = babble(10, rng)
    uv = pinhole_pixels(EYE_L, R_L, X)
    uv[3, 0] = np.nan
    with pytest.raises(InvalidArgumentError, match="NaN"):
        solve_dlt(X, uv)
    with pytest.raises(InvalidArgumentError, match="NaN"):
        reconstruct(np.ones(11), np.ones(11), uv, uv)


def test_reprojection_errors():
    rng = np.random.default_rng(9)
    X = babble(10, rng)
    L = dlt_from_pinhole(EYE_FX_PX, EYE_FY_PX, CX, CY, R_L, EYE_L)
    uv = project(L, X)
    uv[0] += [3.0, 4.0]
    e = reprojection_errors(L, X, uv)
    assert np.isclose(e[0], 5.0) and np.allclose(e[1:], 0.0, atol=1e-9)
