"""The rehearsal's path tie-break (beyond Eq. 7): of imagined paths Eq. 7 scores alike, the one
nearer the demonstrated stroke scores higher, by ``path_tiebreak_per_mm`` per mm of deviation."""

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


def _rehearsal(tiebreak=0.0):
    reh = Rehearsal.__new__(Rehearsal)  # only the scoring is exercised: no body model needed
    reh.goal = _goal()
    reh.context = None
    reh.path_tiebreak_per_mm = tiebreak
    reh._amps = {}  # the analyses of the current batch
    return reh


def test_the_demonstrated_path_itself_deviates_by_zero():
    reh = _rehearsal()
    assert reh.path_deviation_mm(reh.goal.p_demo_world, 0, 2) == pytest.approx(0.0, abs=1e-9)


def test_a_path_shifted_off_the_stroke_deviates_by_about_the_shift():
    reh = _rehearsal()
    shifted = reh.goal.p_demo_world + np.array([0.0, 0.0, 0.002])  # 2 mm up
    d = reh.path_deviation_mm(shifted, 0, 2)
    assert 1.2 < d <= 2.0 + 1e-9  # the ends overlap the stroke partly, the middle is 2 mm off


def test_the_straight_chord_of_a_bump_deviates_by_millimetres():
    reh = _rehearsal()
    chord = np.linspace(reh.goal.p_demo_world[0], reh.goal.p_demo_world[30], 50)
    chord = np.vstack([chord, np.linspace(reh.goal.p_demo_world[30], reh.goal.p_demo_world[60], 50)])
    assert reh.path_deviation_mm(chord, 0, 2) > 1.0


def _scores(reh, paths):
    """Rehearsal.score_simulation on given imagined paths (one target gene per CP after the start)."""
    from types import SimpleNamespace

    sim = SimpleNamespace(p_tip_world=np.stack(paths))
    genes = np.zeros((len(paths), 2, 4))
    genes[:, :, 3] = 1.0  # two segments of equal duration: the whole path is scored
    return reh.score_simulation(sim, genes)


def test_tiebreak_prefers_the_faithful_path_among_equal_scores():
    """Two E-B-E paths through the same CPs: the demonstrated parabola and a flatter-topped bump.
    Eq. 7 gives both (nearly) the same score; with the tie-break the parabola wins, and each
    loses exactly 0.01 per mm of its deviation."""
    demo = _goal().p_demo_world
    x = demo[:, 0]
    flat = np.column_stack([x, demo[:, 1], 0.02 * (1 - (x / 0.03) ** 4)])
    plain = _scores(_rehearsal(0.0), [demo, flat])
    reh = _rehearsal(0.01)
    tied = _scores(reh, [demo, flat])
    assert plain[0] > 0.86 and plain[1] > 0.86 and abs(plain[0] - plain[1]) < 0.05
    d = [reh.path_deviation_mm(p, 0, 2) for p in (demo, flat)]
    assert d[0] < 0.01 < 1.0 < d[1]
    np.testing.assert_allclose(tied, plain - 0.01 * np.array(d), atol=1e-12)
    assert tied[0] > tied[1]


def test_a_dot_has_no_path_to_deviate_from():
    reh = _rehearsal()
    dot = StrokeGoal(0, ShapeGraph((CriticalPoint("D", np.array([0.0, 0.0]), 0, 0),), units="mm", y_up=True,
                                   size=0.0, n_strokes=1),
                      reh.goal.p_demo_world[:1], _Plane(), reh.goal.p_demo_world[:3])
    reh.goal = dot
    assert reh.path_deviation_mm(reh.goal.p_demo_world, 0, 1) == 0.0
