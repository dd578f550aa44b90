"""The scene variant with a moving neck: same eyes at home, the neck held and moved, its chain."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.vision.dlt import dlt_from_pinhole, project
from shapeshaper.vision.gaze import dlt_at_gaze
from shapeshaper.world.execute import execute
from shapeshaper.world.gaze import head_pose_world, with_trunk
from shapeshaper.world.model import load_model
from shapeshaper.world.neck import NECK_JOINTS, NeckMove, has_neck, neck_model, neck_readings
from shapeshaper.world.poses import look_pose
from shapeshaper.world.room import DrawingRoom

EYES = ("left_eye", "right_eye")


@pytest.fixture(scope="module")
def neck_room():
    r = DrawingRoom(model=neck_model())
    yield r
    r.close()


def _true_dlt(room, eye):
    cam = room.true_camera(eye)
    R_mj = cam.R_world_cam @ np.diag([1.0, -1.0, -1.0])
    return dlt_from_pinhole(cam.K[0, 0], cam.K[1, 1], cam.K[0, 2], cam.K[1, 2], R_mj, cam.p_cam_world)


def test_the_default_robot_keeps_its_neck_folded():
    m = load_model()
    assert not has_neck(m)
    assert all(m.joint(i).name not in NECK_JOINTS for i in range(m.njnt))


def test_at_home_the_eyes_are_the_default_robots(room, neck_room):
    assert has_neck(neck_room.model)
    assert neck_room.joint_names == room.joint_names
    assert np.array_equal(neck_room.q_home, room.q_home)
    for eye in EYES:
        a, b = room.true_camera(eye), neck_room.true_camera(eye)
        assert np.allclose(a.p_cam_world, b.p_cam_world, atol=1e-12)
        assert np.allclose(a.R_world_cam, b.R_world_cam, atol=1e-12)
    neck_room.reset()
    neck_room.step(500)  # held at its home bend by its actuators
    assert np.abs(neck_readings(neck_room)).max() < 1e-4


def test_the_neck_moves_and_its_chain_gives_the_true_cameras(neck_room):
    """The neck driven to a posture (with a trunk lean): the home camera carried along the head
    chain of the robot's own model, at the encoders' trunk and neck, is MuJoCo's camera there."""
    neck_room.reset()
    homes = {eye: _true_dlt(neck_room, eye) for eye in EYES}
    T_home = head_pose_world(neck_room.model, neck_room.q_home, np.zeros(3))
    target = np.array([0.3, -0.1, 0.2])
    q = with_trunk(neck_room.model, look_pose(neck_room.model), np.array([0.3, 0.05, -0.3]))
    execute(neck_room, np.array([neck_room.joint_readings(), q]), np.array([0.0, 1.0]), hold_s=0.6,
            on_step=NeckMove(neck_room, target, 1.0))
    neck = neck_readings(neck_room)
    assert np.abs(neck - target).max() < 0.01
    T_gaze = head_pose_world(neck_room.model, neck_room.joint_readings(), neck)
    grid = np.array([[-0.2 + a, 0.32, -0.06 + b]
                     for a in np.linspace(-0.1, 0.1, 9) for b in np.linspace(-0.075, 0.075, 7)])
    for eye in EYES:
        cam = neck_room.true_camera(eye)
        front = cam.depth(grid) > 0
        L = dlt_at_gaze(homes[eye], T_home, T_gaze)
        assert np.abs(project(L, grid[front]) - cam.project(grid[front])).max() < 1e-2  # px
