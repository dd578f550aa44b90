"""Lessons on the tilted, nearer board: the robot is not told where its paper is; it perceives it
from the demonstration, and draws on it as on the nominal board. Words are found by perception."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapeshaper.learning.words import is_word
from shapeshaper.world.scene import BoardPose

TILTED = BoardPose(5.0, 10.0)


def _placed(name):
    from shapeshaper.lesson.demonstration import drawing_area
    from shapeshaper.shapes import get_shape, shape_from_text
    from shapeshaper.shapes.placement import place

    sh = shape_from_text(name[5:]) if name.startswith("text:") else get_shape(name)
    pl = place(sh.trace, drawing_area())
    return [pl.to_paper_mm(pl.to_world(s)) for s in sh.trace.strokes]


@pytest.mark.parametrize("name, word", [("iCub", True), ("text:ab", True), ("text:hello", True), ("S", False),
                                        ("cross", False), ("tee", False), ("star", False), ("eight", False),
                                        ("text:S", False)])
def test_words_are_separate_marks_side_by_side(name, word):
    assert is_word(_placed(name)) is word


def test_word_grouping_needs_a_gap_not_a_name():
    a = np.array([[0.0, 0.0], [5.0, 10.0]])
    b = np.array([[8.0, 0.0], [12.0, 10.0]])  # 3 mm right of a
    assert is_word([a, b])
    assert not is_word([a, b - [2.0, 0.0]])  # 1 mm apart: below the smallest gap
    assert not is_word([a, b - [6.0, 0.0]])  # overlapping along x: one character
    assert not is_word([a])


def test_perceived_words_on_the_tilted_board(tmp_path):
    """From the eyes (learned calibration, the tilted board): the iCub signature is a word, the
    cross is not; the perceived paper tilt is within 1.5 deg of the true 5 deg."""
    from shapeshaper.lesson.calibrate import get_calibration
    from shapeshaper.lesson.demonstration import record_demonstration
    from shapeshaper.lesson.observe import observe
    from shapeshaper.shapes import get_shape
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom(board=TILTED) as room:
        calib, _ = get_calibration(tmp_path, room=room)
        for name, word in (("iCub", True), ("cross", False)):
            cmg = observe(record_demonstration(room, get_shape(name)), calib).cmg
            assert is_word([cmg.plane.to_mm(s) for s in cmg.strokes_world]) is word
            n = cmg.plane.normal
            assert abs(math.degrees(math.atan2(-n[2], n[1])) - 5.0) < 1.5


@pytest.mark.slow
@pytest.mark.parametrize("name", ["S", "bump-up"])
def test_a_lesson_on_the_tilted_board_draws_as_on_the_nominal_one(tmp_path, name):
    """Calibration, perception, learning and drawing unchanged on the tilted board, 10 mm nearer:
    within the bounds docs/drawing.md states from both scenes (ink Eq. 7 or judgement >= S_TG,
    Frechet to the demonstration as placed <= 3.5 mm, the ink's contact points within 2.5 mm of the
    TRUE tilted paper (RMS <= 1.5 mm), every stroke inked)."""
    from shapeshaper import config
    from shapeshaper.lesson.teach import teach

    s = teach(name, home=tmp_path, board=TILTED)
    r = s.real
    assert max(r.ink_score, r.ink_judgement) >= config.S_TG
    assert r.metrics["frechet_mm"] <= 3.5
    assert r.metrics["coverage"] == 1.0
    pts = np.concatenate(r.ink_strokes_world)
    d_mm = 1000.0 * s.demonstration.placement.distance(pts)  # the true tilted paper (evaluation)
    assert np.abs(d_mm).max() <= 2.5 and np.sqrt(np.mean(d_mm**2)) <= 1.5


def test_the_environment_builds_on_the_tilted_board(tmp_path):
    """``board_tilt_deg`` / ``board_offset_mm`` build the environment's room on the tilted board;
    the demonstration is placed on it, and a room of another scene is refused in one line."""
    from shapeshaper.env import drawing_env
    from shapeshaper.errors import UserError
    from shapeshaper.world.room import DrawingRoom

    env = drawing_env("line", home=tmp_path, board_tilt_deg=5.0, board_offset_mm=10.0)
    try:
        assert env.room.board == TILTED
        pl = env.task.demonstration.placement
        assert pl.tilt_rad == pytest.approx(math.radians(5.0)) and pl.y_paper_m == pytest.approx(0.31)
        ts = env.reset()
        for _ in range(3):
            ts = env.step(np.concatenate([ts.observation["joint_angles"], [0.0]]))
        assert np.all(np.isfinite(ts.observation["joint_angles"]))
    finally:
        env.close()
    with DrawingRoom() as nominal, pytest.raises(UserError) as e:
        drawing_env("line", home=tmp_path, room=nominal, board_tilt_deg=5.0)
    assert "\n" not in str(e.value)
