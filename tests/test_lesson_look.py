"""Looking closer at a drawing: the gaze chosen, its resolution, the ink seen from it."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.ct import analyze, score
from shapeshaper.goal import PaperPlane
from shapeshaper.lesson.look import LookConfig, drawing_region, look_at_drawing, start_hint_mm
from shapeshaper.metrics import distances_to_polylines
from shapeshaper.vision.dlt import dlt_from_pinhole, project
from shapeshaper.vision.gaze import in_view
from shapeshaper.world.ink import Ink

PAPER_Y_M = 0.32


def _true_dlt(room, eye):
    cam = room.true_camera(eye)
    R_mj = cam.R_world_cam @ np.diag([1.0, -1.0, -1.0])
    return dlt_from_pinhole(cam.K[0, 0], cam.K[1, 1], cam.K[0, 2], cam.K[1, 2], R_mj, cam.p_cam_world)


def _calib_true(room):
    """A calibration whose DLTs are the true home cameras' and whose felt paper is the true one."""
    room.reset()
    L, R = _true_dlt(room, "left_eye"), _true_dlt(room, "right_eye")
    touch = {"paper_dlt": {"left": list(L), "right": list(R)}, "paper_point": [-0.2, PAPER_Y_M, -0.06],
             "paper_normal": [0.0, 1.0, 0.0]}
    return SimpleNamespace(left=L, right=R, meta={"touch": touch})


def _s_mm():
    """A known S-like stroke on the paper, mm (x right, z up) around the drawing area's centre."""
    t = np.linspace(0.0, 1.0, 500)
    return np.column_stack([30.0 * np.sin(2 * np.pi * t), 70.0 * (0.5 - t)])


def _look(room, calib, mm, closer):
    """Put ``mm`` on a fresh sheet and look at it (``closer``: a bool or a LookConfig)."""
    room.reset(fresh_paper=True)
    ink = Ink(room.model)
    ink.add_stroke(mm)
    c = np.array(room.body.area_center_world)
    plane = PaperPlane(np.array([c[0], PAPER_Y_M, c[2]]), np.array([0.0, 1.0, 0.0]))
    world = c + np.column_stack([mm[:, 0] / 1000.0, np.zeros(len(mm)), mm[:, 1] / 1000.0])
    cmg = SimpleNamespace(plane=plane, strokes_world=[world])
    cfg = closer if isinstance(closer, LookConfig) else LookConfig(closer=closer)
    return look_at_drawing(room, ink, calib, cmg, None, cfg), plane


def _worse(gaze):
    return max(np.sqrt(x * z) for x, z in gaze.resolution_mm_px)


@pytest.mark.parametrize("fuse", [True, False])
def test_looking_closer_resolves_more_and_sees_the_known_ink(room, fuse):
    """A stroke put on the paper (no brush): seen from the closer gaze (its two images alone, or
    fused with the home view's), the worse eye resolves more of the paper per pixel than at home,
    the seen line lies on the known one, and its Eq. 7 score against the known ink's analysis
    passes S_TG; the trunk is back home afterwards."""
    calib = _calib_true(room)
    mm = _s_mm()
    home, plane = _look(room, calib, mm, closer=False)
    near, _ = _look(room, calib, mm, LookConfig(fuse_home=fuse))
    assert home.gaze.home and not near.gaze.home
    assert np.allclose(room.joint_readings()[:3], room.q_home[:3], atol=0.01)  # trunk back home
    assert _worse(near.gaze) < 0.85 * _worse(home.gaze)
    (hx, hz), (nx, nz) = home.gaze.resolution_mm_px[0], near.gaze.resolution_mm_px[0]
    assert nx < 0.75 * hx and nz < 0.95 * hz  # both axes of the paper, the left eye
    known = analyze([mm], y_up=True, units="mm")
    c_mm = plane.to_mm(np.array(room.body.area_center_world)[None])[0]
    for r in (home, near):
        seen = [plane.to_mm(s) - c_mm for s in r.seen.strokes_world if len(s) >= 2]
        assert len(seen) == 1
        d = distances_to_polylines(seen[0], [mm])
        assert d.mean() < 0.5 and d.max() < 2.0
        assert score(known, analyze(seen, y_up=True, units="mm")) >= config.S_TG


@pytest.mark.parametrize("closer", [False, True])
def test_the_seen_stroke_starts_where_the_drawing_began(room, closer):
    """A loop whose ends lie 6 mm apart at its bottom, begun at the right end: the seen stroke
    starts there, from home and from closer (ink has no time: the start comes from the drawing
    meant; the top-left corner of the region would pick the left end)."""
    calib = _calib_true(room)
    a = np.linspace(np.deg2rad(-82.0), np.deg2rad(-82.0 + 344.0), 600)
    mm = np.column_stack([25.0 * np.cos(a), 25.0 * np.sin(a)])  # counter-clockwise from the right end
    assert mm[0, 0] > 0 > mm[-1, 0] and np.linalg.norm(mm[0] - mm[-1]) < 8.0
    r, plane = _look(room, calib, mm, closer=closer)
    c_mm = plane.to_mm(np.array(room.body.area_center_world)[None])[0]
    seen = [plane.to_mm(sw) - c_mm for sw in r.seen.strokes_world if len(sw) >= 2]
    assert len(seen) == 1
    assert np.linalg.norm(seen[0][0] - mm[0]) < 2.5 and np.linalg.norm(seen[0][-1] - mm[-1]) < 2.5


def test_the_start_hint_is_the_plans_first_pen_down_point_in_the_views_frame():
    """:func:`start_hint_mm`: the plan's first pen-down point (else the demonstration's start),
    in mm on the paper from the view's origin."""
    plane = PaperPlane(np.array([-0.2, PAPER_Y_M, -0.06]), np.array([0.0, 1.0, 0.0]))
    origin = np.array([-0.19, PAPER_Y_M + 0.003, -0.05])  # off the plane: projected onto it
    tip = np.array([[-0.3, 0.30, 0.0], [-0.25, PAPER_Y_M, -0.08], [-0.15, PAPER_Y_M, -0.02]])
    program = SimpleNamespace(p_tip_world=tip, pen_down=np.array([False, True, True]))
    cmg = SimpleNamespace(strokes_world=[np.array([[-0.21, PAPER_Y_M, -0.04]])])
    assert np.allclose(start_hint_mm(plane, origin, cmg, program), [-60.0, -30.0])
    assert np.allclose(start_hint_mm(plane, origin, cmg, None), [-20.0, 10.0])
    assert start_hint_mm(plane, origin, SimpleNamespace(strokes_world=[]), None) is None


def test_the_drawing_region_spans_the_strokes_with_its_margin():
    plane = PaperPlane(np.array([-0.2, PAPER_Y_M, -0.06]), np.array([0.0, 1.0, 0.0]))
    s = np.array([[-0.25, PAPER_Y_M, -0.08], [-0.15, PAPER_Y_M, -0.02]])
    r = drawing_region(plane, [s], 10.0)
    assert r.shape == (9, 3)
    mm = plane.to_mm(r)
    assert np.allclose(mm.min(axis=0), plane.to_mm(s).min(axis=0) - 10.0)
    assert np.allclose(mm.max(axis=0), plane.to_mm(s).max(axis=0) + 10.0)


def test_other_bodies_and_the_flag_look_from_home(room):
    """``LookConfig(closer=False)`` is the single home view: the trunk never moves."""
    calib = _calib_true(room)
    r, _ = _look(room, calib, _s_mm(), closer=False)
    assert r.gaze.home and r.gaze.neck is None
    assert np.allclose(r.gaze.trunk, room.q_home[:3], atol=0.01)


@pytest.mark.slow
def test_the_learned_dlt_at_the_gaze_is_sub_pixel_on_the_drawing(room):
    """The eyes' DLTs for the paper, learned by babbling and touching at home, refitted as
    square-pixel pinholes and carried through the head chain to the closer gaze the robot chose,
    at the posture its encoders read there: against MuJoCo's cameras at that posture, sub-pixel
    RMS over the part of the drawing area in view."""
    from shapeshaper.lesson.calibrate import (
        calibrate,
        felt_paper_plane,
        paper_dlt,
        paper_volume,
        square_pixel_paper_dlt,
    )
    from shapeshaper.vision.gaze import dlt_at_gaze, square_pixel_dlt
    from shapeshaper.world.execute import execute
    from shapeshaper.world.gaze import head_pose_world, with_trunk
    from shapeshaper.world.poses import look_pose

    calib = calibrate(room).calibration
    near, _ = _look(room, calib, _s_mm(), closer=True)
    q = with_trunk(room.model, look_pose(room.model), near.gaze.trunk)
    execute(room, np.array([q, q]), 0.01, hold_s=0.6)
    paper = felt_paper_plane(calib)
    T_home = head_pose_world(room.model, room.q_home)
    T_gaze = head_pose_world(room.model, room.joint_readings())
    e1, e2 = paper.basis()
    grid = np.array([paper.point + (a * e1 + b * e2) / 1000.0
                     for a in np.linspace(-100, 100, 9) for b in np.linspace(-75, 75, 7)])
    stored = square_pixel_paper_dlt(calib, paper)  # as the calibration keeps them
    assert "square_pixel_dlt" in calib.meta["touch"]
    for L_home, L_square, eye in zip(paper_dlt(calib), stored, ("left_eye", "right_eye")):
        assert np.array_equal(L_square, square_pixel_dlt(L_home, paper_volume(paper)))
        L = dlt_at_gaze(L_square, T_home, T_gaze)
        vis = in_view(L, grid, 320, 240)
        assert vis.sum() >= 20
        err = np.linalg.norm(project(L, grid[vis]) - room.true_camera(eye).project(grid[vis]), axis=1)
        assert np.sqrt(np.mean(err**2)) < 0.6 and err.max() < 1.3
