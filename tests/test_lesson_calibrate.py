"""Calibration from the robot's own babbling (Appendix A): accuracy vs the true cameras, caching."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapeshaper.errors import UserError
from shapeshaper.lesson.calibrate import BabbleConfig, babble, calibration_fingerprint, get_calibration
from shapeshaper.vision.dlt import project


@pytest.fixture(scope="module")
def result():
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom() as room:
        yield babble(room, BabbleConfig()), room.true_camera("left_eye"), room.true_camera("right_eye")


def test_reprojection_below_half_a_pixel(result):
    res, _, _ = result
    assert res.calibration.n_points >= 40
    assert max(res.calibration.reprojection_rms_px) <= 0.5


def test_learned_dlt_projects_like_the_true_camera(result):
    """Points of the drawing area project within 1.5 px RMS of the simulator's own camera model.

    (Not exactly: the marker's image centroid is not the projection of its centre — shading and
    the sphere's perspective — and the DLT learns that offset with the camera, ~1 px.)"""
    from shapeshaper.world import layout

    res, cam_l, cam_r = result
    c, h = layout.DRAWING_AREA_CENTER_WORLD, layout.DRAWING_AREA_HALF_M
    rng = np.random.default_rng(1)
    pts = c + rng.uniform(-1, 1, (50, 3)) * [h[0], 0.02, h[1]]
    for L, cam in ((res.calibration.left, cam_l), (res.calibration.right, cam_r)):
        err = np.linalg.norm(project(L, pts) - cam.project(pts), axis=1)
        assert np.sqrt(np.mean(err**2)) < 1.5


def test_3d_error_against_truth_is_reported_and_small(result):
    res, _, _ = result
    ev = res.eval
    assert ev["model_vs_true_mm"] < 0.1  # the internal body model is the simulator's own kinematics
    assert ev["area_grid_3d_rms_mm"] <= 6.0
    assert ev["area_grid_in_plane_rms_mm"] <= 2.0


def test_babbling_points_span_a_volume(result):
    res, _, _ = result
    sv = np.linalg.svd(res.xyz_model - res.xyz_model.mean(axis=0), compute_uv=False)
    assert sv[2] / sv[0] > 0.05


def test_too_few_poses_refused():
    with pytest.raises(UserError, match="at least 6"):
        BabbleConfig(n_poses=3)


def test_same_seed_same_calibration():
    from shapeshaper.world.room import DrawingRoom

    cfg = BabbleConfig(n_poses=20, seed=3)
    with DrawingRoom() as room:
        a = babble(room, cfg).calibration
        b = babble(room, cfg).calibration
    np.testing.assert_array_equal(a.left, b.left)
    np.testing.assert_array_equal(a.right, b.right)


def test_calibration_is_cached_in_home_and_reused(tmp_path):
    cfg = BabbleConfig(n_poses=20, seed=1)
    calib, cached = get_calibration(tmp_path, cfg=cfg)
    assert not cached
    doc = json.loads((tmp_path / "calibration.json").read_text())
    assert len(doc["left"]) == 11 and len(doc["right"]) == 11
    assert doc["scene_fingerprint"] == calibration_fingerprint(cfg)
    again, cached = get_calibration(tmp_path, cfg=cfg)
    assert cached
    np.testing.assert_array_equal(again.left, calib.left)
    # another babbling configuration invalidates the cache
    _, cached = get_calibration(tmp_path, cfg=BabbleConfig(n_poses=20, seed=2))
    assert not cached
