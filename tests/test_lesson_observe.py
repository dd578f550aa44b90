"""Watching the teacher: both eyes' AVPs, pen on paper, the CMG vs where the teacher drew."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.ct import analyze
from shapeshaper.lesson.calibrate import BabbleConfig, babble
from shapeshaper.lesson.demonstration import record_demonstration
from shapeshaper.lesson.observe import observe
from shapeshaper.shapes import BUILTIN_NAMES, get_shape


@pytest.fixture(scope="module")
def setup():
    from shapeshaper.world.room import DrawingRoom

    room = DrawingRoom()
    calib = babble(room, BabbleConfig()).calibration
    yield room, calib
    room.close()


def _truth(demo, shape):
    """CPs of the shape as the teacher drew it on the paper (mm in the world x-z plane)."""
    return analyze([demo.placement.to_world(s)[:, [0, 2]] * 1000.0 for s in shape.trace.strokes])


FAST_SHAPES = ("line", "bump-up", "bump-left", "cusp", "cross", "tee", "angle", "S")
TYPES_DIFFER = {"gandhi"}
"""Known: the CMG of ``gandhi`` has an extra T and C (docs/benchmarks.md); no CP-to-CP comparison."""
BOUND_MM = {"eight": (3.0, 3.5)}
"""Per-shape bounds (paper plane, 3-D) where docs/benchmarks.md states an exception; every other
built-in: 1.5 mm in the paper plane (measured 0.41-1.42 mm) and 2.5 mm in 3-D (1.32-2.13 mm);
``eight`` measured 2.74 mm and 3.02 mm."""


@pytest.mark.parametrize("name", [n if n in FAST_SHAPES else pytest.param(n, marks=pytest.mark.slow)
                                  for n in sorted(set(BUILTIN_NAMES) - TYPES_DIFFER)])
def test_cmg_matches_where_the_teacher_drew(setup, name):
    """The CMG's CPs against the CPs of the trace where the teacher drew it (simulator truth):
    same types, RMS distance within the shape's bound."""
    room, calib = setup
    shape = get_shape(name)
    demo = record_demonstration(room, shape)
    obs = observe(demo, calib, robot_model=room.model)
    truth = _truth(demo, shape)
    assert obs.cmg.types == truth.types
    p = obs.cmg.positions_world
    t = np.array([[cp.pos[0] / 1000, 0.32, cp.pos[1] / 1000] for cp in truth.points])
    in_plane = 1000 * np.sqrt(np.mean(np.sum((p - t)[:, [0, 2]] ** 2, axis=1)))
    full = 1000 * np.sqrt(np.mean(np.sum((p - t) ** 2, axis=1)))
    plane_mm, full_mm = BOUND_MM.get(name, (1.5, 2.5))
    assert in_plane <= plane_mm, in_plane
    assert full <= full_mm, full
    assert np.all(np.isfinite(obs.marker_world))


EYES_DISAGREE = {"contact"}
"""Known: the right eye reads an extra bump where the contact's arc leaves the line."""


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(set(BUILTIN_NAMES) - EYES_DISAGREE))
def test_both_eyes_give_the_same_avp(setup, name):
    room, calib = setup
    obs = observe(record_demonstration(room, get_shape(name)), calib)
    assert obs.eyes_agree, (obs.avp_left.types, obs.avp_right.types)


def test_pen_on_paper_segmentation_matches_the_teacher(setup):
    room, calib = setup
    shape = get_shape("cross")
    demo = record_demonstration(room, shape)
    obs = observe(demo, calib)
    assert len(obs.stroke_frames) == 2
    # frames judged down are (nearly) the frames the pen touched the paper
    disagree = np.sum(obs.pen_down != demo.timeline.down)
    assert disagree <= 4 * len(obs.stroke_frames)


def test_the_plane_is_estimated_near_the_paper(setup):
    room, calib = setup
    obs = observe(record_demonstration(room, get_shape("S")), calib)
    assert abs(obs.cmg.plane.point[1] - 0.32) < 0.003
    assert obs.cmg.plane.normal @ [0, 1, 0] > np.cos(np.radians(3))


def test_a_dot_is_a_dot(setup):
    room, calib = setup
    obs = observe(record_demonstration(room, get_shape("dot")), calib)
    assert obs.cmg.types == ("D",)


def test_lost_marker_frames_never_give_nan(setup):
    """The pen hidden from the left eye for 8 frames mid-stroke: tracks and CMG stay finite."""
    room, calib = setup
    demo = record_demonstration(room, get_shape("bump-up"))
    frames = demo.frames_left.copy()
    frames[25:33] = frames[0, :1, :1]  # blank: no green anywhere
    from dataclasses import replace

    obs = observe(replace(demo, frames_left=frames), calib)
    assert obs.track_left.lost[25:33].all()
    assert np.all(np.isfinite(obs.track_left.uv)) and np.all(np.isfinite(obs.marker_world))
    assert np.all(np.isfinite(obs.cmg.positions_world))
    assert obs.cmg.types[0] == "E" and obs.cmg.types[-1] == "E"
