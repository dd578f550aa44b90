"""The same result every time: the same seed gives the identical AVP, learned parameters, joint
trajectory and ink (bit for bit on one machine), in one process and in a fresh interpreter."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from shapeshaper.lesson.teach import teach

VOLATILE = ("wall_s", "timings", "seconds", "memory")  # wall-clock times and the home folder's path


def _lesson(home, shape="bump-up", seed=3):
    return teach(shape, home=home, seed=seed)


def _stable(doc):
    """A lesson's JSON without its wall-clock times and paths (at any depth)."""
    if isinstance(doc, dict):
        return {k: _stable(v) for k, v in doc.items() if k not in VOLATILE}
    if isinstance(doc, (list, tuple)):
        return [_stable(v) for v in doc]
    return doc


@pytest.fixture(scope="module")
def twice(tmp_path_factory):
    return [_lesson(tmp_path_factory.mktemp(f"home{i}")) for i in range(2)]


@pytest.mark.slow
def test_same_seed_same_avp_parameters_trajectory_and_ink(twice):
    a, b = twice
    assert a.avp == b.avp and a.observation.avp_left.types == b.observation.avp_left.types
    np.testing.assert_array_equal(a.observation.cmg.positions_world, b.observation.cmg.positions_world)
    assert _stable(a.strokes) == _stable(b.strokes)  # types, scores, learned stiffness and timing per target
    np.testing.assert_array_equal(a.motor_program.q, b.motor_program.q)  # the joint trajectory
    np.testing.assert_array_equal(a.motor_program.p_tip_world, b.motor_program.p_tip_world)
    ex_a, ex_b = a.real.execution, b.real.execution
    np.testing.assert_array_equal(ex_a.p_tip_world, ex_b.p_tip_world)  # what the arm really did
    assert len(a.real.ink_strokes_world) == len(b.real.ink_strokes_world) >= 1
    for sa, sb in zip(a.real.ink_strokes_world, b.real.ink_strokes_world):
        np.testing.assert_array_equal(sa, sb)  # the ink
    np.testing.assert_array_equal(a.real.ink.texture_image(), b.real.ink.texture_image())  # the paper
    np.testing.assert_array_equal(a.real.left, b.real.left)  # what the eyes saw of it
    assert a.real.ink_score == b.real.ink_score and a.real.visual_score == b.real.visual_score
    assert _stable(a.to_json()) == _stable(b.to_json())


@pytest.mark.slow
def test_a_fresh_interpreter_gives_the_same_lesson(twice, tmp_path):
    env = {**os.environ, "MUJOCO_GL": "egl"}
    p = subprocess.run([sys.executable, "-m", "shapeshaper", "teach", "--shape", "bump-up", "--seed", "3", "--json",
                        "--home", str(tmp_path)], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert _stable(doc) == _stable(json.loads(json.dumps(twice[0].to_json())))


@pytest.mark.slow
def test_a_lesson_is_not_changed_by_the_lesson_before_it_in_the_same_room(tmp_path):
    """The eyes must not see an earlier lesson's ink: a lesson gives the same result alone or
    after another one in the same room (each lesson starts on a blank sheet)."""
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.room import DrawingRoom

    def home(name):
        return tmp_path / name

    with DrawingRoom() as room:
        alone = teach("bump-up", home=home("a"), room=room).to_json()
        teach("cusp", home=home("b"), room=room)
        after = teach("bump-up", home=home("c"), room=room).to_json()
    for key in ("avp", "mental_simulations", "best_mental_score", "ink_score", "visual_score", "frechet_mm"):
        assert alone[key] == after[key], key
