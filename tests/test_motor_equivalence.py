"""Motor equivalence: what one body learned, another draws without exploring.

The genes in long-term memory shape the virtual trajectory in the paper plane; whichever body's
PMP relaxation follows it. A stroke recalled whole from another body's lesson is drawn with no
explorative mental simulation (the search is not run), the line-following adjusting the path.
"""

import json
import shutil

import pytest

from shapeshaper.learning import LearnConfig
from shapeshaper.learning.memory import MEMORY_FILE
from shapeshaper.lesson.teach import teach
from shapeshaper.world.bodies import BodyChoice

FAST = LearnConfig(samples_per_target=400, reach_samples=300)


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    """A home where the left arm learned ``bump-up`` (mental space), and that lesson's summary."""
    home = tmp_path_factory.mktemp("left")
    return home, teach("bump-up", home=home, mental_only=True, learn_cfg=FAST).to_json()


def _copy(src, dst):
    shutil.copytree(src, dst)
    return dst


def _retag(home, body: str) -> int:
    """Say in ``home``'s memory file that ``body`` learned every association; returns how many."""
    path = home / MEMORY_FILE
    doc = json.loads(path.read_text())
    for e in doc["entries"]:
        e["body"] = body
    path.write_text(json.dumps(doc))
    return len(doc["entries"])


@pytest.mark.slow
def test_the_body_that_learned_is_recorded(learned):
    _, first = learned
    s = first["strokes"][0]
    assert s["explorative_simulations"] > 0 and not s["transferred"] and s["learned_by"] == "left"
    assert first["body"] == {"drew": "left", "learned_by": ["left"], "transferred_strokes": 0}


@pytest.mark.slow
def test_a_stroke_another_body_learned_is_drawn_without_exploring(learned, tmp_path):
    home = _copy(learned[0], tmp_path / "home")
    assert _retag(home, "planar3") > 0
    j = teach("bump-up", home=home, mental_only=True, learn_cfg=FAST).to_json()
    s = j["strokes"][0]
    assert s["transferred"] and s["learned_by"] == "planar3"
    assert s["explorative_simulations"] == 0 and s["windows"] == []
    assert j["body"] == {"drew": "left", "learned_by": ["planar3"], "transferred_strokes": 1}
    # what another body learned is its lesson: this one adds nothing of it to memory
    assert j["memory"]["associations_added"] == 0
    # the same body recalling its own stroke is no transfer
    again = teach("bump-up", home=learned[0], mental_only=True, learn_cfg=FAST).to_json()["strokes"][0]
    assert again["recalled"] == ["stroke", "stroke"] and not again["transferred"] and again["learned_by"] == "left"


@pytest.mark.slow
def test_the_right_arm_draws_what_the_left_arm_learned(learned, tmp_path):
    home = _copy(learned[0], tmp_path / "home")
    s = teach("bump-up", home=home, learn_cfg=FAST, body=BodyChoice(arm="right"))
    j = s.to_json()
    st = j["strokes"][0]
    assert st["transferred"] and st["learned_by"] == "left" and st["explorative_simulations"] == 0
    assert j["body"]["drew"] == "right" and s.motor_program.joint_names[3:] == tuple(
        n for n in s.motor_program.joint_names if n.startswith("r_"))
    assert j["ink_score"] >= 0.90 and j["frechet_mm"] <= 3.0
