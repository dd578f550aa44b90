"""The dm_env interface: dm_env's own conformance checks, episodes, termination, determinism."""

from __future__ import annotations

import os
import tempfile

import dm_env
import numpy as np
import pytest
from absl.testing import absltest
from dm_env import test_utils

from shapeshaper.env import drawing_env
from shapeshaper.errors import UserError

_HOME = tempfile.mkdtemp(prefix="shapeshaper-env-dm-")  # one calibration for this module


def _env(**kw):
    kw.setdefault("time_limit_s", 0.1)
    return drawing_env(kw.pop("shape", "line"), home=_HOME, **kw)


class _Sequence:
    """An action sequence that ends episodes both ways: done at the 4th step, then the time limit."""

    def make_action_sequence(self):
        spec = self.environment.action_spec()
        rng = np.random.default_rng(0)
        for k in range(30):
            a = rng.uniform(spec.minimum, spec.maximum)
            a[-1] = 1.0 if k == 3 else 0.0
            yield a


class JointControlConformance(_Sequence, test_utils.EnvironmentTestMixin, absltest.TestCase):
    def make_object_under_test(self):
        return _env()


class TipControlAllObservationsConformance(_Sequence, test_utils.EnvironmentTestMixin, absltest.TestCase):
    def make_object_under_test(self):
        return _env(control="tip", observations=("avp", "demo_frames", "eyes", "ink"), image_size=(30, 40),
                    ink_mm_per_px=5.0)


@pytest.fixture(scope="module")
def env():
    e = _env(time_limit_s=0.2)
    yield e
    e.close()


def _hold(env, done=False):
    """Joint control: keep the last command; the done flag as given."""
    return np.concatenate([env.task.q_cmd, [float(done)]])


def test_physics_has_named_access(env):
    ts = env.reset()
    q = ts.observation["joint_angles"]
    assert env.physics.named.data.qpos["l_elbow"] == pytest.approx(q[list(env.room.joint_names).index("l_elbow")])


def test_time_limit_truncates_with_discount_one(env):
    ts = env.reset()
    n = 0
    while not ts.last():
        ts = env.step(_hold(env))
        n += 1
    assert n == env.step_limit == 20  # 0.2 s at 100 Hz
    assert ts.discount == 1.0
    assert ts.observation["time"][0] == pytest.approx(0.2)
    assert env.step(_hold(env)).first()  # after LAST: a new episode


def test_done_terminates_with_discount_zero_and_final_score(env):
    ts = env.reset()
    ts = env.step(_hold(env))
    ts = env.step(_hold(env, done=True))
    assert ts.last() and ts.discount == 0.0
    # no ink was drawn: the final score is -n (no CP matched), and it is in the last reward
    n = len(env.task.cmg.critical_points)
    assert env.last_score == -n
    assert ts.reward == pytest.approx(-n)


def test_physics_steps_per_action_and_control_period(env):
    env.reset()
    t0 = env.physics.data.time
    env.step(_hold(env))
    assert env.n_sub_steps == 5 and env.control_timestep == pytest.approx(0.01)
    assert env.physics.data.time - t0 == pytest.approx(0.01)


def test_same_seed_same_episode():
    """Two environments with the same seed (and a random start pose), same actions: identical
    time steps; another seed starts elsewhere."""
    runs = []
    for seed in (7, 7, 8):
        e = _env(seed=seed, start_noise_rad=0.05, time_limit_s=0.1)
        rng = np.random.default_rng(1)
        spec = e.action_spec()
        ts = e.reset()
        obs = [ts.observation["joint_angles"]]
        for _ in range(5):
            a = np.concatenate([ts.observation["joint_angles"] + rng.uniform(-0.01, 0.01, 10), [0.0]])
            ts = e.step(np.clip(a, spec.minimum, spec.maximum))
            obs.append(ts.observation["joint_angles"])
        runs.append(np.array(obs))
        e.close()
    assert np.array_equal(runs[0], runs[1])
    assert np.abs(runs[0][0] - runs[2][0]).max() > 1e-3


@pytest.mark.parametrize("action, msg", [(np.zeros(5), "shape"), (np.full(11, np.nan), "NaN")])
def test_bad_actions_are_refused(env, action, msg):
    env.reset()
    with pytest.raises(UserError, match=msg):
        env.step(action)


def test_actions_beyond_the_bounds_are_clipped_to_the_ctrl_range(env):
    env.reset()
    env.step(np.concatenate([env.room.ctrl_max + 5.0, [-1.0]]))
    assert np.allclose(env.physics.data.ctrl[env.room.actuator_ids], env.room.ctrl_max)


@pytest.mark.parametrize("kw, msg", [
    (dict(observations=("smell",)), "unknown observation 'smell'"),
    (dict(control="force"), "unknown control 'force'"),
    (dict(control_hz=300.0), "divide"),
    (dict(time_limit=3.0), "unknown environment option 'time_limit'"),
    (dict(shape="no-such-shape"), "no-such-shape"),
])
def test_bad_settings_are_refused(kw, msg):
    with pytest.raises(UserError, match=msg):
        _env(**kw)


def test_without_the_done_flag_only_the_time_limit_ends_an_episode():
    e = _env(done_action=False, time_limit_s=0.05)
    try:
        assert e.action_spec().shape == (10,)
        ts = e.reset()
        steps = 0
        while not ts.last():
            ts = e.step(np.ones(10) * e.action_spec().maximum)  # no flag to raise
            steps += 1
        assert steps == 5 and ts.discount == 1.0
    finally:
        e.close()


def test_first_step_of_a_fresh_env_is_first():
    e = _env()
    try:
        ts = e.step(np.zeros(11))
        assert ts.step_type == dm_env.StepType.FIRST
    finally:
        e.close()


if __name__ == "__main__":  # pragma: no cover
    os.environ.setdefault("MUJOCO_GL", "egl")
    absltest.main()
