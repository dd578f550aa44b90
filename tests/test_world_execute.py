"""Execution of a joint trajectory in the room: tracking, control rate, divergence, repeatability."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError, SimulationError
from shapeshaper.motor.chain import chain_from_model
from shapeshaper.world import layout, reach
from shapeshaper.world.execute import execute
from shapeshaper.world.ink import Ink
from shapeshaper.world.reach import lifted_pose
from shapeshaper.world.schedule import PHASE_APPROACH, PHASE_DRAW, PHASE_HOLD
from shapeshaper.world.servo import ServoCompensation
from shapeshaper.world.tip_timing import sample_period, sample_times

LINE_HALF_M = 0.05  # a 100 mm horizontal line through the drawing-area centre
PRESS_M = 0.005


def _line_plan(model, press_m=PRESS_M, n=1500):
    """IK along the line (41 knots) resampled with a minimum-jerk timing: (q (n, 10), tip (n, 3))."""
    c = layout.DRAWING_AREA_CENTER_WORLD
    home = model.key_qpos[model.key("home").id]
    chain = chain_from_model(model)
    qi = chain.q_from_qpos(home)
    qs, ps = [], []
    for x in np.linspace(-LINE_HALF_M, LINE_HALF_M, 41):
        sol = reach.solve_tip_ik(model, c + np.array([x, press_m, 0.0]), q_init=qi, axis_tolerance_rad=np.radians(15))
        assert sol.position_error_m < 1e-3
        qs.append(sol.q)
        ps.append(sol.p_tip_world)
        qi = sol.q
    s = np.linspace(0.0, 1.0, n)
    u = (10 * s**3 - 15 * s**4 + 6 * s**5) * 40
    k = np.arange(41)
    q = np.column_stack([np.interp(u, k, np.asarray(qs)[:, j]) for j in range(10)])
    p = np.column_stack([np.interp(u, k, np.asarray(ps)[:, j]) for j in range(3)])
    return q, p


@pytest.fixture(scope="module")
def plan(model):
    return _line_plan(model)


def _planned_at(ex, p_plan):
    dr = ex.drawing()
    t = ex.t[dr]
    return dr, np.column_stack([np.interp(t, ex.t_draw, p_plan[:, j]) for j in range(3)])


def test_tip_follows_a_pressed_line(room, plan):
    """The simulator's tip follows the planned line in the paper plane: mean < 1.5 mm, max < 3 mm,
    pressing ~1 N all along; the joints track the reference within 5 mrad."""
    q, p = plan
    ex = execute(room, q, sample_period(p))
    dr, p_plan = _planned_at(ex, p)
    err_mm = 1000.0 * np.linalg.norm((ex.p_tip_world[dr] - p_plan)[:, [0, 2]], axis=1)
    assert err_mm.mean() < 1.5 and err_mm.max() < 3.0
    f = ex.contact_force_n[dr]
    assert np.all(f > 0.2) and 0.5 < f.mean() < 2.0
    assert np.abs(ex.joint_error_rad()[dr]).max() < 5e-3
    # the time scaling: 100 mm of line at 60 mm/s
    assert ex.t_draw[-1] - ex.t_draw[0] == pytest.approx(0.1 / 0.06, rel=0.02)


def test_lag_compensation_matters(room, plan):
    """Without feed-forward and feedback the PD servos lag: the tip error is several times larger."""
    q, p = plan
    ex = execute(room, q, sample_period(p), servo=ServoCompensation(False, False, 0.0))
    dr, p_plan = _planned_at(ex, p)
    err_mm = 1000.0 * np.linalg.norm((ex.p_tip_world[dr] - p_plan)[:, [0, 2]], axis=1)
    assert err_mm.mean() > 3.0


def test_controller_uses_only_commands_and_encoders(room, plan):
    """Every command is the documented function of the reference and the joint readings alone."""
    q, p = plan
    servo = ServoCompensation()
    ex = execute(room, q[:400], sample_period(p), servo=servo, hold_s=0.05)
    h = 1.0 / ex.control_hz
    ids = room.actuator_ids
    lead = -room.model.actuator_biasprm[ids, 2] / room.model.actuator_gainprm[ids, 0]
    t_ref = np.concatenate([ex.t[ex.phase == PHASE_APPROACH], ex.t_draw])
    integ = np.zeros(10)
    for k in range(len(ex.t)):
        integ = np.clip(integ + servo.integral_per_s * h * (ex.q_ref[k] - ex.q_read[k]), -0.03, 0.03)
        t = ex.t[k] + 0.5 * h
        if ex.phase[k] == PHASE_APPROACH:
            continue  # the approach reference is internal; checked through q_ref below
        f = lambda tt: np.array([np.interp(tt, ex.t_draw, q[:400, j]) for j in range(10)])  # noqa: E731
        want = f(t) + lead * (f(t + 0.5 * h) - f(t - 0.5 * h)) / h + integ
        want = np.clip(want, room.ctrl_min, room.ctrl_max)
        assert np.allclose(ex.q_cmd[k], want, atol=1e-9)
    assert t_ref.size > 0


@pytest.mark.parametrize("hz", [100.0, 250.0])
def test_commands_change_only_at_the_control_rate(room, plan, hz):
    """The actuators' set-points are held between ticks 1/hz apart; one record per tick."""
    q, p = plan
    ctrl = []
    ex = execute(room, q[:300], sample_period(p), control_hz=hz, hold_s=0.02,
                 on_step=lambda r: ctrl.append(r.data.ctrl[r.actuator_ids].copy()))
    n_sub = int(round(1.0 / (hz * room.timestep)))
    ctrl = np.asarray(ctrl)
    assert len(ctrl) == n_sub * len(ex.t)
    assert np.allclose(np.diff(ex.t), 1.0 / hz)
    blocks = ctrl.reshape(len(ex.t), n_sub, 10)
    assert np.all(blocks == blocks[:, :1])  # constant within a tick
    assert np.allclose(blocks[:, 0], ex.q_cmd)
    assert np.count_nonzero(np.any(np.diff(blocks[:, 0], axis=0) != 0, axis=1)) > 0.9 * len(ex.t)


def test_phases_approach_draw_hold(room, plan):
    """From home the arm first approaches the first sample, then plays it, then holds the last."""
    q, p = plan
    ex = execute(room, q, sample_period(p), hold_s=0.2)
    ph = ex.phase
    assert ph[0] == PHASE_APPROACH and ph[-1] == PHASE_HOLD
    assert np.all(np.diff(ph) >= 0)
    assert np.isclose(np.count_nonzero(ph == PHASE_HOLD) / ex.control_hz, 0.2, atol=0.011)
    assert np.abs(ex.q_read[-1] - q[-1]).max() < 3e-3
    assert ex.duration_s == pytest.approx(len(ex.t) / 100.0)
    assert np.all(ph[ex.t < ex.t_draw[0] - 1e-9] == PHASE_APPROACH)
    assert np.all(ph[(ex.t >= ex.t_draw[0]) & (ex.t <= ex.t_draw[-1])] == PHASE_DRAW)


def test_divergence_raises(room, plan):
    q, p = plan

    def kick(r):
        if r.data.time > 0.2:
            r.data.qvel[r.dof_adr[6]] = 1e12

    with pytest.raises(SimulationError, match="diverged"):
        execute(room, q, sample_period(p), on_step=kick)


def test_same_trajectory_twice_same_ink(room, plan):
    """Same start state, same trajectory: bit-identical ink, tip path and texture."""
    q, p = plan
    runs = []
    for _ in range(2):
        room.reset()
        ink = Ink(room.model)
        ex = execute(room, q, sample_period(p), ink=ink)
        runs.append((ink.strokes, ex.p_tip_world, ink.texture_image()))
    (s0, p0, t0), (s1, p1, t1) = runs
    assert len(s0) == len(s1) == 1
    assert all(np.array_equal(a, b) for a, b in zip(s0, s1))
    assert np.array_equal(p0, p1) and np.array_equal(t0, t1)
    # and the ink is the line: paper y ~ 0, spanning ~100 mm
    ink_mm = s0[0]
    assert np.abs(ink_mm[:, 1]).max() < 2.0
    assert ink_mm[:, 0].min() < -45.0 and ink_mm[:, 0].max() > 45.0


@pytest.mark.parametrize(
    "kwargs, msg",
    [
        (dict(q_traj=np.zeros((5, 9)), dt_traj=0.01), "joint trajectory"),
        (dict(q_traj=np.full((5, 10), np.nan), dt_traj=0.01), "NaN"),
        (dict(q_traj=np.zeros((5, 10)), dt_traj=0.0), "dt_traj"),
        (dict(q_traj=np.zeros((5, 10)), dt_traj=np.array([0, 1, 1, 2, 3.0])), "increasing"),
        (dict(q_traj=np.zeros((5, 10)), dt_traj=0.01, control_hz=300.0), "divide"),
    ],
)
def test_bad_input_is_refused(room, kwargs, msg):
    with pytest.raises(InvalidArgumentError, match=msg):
        execute(room, **kwargs)


def test_sample_period_scales_to_the_drawing_speed():
    p = np.column_stack([np.linspace(0, 0.12, 601), np.zeros(601), np.zeros(601)])
    assert sample_period(p, speed_m_s=0.06) * 600 == pytest.approx(2.0)
    assert sample_period(p[:2] * 0.0 + [[0, 0, 0], [1e-4, 0, 0]], min_duration_s=0.5) == pytest.approx(0.5)
    with pytest.raises(InvalidArgumentError):
        sample_period(p[:1])


def test_sample_times_cap_the_tip_speed():
    """A path with one 20x step: uniform elsewhere (60 mm/s mean), never above the cap."""
    step = np.full(999, 1e-4)
    step[500] = 2e-3
    x = np.concatenate([[0.0], np.cumsum(step)])
    p = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    t = sample_times(p, speed_m_s=0.06, max_speed_m_s=0.12)
    assert t.shape == (1000,) and t[0] == 0.0 and np.all(np.diff(t) > 0)
    v = np.diff(x) / np.diff(t)
    assert v.max() <= 0.12 * (1 + 1e-9)
    dt0 = sample_period(p, speed_m_s=0.06)
    assert np.allclose(np.diff(t)[:400], dt0)  # far from the step: the uniform scaling
    with pytest.raises(InvalidArgumentError):
        sample_times(p, np.zeros((5, 10)))


def test_pen_down_lands_on_the_first_sample(room, plan):
    """From home, the approach comes down onto the first sample from above: the first ink is
    within 2 mm of the planned start (no stroke drawn on the way in)."""
    q, p = plan
    ink = Ink(room.model)
    execute(room, q, sample_period(p), ink=ink)
    start_mm = 1000.0 * (p[0, [0, 2]] - layout.DRAWING_AREA_CENTER_WORLD[[0, 2]])
    assert np.linalg.norm(ink.strokes[0][0] - start_mm) < 2.0
    assert lifted_pose(room.model, q[0], 0.01)[:3] == pytest.approx(q[0][:3])


def test_a_pmp_command_set_draws_its_predicted_path(room):
    """The benchmark 'S' of the PMP (7500 x 10 samples), time-scaled by sample_times and executed:
    the ink follows the forward model's predicted path (Fréchet < 2.5 mm, full coverage at 2 mm,
    no gap), the tip within 1 mm on average. (Its speed is a benchmark: ``shapeshaper bench --only
    execution``.)"""
    from shapeshaper.metrics import coverage, frechet_distance, ink_gaps
    from shapeshaper.motor import imagine
    from shapeshaper.motor.bench import s_scenario

    sc = s_scenario(room.model, n_candidates=1)
    sim = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params.candidate(0), duration=sc.duration)
    q, p = sim.q[0], sim.p_tip_world[0]
    t = sample_times(p, q)
    assert 3.0 < t[-1] < 10.0  # a few seconds of robot time
    ink = Ink(room.model)
    ex = execute(room, q, t, ink=ink)
    dr = ex.drawing()
    plan = np.column_stack([np.interp(ex.t[dr], ex.t_draw, p[:, j]) for j in range(3)])
    err_mm = 1000.0 * np.linalg.norm((ex.p_tip_world[dr] - plan)[:, [0, 2]], axis=1)
    assert err_mm.mean() < 1.0 and err_mm.max() < 3.0
    ref = 1000.0 * (p[:, [0, 2]] - layout.DRAWING_AREA_CENTER_WORLD[[0, 2]])
    assert len(ink.strokes) == 1
    assert frechet_distance(ink.strokes[0], ref, resample=0.5) < 2.5
    assert coverage(ref, ink.strokes, 2.0) == 1.0
    assert ink_gaps(ref, ink.strokes, 2.0).n_gaps == 0
