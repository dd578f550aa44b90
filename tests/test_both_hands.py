"""Both hands at once: the two-armed PMP network, the mirror pairing, the lesson."""

import json

import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.goal import MotorGoal, MotorGoalPoint, PaperPlane
from shapeshaper.lesson.both import RIGHT_TIP_SITE, pair_strokes
from shapeshaper.motor.coupled import CoupledBody, imagine_coupled
from shapeshaper.motor.pmp import ShapingParams
from shapeshaper.motor.reference import imagine_continuous_pair
from shapeshaper.shapes import get_shape
from shapeshaper.shapes.pairs import PAIR_NAMES, mirrored
from shapeshaper.world.bodies import BodyChoice, load_body_model

BOTH = config.TRUNK_JOINTS + config.ARM_JOINTS + config.RIGHT_ARM_JOINTS


@pytest.fixture(scope="module")
def model():
    return load_body_model(BodyChoice(arm="both"))


@pytest.fixture(scope="module")
def body(model):
    return CoupledBody.from_model(model, ("brush_tip", RIGHT_TIP_SITE), (config.ARM_JOINTS, config.RIGHT_ARM_JOINTS))


def _home(model, names):
    return model.key_qpos[model.key("home").id][[model.joint(n).qposadr[0] for n in names]]


def _mirror(p):
    return np.asarray(p) * np.array([-1.0, 1.0, 1.0])


def test_the_coupled_chains_match_mujoco(model, body):
    import mujoco

    rng = np.random.default_rng(3)
    data = mujoco.MjData(model)
    for _ in range(5):
        q = rng.uniform(np.maximum(body.q_lower, -1.0), np.minimum(body.q_upper, 1.0))
        data.qpos[:] = model.qpos0
        data.qpos[[model.joint(n).qposadr[0] for n in BOTH]] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        jac = body.jacobians(q)
        for k, site in enumerate(("brush_tip", RIGHT_TIP_SITE)):
            jp = np.zeros((3, model.nv))
            mujoco.mj_jacSite(model, data, jp, None, model.site(site).id)
            assert np.allclose(body.fk(q)[k], data.site(site).xpos, atol=1e-12)
            assert np.allclose(jac[k], jp[:, [model.joint(n).dofadr[0] for n in BOTH]], atol=1e-12)
        # a hand's Jacobian has no column of the other arm's joints
        assert not jac[0][:, 10:].any() and not jac[1][:, 3:10].any()


def test_the_two_handed_network_follows_the_papers_equations(model, body):
    """Against an independent integration of the summed PMP field (scipy Radau, MuJoCo's Jacobians)."""
    q0 = _home(model, BOTH)
    tips = body.fk(q0)
    cp_l = tips[0] + np.array([[0.02, 0.0, 0.015], [0.035, 0.0, -0.01]])
    p_cp = np.stack([cp_l, _mirror(cp_l)])
    k = np.array([[3.0, 3.0, 6.0], [5.0, 5.0, 2.0]])
    params = ShapingParams.of(k, [0.0, 1.0], [1.0, 1.0])
    sim = imagine_coupled(body, q0, p_cp, params, n_samples=1501)
    v, p, q = imagine_continuous_pair(model, q0, p_cp, k, [0.0, 1.0], [1.0, 1.0], sim.t, joints=BOTH)
    rms = 1000.0 * np.sqrt(np.mean(np.sum((sim.p_tip_world - p) ** 2, axis=-1), axis=-1))
    assert np.all(rms < 0.1), rms
    assert np.allclose(sim.p_virtual_world, v, atol=1e-6)
    # each hand reaches its last critical point
    assert np.all(np.linalg.norm(sim.p_tip_world[:, -1] - p_cp[:, -1], axis=1) < 1e-4)


def test_mirrored_hands_leave_the_trunk_unturned(model, body):
    """The trunk is shared: mirrored pulls cancel on its yaw and roll, one hand alone turns it."""
    q0 = _home(model, BOTH)
    tips = body.fk(q0)
    cp_l = tips[0] + np.array([[0.05, 0.0, 0.03]])
    params = ShapingParams.of(np.full((1, 3), 4.0), [0.0], [1.0])
    both = imagine_coupled(body, q0, np.stack([cp_l, _mirror(cp_l)]), params, n_samples=800)
    one = imagine_coupled(body, q0, np.stack([cp_l, tips[1][None]]), params, n_samples=800)
    turn = lambda s: np.ptp(s.q[:, 1:3], axis=0)  # noqa: E731  roll, yaw
    assert np.all(turn(both) < 0.2 * turn(one)), (turn(both), turn(one))


def _goal(strokes_mm, plane_point=(0.0, 0.32, -0.1)) -> MotorGoal:
    plane = PaperPlane(np.array(plane_point), np.array([0.0, 1.0, 0.0]))
    e = plane.basis()
    world = tuple(plane.point + (np.asarray(s) / 1000.0) @ e for s in strokes_mm)
    cps = tuple(MotorGoalPoint("E", w[i], k, i) for k, w in enumerate(world) for i in (0, len(w) - 1))
    return MotorGoal(cps, world, plane)


def test_a_symmetric_drawing_is_paired_about_its_axis():
    for name in PAIR_NAMES:
        left, right = get_shape(name).trace.strokes
        pairs = pair_strokes(_goal([left + [5.0, 0.0], right + [5.0, 0.0]]))
        assert pairs.pairs == ((0, 1),) and abs(pairs.axis_mm - 5.0) < 0.5 and max(pairs.mismatch_mm) < 0.5


@pytest.mark.parametrize("strokes, says", [
    ([np.column_stack([np.linspace(-20, -5, 50), np.linspace(0, 20, 50)])], "1 stroke"),
    ([np.column_stack([np.linspace(-20, -5, 50), np.linspace(0, 20, 50)]),
      np.column_stack([np.linspace(5, 20, 50), np.linspace(0, 5, 50)])], "not symmetric"),
    ([np.column_stack([np.linspace(-20, 20, 50), np.linspace(-20, 20, 50)]),
      np.column_stack([np.linspace(20, -20, 50), np.linspace(-20, 20, 50)])], "cross"),
])
def test_a_drawing_two_hands_cannot_share_is_refused(strokes, says):
    with pytest.raises(UserError, match=says) as err:
        pair_strokes(_goal(strokes))
    assert "\n" not in str(err.value)


def test_the_pairs_are_mirror_images():
    for name in PAIR_NAMES:
        left, right = get_shape(name).trace.strokes
        assert np.array_equal(mirrored(left), right)
        assert left[:, 0].max() <= -5.0  # the halves keep apart: the brushes never meet


@pytest.fixture(scope="module")
def home(tmp_path_factory):
    return tmp_path_factory.mktemp("both")


@pytest.mark.slow
def test_an_asymmetric_drawing_with_both_hands_is_refused_in_one_line(home):
    from shapeshaper.lesson.teach import teach

    with pytest.raises(UserError, match="symmetric") as err:
        teach("S", home=home, mental_only=True, body=BodyChoice(arm="both"))
    assert "\n" not in str(err.value)


@pytest.mark.slow
def test_both_hands_draw_a_vase_together(home):
    from shapeshaper.lesson.teach import teach

    s = teach("pair:vase", home=home, body=BodyChoice(arm="both"))
    j = s.to_json()
    json.dumps(j)
    h = j["both_hands"]
    assert j["body"]["drew"] == "both" and s.motor_program.q.shape[1] == 17
    assert max(h["timing_mismatch_ms"]) <= 20.0  # the hands start and finish together
    assert h["ink_vs_demo_mean_mm"] <= 2.0 and h["ink_score"] >= 0.8
    # neither hand pulls the trunk away from the other: no more trunk motion than one arm alone
    assert max(h["trunk_ptp_deg"]) <= max(h["trunk_ptp_one_arm_deg"])
    assert max(h["trunk_ptp_deg"][1:]) < 0.05  # mirrored pulls cancel on the trunk's roll and yaw


def test_a_point_out_of_a_hands_reach_is_refused_in_one_line(model):
    from shapeshaper.lesson.both import MirrorPairs, _check_reach

    near = _goal([np.column_stack([np.linspace(-30, -10, 20), np.linspace(0, 20, 20)])])
    pairs = MirrorPairs(0.0, ((0, 1),), (False,), (0.0,))
    _check_reach(model, near, pairs)  # both hands reach it and its mirror image
    far = _goal([np.column_stack([np.linspace(-30, -10, 20), np.linspace(900, 920, 20)])])
    with pytest.raises(UserError, match="left hand cannot reach") as err:
        _check_reach(model, far, pairs)
    assert "\n" not in str(err.value)
