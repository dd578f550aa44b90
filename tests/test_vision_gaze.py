"""The eyes' DLT at another trunk posture: the head chain against MuJoCo's cameras; resolution."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.goal import PaperPlane
from shapeshaper.vision.dlt import dlt_from_pinhole, project
from shapeshaper.vision.gaze import (
    dlt_at_gaze,
    dlts_at_gaze,
    in_view,
    resolution_on_plane,
    rigid_motion,
    square_pixel_dlt,
)
from shapeshaper.world.execute import execute
from shapeshaper.world.gaze import head_clearance, head_pose_world, with_trunk
from shapeshaper.world.poses import look_pose

EYES = ("left_eye", "right_eye")
PAPER = PaperPlane(np.array([-0.2, 0.32, -0.06]), np.array([0.0, 1.0, 0.0]))


def _true_dlt(room, eye):
    cam = room.true_camera(eye)
    R_mj = cam.R_world_cam @ np.diag([1.0, -1.0, -1.0])
    return dlt_from_pinhole(cam.K[0, 0], cam.K[1, 1], cam.K[0, 2], cam.K[1, 2], R_mj, cam.p_cam_world)


def _area_grid():
    return np.array([PAPER.point + [a / 1000.0, 0.0, b / 1000.0]
                     for a in np.linspace(-100, 100, 9) for b in np.linspace(-75, 75, 7)])


def _go(room, q):
    execute(room, np.array([q, q]), 0.01, hold_s=0.6)


@pytest.mark.parametrize("trunk", [(0.436, 0.204, -0.218), (0.3, 0.0, -0.3), (-0.2, 0.1, -0.1)])
def test_the_head_chain_carries_the_home_camera_to_the_true_one(room, trunk):
    """The true home camera's DLT, carried along the robot's own head chain to where the encoders
    say the trunk is, projects the drawing area as MuJoCo's camera at that posture does."""
    homes = {eye: _true_dlt(room, eye) for eye in EYES}
    T_home = head_pose_world(room.model, room.q_home)
    _go(room, with_trunk(room.model, look_pose(room.model), np.array(trunk)))
    T_gaze = head_pose_world(room.model, room.joint_readings())
    assert np.linalg.norm(T_gaze[:3, 3] - T_home[:3, 3]) > 0.01  # the head moved
    grid = _area_grid()
    both = dlts_at_gaze([homes[eye] for eye in EYES], T_home, T_gaze)
    for eye, L_both in zip(EYES, both):
        L = dlt_at_gaze(homes[eye], T_home, T_gaze)
        assert np.array_equal(L_both, L)  # the head's motion inverted once for both eyes: the same bits
        cam = room.true_camera(eye)
        seen = cam.depth(grid) > 0
        assert np.abs(project(L, grid[seen]) - cam.project(grid[seen])).max() < 1e-3  # px
        assert np.array_equal(in_view(L, grid, 320, 240), seen & _inside(cam.project(grid)))


def _inside(uv):
    return (uv[:, 0] >= 0) & (uv[:, 0] <= 319) & (uv[:, 1] >= 0) & (uv[:, 1] <= 239)


def test_rigid_motion_composes_and_refuses_bad_poses():
    T0 = np.eye(4)
    T1 = np.eye(4)
    T1[:3, 3] = [0.1, 0.0, 0.0]
    assert np.allclose(rigid_motion(T0, T1) @ T0, T1)
    with pytest.raises(InvalidArgumentError):
        rigid_motion(np.eye(3), T1)


def test_a_square_pixel_camera_is_refitted_to_itself(room):
    L = _true_dlt(room, "left_eye")
    X = np.vstack([_area_grid() - d * PAPER.normal for d in (0.0, 0.04)])
    S = square_pixel_dlt(L, X)
    assert np.abs(project(S, X) - project(L, X)).max() < 1e-6


def test_resolution_on_the_paper_at_home(room):
    """At home the paper's x is ~1.4 mm per pixel and its z ~2.3 (the eyes look down at it):
    against the true camera's pinhole geometry, 1 / (f / depth * foreshortening)."""
    L = _true_dlt(room, "left_eye")
    rx, rz = resolution_on_plane(L, PAPER, PAPER.point)
    cam = room.true_camera("left_eye")
    ray = PAPER.point - cam.p_cam_world
    ray /= np.linalg.norm(ray)
    depth = float(cam.depth(PAPER.point)[0])
    # a step along the paper's z seen at the ray's angle: its component across the ray
    z_across = np.linalg.norm(np.array([0.0, 0.0, 1.0]) - ray[2] * ray)
    assert 1.2 < rx < 1.7 and 2.0 < rz < 2.6
    assert rz == pytest.approx(depth / cam.K[0, 0] / z_across * 1000.0, rel=0.1)


def test_the_head_keeps_clear_of_the_paper_at_home(room):
    assert head_clearance(room.model, room.q_home, PAPER.point, PAPER.normal) > 0.1


def test_the_heads_clearance_is_its_collision_capsules_nearest_point(room):
    """Against MuJoCo's own geometry: the head's collision geoms at a leaning posture, each
    capsule's segment ends from geom_xpos and the third column of geom_xmat, less its radius."""
    import mujoco

    model = room.model
    q = with_trunk(model, look_pose(model), np.array([0.45, 0.25, -0.1]))
    data = mujoco.MjData(model)
    data.qpos[:] = model.key_qpos[model.key("home").id]
    from shapeshaper.world.bodies import body_info
    from shapeshaper.world.model import joint_addresses

    data.qpos[joint_addresses(model, body_info(model).joints).qpos_adr] = q
    mujoco.mj_kinematics(model, data)
    head = model.body("head").id
    expect = np.inf
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != head or (model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0):
            continue
        R = data.geom_xmat[g].reshape(3, 3)
        half = model.geom_size[g, 1] if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE else 0.0
        for sgn in (-1.0, 1.0):
            end = data.geom_xpos[g] + sgn * half * R[:, 2]
            expect = min(expect, float((PAPER.point - end) @ PAPER.normal) - model.geom_size[g, 0])
    assert np.isfinite(expect)
    assert head_clearance(model, q, PAPER.point, PAPER.normal) == pytest.approx(expect, abs=1e-12)
