"""Learning strokes and drawings in mental space: targets reached, determinism, memory reuse,
pen-up / pen-down, the motor program, word layout."""

import numpy as np
import pytest

from shapeshaper import config, load_model
from shapeshaper.ct import analyze
from shapeshaper.goal import MotorGoal, MotorGoalPoint, PaperPlane
from shapeshaper.learning import LearnConfig, LongTermMemory, learn_drawing, stroke_goals
from shapeshaper.learning.words import even_gap_mm, gaps_mm, group_characters, next_offset_mm
from shapeshaper.motor import BodyModel
from shapeshaper.shapes import get_shape

CENTRE = np.array([-0.20, config.BOARD_Y_M, -0.06])


def goal_of(name: str) -> MotorGoal:
    """A CMG made directly from a built-in trace on the paper (test input, not perception)."""
    plane = PaperPlane(CENTRE.copy(), np.array([0.0, 1.0, 0.0]))
    strokes = tuple(np.column_stack([CENTRE[0] + s[:, 0] / 1000, np.full(len(s), CENTRE[1]),
                                     CENTRE[2] + s[:, 1] / 1000])
                    for s in get_shape(name).trace.strokes)
    g = analyze([plane.to_mm(s) for s in strokes])
    e = plane.basis()
    cps = tuple(MotorGoalPoint(cp.type, plane.point + cp.pos / 1000 @ e, cp.stroke, cp.index, cp.orientation)
                for cp in g.points)
    return MotorGoal(cps, strokes, plane)


@pytest.fixture(scope="module")
def body_q():
    import mujoco

    model = load_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    body = BodyModel.from_model(model)
    return body, body.chain.q_from_qpos(data.qpos)


FAST = LearnConfig(samples_per_target=300, reach_samples=300)


def test_bump_from_scratch_reaches_target_and_is_deterministic(body_q):
    body, q = body_q
    a = learn_drawing(body, q, goal_of("bump-up"), cfg=FAST)
    b = learn_drawing(body, q, goal_of("bump-up"), cfg=FAST)
    assert a.strokes[0].score >= config.S_TG and a.score >= config.S_TG
    assert np.array_equal(a.strokes[0].genes, b.strokes[0].genes) and a.n_sims == b.n_sims
    assert a.n_sims >= 1


def test_memory_reuse_needs_fewer_simulations(body_q, tmp_path):
    body, q = body_q
    mem = LongTermMemory.open(tmp_path)
    first = learn_drawing(body, q, goal_of("bump-up"), cfg=FAST, memory=mem, shape_name="bump-up")
    assert first.memory_added > 0
    again = learn_drawing(body, q, goal_of("bump-up"), cfg=FAST, memory=LongTermMemory.open(tmp_path))
    assert again.strokes[0].recalled[0] == "stroke"
    assert again.n_sims < first.n_sims and again.strokes[0].score >= config.S_TG


def test_a_stroke_recalled_whole_is_drawn_along_the_line_memory_followed(body_q, tmp_path):
    """The S learned once (its line followed through via points) and seen again: memory gives
    the followed line back, checked in one simulation, and the same stroke is learned."""
    body, q = body_q
    first = learn_drawing(body, q, goal_of("S"), cfg=FAST, memory=LongTermMemory.open(tmp_path))
    s1 = first.strokes[0]
    assert len(s1.vias) and s1.line_following_sims > 1
    again = learn_drawing(body, q, goal_of("S"), cfg=FAST, memory=LongTermMemory.open(tmp_path))
    s2 = again.strokes[0]
    assert s2.recalled[0] == "stroke" and s2.line_following_sims == 1
    np.testing.assert_allclose(s2.genes, s1.genes, rtol=0, atol=1e-12)  # as kept in JSON: exp / log
    np.testing.assert_array_equal(s2.vias.before_cp, s1.vias.before_cp)
    assert s2.score == pytest.approx(s1.score, abs=1e-6)
    np.testing.assert_allclose(s2.p_tip_world, s1.p_tip_world, rtol=0, atol=1e-9)  # the same motor command set
    # memory keeps the path error of the path as drawn (every sample relaxed); the recall measures it again
    assert s2.line_error_mm == pytest.approx(s1.line_error_drawn_mm, abs=1e-9)
    assert s2.line_error_drawn_mm == pytest.approx(s1.line_error_drawn_mm, abs=1e-9)
    # with the line forgotten, the same recall follows the line anew
    plain = LongTermMemory.open(tmp_path)
    plain.entries = [e if e.kind == "cp" else type(e)(e.kind, e.types, e.orientations, e.geometry, e.genes, e.score)
                     for e in plain.entries]
    anew = learn_drawing(body, q, goal_of("S"), cfg=FAST, memory=LongTermMemory(None, plain.entries))
    assert anew.strokes[0].recalled[0] == "stroke" and anew.strokes[0].line_following_sims > 1


def test_S_composed_from_bump_knowledge(body_q, tmp_path):
    body, q = body_q
    mem = LongTermMemory.open(tmp_path)
    learn_drawing(body, q, goal_of("bump-up"), cfg=FAST, memory=mem)
    s = learn_drawing(body, q, goal_of("S"), cfg=FAST, memory=mem)
    assert all(r == "cp" for r in s.strokes[0].recalled)  # sub-shape knowledge, not the whole S
    assert s.strokes[0].score >= config.S_TG and s.n_sims <= 9


def test_S_from_scratch_uses_fifo_windows(body_q):
    body, q = body_q
    s = learn_drawing(body, q, goal_of("S"), cfg=FAST)
    w = s.strokes[0].windows
    assert [x[:2] for x in w[:4]] == [(0, 2), (1, 3), (2, 4), (3, 5)]
    assert s.strokes[0].score >= config.S_TG


def test_multi_stroke_program_has_pen_up_down(body_q):
    body, q = body_q
    d = learn_drawing(body, q, goal_of("cross"), cfg=FAST)
    p = d.program
    kinds = [s[0] for s in p.segments]
    assert kinds == ["reach", "stroke", "reach", "stroke", "reach"] and p.n_pen_up_down == 1
    assert p.q.shape == (p.n_samples, 10) and np.all(np.diff(p.t) > 0)
    # pen down exactly on the strokes; during the pen-up the tip leaves the paper toward the robot
    _, _, a, b = p.segments[2]
    assert not p.pen_down[a:b].any() and p.pen_down[p.segments[1][2]:p.segments[1][3]].all()
    assert p.p_tip_world[a:b, 1].min() < config.BOARD_Y_M - 0.02
    assert all(s.score >= config.S_TG for s in d.strokes)


def test_word_layout_even_spacing_no_overlap():
    strokes = [np.array([[0.0, 0], [0, 10]]), np.array([[-1.0, 12], [1, 12]]), np.array([[4.0, 0], [9, 10]]),
               np.array([[15.0, 0], [20, 10]])]
    groups = group_characters(strokes)
    assert groups == [[0, 1], [2], [3]]
    gap = even_gap_mm(strokes, groups)
    assert gap == pytest.approx(np.mean(gaps_mm(strokes, groups)))
    dx = next_offset_mm(12.0, [strokes[2]], gap)
    assert 4.0 + dx == pytest.approx(12.0 + gap)


def test_stroke_goals_split_the_cmg():
    goals = stroke_goals(goal_of("tee"))
    assert len(goals) == 2 and goals[0].template.types == ("E", "E")


def _cmg_of_strokes(strokes_mm) -> MotorGoal:
    """A CMG of strokes given in paper mm about the drawing-area centre (test input)."""
    plane = PaperPlane(CENTRE.copy(), np.array([0.0, 1.0, 0.0]))
    sw = tuple(np.column_stack([CENTRE[0] + s[:, 0] / 1000, np.full(len(s), CENTRE[1]), CENTRE[2] + s[:, 1] / 1000])
               for s in strokes_mm)
    g = analyze([plane.to_mm(s) for s in sw])
    e = plane.basis()
    return MotorGoal(tuple(MotorGoalPoint(cp.type, plane.point + cp.pos / 1000 @ e, cp.stroke, cp.index)
                           for cp in g.points), sw, plane)


def test_contact_is_a_target_of_the_stroke_that_makes_it():
    # the built-in contact: the line y = x from (-20, -20) to (20, 20), then a parabola tangent to
    # it at its vertex, the origin (mm on the paper, here the plane's own origin)
    goals = stroke_goals(goal_of("contact"))
    assert [g.template.types for g in goals] == [("E", "E"), ("E", "Co", "E")]
    co = goals[1].template.points[1]
    assert np.hypot(*co.pos) < 1.0
    arc = get_shape("contact").trace.strokes[1]
    assert abs(co.index - int(np.argmin(np.hypot(arc[:, 0], arc[:, 1])))) <= 3  # the visit on the arc
    assert np.allclose(goals[1].p_cp_world[1], CENTRE + np.array([co.pos[0], 0.0, co.pos[1]]) / 1000)


def test_contact_pinned_by_a_bump_adds_no_target():
    # y = x^2 / 60 resting on y = 0: the bump's B (its lowest point) is the contact itself
    x = np.linspace(-20.0, 20.0, 201)
    cmg = _cmg_of_strokes([np.column_stack([x, 0 * x]), np.column_stack([x, x**2 / 60])])
    assert "Co" in cmg.types
    assert [g.template.types for g in stroke_goals(cmg)] == [("E", "E"), ("E", "B", "E")]


def test_contact_learned_where_the_teacher_touched(body_q):
    # the learned second stroke touches the line at the hand-derived contact (the origin) and the
    # drawing has that one Co: a single E-E segment bent by one stiffness ratio touched ~5 mm off
    body, q = body_q
    cmg = goal_of("contact")
    d = learn_drawing(body, q, cmg, cfg=FAST)
    from shapeshaper.learning.rehearsal import path_mm

    amp = analyze([path_mm(cmg.plane, s.p_tip_world) for s in d.strokes], y_up=True, units="mm")
    cos = [cp for cp in amp.points if cp.type == "Co"]
    assert len(cos) == 1 and np.hypot(*cos[0].pos) < 1.5
    assert d.strokes[1].score >= config.S_TG and d.score >= config.S_TG


def test_stroke_score_is_eq7_and_the_path_penalty_is_reported_apart(body_q):
    """The learned stroke's ``score`` is Eq. 7 of its predicted path against its AVP, computed
    here from the path alone; the search's tie-break is ``path_penalty`` (0.01 per mm of the
    path's mean deviation), never in ``score``."""
    from shapeshaper.learning.rehearsal import Rehearsal, path_mm, score_graphs

    body, q = body_q
    cmg = goal_of("bump-up")
    d = learn_drawing(body, q, cmg, cfg=FAST)
    sl = d.strokes[0]
    goal = stroke_goals(cmg)[0]
    amp = analyze([path_mm(cmg.plane, sl.p_tip_world)], y_up=True, units="mm")
    assert sl.score == pytest.approx(score_graphs(goal.template, amp), abs=1e-12)
    reh = Rehearsal(body, q, goal, samples_per_target=FAST.samples_per_target)
    dev = reh.path_deviation_mm(sl.p_tip_world, 0, len(goal.template.points) - 1)
    assert dev > 0.0
    assert sl.path_penalty == pytest.approx(FAST.path_tiebreak_per_mm * dev, rel=1e-9)
    j = sl.to_json()
    assert j["score"] == round(sl.score, 4) and j["path_penalty"] == round(sl.path_penalty, 4)
