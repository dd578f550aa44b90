"""Motor equivalence: what one body learned, another draws without exploring.

The genes in long-term memory shape the virtual trajectory in the paper plane; whichever body's
PMP relaxation follows it. A stroke recalled whole from another body's lesson is drawn with no
explorative mental simulation (the search is not run), the line-following adjusting the path.
"""

import json

import pytest

from shapeshaper.learning import LearnConfig
from shapeshaper.learning.memory import MEMORY_FILE
from shapeshaper.lesson.teach import teach

FAST = LearnConfig(samples_per_target=400, reach_samples=300)


def _retag(home, body: str) -> int:
    """Say in ``home``'s memory file that ``body`` learned every association; returns how many."""
    path = home / MEMORY_FILE
    doc = json.loads(path.read_text())
    for e in doc["entries"]:
        e["body"] = body
    path.write_text(json.dumps(doc))
    return len(doc["entries"])


@pytest.mark.slow
def test_a_stroke_another_body_learned_is_drawn_without_exploring(tmp_path):
    first = teach("bump-up", home=tmp_path, mental_only=True, learn_cfg=FAST)
    s1 = first.to_json()["strokes"][0]
    assert s1["explorative_simulations"] > 0 and not s1["transferred"] and s1["learned_by"] == "left"
    assert first.to_json()["body"] == {"drew": "left", "learned_by": ["left"], "transferred_strokes": 0}
    assert _retag(tmp_path, "planar3") > 0
    again = teach("bump-up", home=tmp_path, mental_only=True, learn_cfg=FAST)
    j = again.to_json()
    s2 = j["strokes"][0]
    assert s2["transferred"] and s2["learned_by"] == "planar3"
    assert s2["explorative_simulations"] == 0 and s2["windows"] == []
    assert j["body"] == {"drew": "left", "learned_by": ["planar3"], "transferred_strokes": 1}
    # what another body learned is its lesson: this one adds nothing of it to memory
    assert j["memory"]["associations_added"] == 0


@pytest.mark.slow
def test_the_same_body_recalling_its_own_stroke_is_no_transfer(tmp_path):
    teach("bump-up", home=tmp_path, mental_only=True, learn_cfg=FAST)
    again = teach("bump-up", home=tmp_path, mental_only=True, learn_cfg=FAST).to_json()
    s = again["strokes"][0]
    assert s["recalled"] == ["stroke", "stroke"] and not s["transferred"] and s["learned_by"] == "left"


@pytest.mark.slow
def test_the_right_arm_draws_what_the_left_arm_learned(tmp_path):
    from shapeshaper.world.bodies import BodyChoice

    teach("bump-up", home=tmp_path, mental_only=True, learn_cfg=FAST)
    s = teach("bump-up", home=tmp_path, learn_cfg=FAST, body=BodyChoice(arm="right"))
    j = s.to_json()
    st = j["strokes"][0]
    assert st["transferred"] and st["learned_by"] == "left" and st["explorative_simulations"] == 0
    assert j["body"]["drew"] == "right" and s.motor_program.joint_names[3:] == tuple(
        n for n in s.motor_program.joint_names if n.startswith("r_"))
    assert j["ink_score"] >= 0.90 and j["frechet_mm"] <= 3.0
