"""PMP mental simulation on the drawing room's body: tracking, plane, limits, batching, safety."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.optimize import least_squares

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.motor.bench import s_scenario
from shapeshaper.motor.pmp import PmpConfig, ShapingParams, imagine, relaxed_samples
from shapeshaper.motor.reference import imagine_continuous, imagine_reference


@pytest.fixture(scope="module")
def model():
    from shapeshaper import load_model

    return load_model()


@pytest.fixture(scope="module")
def scenario(model):
    return s_scenario(model, n_candidates=8, seed=1)


@pytest.fixture(scope="module")
def s_batch(scenario):
    sc = scenario
    return imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params, duration=sc.duration)


def _mujoco_tip(model, chain):
    data = mujoco.MjData(model)
    sid = model.site(chain.site_name).id

    def tip(q):
        data.qpos[:] = model.qpos0
        data.qpos[chain.qpos_adr] = q
        mujoco.mj_kinematics(model, data)
        return data.site_xpos[sid].copy()

    return tip


def test_outputs_shapes_and_the_paper_s_motor_command_set(scenario, s_batch):
    r = s_batch
    n = relaxed_samples(config.N_SAMPLES_S, config.PMP_RELAX_EVERY).size  # the VTGS's 7500, relaxed every 4th
    assert n == 1876
    assert r.q.shape == (8, n, 10)
    assert r.p_tip_world.shape == r.p_virtual_world.shape == (8, n, 3)
    assert r.tbg_gain.shape == (8, n, 6)
    sc = scenario
    full = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params.candidate(0), duration=sc.duration,
                   pmp=PmpConfig(relax_every=1))
    assert full.q.shape == (1, config.N_SAMPLES_S, 10)  # the paper's 7500 x 10
    assert r.joint_names == config.DRIVEN_JOINTS
    for arr in (r.q, r.p_tip_world, r.p_virtual_world, r.tbg_gain):
        assert np.all(np.isfinite(arr))


def test_predicted_tip_tracks_the_virtual_trajectory_and_stays_on_the_paper(scenario, s_batch):
    r = s_batch
    assert np.all(r.tracking_rms_m() < 1e-3)
    assert np.all(r.normal_motion_m() < 2e-3)
    plane = config.BOARD_Y_M + config.PRESS_DEPTH_M
    assert np.all(np.abs(r.p_tip_world[..., 1] - plane) < 2e-3)  # pressed into the paper
    # ends on the last critical point (on the pressed plane)
    last = scenario.p_cp_world[-1].copy()
    last[1] = plane
    assert np.all(np.linalg.norm(r.p_tip_world[:, -1] - last, axis=1) < 1e-4)


def test_forward_model_agrees_with_the_simulator_kinematics(model, scenario, s_batch):
    tip = _mujoco_tip(model, scenario.body.chain)
    for k in (0, s_batch.t.size // 2, s_batch.t.size - 2, s_batch.t.size - 1):
        np.testing.assert_allclose(s_batch.p_tip_world[3, k], tip(s_batch.q[3, k]), atol=1e-12)


def test_tbg_gains_finite_bounded_and_reach_one_over_dt_at_each_deadline(scenario, s_batch):
    g = s_batch.tbg_gain
    dt = np.diff(s_batch.t)  # the step ending at sample k is dt[k - 1] long
    assert np.all(g >= 0) and np.all(g[:, 1:] <= (1 + 1e-12) / dt[None, :, None])
    p = scenario.params
    for b in range(2):
        for i in range(p.n_cp):
            k = int(np.searchsorted(s_batch.t, p.t_start[b, i] + p.t_len[b, i]))
            assert g[b, k, i] == pytest.approx(1.0 / dt[k - 1])


def test_batched_equals_one_at_a_time(scenario, s_batch):
    sc = scenario
    for b in (0, 5):
        one = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params.candidate(b), duration=sc.duration)
        np.testing.assert_array_equal(one.p_tip_world[0], s_batch.p_tip_world[b])
        np.testing.assert_array_equal(one.p_virtual_world[0], s_batch.p_virtual_world[b])
        np.testing.assert_array_equal(one.q[0], s_batch.q[b])
        np.testing.assert_array_equal(one.tbg_gain[0], s_batch.tbg_gain[b])


def test_per_candidate_critical_points_equal_the_shared_ones(scenario, s_batch):
    sc = scenario
    per = np.broadcast_to(sc.p_cp_world, (sc.params.n_candidates,) + sc.p_cp_world.shape)
    r = imagine(sc.body, sc.q_start, per, sc.params, duration=sc.duration, store_joints=False)
    np.testing.assert_array_equal(r.p_tip_world, s_batch.p_tip_world)
    assert r.q is None


def test_simulation_matches_the_papers_equations_integrated_independently(model, scenario):
    """The paper's Eq. 6 and Eqs. C.1-C.5 integrated by scipy's Radau on MuJoCo's kinematics
    (:func:`~shapeshaper.motor.reference.imagine_continuous`: its own TBG gain, field, admittances
    and integrator) against the simulator at the paper's 7500 samples, overlapping TBG windows.
    Measured: virtual point and tip 0.03 mm RMS apart, 0.31 mm at worst (on a deadline step, first
    order in the step: 2.0 mm at 1500 samples, 0.09 mm at 30000); both end on the last CP."""
    sc = scenario
    one = sc.params.candidate(2)
    pmp = PmpConfig(plane_constraint=False)
    r = imagine(sc.body, sc.q_start, sc.p_cp_world, one, duration=sc.duration, pmp=pmp)
    assert r.t.size == relaxed_samples(config.N_SAMPLES_S, pmp.relax_every).size
    v, p, q = imagine_continuous(model, sc.q_start, sc.p_cp_world, one.stiffness[0], one.t_start[0],
                                 one.t_len[0], r.t, ke_n_per_m=pmp.ke_n_per_m)
    for mine, ref in ((r.p_virtual_world[0], v), (r.p_tip_world[0], p)):
        d = np.linalg.norm(mine - ref, axis=1)
        assert np.sqrt(np.mean(d * d)) < 5e-5 and d.max() < 5e-4 and d[-1] < 1e-6, (d.max(), d[-1])
    assert np.abs(r.q[0] - q).max() < 2e-3
    assert np.linalg.norm(p[-1] - sc.p_cp_world[-1]) < 1e-6
    chain = sc.body.chain  # the reference has no joint-limit terms: none acted here
    margin = pmp.limit_margin * (chain.q_upper - chain.q_lower)
    assert np.all(np.minimum(r.q[0] - chain.q_lower, chain.q_upper - r.q[0]) > margin)


def test_kernel_matches_the_same_scheme_on_mujoco_kinematics(model, scenario):
    """The compiled chain and kernels against the same discrete scheme written in numpy around
    ``mj_kinematics`` / ``mj_jacSite`` (the benchmark's baseline; not an independent method)."""
    sc = scenario
    one = sc.params.candidate(2)
    r = imagine(sc.body, sc.q_start, sc.p_cp_world, one, n_samples=1500, duration=sc.duration)
    t, v, p, q = imagine_reference(model, sc.body, sc.q_start, sc.p_cp_world, one, n_samples=1500, duration=sc.duration)
    np.testing.assert_allclose(r.p_virtual_world[0], v, atol=1e-12)
    np.testing.assert_allclose(r.p_tip_world[0], p, atol=1e-9)
    np.testing.assert_allclose(r.q[0], q, atol=1e-7)


def test_joint_limits_never_crossed_even_when_pulled_past_them(scenario):
    sc = scenario
    chain = sc.body.chain
    targets = np.array([[-0.2, 0.32, 0.9], [0.6, 0.3, 0.2], [-0.2, -0.5, 0.0], [-0.6, 0.1, -0.6]])
    rng = np.random.default_rng(4)
    q0 = np.vstack([sc.q_start, rng.uniform(chain.q_lower, chain.q_upper, (3, 10))])
    for target in targets:
        r = imagine(sc.body, q0, target[None], ShapingParams.of(np.full((4, 1, 3), 4.0), np.zeros((4, 1)),
                    np.ones((4, 1))), n_samples=2000, pmp=PmpConfig(plane_constraint=False))  # fmt: skip
        assert np.all(r.q >= chain.q_lower) and np.all(r.q <= chain.q_upper)
        assert np.all(np.isfinite(r.q))
    s = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params, duration=sc.duration, store_gains=False)
    assert np.all(s.q >= chain.q_lower) and np.all(s.q <= chain.q_upper)


@pytest.mark.parametrize("target", [[0.6, 0.3, 0.2], [-1.0, 0.0, -0.5]])
def test_unreachable_target_ends_at_the_closest_point_with_bounded_steps(model, scenario, target):
    sc = scenario
    chain = sc.body.chain
    target = np.array(target)
    pmp = PmpConfig(plane_constraint=False)
    r = imagine(sc.body, sc.q_start, target[None], ShapingParams.of([[3.0, 3.0, 3.0]], [0.0], [1.0]),
                n_samples=7500, pmp=pmp)  # fmt: skip
    assert np.all(np.isfinite(r.q))
    assert np.abs(np.diff(r.q[0], axis=0)).max() <= pmp.max_joint_step_rad + 1e-12
    # independent truth: the closest reachable point, multi-start bounded least squares on
    # MuJoCo's own kinematics
    tip = _mujoco_tip(model, chain)
    rng = np.random.default_rng(0)
    best = np.inf
    for _ in range(12):
        sol = least_squares(lambda q: tip(q) - target, rng.uniform(chain.q_lower, chain.q_upper),
                            bounds=(chain.q_lower, chain.q_upper))  # fmt: skip
        best = min(best, float(np.linalg.norm(sol.fun)))
    assert best > 0.1  # really unreachable
    final = float(np.linalg.norm(r.p_tip_world[0, -1] - target))
    assert final - best < 5e-3


def test_implicit_step_stays_stable_where_explicit_jacobian_transpose_diverges(scenario):
    sc = scenario
    chain, adm = sc.body.chain, sc.body.admittance
    target = chain.fk(sc.q_start) + np.array([0.03, 0.0, 0.02])
    ke = 1e7  # h Ke A sigma_max^2 >> 2 at the deadline steps
    pmp = PmpConfig(plane_constraint=False, ke_n_per_m=(ke,) * 3, rel_gain_max=1e9)
    r = imagine(sc.body, sc.q_start, target[None], ShapingParams.of([[3.0, 3.0, 3.0]], [0.0], [1.0]),
                n_samples=1000, pmp=pmp)  # fmt: skip
    assert np.all(np.isfinite(r.q))
    assert np.linalg.norm(r.p_tip_world[0, -1] - target) < 1e-5
    # the explicit step at the same gain blows up
    q = sc.q_start.copy()
    errs = []
    for _ in range(20):
        p, jac = chain.fk_jacobian(q)
        q = q + 1.0 * adm * (jac.T @ (ke * (target - p)))
        errs.append(np.linalg.norm(chain.fk(q) - target))
    assert errs[-1] > 3 * np.linalg.norm(target - chain.fk(sc.q_start))
    assert np.abs(q).max() > 2 * np.pi  # joints spun far out of any range


def test_plane_constraint_off_tracks_the_cps_own_depth(scenario):
    sc = scenario
    cps = sc.p_cp_world.copy()
    cps[:, 1] = config.BOARD_Y_M - 0.01  # 1 cm in front of the paper
    r = imagine(sc.body, sc.q_start, cps, sc.params.candidate(0), duration=sc.duration,
                pmp=PmpConfig(plane_constraint=False))  # fmt: skip
    assert abs(r.p_tip_world[0, -1, 1] - cps[-1, 1]) < 1e-4
    assert np.isnan(r.plane_y_m)


def test_bad_inputs_raise_user_errors(scenario):
    sc = scenario
    with pytest.raises(InvalidArgumentError, match="q0"):
        imagine(sc.body, np.zeros(7), sc.p_cp_world, sc.params)
    with pytest.raises(InvalidArgumentError, match="critical points"):
        imagine(sc.body, sc.q_start, sc.p_cp_world[:, :2], sc.params)
    with pytest.raises(InvalidArgumentError, match="durations"):
        ShapingParams.of([[1.0, 1.0, 1.0]], [0.0], [0.0])
    with pytest.raises(InvalidArgumentError, match=">= 0"):
        ShapingParams.of([[1.0, -1.0, 1.0]], [0.0], [1.0])
    with pytest.raises(InvalidArgumentError, match="n_samples"):
        imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params, n_samples=1)


def test_relaxing_every_fourth_sample_keeps_the_virtual_trajectory_and_the_tracking(scenario, s_batch):
    """The VTGS on the paper's 7500 samples, the PMP relaxing at every 4th: the virtual trajectory is
    the every-sample one's, bit for bit, at the relaxed samples; the tip tracks it within 0.05 mm
    RMS (measured 0.027-0.044 mm) and lies within 0.3 mm of the every-sample tip (measured 0.23)."""
    sc = scenario
    assert s_batch.t.size < config.N_SAMPLES_S
    full = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params, duration=sc.duration,
                   pmp=PmpConfig(relax_every=1), store_joints=False, store_gains=False)
    idx = relaxed_samples(config.N_SAMPLES_S, config.PMP_RELAX_EVERY)
    np.testing.assert_array_equal(s_batch.t, full.t[idx])
    np.testing.assert_array_equal(s_batch.p_virtual_world, full.p_virtual_world[:, idx])
    assert np.all(s_batch.tracking_rms_m() < 5e-5)
    assert np.all(full.tracking_rms_m() < s_batch.tracking_rms_m())
    d = np.linalg.norm(s_batch.p_tip_world - full.p_tip_world[:, idx], axis=-1)
    assert d.max() < 3e-4 and d[:, -1].max() < 1e-5


def test_relax_every_must_be_a_positive_integer():
    for bad in (0, -3, 1.5):
        with pytest.raises(InvalidArgumentError, match="relax_every"):
            PmpConfig(relax_every=bad)
    np.testing.assert_array_equal(relaxed_samples(10, 3), [0, 3, 6, 9])
    np.testing.assert_array_equal(relaxed_samples(11, 3), [0, 3, 6, 9, 10])


def test_many_overlapping_windows_give_the_virtual_trajectory_of_every_tbg(scenario):
    """Fourteen targets whose TBG windows overlap (random genes, leads up to the box's): the
    kernel (which visits on each step only the TBGs whose window meets it) integrates Eq. 6 exactly
    as :func:`~shapeshaper.motor.vtgs.virtual_trajectory` does over every TBG at every step."""
    from shapeshaper.learning.encoding import DEFAULT_BOX, to_shaping_params
    from shapeshaper.motor.pmp import PmpConfig
    from shapeshaper.motor.vtgs import virtual_trajectory

    sc = scenario
    n = 14
    ang = np.linspace(0.0, 3 * np.pi, n)
    p0 = np.asarray(sc.p_cp_world, float).reshape(-1, 3)[0]
    p_cp = p0 + np.column_stack([0.04 * np.cos(ang) - 0.04, np.zeros(n), 0.03 * np.sin(ang)])
    genes = np.random.default_rng(5).uniform(DEFAULT_BOX.lo, DEFAULT_BOX.hi, (6, n, 4))
    genes[:, 0, 2] = 0.0
    prm = to_shaping_params(genes, total=float(n))
    sim = imagine(sc.body, sc.q_start, p_cp, prm, n_samples=300 * n + 1, duration=float(n),
                  pmp=PmpConfig(relax_every=1), store_joints=False, store_gains=False)
    t0, tl = np.asarray(prm.t_start), np.asarray(prm.t_len)
    n_open = ((sim.t[None, :, None] > t0[:, None]) & (sim.t[None, :, None] < (t0 + tl)[:, None])).sum(axis=2)
    assert n_open.max() >= 3  # three fields blending at once somewhere
    for b in range(len(genes)):
        v = virtual_trajectory(sim.p_virtual_world[b, 0], p_cp, prm.stiffness[b], prm.t_start[b], prm.t_len[b], sim.t)
        np.testing.assert_allclose(sim.p_virtual_world[b], v, rtol=0, atol=1e-15)
