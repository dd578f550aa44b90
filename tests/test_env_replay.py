"""Replay of a motor program through the environment: the same ink and the same Eq. 7 score as
executing it in the room (``shapeshaper.world.execute``) or as ``teach`` reported."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.env import drawing_env, replay
from shapeshaper.errors import InvalidArgumentError, UserError
from shapeshaper.lesson.draw import ink_score
from shapeshaper.metrics import resample_polyline
from shapeshaper.world import Ink, reach
from shapeshaper.world.execute import execute
from shapeshaper.world.tip_timing import sample_period

SCORE_TOL = 1e-9
"""Replay vs execute, same machine and MuJoCo version: the same commands at the same ticks from
the same state, so the ink is bit-identical; the tolerance only absorbs float formatting."""
PRESS_M = 0.005


@pytest.fixture(scope="module")
def home(tmp_path_factory):
    return tmp_path_factory.mktemp("home")


@pytest.fixture(scope="module")
def env(home):
    e = drawing_env("bump-up", home=home, time_limit_s=4.0)
    yield e
    e.close()


@pytest.fixture(scope="module")
def plan(env):
    """A trajectory built independently of any learning: the simulator's IK along the placed
    demonstration pressed 5 mm into the paper, resampled with a minimum-jerk timing."""
    model = env.room.model
    stroke = env.task.shape.trace.strokes[0]
    knots = env.task.demonstration.placement.to_world(resample_polyline(stroke, 2.5))
    qi = env.room.q_home
    qs, ps = [], []
    for p in knots:
        sol = reach.solve_tip_ik(model, p + [0.0, PRESS_M, 0.0], q_init=qi, axis_tolerance_rad=np.radians(15))
        assert sol.position_error_m < 1e-3
        qs.append(sol.q)
        ps.append(sol.p_tip_world)
        qi = sol.q
    qs, ps = np.asarray(qs), np.asarray(ps)
    s = np.linspace(0.0, 1.0, 1500)
    u = (10 * s**3 - 15 * s**4 + 6 * s**5) * (len(qs) - 1)
    k = np.arange(len(qs))
    q = np.column_stack([np.interp(u, k, qs[:, j]) for j in range(10)])
    p = np.column_stack([np.interp(u, k, ps[:, j]) for j in range(3)])
    return q, sample_period(p)


def test_replay_gives_the_ink_and_score_of_execute(env, plan, room):
    q, dt = plan
    ink = Ink(room.model)
    ex = execute(room, q, dt, ink=ink)
    want = ink_score(env.task.cmg, ink.strokes_world)
    r = replay(env, q, dt)
    assert r.n_steps == len(ex.t)
    assert abs(r.score - want) <= SCORE_TOL
    assert want > 0.8  # the trajectory draws the bump (E B E)
    assert len(r.ink_strokes) == len(ink.strokes)
    assert all(np.array_equal(a, b) for a, b in zip(r.ink_strokes, ink.strokes))
    # the controller saw what execute's saw: the encoder readings at every tick
    assert np.array_equal(r.q_read, ex.q_read)
    assert np.array_equal(r.actions[:, :10], ex.q_cmd)
    # the return: the progress rewards sum to the final coverage minus the stray penalty, plus S
    stray = env.task.cfg.stray_weight * env.task.progress.stray_length_mm / env.task.progress.length_mm
    assert r.total_reward == pytest.approx(r.coverage - stray + r.score, abs=1e-9)
    assert r.coverage > 0.9


def test_replay_is_repeatable(env, plan):
    q, dt = plan
    a, b = replay(env, q[::3], dt * 3), replay(env, q[::3], dt * 3)
    assert a.score == b.score and a.total_reward == b.total_reward


def test_replay_refuses_what_it_cannot_play(env, plan, home):
    q, dt = plan
    with pytest.raises(UserError, match="time limit"):
        replay(env, q, dt * 10)
    with pytest.raises(InvalidArgumentError, match=r"\(n >= 2, 10\)"):
        replay(env, q[:, :9], dt)
    with pytest.raises(InvalidArgumentError, match="increasing"):
        replay(env, q[:3], np.array([0.0, 0.1, 0.1]))
    tip = drawing_env("line", home=home, control="tip", time_limit_s=0.1)
    try:
        with pytest.raises(UserError, match="control='joints'"):
            replay(tip, q, dt)
    finally:
        tip.close()


@pytest.mark.slow
@pytest.mark.parametrize("shape", ["line", "bump-up"])
def test_replaying_what_teach_learned_gives_teachs_ink_score(home, shape):
    """``teach`` learns and draws the shape; its motor program, timed as teach times it, replayed
    through the environment gives the ink score teach reported (when teach drew it once,
    without corrections, it is the same execution)."""
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.tip_timing import sample_times

    lesson = teach(shape, home=home, seed=0)
    real = lesson.real
    if real.corrections:
        pytest.skip(f"teach corrected its drawing ({real.corrections[0]}): it played a changed program")
    prog = lesson.motor_program
    t_s = sample_times(prog.p_tip_world, prog.q)
    env = drawing_env(shape, home=home, time_limit_s=float(t_s[-1]) + 6.0)
    try:
        r = replay(env, prog.q, t_s)
    finally:
        env.close()
    assert abs(r.score - real.ink_score) <= SCORE_TOL
    assert r.n_steps == len(real.execution.t)
