"""Kinematic chain read from the MJCF: FK and Jacobian against MuJoCo and finite differences."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.errors import ModelError
from shapeshaper.motor.chain import chain_from_model

# A small arm with what the real one may have: off-centre anchors, rotated bodies, two joints in
# one body, a driven slide, joints with a reference angle (qpos0 != 0), a passive joint with a
# reference on the chain, a rotated site, and joints off the chain.
ARM_XML = """
<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="other"><freejoint name="other_free"/><geom size="0.01"/></body>
    <body name="base" pos="0.1 0.0 0.2" quat="0.9 0.1 0.2 0.3">
      <joint name="j0" type="hinge" axis="0 0 1" pos="0.01 0.02 0" range="-2 2"/>
      <geom size="0.02"/>
      <body name="l1" pos="0 0.1 0.05" euler="0.3 0 0.2">
        <joint name="j1" type="hinge" axis="1 0.2 0" pos="0 0 0.03" range="-2 2" ref="0.2"/>
        <joint name="j2" type="slide" axis="0 1 0" range="-0.05 0.1"/>
        <joint name="p0" type="hinge" axis="0 0.3 1" pos="0.01 0 0" ref="0.4" range="-1 1"/>
        <geom size="0.02"/>
        <body name="l2" pos="0.2 0 0" quat="0.7 0 0.7 0.1">
          <joint name="j3" type="hinge" axis="0 1 1" pos="0.02 0 0" range="-1.5 1.5" ref="-0.3"/>
          <joint name="pb" type="ball"/>
          <geom size="0.02"/>
          <body name="side"><joint name="side_j" type="hinge" axis="1 0 0"/><geom size="0.01"/></body>
          <site name="tip" pos="0.15 0.01 -0.02" quat="0.9 0.3 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
ARM_JOINTS = ("j3", "j0", "j2", "j1")  # q order deliberately unlike the chain order


def _mujoco_tip_and_jac(model, data, chain, q, site):
    data.qpos[:] = model.qpos0
    data.qpos[chain.qpos_adr] = q
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    sid = model.site(site).id
    jp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jp, None, sid)
    return data.site_xpos[sid].copy(), jp[:, chain.dof_adr]


def _fd_jacobian(chain, q, h=1e-6):
    cols = []
    for j in range(q.size):
        dq = np.zeros_like(q)
        dq[j] = h
        cols.append((chain.fk(q + dq) - chain.fk(q - dq)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.fixture(scope="module")
def arm():
    model = mujoco.MjModel.from_xml_string(ARM_XML)
    return model, mujoco.MjData(model), chain_from_model(model, site="tip", joints=ARM_JOINTS)


@pytest.fixture(scope="module")
def room():
    from shapeshaper import load_model

    model = load_model()
    return model, mujoco.MjData(model), chain_from_model(model)


def _matches_mujoco_and_finite_differences(model, data, chain, site, *, seed, n=20):
    """FK and Jacobian at ``n`` random postures equal MuJoCo's (mj_jacSite; measured <= 2e-15)
    and central finite differences (h = 1e-6; measured <= 1.3e-10, the differences' own round-off)."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = rng.uniform(chain.q_lower, chain.q_upper)
        p_mj, j_mj = _mujoco_tip_and_jac(model, data, chain, q, site)
        p, jac = chain.fk_jacobian(q)
        np.testing.assert_allclose(p, p_mj, atol=1e-12)
        np.testing.assert_allclose(jac, j_mj, atol=1e-12)
        np.testing.assert_allclose(jac, _fd_jacobian(chain, q), atol=5e-10)


def test_small_arm_fk_and_jacobian_match_mujoco_and_finite_differences(arm):
    model, data, chain = arm
    assert chain.passive_joint_names == ("p0", "pb")
    _matches_mujoco_and_finite_differences(model, data, chain, "tip", seed=0)


def test_batched_fk_equals_rowwise(arm):
    _, _, chain = arm
    q = np.random.default_rng(1).uniform(chain.q_lower, chain.q_upper, (4, 5, chain.n_joints))
    p, jac = chain.fk_jacobian(q)
    assert p.shape == (4, 5, 3) and jac.shape == (4, 5, 3, chain.n_joints)
    np.testing.assert_array_equal(p[2, 3], chain.fk(q[2, 3]))
    np.testing.assert_array_equal(jac[1, 4], chain.jacobian(q[1, 4]))


def test_drawing_room_chain_matches_mj_jacsite_and_finite_differences(room):
    model, data, chain = room
    assert chain.joint_names == config.DRIVEN_JOINTS
    assert "brush_bristle_slide" in chain.passive_joint_names
    _matches_mujoco_and_finite_differences(model, data, chain, "brush_tip", seed=2)


def test_tracking_steps_are_damped_least_squares_steps(room):
    """``track``: one damped least-squares step per point (against shapeshaper.linalg's numpy
    formula), only the free joints moving, each step clipped; with a tolerance it is an IK that
    stops within it."""
    from shapeshaper.linalg import damped_least_squares

    model, data, chain = room
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    q0 = chain.q_from_qpos(data.qpos)
    free = np.ones(chain.n_joints, bool)
    free[:3] = False
    lo, hi = chain.q_lower.copy(), chain.q_upper.copy()
    lo[6] = q0[6] - 0.05  # a limit the path runs into
    pts = chain.fk(q0) + np.outer(np.arange(1, 121), [4e-4, 2e-4, -3e-4])
    q, ref = q0.copy(), []
    for p_cmd in pts:
        p, jac = chain.fk_jacobian(q)
        jac[:, ~free] = 0.0
        q = np.clip(q + damped_least_squares(jac, p_cmd - p, 1e-6), lo, hi)
        ref.append(q)
    got = chain.track(q0, pts, free=free, q_min=lo, q_max=hi)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)
    assert np.all(got[:, :3] == q0[:3]) and np.any(got[:, 6] == lo[6])
    target = chain.fk(q0) + np.array([0.02, 0.01, -0.015])
    ik = chain.track(q0, np.tile(target, (200, 1)), free=free, tol_m=1e-7)
    assert 1 <= len(ik) < 200 and np.linalg.norm(chain.fk(ik[-1]) - target) < 1e-7


def test_limits_come_from_the_model(room):
    model, _, chain = room
    for i, name in enumerate(chain.joint_names):
        lo, hi = model.joint(name).range
        assert (chain.q_lower[i], chain.q_upper[i]) == (lo, hi)


def test_bad_site_or_joints_raise_model_error(arm):
    model, _, _ = arm
    with pytest.raises(ModelError, match="site"):
        chain_from_model(model, site="nope", joints=ARM_JOINTS)
    with pytest.raises(ModelError, match="not found"):
        chain_from_model(model, site="tip", joints=("j0", "nope"))
    with pytest.raises(ModelError, match="not on the chain"):
        chain_from_model(model, site="tip", joints=("j0", "side_j"))
    with pytest.raises(ModelError, match="not on the chain"):
        chain_from_model(model, site="tip", joints=("j0", "other_free"))
    with pytest.raises(ModelError, match="hinge or a slide"):
        chain_from_model(model, site="tip", joints=("j0", "pb"))
