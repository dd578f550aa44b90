"""The tilted-board scene variant (world side): it loads and steps cleanly, its paper, texture and
drawing area follow the board, a plan made on the (true) tilted paper inks it, the eyes see ink on
a tilted sheet with the plane they are given, and the calibration cache tells the scenes apart."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError, UserError
from shapeshaper.goal import PaperPlane
from shapeshaper.world.room import DrawingRoom, check_warnings
from shapeshaper.world.scene import BoardPose

TILTED = BoardPose(5.0, 10.0)


@pytest.fixture
def tilted_room():
    r = DrawingRoom(board=TILTED)
    yield r
    r.close()


def _true_paper(room) -> PaperPlane:
    """The paper's front surface where the simulator has it (evaluation only)."""
    g = room.model.geom("paper").id
    R = room.data.geom_xmat[g].reshape(3, 3)
    n = R[:, 1]
    return PaperPlane(room.data.geom_xpos[g] - float(room.model.geom_size[g][1]) * n, n)


def test_the_tilted_scene_loads_and_steps_without_any_warning(tilted_room):
    room = tilted_room
    room.command(room.q_home)
    room.step(1000)  # 2 s at the home pose, the sheet settling on its sponge
    check_warnings(room.data, strict=True)
    assert np.abs(room.joint_readings() - room.q_home).max() < 0.01


def test_the_paper_and_drawing_area_follow_the_board(tilted_room):
    room = tilted_room
    paper = _true_paper(room)
    t = math.radians(5.0)
    assert np.allclose(paper.normal, [0.0, math.cos(t), -math.sin(t)], atol=1e-12)  # top edge away
    site = room.data.site("drawing_area").xpos
    assert np.allclose(site, [-0.20, 0.31, -0.06], atol=1e-9)  # the pivot, 10 mm nearer
    assert abs(float(paper.distance(site)[0])) < 1e-9
    # the texture's film rides on the paper: same normal, just in front of it
    f = room.model.geom("paper_face").id
    assert np.allclose(room.data.geom_xmat[f].reshape(3, 3), room.data.geom_xmat[room.model.geom("paper").id]
                       .reshape(3, 3))
    assert -0.0005 < float(paper.distance(room.data.geom_xpos[f])[0]) < 0.0


def test_the_teachers_drawing_area_is_the_true_tilted_one(tilted_room):
    from shapeshaper.lesson.demonstration import drawing_area
    from shapeshaper.shapes import get_shape
    from shapeshaper.shapes.placement import place

    area = drawing_area(tilted_room.model)
    assert area.tilt_rad == pytest.approx(math.radians(5.0), abs=1e-12)
    pl = place(get_shape("S").trace, area)
    p = pl.to_world(get_shape("S").trace.strokes[0])
    paper = _true_paper(tilted_room)
    assert np.abs(paper.distance(p)).max() < 1e-9  # on the tilted paper
    assert np.allclose(pl.to_trace_mm(p), get_shape("S").trace.strokes[0], atol=1e-9)
    lifted = pl.to_world(get_shape("S").trace.strokes[0], 0.01)
    assert np.allclose(paper.distance(lifted), -0.01, atol=1e-9)  # lifted along the normal


def test_board_pose_bounds_are_one_line_user_errors():
    for bad in (float("nan"), 15.5, -16.0, "x", True):
        with pytest.raises(UserError) as e:
            BoardPose(bad, 0.0)
        assert "\n" not in str(e.value)
    with pytest.raises(UserError):
        BoardPose(0.0, 60.0)
    assert BoardPose(0.0, 0.0).nominal and not TILTED.nominal


def test_the_calibration_cache_tells_the_scenes_apart():
    from shapeshaper.lesson.calibrate import BabbleConfig, calibration_file, calibration_fingerprint
    from shapeshaper.vision.calib_io import values_fingerprint
    from shapeshaper.world.model import model_files_fingerprint

    cfg = BabbleConfig()
    keys = {calibration_fingerprint(cfg, b) for b in (BoardPose(), TILTED, BoardPose(5.0, 0.0), BoardPose(0.0, 10.0))}
    assert len(keys) == 4
    assert calibration_file(BoardPose()) == "calibration.json" != calibration_file(TILTED)
    # the nominal scene's key is its files' with no board pose in it (the babbling and the touch
    # calibration's settings beside them)
    assert calibration_fingerprint(cfg) == values_fingerprint(model_files_fingerprint(), cfg.n_poses, cfg.seed,
                                                              cfg.spread_rad, cfg.move_s, cfg.settle_s,
                                                              repr(cfg.touch))


def test_a_plan_on_the_true_tilted_paper_inks_it(tilted_room):
    """The benchmark 'S' built on the tilted sheet (critical points pressed along its normal),
    imagined with the default PmpConfig (which keeps their depth) and executed with the paper
    plane given: one stroke of ink, every contact point within 3 mm of the TRUE tilted plane (the
    sponge gives ~1-2 mm under the press), RMS < 2 mm, and the texture dark where the ink is."""
    from shapeshaper.motor import imagine
    from shapeshaper.motor.bench import s_scenario
    from shapeshaper.world.execute import execute
    from shapeshaper.world.ink import Ink
    from shapeshaper.world.tip_timing import sample_times

    room = tilted_room
    paper = _true_paper(room)
    sc = s_scenario(room.model, n_candidates=1)
    assert np.allclose(paper.distance(sc.p_cp_world), 0.003, atol=1e-9)
    sim = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params.candidate(0), duration=sc.duration)
    q, p = sim.q[0], sim.p_tip_world[0]
    ink = Ink(room.model)
    execute(room, q, sample_times(p, q), ink=ink, paper=paper)
    check_warnings(room.data, strict=True)
    assert len(ink.strokes) == 1 and len(ink.strokes[0]) > 500
    d_mm = 1000.0 * paper.distance(ink.strokes_world[0])
    assert np.abs(d_mm).max() < 3.0 and np.sqrt(np.mean(d_mm**2)) < 2.0
    tex = ink.texture_image()
    cr = np.rint(ink.paper_mm_to_texel(ink.strokes[0])).astype(int)
    assert tex[cr[:, 1], cr[:, 0]].max() < 60  # dark under every ink point
    assert (tex.min(axis=2) < 128).mean() < 0.05  # and white elsewhere


def test_the_eyes_see_ink_on_a_tilted_sheet_with_the_plane_given(tilted_room):
    """A wave painted on the tilted sheet, seen from the look pose with the true cameras' DLT and
    the TRUE plane: within 1.5 mm of the ink; with the plane taken upright instead, worse."""
    from shapeshaper.metrics import distances_to_polylines
    from shapeshaper.vision.dlt import dlt_from_pinhole
    from shapeshaper.vision.ink_view import InkViewConfig, see_ink
    from shapeshaper.world.execute import execute
    from shapeshaper.world.ink import Ink
    from shapeshaper.world.poses import look_pose

    room = tilted_room
    x = np.linspace(-70.0, 70.0, 400)
    curve = np.column_stack([x, 25.0 * np.sin(x / 30.0) - 10.0])
    ink = Ink(room.model)
    ink.add_stroke(curve)
    q = look_pose(room.model)
    execute(room, np.array([q, q]), 0.01, hold_s=0.2)
    ink.upload(room.renderer)
    left, right = room.render_pair()
    dlts = []
    for eye in ("left_eye", "right_eye"):
        cam = room.true_camera(eye)
        R_mj = cam.R_world_cam @ np.diag([1.0, -1.0, -1.0])
        dlts.append(dlt_from_pinhole(cam.K[0, 0], cam.K[1, 1], cam.K[0, 2], cam.K[1, 2], R_mj, cam.p_cam_world))
    paper = _true_paper(room)
    truth_world = ink.paper_mm_to_world(room.data, curve)
    seen = see_ink(left, right, *dlts, InkViewConfig(), plane=paper)
    assert len(seen.strokes_world) == 1
    err = 1000.0 * distances_to_polylines(seen.strokes_world[0], [truth_world])
    assert err.max() < 1.5
    assert np.abs(paper.distance(seen.strokes_world[0])).max() < 1e-9  # on the plane given
    upright = see_ink(left, right, *dlts, InkViewConfig(plane_y_m=0.31), origin_world=paper.point)
    err_up = 1000.0 * distances_to_polylines(np.concatenate(upright.strokes_world), [truth_world])
    assert err_up.max() > 2.0 * err.max()


def test_pmp_config_keeps_the_critical_points_depth_unless_asked(model):
    from shapeshaper.motor import PmpConfig, imagine
    from shapeshaper.motor.bench import s_scenario

    sc = s_scenario(model, n_candidates=1)
    cps = sc.p_cp_world.copy()
    cps[:, 1] = 0.305  # 15 mm in front of the nominal paper
    r = imagine(sc.body, sc.q_start, cps, sc.params.candidate(0), duration=sc.duration)
    assert abs(r.p_tip_world[0, -1, 1] - 0.305) < 1e-4 and np.isnan(r.plane_y_m)
    asked = imagine(sc.body, sc.q_start, cps, sc.params.candidate(0), duration=sc.duration,
                    pmp=PmpConfig(plane_constraint=True, board_y_m=0.32))
    assert abs(asked.p_tip_world[0, -1, 1] - 0.323) < 1e-4
    with pytest.raises(InvalidArgumentError):
        PmpConfig(plane_constraint=True)


def test_the_pen_down_and_lift_go_along_the_perceived_normal(tilted_room):
    """The schedule's pen-down: decided by the perceived plane, the lifted pose off it along its
    normal (10 mm, in-plane drift < 1 mm); without a plane, toward the robot along its forward axis."""
    from shapeshaper.world.reach import lifted_pose, tip_position
    from shapeshaper.world.schedule import plan_schedule

    room = tilted_room
    paper = _true_paper(room)
    from shapeshaper.motor.bench import s_scenario

    q0 = s_scenario(room.model, n_candidates=1).q_start
    p0 = tip_position(room.model, q0)
    q_up = lifted_pose(room.model, q0, 0.01, paper.normal)
    dp = tip_position(room.model, q_up) - p0
    assert dp @ paper.normal == pytest.approx(-0.01, abs=2e-4)
    assert np.linalg.norm(dp - (dp @ paper.normal) * paper.normal) < 1e-3
    q_traj = np.array([q0, q0])
    on = plan_schedule(room.model, room.q_home, q_traj, np.array([0.0, 0.1]), 0.01, paper=paper)
    far = PaperPlane(paper.point + 0.05 * paper.normal, paper.normal)  # a paper 5 cm farther: no pen-down
    off = plan_schedule(room.model, room.q_home, q_traj, np.array([0.0, 0.1]), 0.01, paper=far)
    assert on.t0_draw > off.t0_draw  # the pen-down adds its descent
    dp_prior = tip_position(room.model, lifted_pose(room.model, q0, 0.01)) - p0
    assert np.allclose(dp_prior, [0.0, -0.01, 0.0], atol=3e-4)
    none = plan_schedule(room.model, room.q_home, q_traj, np.array([0.0, 0.1]), 0.01)
    assert none.t0_draw > off.t0_draw  # no plane: a pen-down all the same


@pytest.mark.parametrize("cmd", [["teach", "--shape", "S"], ["demo", "--shape", "S", "--out", "OUT"], ["calibrate"]])
@pytest.mark.parametrize("opt", [["--board-tilt", "99"], ["--board-offset", "-51"], ["--board-tilt", "nan"]])
def test_board_options_out_of_bounds_exit_2_in_one_line(cmd, opt, tmp_path, capsys):
    from shapeshaper.cli import main

    argv = [str(tmp_path / "out") if a == "OUT" else a for a in cmd] + opt + ["--home", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("shapeshaper: error: the board") and "\n" not in err
