"""The drawing room compiles and carries the official iCub's kinematics (vs the URDF itself)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.world import layout

R_WORLD_ROOT = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # root_link: x back, y right


def _rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


@pytest.fixture(scope="module")
def urdf():
    import icub_models

    root = ET.parse(icub_models.get_model_file("iCubGazeboV2_5")).getroot()
    joints = {j.get("name"): j for j in root.findall("joint")}
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    return joints, by_child


def _urdf_joint_frame(urdf, name):
    """Pose of a URDF joint frame in root_link at the zero pose: independent forward kinematics."""
    joints, by_child = urdf
    chain = []
    j = joints[name]
    while j is not None:
        chain.append(j)
        j = by_child.get(j.find("parent").get("link"))
    p, R = np.zeros(3), np.eye(3)
    for j in reversed(chain):
        o = j.find("origin")
        xyz = np.array([float(v) for v in o.get("xyz", "0 0 0").split()])
        rpy = [float(v) for v in o.get("rpy", "0 0 0").split()]
        p = p + R @ xyz
        R = R @ _rpy(*rpy)
    return p, R


def test_scene_compiles_with_named_parts(model):
    for name in ("paper", "brush_marker", "brush_tip_geom", "board"):
        assert model.geom(name).id >= 0
    for name in ("brush_tip", "drawing_area"):
        assert model.site(name).id >= 0
    for name in ("left_eye", "right_eye", "overview"):
        assert model.camera(name).id >= 0
    assert model.body("teacher_pen").mocapid[0] >= 0
    assert model.key("home").id >= 0
    assert [model.actuator(i).name for i in range(model.nu)] == list(config.DRIVEN_JOINTS)
    assert model.opt.timestep == pytest.approx(0.002)


def test_only_torso_and_left_arm_move(model):
    hinges = [model.joint(i).name for i in range(model.njnt) if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE]
    assert hinges == list(config.DRIVEN_JOINTS)
    for joint in ("neck_pitch", "neck_yaw", "r_elbow", "r_hip_pitch", "l_knee"):
        with pytest.raises(KeyError):
            model.joint(joint)
    for body in ("r_hip_1", "l_hip_1", "l_foot"):
        with pytest.raises(KeyError):
            model.body(body)


def assert_joint_frame_is_the_urdfs(model, urdf, name):
    """With all joints at zero, the joint's axis and anchor in the world and its limits equal the URDF's."""
    joints, _ = urdf
    data = mujoco.MjData(model)
    data.qpos[:] = 0.0
    mujoco.mj_kinematics(model, data)
    j = model.joint(name)
    p, R = _urdf_joint_frame(urdf, name)
    axis = np.array([float(v) for v in joints[name].find("axis").get("xyz").split()])
    axis_world = R_WORLD_ROOT @ (R @ axis)
    np.testing.assert_allclose(data.xaxis[j.id], axis_world / np.linalg.norm(axis_world), atol=1e-5)
    np.testing.assert_allclose(data.xanchor[j.id], R_WORLD_ROOT @ p, atol=2e-5)
    lim = joints[name].find("limit")
    np.testing.assert_allclose(model.jnt_range[j.id], [float(lim.get("lower")), float(lim.get("upper"))], atol=1e-5)
    assert model.jnt_limited[j.id]


@pytest.mark.parametrize("name", config.DRIVEN_JOINTS)
def test_joint_axis_anchor_and_limits_match_urdf(model, urdf, name):
    """With all joints at zero, each joint's axis, anchor and limits in the world equal the URDF's."""
    assert_joint_frame_is_the_urdfs(model, urdf, name)


def test_link_masses_match_urdf(model):
    import icub_models

    root = ET.parse(icub_models.get_model_file("iCubGazeboV2_5")).getroot()
    mass = {link.get("name"): float(link.find("inertial/mass").get("value")) for link in root.findall("link")
            if link.find("inertial/mass") is not None}
    for body in ("chest", "l_upper_arm", "l_forearm", "l_hand", "torso_1"):
        assert model.body(body).mass[0] == pytest.approx(mass[body], rel=1e-5)


def test_world_frame_is_egocentric(model):
    """Zero pose: the left hand hangs at the robot's left (x < 0), below the waist."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    p = data.body("l_hand").xpos
    np.testing.assert_allclose(p, [-0.090, 0.011, -0.127], atol=2e-3)


def test_paper_front_surface_and_drawing_area(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    g = model.geom("paper").id
    front = data.geom_xpos[g][1] - model.geom_size[g][1]
    assert front == pytest.approx(config.BOARD_Y_M, abs=1e-6)
    s = model.site("drawing_area").id
    np.testing.assert_allclose(data.site_xpos[s], layout.DRAWING_AREA_CENTER_WORLD, atol=1e-6)
    half = model.site_size[s]
    np.testing.assert_allclose([half[0], half[2]], layout.DRAWING_AREA_HALF_M, atol=1e-9)
    assert 2 * half[0] >= 0.160 and 2 * half[2] >= 0.120
    # the paper covers the drawing area
    assert model.geom_size[g][0] >= half[0] and model.geom_size[g][2] >= half[2]


def test_eyes_intrinsics_and_baseline(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    for eye in ("left_eye", "right_eye"):
        c = model.camera(eye).id
        assert tuple(model.cam_resolution[c]) == (320, 240)
        f = 120.0 / np.tan(np.radians(model.cam_fovy[c]) / 2)
        assert f == pytest.approx(config.EYE_FY_PX, abs=0.01)
    baseline = np.linalg.norm(data.cam_xpos[model.camera("left_eye").id] - data.cam_xpos[model.camera("right_eye").id])
    assert baseline == pytest.approx(config.EYE_BASELINE_M, abs=1e-4)
    # the left eye is on the robot's left
    assert data.cam_xpos[model.camera("left_eye").id][0] < data.cam_xpos[model.camera("right_eye").id][0]


def test_home_keyframe_ctrl_equals_qpos(model):
    k = model.key("home").id
    qadr = [model.jnt_qposadr[model.joint(n).id] for n in config.DRIVEN_JOINTS]
    np.testing.assert_allclose(model.key_ctrl[k], model.key_qpos[k][qadr])


def test_visual_meshes_are_decimated_official_meshes(model):
    from shapeshaper.world.meshes import official_mesh_dir, read_stl

    assert model.nmesh >= 15
    assert model.mesh_facenum.sum() < 30000  # the official upper body has ~110k faces
    # the robot MJCF references the official file names, not copies in the repository
    from shapeshaper.world.model import robot_path

    files = {m.get("file") for m in ET.parse(robot_path()).getroot().iter("mesh")}
    assert all((official_mesh_dir() / f).exists() for f in files)
    assert not list(Path(robot_path()).parent.glob("**/*.stl"))
    v, f = read_stl(official_mesh_dir() / "sim_sea_2-5_l_hand_prt-binary.stl")
    assert len(f) > 100 and np.all(np.isfinite(v))


def test_load_model_returns_independent_copies():
    from shapeshaper import load_model

    a, b = load_model(), load_model()
    a.opt.timestep = 0.01
    assert b.opt.timestep == pytest.approx(0.002)


def test_public_api_is_lazy_and_complete():
    """`import shapeshaper` does not import MuJoCo; every name of __all__ resolves."""
    import subprocess
    import sys

    code = ("import sys, shapeshaper; assert 'mujoco' not in sys.modules; "
            "[getattr(shapeshaper, n) for n in shapeshaper.__all__]; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
