"""Interior via points (:mod:`shapeshaper.learning.vias`): found where the perceived line bends
more than once between two CPs (hand-made lines with known inflections and apexes), inserted in
drawing order among the motor targets, and used by learning to follow a line one bend per segment
cannot."""

import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.ct import CriticalPoint, ShapeGraph
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.goal import PaperPlane
from shapeshaper.learning import LearnConfig, ViaConfig, ViaPoints, find_via_points, learn_drawing, stroke_goals
from shapeshaper.learning.encoding import DEFAULT_BOX
from shapeshaper.learning.rehearsal import StrokeGoal
from test_learning_compose import FAST, body_q, goal_of  # noqa: F401  (fixture)

CENTRE = np.array([-0.20, config.BOARD_Y_M, -0.06])
PLANE = PaperPlane(CENTRE.copy(), np.array([0.0, 1.0, 0.0]))


def _goal(line_mm: np.ndarray, cp_index=(0, -1)) -> StrokeGoal:
    """A stroke's goal from a hand-made line (paper mm, samples uniform in time) with E points at
    the given sample indices (test input, not perception)."""
    idx = [i % len(line_mm) for i in cp_index]
    pts = tuple(CriticalPoint("E", line_mm[i], 0, i) for i in idx)
    tmpl = ShapeGraph(pts, units="mm", y_up=True, size=100.0, n_strokes=1)
    e = PLANE.basis()
    world = PLANE.point + (line_mm / 1000.0) @ e
    return StrokeGoal(0, tmpl, world[idx], PLANE, world)


X = np.linspace(0.0, 60.0, 121)


def test_an_inflection_between_two_cps_gets_one_via_point_at_the_crossing():
    line = np.column_stack([X, 5.0 * np.sin(2 * np.pi * X / 60.0)])  # one S-bend, inflection at x = 30
    v = find_via_points(_goal(line), ViaConfig(deep_frac=0.5))  # inflections only
    assert len(v) == 1 and v.before_cp.tolist() == [1]
    x_mm = PLANE.to_mm(v.p_world)[0]
    assert abs(x_mm[0] - 30.0) < 1.0 and abs(x_mm[1]) < 0.5
    assert v.time_frac[0] == pytest.approx(0.5, abs=0.02)


def test_a_deep_one_sided_bow_gets_its_apex_and_a_shallow_one_nothing():
    deep = np.column_stack([X, 15.0 * np.sin(np.pi * X / 60.0)])  # 25 % of the chord
    v = find_via_points(_goal(deep))
    assert len(v) == 1
    assert np.allclose(PLANE.to_mm(v.p_world)[0], [30.0, 15.0], atol=0.6)
    shallow = np.column_stack([X, 4.5 * np.sin(np.pi * X / 60.0)])  # 7.5 %: one bend follows it
    assert len(find_via_points(_goal(shallow))) == 0


def test_tremor_on_a_straight_line_is_not_a_bend():
    rng = np.random.default_rng(3)
    line = np.column_stack([X, 0.4 * rng.standard_normal(len(X))])  # +-0.4 mm pixel noise
    assert len(find_via_points(_goal(line))) == 0


def test_two_inflections_give_two_via_points_in_order_and_disabled_gives_none():
    line = np.column_stack([X, 6.0 * np.sin(3 * np.pi * X / 60.0)])  # inflections at x = 20, 40
    g = _goal(line)
    v = find_via_points(g, ViaConfig(deep_frac=0.5))  # inflections only
    x = PLANE.to_mm(v.p_world)[:, 0]
    assert len(v) == 2 and np.allclose(x, [20.0, 40.0], atol=1.0) and np.all(np.diff(v.sample) > 0)
    assert len(find_via_points(g, ViaConfig(enabled=False))) == 0


def test_via_points_are_motor_targets_in_drawing_order():
    v = ViaPoints(np.array([2, 2, 3]), np.array([10, 20, 40]), np.arange(9.0).reshape(3, 3) + 100,
                  np.array([0.25, 0.5, 0.5]))
    cps = np.arange(9.0).reshape(3, 3)  # three target CPs
    assert v.via_rows().tolist() == [1, 2, 4] and v.cp_rows(3).tolist() == [0, 3, 5]
    m = v.motor_targets(cps, offset_world=np.array([0.0, 1.0, 0.0]))
    assert np.array_equal(m[[0, 3, 5]], cps)
    assert np.array_equal(m[[1, 2, 4]], v.p_world + [0.0, 1.0, 0.0])
    genes = DEFAULT_BOX.neutral(3)
    genes[:, 0] = [0.1, 0.2, 0.3]
    sg = v.split_genes(genes, DEFAULT_BOX)
    assert sg.shape == (6, 4)
    assert sg[:, 0].tolist() == pytest.approx([0.1, 0.2, 0.2, 0.2, 0.3, 0.3])  # each piece takes its CP's gene
    d = genes[1, 3]
    assert sg[1:4, 3].tolist() == pytest.approx(np.clip(3 * d * np.array([0.25, 0.25, 0.5]), DEFAULT_BOX.dur_min,
                                                        DEFAULT_BOX.dur_max).tolist())


def test_bad_via_numbers_are_refused():
    with pytest.raises(InvalidArgumentError, match="min_samples"):
        ViaConfig(min_samples=2)
    with pytest.raises(InvalidArgumentError, match=">= 0"):
        ViaConfig(deep_frac=-0.1)


@pytest.fixture(scope="module")
def s_both(body_q):  # noqa: F811
    from shapeshaper.learning.line_following import LineFollowingConfig

    body, q = body_q
    cmg = goal_of("S")
    plain = LearnConfig(**{**FAST.__dict__, "line_following": LineFollowingConfig(vias=ViaConfig(enabled=False))})
    return cmg, learn_drawing(body, q, cmg, cfg=plain), learn_drawing(body, q, cmg, cfg=FAST)


def test_the_s_diagonal_is_followed_through_its_inflection(s_both):
    cmg, plain, via = s_both
    goal = stroke_goals(cmg)[0]
    sl = via.strokes[0]
    assert len(sl.vias) >= 1 and len(sl.genes) == goal.n_targets + len(sl.vias)
    # the S's inflection (between its 2nd and 3rd bumps) is among them
    assert 3 in sl.vias.before_cp.tolist()
    assert sl.line_error_mm < plain.strokes[0].line_error_mm - 0.5
    assert sl.score >= config.S_TG and via.n_sims == plain.n_sims
    j = sl.to_json(cmg.plane)
    assert len(j["via_points"]) == len(sl.vias) and sum(1 for p in j["params"] if p.get("via")) == len(sl.vias)
    assert sl.memory_genes.shape == (goal.n_targets, 4)  # memory keeps the CP targets' genes only


def test_the_learned_path_passes_through_its_via_points(s_both):
    cmg, _, via = s_both
    sl = via.strokes[0]
    p = cmg.plane.to_mm(sl.p_tip_world)
    for q in cmg.plane.to_mm(sl.vias.p_world):
        assert np.min(np.linalg.norm(p - q, axis=1)) < 1.0  # TBG terminal attractors: through each target


def test_halves_that_still_bow_deeply_get_their_apexes_too():
    line = np.column_stack([X, 7.5 * np.sin(2 * np.pi * X / 60.0)])  # each half: 25 % of its 30 mm chord
    v = find_via_points(_goal(line))
    assert np.allclose(PLANE.to_mm(v.p_world), [[15.0, 7.5], [30.0, 0.0], [45.0, -7.5]], atol=0.8)


def test_via_points_add_no_samples_and_the_relaxation_stays_as_accurate(s_both, body_q):  # noqa: F811
    """A stroke with via points is imagined with as many samples as its CP targets alone call for,
    within 0.05 mm RMS of the same equations integrated 4 x finer at every sample (the reference)
    and of its own virtual trajectory."""
    from dataclasses import replace

    from shapeshaper.learning.encoding import to_shaping_params
    from shapeshaper.learning.rehearsal import Rehearsal
    from shapeshaper.motor.pmp import imagine

    body, _ = body_q
    cmg, _, via = s_both
    sl, goal = via.strokes[0], stroke_goals(cmg)[0]
    reh = Rehearsal(body, sl.q[0], goal, samples_per_target=1500).with_vias(sl.vias)
    m = len(sl.genes)
    assert m > goal.n_targets and reh.n_samples(m) == 1500 * goal.n_targets + 1
    assert Rehearsal(body, sl.q[0], goal, samples_per_target=1500).n_samples(goal.n_targets) == reh.n_samples(m)
    sim = reh.simulate(sl.genes)
    assert sim.p_tip_world.shape[1] == len(sim.t) and sim.t[-1] == pytest.approx(float(m))
    fine = imagine(body, sl.q[0], reh.p_targets, to_shaping_params(sl.genes[None], total=float(m)),
                   n_samples=4 * 1500 * m + 1, duration=float(m), p_start_world=reh.p_start,
                   pmp=replace(reh.pmp, relax_every=1), store_joints=False, store_gains=False)
    tq = np.linspace(0.0, float(m), 2001)
    at = lambda s: np.column_stack([np.interp(tq, s.t, s.p_tip_world[0][:, k]) for k in range(3)])  # noqa: E731
    d_mm = 1e3 * np.linalg.norm(at(sim) - at(fine), axis=1)
    track_mm = 1e3 * np.linalg.norm(sim.p_tip_world[0] - sim.p_virtual_world[0], axis=1)
    assert np.sqrt(np.mean(d_mm ** 2)) <= 0.05
    assert np.sqrt(np.mean(track_mm ** 2)) <= 0.05
