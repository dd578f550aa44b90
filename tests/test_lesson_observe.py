"""Watching the teacher: both eyes' AVPs, pen on paper, the CMG vs where the teacher drew."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.ct import analyze
from shapeshaper.lesson.calibrate import BabbleConfig, babble
from shapeshaper.lesson.demonstration import record_demonstration
from shapeshaper.lesson.observe import SMOOTH_FRAMES, observe, smooth_in_time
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
BOUND_MM: dict[str, tuple[float, float]] = {}
"""Per-shape bounds (paper plane, 3-D) where docs/benchmarks.md states an exception; every
built-in: 1.5 mm in the paper plane (measured 0.44-1.39 mm, the track smoothed over time) and
2.5 mm in 3-D (1.31-2.00 mm)."""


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


def test_smoothing_in_time_keeps_lines_ends_and_stops_and_lowers_noise():
    """:func:`smooth_in_time`: a track moving at constant velocity is unchanged (a Gaussian of a
    linear function is itself, and point reflection keeps the ends' line); frames where the pen
    stopped stay where it stopped; frame-to-frame noise of 1 mm is lowered below 0.6 mm."""
    t = np.arange(40.0)
    line = np.column_stack([2.0 * t, -0.5 * t + 3.0, np.full_like(t, 0.32)])
    assert np.allclose(smooth_in_time(line, SMOOTH_FRAMES), line, atol=1e-12)
    stop = np.vstack([line[:20], np.repeat(line[19:20], 10, axis=0), line[20:]])  # 10 frames at rest
    sm = smooth_in_time(stop, SMOOTH_FRAMES)
    assert np.allclose(sm[23:27], stop[23:27], atol=1e-3)  # 3 frames inside the stop: it stays put
    assert np.allclose(sm[[0, -1]], stop[[0, -1]])
    noise = np.random.default_rng(0).normal(0.0, 1.0, line.shape)
    err = smooth_in_time(line + noise, SMOOTH_FRAMES) - line
    assert np.sqrt(np.mean(err[3:-3] ** 2)) < 0.6
