"""The teacher's demonstration watched from another posture: the eyes render where they are."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.lesson.demonstration import record_demonstration
from shapeshaper.shapes import get_shape
from shapeshaper.vision.tracking import GREEN_PEN, track
from shapeshaper.world.gaze import with_trunk
from shapeshaper.world.poses import look_pose

LEANED_IN = np.array([0.44, 0.25, -0.11])
"""A trunk posture the closer look chooses for a drawing at the area's centre (pitch, roll, yaw), rad."""


def test_a_demonstration_watched_leaning_in_is_seen_from_that_posture(room):
    """With the trunk leaned in, the pen's ball is tracked where MuJoCo's own camera at that
    posture projects it (< 1.5 px: the pen's shaft hides part of the ball), tens of pixels from
    where the eyes at home see it."""
    shape = get_shape("bump-up")
    home = track(record_demonstration(room, shape).frames_left, GREEN_PEN)
    q = with_trunk(room.model, look_pose(room.model), LEANED_IN)
    demo = record_demonstration(room, shape, posture=q)
    leaned = track(demo.frames_left, GREEN_PEN)
    frames = np.linspace(0, demo.n_frames - 1, 9).astype(int)
    errs, moved = [], []
    for k in frames:
        room.set_pen(demo.p_pen_world_true[k])
        expected = room.true_camera("left_eye").project(room.data.geom("teacher_pen_marker").xpos)[0]
        assert not leaned.lost[k]
        errs.append(float(np.hypot(leaned.u[k] - expected[0], leaned.v[k] - expected[1])))
        moved.append(float(np.hypot(leaned.u[k] - home.u[k], leaned.v[k] - home.v[k])))
    room.set_pen(None)
    assert max(errs) < 1.5
    assert min(moved) > 20.0


def test_a_posture_and_the_arm_out_of_view_are_not_both_given(room):
    with pytest.raises(InvalidArgumentError, match="not both"):
        record_demonstration(room, get_shape("dot"), arm_out_of_view=True, posture=look_pose(room.model))
