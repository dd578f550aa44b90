"""The Gymnasium interface: Gymnasium's own env checker, registration, render, termination."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from shapeshaper.env import GYM_ID, register_gym  # noqa: E402


@pytest.fixture(scope="module")
def home(tmp_path_factory):
    return tmp_path_factory.mktemp("home")


def _make(home, **kw):
    kw.setdefault("time_limit_s", 0.1)
    return gymnasium.make(register_gym(), home=home, **kw)


@pytest.mark.parametrize("kw", [
    dict(),
    dict(control="tip", observations=("avp", "eyes", "ink"), image_size=(30, 40), ink_mm_per_px=5.0),
])
def test_gymnasium_env_checker_passes(home, kw):
    env = _make(home, render_mode="rgb_array", **kw)
    try:
        check_env(env.unwrapped, skip_render_check=False)
    finally:
        env.close()


def test_spaces_mirror_the_dm_env_specs(home):
    env = _make(home)
    try:
        dm = env.unwrapped.dm_env
        spec = dm.action_spec()
        assert np.array_equal(env.action_space.low, spec.minimum)
        assert np.array_equal(env.action_space.high, spec.maximum)
        assert set(env.observation_space.spaces) == set(dm.observation_spec())
        obs, info = env.reset(seed=3)
        assert env.observation_space.contains(obs)
        assert info["coverage"] == 0.0
    finally:
        env.close()


def test_done_terminates_and_the_time_limit_truncates(home):
    env = _make(home, time_limit_s=0.05)
    try:
        obs, _ = env.reset(seed=0)
        hold = np.concatenate([obs["joint_angles"], [0.0]])
        for _ in range(5):
            obs, r, terminated, truncated, info = env.step(hold)
        assert truncated and not terminated and "score" in info
        env.reset(seed=0)
        obs, r, terminated, truncated, info = env.step(np.concatenate([hold[:-1], [1.0]]))
        assert terminated and not truncated
        assert info["score"] == -len(env.unwrapped.task.cmg.critical_points)  # no ink drawn
        assert r == pytest.approx(info["score"])
    finally:
        env.close()


def test_render_shows_the_room_and_its_ink(home):
    env = _make(home, render_mode="rgb_array")
    try:
        env.reset(seed=0)
        before = env.render()
        assert before.shape == (240, 320, 3) and before.dtype == np.uint8 and before.std() > 10
        task = env.unwrapped.task
        task.ink.add_stroke(task.reference_mm[0])
        after = env.render()
        assert np.abs(after.astype(int) - before.astype(int)).sum() > 0  # the ink is seen
    finally:
        env.close()


def test_importing_the_package_does_not_import_gymnasium():
    code = "import sys, shapeshaper.env; assert 'gymnasium' not in sys.modules"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr


def test_make_by_module_prefix_registers_it(home):
    """``gymnasium.make("shapeshaper.env:shapeshaper/Draw-v0")`` in a fresh interpreter."""
    code = ("import os; os.environ.setdefault('MUJOCO_GL', 'egl'); import gymnasium; "
            "env = gymnasium.make('shapeshaper.env:" + GYM_ID + "', time_limit_s=0.05); "
            "print(env.spec.id, env.reset(seed=0)[0]['joint_angles'].shape); env.close()")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "SHAPESHAPER_HOME": str(home)})
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == f"{GYM_ID} (10,)"
    assert register_gym() == GYM_ID and GYM_ID in gymnasium.registry
