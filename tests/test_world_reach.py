"""Every point of the drawing area is reachable by the brush tip, brush roughly normal to the paper."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.world import layout, reach

AXIS_TOL_DEG = 20.0


def test_brush_is_12cm_from_grasp_to_tip(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_kinematics(model, data)
    grasp = data.body("brush").xpos
    tip = data.site("brush_tip").xpos
    assert np.linalg.norm(tip - grasp) == pytest.approx(config.BRUSH_LENGTH_M, abs=1e-6)


def test_home_pose_holds_the_brush_before_the_area(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_kinematics(model, data)
    want = layout.DRAWING_AREA_CENTER_WORLD - [0, layout.HOME_STANDOFF_M, 0]
    np.testing.assert_allclose(data.site("brush_tip").xpos, want, atol=5e-4)
    axis = data.body("brush").xmat.reshape(3, 3)[:, 2]
    assert np.degrees(np.arccos(axis @ [0, 1, 0])) < 16


def test_brush_tip_reaches_a_5x4_grid_over_the_drawing_area(model):
    """IK with the model's own Jacobian (mj_jacSite): each grid point within 1 mm, joints in limits."""
    c, h = layout.DRAWING_AREA_CENTER_WORLD, layout.DRAWING_AREA_HALF_M
    jids = [model.joint(n).id for n in config.DRIVEN_JOINTS]
    lo, hi = model.jnt_range[jids].T
    q = None
    data = mujoco.MjData(model)
    for x in np.linspace(-h[0], h[0], 5):
        for z in np.linspace(-h[1], h[1], 4):
            target = c + np.array([x, 0.0, z])
            sol = reach.solve_tip_ik(model, target, q_init=q, axis_tolerance_rad=np.radians(AXIS_TOL_DEG))
            assert sol.position_error_m < 1e-3, (x, z, sol)
            assert sol.axis_angle_rad < np.radians(AXIS_TOL_DEG + 1.0), (x, z, sol)
            assert np.all(sol.q >= lo - 1e-9) and np.all(sol.q <= hi + 1e-9)
            # independent check of the solution with the simulator's forward kinematics
            data.qpos[[model.jnt_qposadr[j] for j in jids]] = sol.q
            mujoco.mj_kinematics(model, data)
            assert np.linalg.norm(data.site("brush_tip").xpos - target) < 1e-3
            q = sol.q


def test_unreachable_target_ends_close_with_joints_in_limits(model):
    far = layout.DRAWING_AREA_CENTER_WORLD + np.array([-0.6, 0.3, 0.0])
    sol = reach.solve_tip_ik(model, far, axis_world=None)
    jids = [model.joint(n).id for n in config.DRIVEN_JOINTS]
    lo, hi = model.jnt_range[jids].T
    assert sol.position_error_m > 0.1
    assert np.all(sol.q >= lo) and np.all(sol.q <= hi)
