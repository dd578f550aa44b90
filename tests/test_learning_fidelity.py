"""The optional path-fidelity term of the rehearsal (beyond Eq. 7): a faithful path loses nothing,
a path off the demonstrated stroke loses score as exp(-(d/d0)^2)."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.ct import CriticalPoint, ShapeGraph
from shapeshaper.learning.rehearsal import Rehearsal, StrokeGoal


class _Plane:
    point = np.array([0.0, 0.32, 0.0])
    normal = np.array([0.0, 1.0, 0.0])

    def to_mm(self, p):
        p = np.atleast_2d(p)
        return 1000.0 * np.column_stack([p[:, 0] - self.point[0], p[:, 2] - self.point[2]])


def _goal():
    x = np.linspace(-0.03, 0.03, 61)
    demo = np.column_stack([x, np.full_like(x, 0.32), 0.02 * (1 - (x / 0.03) ** 2)])
    pts = (CriticalPoint("E", np.array([-30.0, 0.0]), 0, 0), CriticalPoint("B", np.array([0.0, 20.0]), 0, 30, "Vmax"),
           CriticalPoint("E", np.array([30.0, 0.0]), 0, 60))
    g = ShapeGraph(pts, units="mm", y_up=True, size=70.0, n_strokes=1)
    return StrokeGoal(0, g, demo[[0, 30, 60]], _Plane(), demo)


def _rehearsal(d0):
    reh = Rehearsal.__new__(Rehearsal)  # only the scoring helpers are exercised
    reh.goal = _goal()
    reh.path_d0_mm = d0
    return reh


def test_the_demonstrated_path_itself_deviates_by_zero():
    reh = _rehearsal(3.0)
    assert reh.path_deviation_mm(reh.goal.p_demo_world, 0, 2) == pytest.approx(0.0, abs=1e-9)


def test_a_path_shifted_off_the_stroke_deviates_by_about_the_shift():
    reh = _rehearsal(3.0)
    shifted = reh.goal.p_demo_world + np.array([0.0, 0.0, 0.002])  # 2 mm up
    d = reh.path_deviation_mm(shifted, 0, 2)
    assert 1.2 < d <= 2.0 + 1e-9  # the ends overlap the stroke partly, the middle is 2 mm off


def test_the_straight_chord_of_a_bump_deviates_by_millimetres():
    reh = _rehearsal(3.0)
    chord = np.linspace(reh.goal.p_demo_world[0], reh.goal.p_demo_world[30], 50)
    chord = np.vstack([chord, np.linspace(reh.goal.p_demo_world[30], reh.goal.p_demo_world[60], 50)])
    assert reh.path_deviation_mm(chord, 0, 2) > 1.0


def test_tiebreak_prefers_the_faithful_path_among_equal_scores():
    """With the tie-break, of two paths Eq. 7 scores alike the one nearer the demonstrated stroke
    scores higher, by 0.01 per mm of mean deviation."""
    reh = _rehearsal(None)
    reh.path_tiebreak_per_mm = 0.01
    demo = reh.goal.p_demo_world
    chord = np.vstack([np.linspace(demo[0], demo[30], 50), np.linspace(demo[30], demo[60], 50)])
    d_demo = reh.path_deviation_mm(demo, 0, 2)
    d_chord = reh.path_deviation_mm(chord, 0, 2)
    assert 1.0 - 0.01 * d_demo > 1.0 - 0.01 * d_chord


def test_a_dot_has_no_path_to_deviate_from():
    reh = _rehearsal(None)
    dot = StrokeGoal(0, ShapeGraph((CriticalPoint("D", np.array([0.0, 0.0]), 0, 0),), units="mm", y_up=True,
                                   size=0.0, n_strokes=1), reh.goal.p_demo_world[:1], _Plane(), reh.goal.p_demo_world[:3])
    reh.goal = dot
    assert reh.path_deviation_mm(reh.goal.p_demo_world, 0, 1) == 0.0
