"""Touch calibration: ink dots on a calibration sheet, found where the body model says.

Independent truth: MuJoCo's own cameras (``DrawingRoom.true_camera``) and the paper's real
position in the scene (its front face at y = 0.32 m at rest).
"""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.lesson.calibrate import BabbleConfig, babble
from shapeshaper.lesson.touch import TouchConfig, touch_sheet
from shapeshaper.motor.chain import chain_from_model

PAPER_Y_M = 0.32  # the scene's paper front face at rest (scenes/drawing_room.xml); truth for the test


@pytest.fixture(scope="module")
def room():
    from shapeshaper.world.room import DrawingRoom

    r = DrawingRoom()
    yield r
    r.close()


@pytest.fixture(scope="module")
def babbled(room):
    return babble(room, BabbleConfig(touch=None))


@pytest.fixture(scope="module")
def touched(room, babbled):
    c = babbled.calibration
    return touch_sheet(room, chain_from_model(room.model, "brush_tip"), chain_from_model(room.model, "brush_marker"),
                       c.left, c.right, TouchConfig())


@pytest.mark.slow
def test_every_touch_is_felt_and_its_dot_seen_by_both_eyes(touched):
    assert touched.n_targets == 20
    assert touched.n_touched == 20
    assert len(touched.p_contact_world) >= 17  # a touch that felt unlike the others is dropped
    # the felt force grows with the travel as the sponge (500 N/m) and the bristles (300 N/m) in
    # series do (the estimate from the joint torques is rougher where the arm is stretched)
    assert abs(np.median(touched.stiffness_n_m) - 187.5) < 0.15 * 187.5


@pytest.mark.slow
def test_the_felt_touch_is_on_the_paper(touched):
    # where the body model says the bristle ball met the paper, against the paper's true face
    assert np.max(np.abs(touched.p_contact_world[:, 1] - PAPER_Y_M)) < 0.0008


@pytest.mark.slow
def test_dots_are_found_where_the_true_cameras_see_the_touch(room, touched):
    for eye, uv in (("left_eye", touched.uv_left), ("right_eye", touched.uv_right)):
        err = np.linalg.norm(uv - room.true_camera(eye).project(touched.p_contact_world), axis=1)
        assert np.median(err) < 0.3  # sub-pixel
        assert np.max(err) < 1.5


@pytest.mark.slow
def test_the_paper_is_blank_after_touching(room, touched):
    left, right = room.render_pair()
    room.reset(fresh_paper=True)
    l2, r2 = room.render_pair()
    assert np.array_equal(left, l2) and np.array_equal(right, r2)


@pytest.mark.slow
def test_touch_calibration_holds_at_the_paper(room):
    """The learned DLTs against MuJoCo's camera model over the drawing area (the paper plane and
    2 cm in front of it): babbling alone vs the DLTs for the paper (babbling + touching)."""
    alone = babble(room, BabbleConfig(touch=None)).eval
    both = babble(room, BabbleConfig()).eval["paper_dlt"]  # the DLTs for what lies on the paper
    assert both["area_reprojection_rms_px"] <= 0.3 < alone["area_reprojection_rms_px"]
    assert max(both["paper_backprojection_bias_mm"].values()) <= 0.5
    assert max(alone["paper_backprojection_bias_mm"].values()) > 1.0


def test_touch_config_refuses_nonsense():
    with pytest.raises(InvalidArgumentError, match="grid"):
        TouchConfig(grid=(0, 4))
    with pytest.raises(InvalidArgumentError, match="fit_force_n"):
        TouchConfig(fit_force_n=(0.5, 0.1))


@pytest.mark.slow
def test_the_felt_plane_is_the_paper(touched):
    n = touched.paper_normal_world
    assert np.degrees(np.arccos(abs(n[1]))) < 0.2  # the true paper's normal is world +y
    assert abs(touched.paper_point_world[1] - PAPER_Y_M) < 0.0005
    assert touched.plane_rms_mm < 0.3


def test_the_felt_plane_of_known_points():
    from shapeshaper.lesson.touch import felt_plane

    rng = np.random.default_rng(0)
    n_true = np.array([0.0, np.cos(0.1), -np.sin(0.1)])
    basis = np.array([[1.0, 0.0, 0.0], [0.0, np.sin(0.1), np.cos(0.1)]])
    p = np.array([0.0, 0.32, 0.0]) + rng.uniform(-0.1, 0.1, (20, 2)) @ basis
    c, n, rms = felt_plane(p)
    assert np.allclose(n, n_true, atol=1e-9) and rms < 1e-9
    assert np.all(np.isnan(felt_plane(p[:2])[1]))


def test_the_felt_plane_is_not_used_when_the_board_moved():
    from shapeshaper.goal import PaperPlane
    from shapeshaper.lesson.calibrate import felt_paper_plane
    from shapeshaper.vision.calib_io import StereoCalibration

    L = np.arange(11, dtype=float)
    calib = StereoCalibration(L, L, "x", 20, (0.3, 0.3),
                              meta={"touch": {"paper_point": [-0.2, 0.32, -0.06], "paper_normal": [0.0, 1.0, 0.0]}})
    felt = felt_paper_plane(calib)
    assert felt is not None and np.allclose(felt.normal, [0.0, 1.0, 0.0])
    here = PaperPlane(np.array([-0.2, 0.3212, -0.06]), np.array([0.0, 1.0, 0.01]))  # 1.2 mm, 0.6 deg off
    assert felt_paper_plane(calib, here) is not None
    tilted = PaperPlane(np.array([-0.2, 0.32, -0.06]), np.array([0.0, np.cos(0.1), -np.sin(0.1)]))  # 5.7 deg
    assert felt_paper_plane(calib, tilted) is None
    moved = PaperPlane(np.array([-0.2, 0.31, -0.06]), np.array([0.0, 1.0, 0.0]))  # 10 mm nearer
    assert felt_paper_plane(calib, moved) is None
    assert felt_paper_plane(StereoCalibration(L, L, "x", 20, (0.3, 0.3))) is None


def test_the_square_pixel_cameras_are_read_from_the_calibration_only_for_its_felt_plane():
    """The closer look's square-pixel refits are kept in the calibration for the plane the brush
    felt; for any other plane they are fitted again from the eyes' paper DLTs."""
    from shapeshaper.goal import PaperPlane
    from shapeshaper.lesson.calibrate import felt_paper_plane, paper_volume, square_pixel_paper_dlt
    from shapeshaper.vision.calib_io import StereoCalibration
    from shapeshaper.vision.dlt import solve_dlt
    from shapeshaper.vision.gaze import square_pixel_dlt
    from shapeshaper.world.render import EyeCamera

    rng = np.random.default_rng(0)
    centre = np.array([-0.03, 0.0, 0.1])
    z = np.array([-0.2, 0.32, -0.06]) - centre
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    K = np.array([[280.0, 0.0, 159.5], [0.0, 280.0, 119.5], [0.0, 0.0, 1.0]])
    cam = EyeCamera(K, np.column_stack([x, np.cross(z, x), z]), centre, 320, 240)
    X = np.array([-0.2, 0.25, -0.06]) + rng.uniform(-0.1, 0.1, (60, 3))
    L = solve_dlt(X, cam.project(X)).L
    stored = {"left": [1.0] * 11, "right": [2.0] * 11}
    touch = {"paper_point": [-0.2, 0.32, -0.06], "paper_normal": [0.0, 1.0, 0.0], "square_pixel_dlt": stored}
    calib = StereoCalibration(L, L, "x", 60, (0.3, 0.3), meta={"touch": touch})
    left, right = square_pixel_paper_dlt(calib, felt_paper_plane(calib))
    assert np.array_equal(left, stored["left"]) and np.array_equal(right, stored["right"])
    other = PaperPlane(np.array([-0.2, 0.31, -0.06]), np.array([0.0, 1.0, 0.0]))
    left, right = square_pixel_paper_dlt(calib, other)
    assert np.array_equal(left, square_pixel_dlt(L, paper_volume(other))) and np.array_equal(left, right)


def test_the_compiled_check_estimates_the_force_the_touch_is_fitted_with():
    """The guarded move's stop check (one compiled call) against the trend and force functions the
    touch itself is fitted with, on torques that rise linearly in the travel and then press."""
    from shapeshaper.lesson.touch import FREE_WINDOW_M, _force, _trend_before
    from shapeshaper.lesson.touch_kernels import check_force

    rng = np.random.default_rng(5)
    s = np.cumsum(rng.uniform(2e-5, 6e-5, 800))
    taus = 0.3 + np.outer(s, rng.normal(size=7)) + 1e-4 * rng.normal(size=(800, 7))
    taus[600:] += np.outer(s[600:] - s[600], rng.normal(size=7)) * 40.0  # the paper pushes back
    J = rng.normal(size=(800, 3, 7)) * 0.2
    d = np.array([0.0, 1.0, 0.0])
    for upto in (300, 640, 799):
        coef = _trend_before(s[: upto + 1], taus[: upto + 1], upto)
        ref = _force(J[upto][None], (taus[upto] - coef[0] - coef[1] * s[upto])[None], d)[0]
        got = check_force(s, taus, J[upto], upto, *FREE_WINDOW_M, d, 10)
        assert got == pytest.approx(ref, rel=1e-9, abs=1e-12)
    # too few samples in the window yet: no trend, no force
    assert np.isnan(check_force(s, taus, J[5], 5, *FREE_WINDOW_M, d, 10))
