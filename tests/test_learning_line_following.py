"""Following the teacher's line (beyond Eq. 7, :mod:`shapeshaper.learning.line_following`): the imagined
path comes nearer the perceived stroke, the Eq. 7 score is kept, the same seed gives the same genes,
and the simulations are counted apart from the exploration."""

import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning import LearnConfig, learn_drawing, stroke_goals
from shapeshaper.learning.encoding import DEFAULT_BOX
from shapeshaper.learning.line_following import LineFollowingConfig, follow_line
from shapeshaper.learning.rehearsal import Rehearsal
from shapeshaper.metrics import frechet_distance
from test_learning_compose import FAST, body_q, goal_of  # noqa: F401  (fixture)

OFF = LearnConfig(**{**FAST.__dict__, "line_following": LineFollowingConfig(sims_per_target=0)})
ON = LearnConfig(**{**FAST.__dict__, "line_following": LineFollowingConfig(sims_per_target=160)})


def _frechet_to_demo(goal, p_tip_world):
    plane = goal.plane
    return frechet_distance(plane.to_mm(p_tip_world[::3]), plane.to_mm(goal.p_demo_world), resample=0.5)


@pytest.fixture(scope="module")
def bump_both(body_q):  # noqa: F811
    body, q = body_q
    cmg = goal_of("bump-right")
    return cmg, learn_drawing(body, q, cmg, cfg=OFF), learn_drawing(body, q, cmg, cfg=ON)


def test_following_the_line_brings_the_imagined_path_nearer_the_stroke(bump_both):
    cmg, off, on = bump_both
    goal = stroke_goals(cmg)[0]
    f_off = _frechet_to_demo(goal, off.strokes[0].p_tip_world)
    f_on = _frechet_to_demo(goal, on.strokes[0].p_tip_world)
    s = on.strokes[0]
    assert s.line_error_mm < s.line_error0_mm - 0.3
    assert f_on < f_off - 0.5, (f_off, f_on)


def test_following_the_line_keeps_the_eq7_score(body_q, bump_both):  # noqa: F811
    body, _ = body_q
    cmg, off, on = bump_both
    reh = Rehearsal(body, off.strokes[0].q[0], stroke_goals(cmg)[0], samples_per_target=FAST.samples_per_target)
    s_off, _ = reh.score_and_path_error(off.strokes[0].genes, max_weight=0.0)  # Eq. 7 alone, no tie-break
    s_on, _ = reh.with_vias(on.strokes[0].vias).score_and_path_error(on.strokes[0].genes, max_weight=0.0)
    assert s_on[0] >= config.S_TG
    assert s_on[0] >= s_off[0] - LineFollowingConfig().max_loss - 1e-9


def test_line_simulations_are_counted_apart_from_the_exploration(bump_both):
    _, off, on = bump_both
    assert off.n_sims == on.n_sims  # the paper's exploration count is untouched
    v = len(on.strokes[0].vias)  # via points: one more budget of 160 each (and the plain run, if needed)
    assert off.line_following_sims == 0 and 0 < on.line_following_sims <= 160 * (2 + v) + 2 + (160 * 2 + 1 if v else 0)
    assert on.strokes[0].to_json()["line_simulations"] == on.line_following_sims


def test_follow_the_line_is_deterministic_and_off_when_its_budget_is_zero(body_q, bump_both):  # noqa: F811
    body, q = body_q
    cmg, off, _ = bump_both
    goal = stroke_goals(cmg)[0]
    q0 = off.strokes[0].q[0]
    reh = Rehearsal(body, q0, goal, samples_per_target=FAST.samples_per_target)
    g = off.strokes[0].genes
    a = follow_line(reh, g, DEFAULT_BOX, s_tg=config.S_TG, cfg=LineFollowingConfig(sims_per_target=48), seed=3)
    b = follow_line(reh, g, DEFAULT_BOX, s_tg=config.S_TG, cfg=LineFollowingConfig(sims_per_target=48), seed=3)
    assert np.array_equal(a.genes, b.genes) and a.n_sims == b.n_sims <= 2 * 48 + 1
    z = follow_line(reh, g, DEFAULT_BOX, s_tg=config.S_TG, cfg=LineFollowingConfig(sims_per_target=0))
    assert np.array_equal(z.genes, DEFAULT_BOX.clip(g)) and z.error_mm == z.error0_mm and z.n_sims == 1


def test_it_stops_once_the_path_is_within_what_execution_reproduces(body_q, bump_both):  # noqa: F811
    body, _ = body_q
    cmg, off, _ = bump_both
    reh = Rehearsal(body, off.strokes[0].q[0], stroke_goals(cmg)[0], samples_per_target=FAST.samples_per_target)
    g = off.strokes[0].genes

    def follow(good_enough_mm, **kw):
        return follow_line(reh, g, DEFAULT_BOX, s_tg=config.S_TG, seed=3,
                           cfg=LineFollowingConfig(good_enough_mm=good_enough_mm), **kw)

    finest = follow(0.0)  # never good enough: budget or patience end it
    assert finest.error_mm < finest.error0_mm - 0.3
    enough = 0.5 * (finest.error0_mm + finest.error_mm)
    early = follow(enough)  # the same search, ended on its first path within ``enough``
    assert finest.error_mm <= early.error_mm <= enough and early.n_sims < finest.n_sims
    assert early.kept and early.score >= config.S_TG
    # a path already good enough is kept as it is: the one simulation that measured it, or none
    # when its score and error are known
    kept = follow(finest.error0_mm + 0.01)
    assert np.array_equal(kept.genes, DEFAULT_BOX.clip_stroke(g)) and kept.n_sims == 1
    assert kept.error_mm == kept.error0_mm == finest.error0_mm
    known = follow(finest.error0_mm + 0.01, start=(kept.score, kept.error0_mm))
    assert np.array_equal(known.genes, kept.genes) and known.n_sims == 0


def test_a_stroke_already_near_its_line_is_not_followed_further(body_q, bump_both):  # noqa: F811
    body, q = body_q
    cmg, off, on = bump_both
    lax = LearnConfig(**{**FAST.__dict__, "line_following": LineFollowingConfig(good_enough_mm=50.0)})
    a = learn_drawing(body, q, cmg, cfg=lax)
    s = a.strokes[0]
    assert np.array_equal(s.genes, off.strokes[0].genes) and len(s.vias) == 0  # the search's genes
    assert s.line_error_mm == s.line_error0_mm
    # measured and judged (once keeping Eq. 7, once keeping the judgement), never fine-tuned
    assert s.line_following_sims <= 4 < on.line_following_sims


def test_the_error_it_minimises_is_mean_plus_a_share_of_the_largest(body_q, bump_both):  # noqa: F811
    body, q = body_q
    cmg, off, _ = bump_both
    goal = stroke_goals(cmg)[0]
    reh = Rehearsal(body, off.strokes[0].q[0], goal, samples_per_target=FAST.samples_per_target)
    up = goal.p_demo_world + np.array([0.0, 0.0, 0.002])  # the stroke moved 2 mm up the paper
    mean = reh.path_error_mm(up, 0, 2)
    both = reh.path_error_mm(up, 0, 2, max_weight=0.5)
    assert both == pytest.approx(mean + 0.5 * 2.0, abs=0.05)


def test_a_hook_is_charged_in_the_path_error_beyond_what_is_free(body_q, bump_both):  # noqa: F811
    body, _ = body_q
    cmg, off, _ = bump_both
    goal = stroke_goals(cmg)[0]
    reh = Rehearsal(body, off.strokes[0].q[0], goal, samples_per_target=FAST.samples_per_target)
    demo = goal.p_demo_world
    k = len(demo) // 2
    ahead = demo[k + 1] - demo[k]
    ahead /= np.linalg.norm(ahead)
    over = demo[k] + np.outer(np.linspace(0.0, 0.0015, 7)[1:], ahead)  # 1.5 mm past sample k ...
    hooked = np.concatenate([demo[: k + 1], over, over[::-1][1:], demo[k:]])  # ... and back to it
    i2 = len(goal.template.points) - 1
    assert len(reh.hooks_mm(demo, 0, i2)) == 0
    runs = reh.hooks_mm(hooked, 0, i2)
    assert len(runs) == 1 and runs[0] == pytest.approx(1.5, abs=0.05)
    plain = reh.path_error_mm(hooked, 0, i2, max_weight=0.25)
    charged = reh.path_error_mm(hooked, 0, i2, max_weight=0.25, hook_weight=2.0, hook_free_mm=0.5)
    assert charged - plain == pytest.approx(2.0 * (runs[0] - 0.5), abs=1e-9)


def test_a_cusps_own_turn_is_not_a_hook(body_q):  # noqa: F811
    """Overshooting the cusp's tip by 1.5 mm and coming back is the cusp (its line turns back
    there); the same overshoot halfway along an arm is a hook."""
    from shapeshaper.learning.rehearsal import HOOK_CUSP_CLEAR_MM

    body, q = body_q
    goal = stroke_goals(goal_of("cusp"))[0]
    reh = Rehearsal(body, q, goal, samples_per_target=FAST.samples_per_target)
    demo = goal.p_demo_world
    i2 = len(goal.template.points) - 1
    tip = next(int(p.index) for p in goal.template.points if p.type == "C")

    def overshoot(k):
        ahead = demo[k] - demo[k - 1]
        ahead /= np.linalg.norm(ahead)
        over = demo[k] + np.outer(np.linspace(0.0, 0.0015, 7)[1:], ahead)
        return np.concatenate([demo[: k + 1], over, over[::-1][1:], demo[k:]])

    assert HOOK_CUSP_CLEAR_MM > 1.5
    assert len(reh.hooks_mm(overshoot(tip), 0, i2)) == 0
    runs = reh.hooks_mm(overshoot(tip // 2), 0, i2)
    assert len(runs) == 1 and runs[0] == pytest.approx(1.5, abs=0.05)


def test_following_the_line_takes_the_hooks_out_of_the_wiggle(body_q):  # noqa: F811
    """The wiggle's imagined path overshoots its two via points by more than a millimetre each
    when hooks are not charged; charged beyond half a millimetre, the path keeps none that long.
    At the lesson's own sampling (``LearnConfig()``): at FAST's 300 samples per target the
    relaxation every 4th sample leaves a 0.67 mm hook."""
    body, q = body_q
    cmg = goal_of("wiggle")
    goal = stroke_goals(cmg)[0]
    i2 = len(goal.template.points) - 1
    base = LearnConfig()

    def hooks(hook_weight):
        cfg = LearnConfig(**{**base.__dict__, "line_following": LineFollowingConfig(hook_weight=hook_weight)})
        sl = learn_drawing(body, q, cmg, cfg=cfg).strokes[0]
        reh = Rehearsal(body, sl.q[0], goal, samples_per_target=base.samples_per_target)
        return reh.hooks_mm(sl.p_tip_world, 0, i2)

    free = LineFollowingConfig().hook_free_mm
    assert np.sum(hooks(0.0) > 1.0) >= 2
    assert np.max(hooks(LineFollowingConfig().hook_weight), initial=0.0) <= free


@pytest.mark.parametrize("bad", [dict(sims_per_target=-1), dict(elite=0), dict(elite=32, population=32),
                                 dict(sigma=0.0), dict(max_loss=-0.1), dict(patience=0),
                                 dict(good_enough_mm=-0.1), dict(hook_weight=-1.0), dict(hook_free_mm=-0.1)])
def test_bad_line_following_numbers_are_refused(bad):
    with pytest.raises(InvalidArgumentError):
        LineFollowingConfig(**bad)


def test_a_single_stroke_is_learned_against_the_cmg_the_eyes_agreed_on():
    """When the CMG (the eyes' agreed AVP) differs from the analysis of the reconstructed stroke
    alone, the stroke's goal is the CMG's points, indexed along the stroke in order."""
    from shapeshaper.goal import MotorGoal, MotorGoalPoint

    cmg = goal_of("bump-up")
    s = cmg.strokes_world[0]
    n = len(s)
    assert stroke_goals(cmg)[0].template.types == ("E", "B", "E")
    seen = (MotorGoalPoint("E", s[0], 0, 0), MotorGoalPoint("B", s[n // 3], 0, n // 3, "Vmax"),
            MotorGoalPoint("B", s[2 * n // 3], 0, 2 * n // 3, "Vmax"), MotorGoalPoint("E", s[-1], 0, n - 1))
    goal = stroke_goals(MotorGoal(seen, cmg.strokes_world, cmg.plane))[0]
    assert goal.template.types == ("E", "B", "B", "E")
    assert [cp.index for cp in goal.template.points] == [0, n // 3, 2 * n // 3, n - 1]
    np.testing.assert_allclose(goal.p_cp_world, np.array([cp.pos for cp in seen]), atol=1e-12)


def test_a_multi_stroke_goal_keeps_each_strokes_own_analysis():
    from shapeshaper.goal import MotorGoal

    cmg = goal_of("cross")
    odd = MotorGoal(cmg.critical_points[:2] + cmg.critical_points[3:], cmg.strokes_world, cmg.plane)
    assert [g.template.types for g in stroke_goals(odd)] == [g.template.types for g in stroke_goals(cmg)]
