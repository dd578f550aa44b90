"""The drawing task: observations (internal model, eyes, ink raster, AVP), tip control through the
robot's own Jacobian, ink-progress reward (vs metrics.coverage), the final Eq. 7 score."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.ct import CP_TYPES
from shapeshaper.env import EnvConfig, InkProgress, drawing_env
from shapeshaper.errors import UserError
from shapeshaper.lesson.draw import ink_score
from shapeshaper.metrics import coverage, distances_to_polylines


@pytest.fixture(scope="module")
def home(tmp_path_factory):
    return tmp_path_factory.mktemp("home")


@pytest.fixture(scope="module")
def env(home):
    e = drawing_env("bump-up", home=home, observations=("avp", "eyes", "ink"), image_size=(60, 80),
                    time_limit_s=0.5)
    yield e
    e.close()


@pytest.fixture(scope="module")
def tip_env(home):
    e = drawing_env("line", home=home, control="tip", time_limit_s=1.0)
    yield e
    e.close()


def test_brush_tip_is_the_internal_models_forward_kinematics(env):
    """At rest the robot's own chain (its MJCF, read by the robot) gives the simulator's site."""
    ts = env.reset()
    assert np.linalg.norm(ts.observation["brush_tip"] - env.room.p_tip_world_true()) < 1e-6
    assert np.array_equal(ts.observation["joint_angles"], env.room.joint_readings())


def test_avp_observation_is_the_cmg(env):
    obs = env.reset().observation
    cmg = env.task.cmg
    n = len(cmg.critical_points)
    assert tuple(CP_TYPES[i] for i in obs["demo_cp_type"][:n]) == cmg.types == ("E", "B", "E")
    assert np.all(obs["demo_cp_type"][n:] == -1)
    assert np.allclose(obs["demo_cp_pos"][:n], cmg.positions_world)
    assert np.all(obs["demo_cp_pos"][n:] == 0.0)


def test_eye_observations_are_the_eyes_downsampled(env):
    obs = env.reset().observation
    left, right = env.room.render_pair()
    assert obs["left_eye"].shape == (60, 80, 3) and obs["left_eye"].dtype == np.uint8
    import cv2

    want = cv2.resize(left, (80, 60), interpolation=cv2.INTER_AREA)
    assert np.array_equal(obs["left_eye"], want)
    assert not np.array_equal(obs["left_eye"], obs["right_eye"])


def test_the_eyes_see_new_ink_on_the_paper(env):
    ts = env.reset()
    hold = np.concatenate([env.task.q_cmd, [0.0]])
    before = env.step(hold).observation["left_eye"].astype(int)
    env.task.ink.add_stroke(env.task.reference_mm[0])
    after = env.step(hold).observation["left_eye"].astype(int)
    assert np.abs(after - before).sum(axis=2).max() > 100  # dark ink on white paper
    assert ts.observation["left_eye"].shape == (60, 80, 3)


def test_ink_raster_shows_ink_where_it_is(env):
    """A stroke put on the paper at paper x in [-40, 40] mm, y = 20 mm appears at raster row
    (150 - 20) / 2 = 65, columns (x + 200) / 2; elsewhere the raster is blank."""
    env.reset()
    env.task.ink.add_stroke(np.column_stack([np.linspace(-40, 40, 81), np.full(81, 20.0)]))
    r = env.task.get_observation(env.physics)["ink"]
    assert r.shape == (150, 200)
    assert r[65, 85:115].min() > 150
    assert r[:55].max() == 0 and r[75:].max() == 0 and r[:, :75].max() == 0
    env.reset()
    assert env.task.get_observation(env.physics)["ink"].max() == 0  # a fresh sheet each episode


def test_ink_progress_equals_coverage_and_counts_stray_ink():
    """Grown in random pieces, the incremental coverage equals metrics.coverage of all the ink,
    and the stray length equals the brute-force length of segments whose midpoint is far."""
    rng = np.random.default_rng(3)
    ref = [np.column_stack([np.linspace(0, 100, 50), 10 * np.sin(np.linspace(0, 3, 50))]),
           np.array([[50.0, -30.0], [50.0, 30.0]])]
    ink = [np.cumsum(rng.normal(0, 2.0, size=(300, 2)), axis=0) + [40, 0], ref[1] + [1.0, 0.0]]
    prog = InkProgress(ref, tol_mm=3.0, stray_mm=10.0)
    grown = [ink[0][:0]]
    cuts = np.sort(rng.choice(np.arange(1, 300), 12, replace=False))
    gained = 0.0
    for c in list(cuts) + [300]:
        grown[0] = ink[0][:c]
        g, _ = prog.update(grown)
        gained += g
        assert prog.coverage == pytest.approx(coverage(ref, grown, 3.0), abs=1e-12)
    grown.append(ink[1])
    gained += prog.update(grown)[0]
    assert prog.coverage == pytest.approx(coverage(ref, grown, 3.0), abs=1e-12)
    assert gained == pytest.approx(prog.coverage)
    seg = [np.linalg.norm(np.diff(s, axis=0), axis=1) for s in ink]
    far = [distances_to_polylines(0.5 * (s[1:] + s[:-1]), ref) > 10.0 for s in ink]
    assert prog.stray_length_mm == pytest.approx(sum(float(a[f].sum()) for a, f in zip(seg, far)))
    assert prog.length_mm == pytest.approx(sum(float(np.linalg.norm(np.diff(s, axis=0), axis=1).sum()) for s in ref))


def test_reward_rewards_ink_on_the_demonstration_and_penalises_stray_ink(env):
    env.reset()
    task = env.task
    task.ink.add_stroke(task.reference_mm[0])
    r_on = task.get_reward(env.physics)
    assert r_on == pytest.approx(1.0)  # the whole demonstration covered in one go
    env.reset()
    far = task.reference_mm[0] + [0.0, 60.0]
    task.ink.add_stroke(far)
    r_far = task.get_reward(env.physics)
    length = float(np.linalg.norm(np.diff(far, axis=0), axis=1).sum())
    assert r_far == pytest.approx(-task.cfg.stray_weight * length / task.progress.length_mm)
    assert r_far < 0


def test_ink_score_of_the_demonstration_itself_is_high_and_of_nothing_is_minus_n(env):
    env.reset()
    task = env.task
    demo_world = [task.demonstration.placement.to_world(s) for s in task.shape.trace.strokes]
    assert ink_score(task.cmg, demo_world) > 0.8
    assert ink_score(task.cmg, []) == -3.0


def test_ink_score_is_the_score_teach_reports(env):
    """Same function of the ink as the one teach uses for its real drawing."""
    from shapeshaper.lesson.draw import _score

    task = env.task
    rng = np.random.default_rng(0)
    demo_world = [task.demonstration.placement.to_world(s) for s in task.shape.trace.strokes]
    wobbly = [p + np.column_stack([rng.normal(0, 5e-4, (len(p), 1)), np.zeros((len(p), 1)),
                                   rng.normal(0, 5e-4, (len(p), 1))]) for p in demo_world]
    for strokes in (demo_world, wobbly, [demo_world[0][:2]]):
        assert ink_score(task.cmg, strokes) == pytest.approx(_score(task.cmg, strokes)[0], abs=1e-12)


def test_tip_control_moves_the_tip_by_the_displacement(tip_env):
    """One action of dx = (2, 0, -1.5) mm: the internal model's tip at the new command moves by
    dx (first order, within 3 %); the simulator's tip, after settling, moves by dx within 0.1 mm
    compared with holding still (an independent check through the real arm)."""
    env = tip_env
    dx = np.array([0.002, 0.0, -0.0015])
    settled = []
    for first in (np.zeros(3), dx):
        env.reset()
        q0 = env.task.q_cmd.copy()
        env.step(np.concatenate([first, [0.0]]))
        q1 = env.task.q_cmd.copy()
        for _ in range(40):
            env.step(np.zeros(4))
        settled.append(env.room.p_tip_world_true())
        if np.any(first):
            moved = env.task.chain.fk(q1) - env.task.chain.fk(q0)
            assert np.linalg.norm(moved - dx) < 0.03 * np.linalg.norm(dx)
    real = settled[1] - settled[0]
    assert np.linalg.norm(real - dx) < 1e-4


def test_tip_control_moves_the_arm_more_than_the_trunk(tip_env):
    """The PMP's admittances (A_J = 0.4 for the arm, A_T = 0.02 for the trunk) weight the step."""
    env = tip_env
    env.reset()
    q0 = env.task.q_cmd.copy()
    env.step(np.array([0.002, 0.0, 0.0, 0.0]))
    dq = np.abs(env.task.q_cmd - q0)
    assert dq[:3].max() < 0.2 * dq[3:].max()


def test_tip_displacement_is_bounded(tip_env):
    env = tip_env
    env.reset()
    q0 = env.task.q_cmd.copy()
    env.step(np.array([1.0, 0.0, 0.0, 0.0]))  # asks for 1 m; clipped to max_tip_step_m
    moved = env.task.chain.fk(env.task.q_cmd) - env.task.chain.fk(q0)
    assert np.linalg.norm(moved) == pytest.approx(env.task.cfg.max_tip_step_m, rel=0.05)


@pytest.mark.parametrize("kw, msg", [
    (dict(observations=("avp", "nose")), "choose from avp, demo_frames, eyes, ink"),
    (dict(control="torque"), "choose from joints, tip"),
    (dict(time_limit_s=-1.0), "time_limit_s"),
    (dict(image_size=(4, 4)), "image_size"),
    (dict(max_cps=0), "max_cps"),
    (dict(stray_weight=-1.0), "stray_weight"),
])
def test_config_refuses_bad_values(kw, msg):
    with pytest.raises(UserError, match=msg):
        EnvConfig(**kw)


def test_too_many_critical_points_for_the_observation(home):
    with pytest.raises(UserError, match="raise max_cps"):
        drawing_env("bump-up", home=home, max_cps=2)


def test_a_body_out_of_reach_is_refused_before_calibrating(tmp_path):
    """A plotter mounted 0.4 m too low (its scene built here, so that no builder checked it)."""
    from shapeshaper.env.task import DrawTask
    from shapeshaper.world.bodies import BodyChoice
    from shapeshaper.world.foreign import planar3_spec
    from shapeshaper.world.room import DrawingRoom

    spec = planar3_spec()
    base = spec.body("planar3_base")
    base.pos = [base.pos[0], base.pos[1], base.pos[2] - 0.4]
    with DrawingRoom(spec.compile(), body=BodyChoice(body="planar3")) as room:
        with pytest.raises(UserError, match="cannot reach its drawing area"):
            DrawTask(room, EnvConfig(shape="line", body="planar3", home=tmp_path))
    assert not (tmp_path / "calibration.json").exists()
