"""Corners through the eyes: a stroke that stops and turns sharply is seen as a cusp (C).

The teacher's pen stops at every corner that turns by more than 60° (``TeacherTiming.corner_deg``),
so a V (opening 30-75°, a turn of 105-150°) and a zig-zag of such V's are, by construction,
E C E and E C C C E: both velocities vanish at each tip (Eq. 4). The eyes look down at the board
and foreshorten its vertical, which widens the angle they see; the CMG keeps the cusps the
rectified view measures.
"""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.lesson.calibrate import BabbleConfig, babble
from shapeshaper.lesson.demonstration import record_demonstration
from shapeshaper.lesson.observe import _cusps_foreshortened, observe
from shapeshaper.shapes.library import Shape
from shapeshaper.shapes.trace import Trace


def _v(opening_deg: float, height_mm: float = 30.0) -> np.ndarray:
    half = np.tan(np.radians(opening_deg / 2)) * height_mm
    return np.array([[-half, height_mm], [0.0, 0.0], [half, height_mm]])


def _zigzag(opening_deg: float, tips: int = 3, height_mm: float = 20.0) -> np.ndarray:
    half = np.tan(np.radians(opening_deg / 2)) * height_mm
    return np.array([[i * half, height_mm * (i % 2)] for i in range(tips + 2)])


def test_only_cusps_seen_as_bumps_count_as_foreshortened():
    assert _cusps_foreshortened(("E", "B", "E"), ("E", "C", "E"))
    assert _cusps_foreshortened(("E", "B", "B", "E"), ("E", "C", "B", "E"))
    assert not _cusps_foreshortened(("E", "B", "E"), ("E", "B", "B", "E"))   # an extra CP
    assert not _cusps_foreshortened(("E", "C", "E"), ("E", "B", "E"))        # the other way round
    assert not _cusps_foreshortened(("E", "W", "E"), ("E", "C", "E"))


@pytest.fixture(scope="module")
def eyes():
    from shapeshaper.world.room import DrawingRoom

    room = DrawingRoom()
    calib = babble(room, BabbleConfig()).calibration
    yield room, calib
    room.close()


@pytest.mark.slow
@pytest.mark.parametrize("name, stroke, types", [
    ("V30", _v(30), ("E", "C", "E")),
    ("V60", _v(60), ("E", "C", "E")),
    ("V75", _v(75), ("E", "C", "E")),
    ("zigzag45", _zigzag(45), ("E", "C", "C", "C", "E")),
    ("zigzag60", _zigzag(60), ("E", "C", "C", "C", "E")),
])
def test_a_corner_where_the_pen_stops_is_a_cusp_in_the_cmg(eyes, name, stroke, types):
    room, calib = eyes
    shape = Shape(name=name, description=name, trace=Trace((stroke,), name=name), source="file")
    demo = record_demonstration(room, shape)
    obs = observe(demo, calib)
    assert obs.cmg.types == types
    # each cusp where the teacher's pen turned: within 2 mm of the V's tip on the paper
    tips_mm = stroke[1:-1]
    seen_mm = np.array([obs.cmg.plane.to_mm(cp.pos)[0] for cp in obs.cmg.critical_points if cp.type == "C"])
    placed = np.array([obs.cmg.plane.to_mm(p)[0] for p in demo.placement.to_world(tips_mm)])
    assert np.max(np.linalg.norm(seen_mm - placed, axis=1)) < 2.0
