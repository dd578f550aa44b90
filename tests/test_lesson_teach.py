"""The lesson end to end in mental space: perception -> learning with memory -> summary."""

import json

import pytest

from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.learning import LearnConfig
from shapeshaper.lesson.teach import teach

FAST = LearnConfig(samples_per_target=400, reach_samples=300)


@pytest.fixture(scope="module")
def home(tmp_path_factory):
    return tmp_path_factory.mktemp("home")


def test_teach_bump_then_reuse(home):
    a = teach("bump-up", home=home, mental_only=True, learn_cfg=FAST)
    j = a.to_json()
    json.dumps(j)
    assert j["avp"] == ["E", "B", "E"] and j["best_mental_score"] >= config.S_TG
    assert "ink" not in json.dumps(j) and j["memory"]["associations_added"] > 0
    assert a.motor_program.q.shape[1] == 10
    b = teach("bump-up", home=home, mental_only=True, learn_cfg=FAST)
    assert b.mental_simulations < a.mental_simulations


def test_lesson_draws_for_real(home):
    """The full loop on a line: ink on the paper, scored by its AMP and by the eyes."""
    s = teach("line", home=home, learn_cfg=FAST)
    assert s.real is not None and not s.mental_only
    j = s.to_json()
    assert j["ink_strokes"] == 1
    assert j["ink_score"] >= 0.86 and j["visual_score"] >= 0.86
    assert j["amp_ink"] == ["E", "E"]
    assert j["planarity_mm"] <= 2.0
    assert j["longest_gap_mm"] <= 2.0  # no gap in the ink along the robot's own pen-down plan


def test_a_scale_too_big_for_the_paper_is_reduced_and_said(home):
    said = []
    s = teach("line", home=home, scale=50.0, mental_only=True, learn_cfg=FAST, progress=said.append)
    placement = s.to_json()["placement"]
    assert placement["scale"] < 50.0 and "scaled down from 50" in placement["note"]
    assert any("scaled down from 50" in line for line in said)


def test_bad_shape_is_a_user_error(home):
    with pytest.raises(UserError):
        teach("no-such-shape", home=home, mental_only=True)


PRIMITIVES = ("line", "bump-up", "bump-down", "bump-left", "bump-right", "cusp", "wiggle", "dot", "cross",
              "tee", "star", "contact", "peck", "angle")


@pytest.mark.slow
@pytest.mark.parametrize("name", PRIMITIVES)
def test_every_primitive_is_learned_in_mental_space(home, name):
    """Each built-in primitive reaches S_TG from scratch in mental space, every stroke learned."""
    s = teach(name, home=home, mental_only=True, learn_cfg=LearnConfig(use_memory=False))
    assert s.best_mental_score >= 0.86, (name, s.best_mental_score)
    assert s.drawing.strokes_not_learned == 0, name
