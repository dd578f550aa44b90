#!/usr/bin/env python
"""Derive the shapeshaper iCub upper-body MJCF from the official URDF of ``icub-models``.

Output (committed): ``assets/icub_mjcf/icub_upper_body.xml``, the paper's robot, and
``assets/icub_mjcf/icub_bimanual.xml``, both arms free (see :func:`write_bimanual`). Steps for the
first (also in the folder's README; the second differs as the README's "bimanual robot" says):

1. Load ``iCubGazeboV2_5/model.urdf`` with MuJoCo's URDF importer (``package://iCub/`` resolved to
   the installed package, ``fusestatic="false"``, ``discardvisual="false"``, ``balanceinertia``)
   and save the result as MJCF.
2. Keep ``root_link`` and its upper-body subtree; drop the legs and the empty sensor frames.
   ``root_link`` is fixed to the world and rotated so that the world frame is the paper's
   egocentric frame (x to the robot's right, y forward, z up) with the origin at the waist.
3. Neck and right arm: their joints are removed and their bodies fixed at a pose (the neck bent
   to look at the drawing area, the right arm parked at the side); the rotation is folded into
   the child body's orientation, so the kinematics of the rest are unchanged.
4. Visual geoms keep the official meshes (files named as in the package; decimated into a cache
   folder on first use by ``shapeshaper.world.meshes``); collision geoms become primitives
   (a capsule fitted to each link's mesh by principal axes; a box for the hand).
5. The torso and left arm keep the URDF's names, axes, limits and inertias; each gets a
   position actuator through ``<default>`` classes (kp, damping, armature, forcerange).
6. A 12 cm paint brush is welded into the left hand in a grasp pose, with a compliant tip
   (a sprung slide of the bristles along the brush axis) and site ``brush_tip``; a magenta
   calibration marker sits on the handle near the bristles.
7. Two eye cameras (68 mm apart, 320x240, fovy 38.55 deg as the official Gazebo eyes) are placed
   on the head where the official visuomanip model has them and verged on the drawing area.
8. A ``home`` keyframe (ctrl = qpos) with the brush in front of the drawing area.

Run from the repository root: ``python scripts/import_icub.py [--robot upper_body|bimanual]``
(default: both).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")
import mujoco  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shapeshaper import config  # noqa: E402
from shapeshaper.world.meshes import official_mesh_dir, read_stl  # noqa: E402

ASSETS = ROOT / "assets" / "icub_mjcf"
OUT = ASSETS / "icub_upper_body.xml"
OUT_BIMANUAL = ASSETS / "icub_bimanual.xml"
URDF_MODEL = "iCubGazeboV2_5"

# -- Poses chosen for the drawing task (radians) -----------------------------------------------
NECK_POSE = {"neck_pitch": -0.52, "neck_roll": 0.0, "neck_yaw": 0.10}
"""The neck bent forward ~30 deg and turned slightly toward the left arm's drawing area."""
RIGHT_ARM_PARK = {
    "r_shoulder_pitch": 0.10,
    "r_shoulder_roll": 0.35,
    "r_shoulder_yaw": 0.0,
    "r_elbow": 0.45,
    "r_wrist_prosup": 0.0,
    "r_wrist_pitch": 0.0,
    "r_wrist_yaw": 0.0,
}
"""The right arm hanging at the robot's right side, out of the eyes' view of the board."""
BIMANUAL_PARK = {"shoulder_pitch": 0.10, "shoulder_roll": 0.80, "shoulder_yaw": 0.0, "elbow": 0.30,
                 "wrist_prosup": 0.0, "wrist_pitch": 0.0, "wrist_yaw": 0.0}
"""An arm of the bimanual robot not drawing: spread out to the robot's side, brush down, out of
the eyes' view even with their field of view 30 % wider (its forearm and hand are drawn, unlike
the upper body's parked right arm). The URDF's arms mirror each other about the mid-plane at
equal joint angles (within 0.3 mm), so both arms park at the same angles."""
LEFT_ARM_PARK = {f"l_{j}": v for j, v in BIMANUAL_PARK.items()}
RIGHT_ARM_PARK_BIMANUAL = {f"r_{j}": v for j, v in BIMANUAL_PARK.items()}
BIMANUAL_NECK_POSE = {"neck_pitch": -0.52, "neck_roll": 0.0, "neck_yaw": 0.0}
"""The bimanual robot's neck: bent forward as the upper body's, looking straight ahead at the
paper's centre between the two drawing areas."""
HAND_MIRROR = np.diag([-1.0, 1.0, 1.0])
"""The ``r_hand`` frame is the mirror image of the ``l_hand`` frame with its x axis reversed:
a point ``p`` in ``l_hand`` mirrors to ``HAND_MIRROR @ p`` in ``r_hand`` (measured on the URDF)."""

DROP_BODIES = ("r_hip_1", "l_hip_1", "base_link")

EYE_HIDDEN_BODIES = (
    # the eyes sit inside the head
    "head", "neck_1", "neck_2",
    # behind and below the eyes' view of the board in every pose of babbling and drawing (a test,
    # tests/test_world_render.py, checks that none of their vertices ever enters an eye's image):
    # not drawing them is frustum culling, and a third of the eyes' rendering time
    "torso_1", "torso_2", "chest",
    "l_shoulder_1", "l_shoulder_2", "l_shoulder_3", "l_upper_arm", "l_elbow_1",
    "r_shoulder_1", "r_shoulder_2", "r_shoulder_3", "r_upper_arm", "r_elbow_1", "r_forearm", "r_wrist_1",
    "r_hand",
)
"""Bodies whose visual geoms are in group 3, which the eye cameras do not render (the overview does)."""
BIMANUAL_EYE_HIDDEN_BODIES = (
    "head", "neck_1", "neck_2", "torso_1", "torso_2", "chest",
    "l_shoulder_1", "l_shoulder_2", "l_shoulder_3", "l_upper_arm", "l_elbow_1",
    "r_shoulder_1", "r_shoulder_2", "r_shoulder_3", "r_upper_arm", "r_elbow_1",
)
"""As :data:`EYE_HIDDEN_BODIES`, both arms drawing: their forearms and hands are drawn."""

# Position-actuator gains per joint group (torque limits of the real iCub's joints, N m).
ACTUATOR_CLASSES = {
    "torso": dict(kp=400.0, kv=40.0, armature=0.2, forcerange=(-60.0, 60.0)),
    "shoulder": dict(kp=200.0, kv=12.0, armature=0.05, forcerange=(-40.0, 40.0)),
    "elbow": dict(kp=120.0, kv=6.0, armature=0.03, forcerange=(-20.0, 20.0)),
    "wrist": dict(kp=60.0, kv=2.5, armature=0.02, forcerange=(-10.0, 10.0)),
}
JOINT_CLASS = {
    "torso_pitch": "torso",
    "torso_roll": "torso",
    "torso_yaw": "torso",
    "l_shoulder_pitch": "shoulder",
    "l_shoulder_roll": "shoulder",
    "l_shoulder_yaw": "shoulder",
    "l_elbow": "elbow",
    "l_wrist_prosup": "wrist",
    "l_wrist_pitch": "wrist",
    "l_wrist_yaw": "wrist",
}
JOINT_CLASS.update({"r" + j[1:]: cls for j, cls in JOINT_CLASS.items() if j.startswith("l_")})

# Eye centres at zero pose in root_link (x back, y right, z up), from the official visuomanip model.
LEFT_EYE_ROOT = np.array([-0.056, -0.034, 0.347])
RIGHT_EYE_ROOT = np.array([-0.056, 0.034, 0.347])



@dataclass(frozen=True, eq=False)
class Robot:
    """One robot file the script writes.

    Attributes:
        out: the MJCF file.
        model: its ``<mujoco model=...>``.
        title: what it is, for the file's header.
        fixed: joints removed, their angle (rad) folded into the child body.
        driven: joints with a position actuator, in the actuators' order.
        hidden: bodies whose visual geoms the eyes do not draw (group 3).
        brushes: (hand body, name prefix) of each brush.
    """

    out: Path
    model: str
    title: str
    fixed: dict[str, float]
    driven: tuple[str, ...]
    hidden: tuple[str, ...]
    brushes: tuple[tuple[str, str], ...]


UPPER_BODY = Robot(OUT, "icub_upper_body", "iCub upper body", {**NECK_POSE, **RIGHT_ARM_PARK}, config.DRIVEN_JOINTS,
                   EYE_HIDDEN_BODIES, (("l_hand", ""),))
"""The paper's robot: torso and left arm, a brush in the left hand."""
BIMANUAL = Robot(OUT_BIMANUAL, "icub_bimanual", "iCub upper body with both arms", BIMANUAL_NECK_POSE,
                 config.DRIVEN_JOINTS + config.RIGHT_ARM_JOINTS, BIMANUAL_EYE_HIDDEN_BODIES,
                 (("l_hand", "l_"), ("r_hand", "r_")))
"""Both arms free, a brush in each hand (``l_brush...``, ``r_brush...``)."""

def _fmt(x) -> str:
    return " ".join(f"{v:.6g}" if abs(v) > 1e-12 else "0" for v in np.ravel(x))


def load_urdf_as_mjcf() -> ET.Element:
    """Step 1: MuJoCo's URDF importer on the official model; returns the saved MJCF tree."""
    import icub_models

    urdf_path = Path(icub_models.get_model_file(URDF_MODEL))
    share = urdf_path.parents[3]
    text = urdf_path.read_text().replace("package://iCub/", f"{share}/iCub/")
    text = text.replace(
        '<robot name="iCub">',
        '<robot name="iCub"><mujoco><compiler balanceinertia="true" discardvisual="false" '
        'fusestatic="false" strippath="false"/></mujoco>',
        1,
    )
    model = mujoco.MjModel.from_xml_string(text)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "raw.xml")
        mujoco.mj_saveLastXML(path, model)
        return ET.parse(path).getroot()


def quat_mul(a, b):
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, np.asarray(a, float), np.asarray(b, float))
    return out


def axis_quat(axis, angle):
    out = np.zeros(4)
    mujoco.mju_axisAngle2Quat(out, np.asarray(axis, float), float(angle))
    return out


def quat_of(el) -> np.ndarray:
    return np.array([float(v) for v in el.get("quat", "1 0 0 0").split()])


def pos_of(el) -> np.ndarray:
    return np.array([float(v) for v in el.get("pos", "0 0 0").split()])


def mat_to_quat(R) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(R, float).ravel())
    return q


def quat_to_mat(q) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(q, float))
    return R.reshape(3, 3)


def strip_tree(root: ET.Element) -> ET.Element:
    """Step 2: the upper body only, no empty frames. Returns the root_link body."""
    wb = root.find("worldbody")
    for b in list(wb):
        if b.get("name") in DROP_BODIES:
            wb.remove(b)
    root_link = wb.find("body[@name='root_link']")

    def prune(body: ET.Element) -> bool:
        for child in list(body.findall("body")):
            if child.get("name") in DROP_BODIES or prune(child):
                body.remove(child)
        return not body.findall("geom") and not body.findall("joint") and not body.findall("body")

    prune(root_link)
    return root_link


def fold_fixed_joints(root_link: ET.Element, pose: dict[str, float]) -> None:
    """Step 3: remove the named joints, folding their angle into the body's orientation."""
    for body in root_link.iter("body"):
        for joint in list(body.findall("joint")):
            name = joint.get("name")
            if name not in pose:
                continue
            jpos = pos_of(joint)
            if np.linalg.norm(jpos) > 1e-9:
                raise RuntimeError(f"joint {name} is not at its body origin")
            axis = np.array([float(v) for v in joint.get("axis", "0 0 1").split()])
            q = quat_mul(quat_of(body), axis_quat(axis, pose[name]))
            body.set("quat", _fmt(q / np.linalg.norm(q)))
            body.remove(joint)


def fit_capsule(verts_body: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """A capsule (end points, radius) along the principal axis of a vertex cloud."""
    c = verts_body.mean(axis=0)
    _, _, vt = np.linalg.svd(verts_body - c, full_matrices=False)
    a = vt[0]
    t = (verts_body - c) @ a
    radial = np.linalg.norm((verts_body - c) - np.outer(t, a), axis=1)
    r = float(np.percentile(radial, 85))
    lo, hi = np.percentile(t, 2), np.percentile(t, 98)
    half = max((hi - lo) / 2 - r, 1e-3)
    mid = c + a * (lo + hi) / 2
    return mid - a * half, mid + a * half, max(r, 0.005)


def convert_geoms(root: ET.Element, root_link: ET.Element, hidden: tuple[str, ...]) -> list[str]:
    """Step 4: visual mesh geoms (class visual) and primitive collision geoms (class collision);
    the visual geoms of the bodies in ``hidden`` go to group 3 (see :data:`EYE_HIDDEN_BODIES`)."""
    mesh_files = {}
    for mesh in root.find("asset").findall("mesh"):
        mesh_files[mesh.get("name")] = Path(mesh.get("file")).name
    src = official_mesh_dir()
    used = []
    for body in root_link.iter("body"):
        geoms = body.findall("geom")
        for g in geoms:
            body.remove(g)
        visual = [g for g in geoms if g.get("group") == "1"]
        insert_at = len(body.findall("inertial")) + len(body.findall("joint"))
        for g in visual:
            mesh = g.get("mesh")
            fname = mesh_files[mesh]
            short = fname.replace("sim_sea_2-5_", "").replace("_prt-binary.stl", "")
            new = ET.Element("geom")
            new.set("class", "visual")
            new.set("mesh", short)
            new.set("pos", g.get("pos", "0 0 0"))
            new.set("quat", g.get("quat", "1 0 0 0"))
            if g.get("rgba"):
                new.set("material", _material_for(g.get("rgba")))
            if body.get("name") in hidden:
                new.set("group", "3")  # not drawn by the eye cameras (see EYE_HIDDEN_BODIES)
            body.insert(insert_at, new)
            insert_at += 1
            used.append((short, fname))
            # collision primitive fitted to the official mesh in the body frame
            verts, _ = read_stl(src / fname)
            verts = verts * 0.001
            R = quat_to_mat(quat_of(g))
            vb = verts @ R.T + pos_of(g)
            p0, p1, r = fit_capsule(vb)
            col = ET.Element("geom")
            col.set("class", "collision")
            col.set("name", f"{body.get('name')}_collision")
            col.set("type", "capsule")
            col.set("fromto", _fmt(np.concatenate([p0, p1])))
            col.set("size", f"{r:.4g}")
            body.insert(insert_at, col)
            insert_at += 1
    return sorted(set(used))


_MATERIALS: dict[str, str] = {}


def _material_for(rgba: str) -> str:
    vals = tuple(float(v) for v in rgba.split())
    if vals[:3] == (0.9, 0.9, 0.9):
        name = "icub_white"
    elif vals[0] > 0.5 and vals[1] < 0.3:
        name = "icub_red"
    else:
        name = f"icub_{len(_MATERIALS)}"
    _MATERIALS.setdefault(name, rgba)
    return name


def tidy_joints(root_link: ET.Element) -> None:
    """Step 5: URDF names, axes, limits kept; damping and limits through default classes."""
    for body in root_link.iter("body"):
        for joint in body.findall("joint"):
            name = joint.get("name")
            cls = JOINT_CLASS[name]
            joint.attrib.pop("actuatorfrcrange", None)  # the URDF's 50000 N m: no limit at all
            joint.set("class", cls)
        # the motor boards compensate gravity (as iCub's firmware does), through the actuators
        body.set("gravcomp", "1")
        inertial = body.find("inertial")
        if inertial is not None:
            body.remove(inertial)
            body.insert(0, inertial)


def add_brush(root_link: ET.Element, grasp_pos: np.ndarray, grasp_quat: np.ndarray, hand_name: str = "l_hand",
              prefix: str = "") -> None:
    """Step 6: the brush, welded in a hand (no finger joints in the model); its bodies, geoms,
    joint and sites are named ``brush...`` with ``prefix`` before."""
    hand = next(b for b in root_link.iter("body") if b.get("name") == hand_name)
    L = config.BRUSH_LENGTH_M
    bristle_len = 0.018
    brush = ET.SubElement(hand, "body", name=f"{prefix}brush", pos=_fmt(grasp_pos), quat=_fmt(grasp_quat), gravcomp="1")
    ET.SubElement(brush, "inertial", pos=f"0 0 {L * 0.4:.4g}", mass="0.012", diaginertia="1.6e-5 1.6e-5 2e-7")
    # the handle: from 3 cm behind the grasp point to the ferrule (brush axis = body z)
    ET.SubElement(brush, "geom", name=f"{prefix}brush_handle", type="capsule",
                  fromto=f"0 0 -0.03 0 0 {L - bristle_len:.4g}", size="0.0045", material="brush_wood",
                  attrib={"class": "collision"})
    ET.SubElement(brush, "geom", name=f"{prefix}brush_handle_visual", type="capsule",
                  fromto=f"0 0 -0.03 0 0 {L - bristle_len:.4g}", size="0.0045", material="brush_wood",
                  attrib={"class": "visual"})
    ET.SubElement(brush, "geom", name=f"{prefix}brush_ferrule", type="cylinder",
                  pos=f"0 0 {L - bristle_len - 0.006:.4g}", size="0.005 0.006", material="brush_metal",
                  attrib={"class": "visual"})
    ET.SubElement(brush, "geom", name=f"{prefix}brush_marker", type="sphere", pos=f"0 0 {L - bristle_len - 0.018:.4g}",
                  size="0.0065", material="marker_magenta", attrib={"class": "visual"})
    # the marker's centre, for the internal body model's forward kinematics during calibration
    ET.SubElement(brush, "site", name=f"{prefix}brush_marker", pos=f"0 0 {L - bristle_len - 0.018:.4g}", size="0.001",
                  group="5")
    bristles = ET.SubElement(brush, "body", name=f"{prefix}brush_bristles", pos=f"0 0 {L - bristle_len:.4g}")
    ET.SubElement(bristles, "inertial", pos=f"0 0 {bristle_len / 2:.4g}", mass="0.002", diaginertia="1e-7 1e-7 1e-8")
    ET.SubElement(bristles, "joint", name=f"{prefix}brush_bristle_slide", attrib={"class": "bristle"})
    ET.SubElement(bristles, "geom", name=f"{prefix}brush_bristles_visual", type="capsule",
                  fromto=f"0 0 0 0 0 {bristle_len - 0.003:.4g}", size="0.003", material="brush_ink",
                  attrib={"class": "visual"})
    ET.SubElement(bristles, "geom", name=f"{prefix}brush_tip_geom", type="sphere", pos=f"0 0 {bristle_len - 0.003:.4g}",
                  size="0.003", material="brush_ink", attrib={"class": "tip"})
    ET.SubElement(bristles, "site", name=f"{prefix}brush_tip", pos=f"0 0 {bristle_len:.4g}", size="0.002",
                  rgba="1 0 1 1")


def eye_positions_head(head_T_zero) -> dict[str, np.ndarray]:
    """The official eye centres (given at the zero pose, root_link frame) in the head frame."""
    p0, R0 = head_T_zero  # head frame in the root_link frame at the zero pose
    return {"left_eye": R0.T @ (LEFT_EYE_ROOT - p0), "right_eye": R0.T @ (RIGHT_EYE_ROOT - p0)}


def verged_cameras(model: mujoco.MjModel, home: dict[str, float], eyes_head: dict[str, np.ndarray],
                   target_world: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Step 7: camera poses in the head frame so that, at the home pose, each eye looks at the target.

    A MuJoCo camera looks along its -z with +y up. Its x axis is the paper's x axis (the
    robot's medio-lateral direction) made perpendicular to the line of sight, so that a row
    of the paper through the target is a row of the image: the eyes' U and V run along the
    paper's x and z, as the shape analysis of each eye's track (the AVP) expects. (On the real
    robot this is the neck's roll with the eyes' tilt, version and vergence.)
    """
    data = mujoco.MjData(model)
    for j, v in home.items():
        data.joint(j).qpos = v
    mujoco.mj_kinematics(model, data)
    p_world_head = data.body("head").xpos.copy()
    R_world_head = data.body("head").xmat.reshape(3, 3).copy()
    out = {}
    for name, p_eye_head in eyes_head.items():
        eye_world = p_world_head + R_world_head @ p_eye_head
        z_cam = eye_world - target_world
        z_cam /= np.linalg.norm(z_cam)
        x_cam = np.array([1.0, 0.0, 0.0]) - z_cam[0] * z_cam
        x_cam /= np.linalg.norm(x_cam)
        y_cam = np.cross(z_cam, x_cam)
        R_head_cam = R_world_head.T @ np.column_stack([x_cam, y_cam, z_cam])
        out[name] = (p_eye_head, mat_to_quat(R_head_cam))
    return out


def add_eyes(root_link: ET.Element, cameras: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
    """Eye cameras on the head (320x240, fovy of the official Gazebo eyes)."""
    head = next(b for b in root_link.iter("body") if b.get("name") == "head")
    for name, (pos, quat) in cameras.items():
        ET.SubElement(head, "camera", name=name, pos=_fmt(pos), quat=_fmt(quat),
                      fovy=f"{config.EYE_FOVY_DEG:.4f}",
                      resolution=f"{config.EYE_WIDTH_PX} {config.EYE_HEIGHT_PX}")


def build(robot: Robot, grasps: dict[str, tuple[np.ndarray, np.ndarray]], keys: dict[str, dict[str, float]],
          cameras=None) -> tuple[str, dict]:
    """The MJCF text of ``robot``, and the eye centres in the head frame (for :func:`verged_cameras`).

    Args:
        robot: which file.
        grasps: per hand of ``robot.brushes``, the brush's grasp point and orientation in the hand frame.
        keys: keyframes by name, each the joint angles it sets (others 0), rad.
        cameras: eye poses in the head frame (default provisional: looking straight ahead).
    """
    root = load_urdf_as_mjcf()
    root_link = strip_tree(root)
    eyes_head = eye_positions_head(_head_pose(root_link))
    fold_fixed_joints(root_link, robot.fixed)
    used = convert_geoms(root, root_link, robot.hidden)
    tidy_joints(root_link)
    # root_link: x back, y right, z up  ->  world: x right, y forward, z up
    R_root = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    root_link.set("quat", _fmt(mat_to_quat(R_root)))
    root_link.set("childclass", "icub")
    for hand, prefix in robot.brushes:
        add_brush(root_link, *grasps[hand], hand_name=hand, prefix=prefix)
    if cameras is None:  # provisional: looking straight ahead
        cameras = {n: (p, np.array([0.5, 0.5, -0.5, -0.5])) for n, p in eyes_head.items()}
    add_eyes(root_link, cameras)
    return _write(robot, root_link, used, keys), eyes_head


def _head_pose(root_link: ET.Element) -> tuple[np.ndarray, np.ndarray]:
    """Pose of the head body in the root_link frame (after folding the neck)."""
    path = []

    def find(b, trail):
        if b.get("name") == "head":
            path.extend(trail + [b])
            return True
        return any(find(c, trail + [b]) for c in b.findall("body"))

    find(root_link, [])
    p, R = np.zeros(3), np.eye(3)
    for b in path[1:]:
        p = p + R @ pos_of(b)
        R = R @ quat_to_mat(quat_of(b))
    return p, R


def _write(robot: Robot, root_link: ET.Element, used: list[tuple[str, str]], keys: dict[str, dict[str, float]]) -> str:
    m = ET.Element("mujoco", model=robot.model)
    ET.SubElement(m, "compiler", angle="radian", meshdir="meshes", autolimits="true")
    ET.SubElement(m, "option", timestep="0.002", integrator="implicitfast")
    default = ET.SubElement(m, "default")
    icub = ET.SubElement(default, "default", attrib={"class": "icub"})
    ET.SubElement(icub, "joint", damping="1")
    vis = ET.SubElement(icub, "default", attrib={"class": "visual"})
    ET.SubElement(vis, "geom", type="mesh", contype="0", conaffinity="0", group="2", density="0")
    col = ET.SubElement(icub, "default", attrib={"class": "collision"})
    # robot geoms collide with the room (conaffinity 2 there), never with each other
    ET.SubElement(col, "geom", contype="2", conaffinity="0", group="4", density="0", rgba="0.3 0.6 0.9 0.4")
    tip = ET.SubElement(icub, "default", attrib={"class": "tip"})
    ET.SubElement(tip, "geom", contype="2", conaffinity="0", group="2", density="0", friction="0.25 0.005 0.0001",
                  solref="0.004 1", solimp="0.95 0.99 0.0005", condim="3")
    bristle = ET.SubElement(icub, "default", attrib={"class": "bristle"})
    # the bristles give along the brush axis: 5 mm of travel, 300 N/m, well damped
    ET.SubElement(bristle, "joint", type="slide", axis="0 0 1", range="-0.005 0.0005", stiffness="300",
                  damping="1.5", armature="0.001", springref="0")
    for cls, p in ACTUATOR_CLASSES.items():
        d = ET.SubElement(icub, "default", attrib={"class": cls})
        ET.SubElement(d, "joint", armature=f"{p['armature']:g}", actuatorgravcomp="true")
        ET.SubElement(d, "position", kp=f"{p['kp']:g}", kv=f"{p['kv']:g}", forcerange=_fmt(p["forcerange"]),
                      inheritrange="1")
    asset = ET.SubElement(m, "asset")
    for name, rgba in sorted(_MATERIALS.items()):
        ET.SubElement(asset, "material", name=name, rgba=rgba, specular="0.2", shininess="0.3")
    ET.SubElement(asset, "material", name="brush_wood", rgba="0.55 0.32 0.12 1")
    ET.SubElement(asset, "material", name="brush_metal", rgba="0.7 0.7 0.72 1", specular="0.6")
    ET.SubElement(asset, "material", name="brush_ink", rgba="0.08 0.08 0.35 1")
    ET.SubElement(asset, "material", name="marker_magenta", rgba="0.92 0.08 0.82 1", emission="1")
    for short, fname in used:
        ET.SubElement(asset, "mesh", name=short, file=fname, scale="0.001 0.001 0.001")
    wb = ET.SubElement(m, "worldbody")
    wb.append(root_link)
    act = ET.SubElement(m, "actuator")
    for j in robot.driven:
        ET.SubElement(act, "position", name=j, joint=j, attrib={"class": JOINT_CLASS[j]})
    kf = ET.SubElement(m, "keyframe")
    qpos_joints = [j.get("name") for j in root_link.iter("joint")]  # MuJoCo's qpos order (one tree)
    for name, pose in keys.items():
        ET.SubElement(kf, "key", name=name, qpos=_fmt([pose.get(j, 0.0) for j in qpos_joints]),
                      ctrl=_fmt([pose.get(j, 0.0) for j in robot.driven]))
    ET.indent(m, space="  ")
    header = (
        f"<!--\n  {robot.title} for shapeshaper, derived from the official iCubGazeboV2_5 URDF of the\n"
        "  icub-models package by scripts/import_icub.py (see README.md beside this file).\n"
        "  Licence: CC BY-SA 4.0, as the official model (see LICENSE). Do not edit by hand: re-run the script.\n-->\n"
    )
    return header + ET.tostring(m, encoding="unicode") + "\n"


def quat_from_z(direction) -> np.ndarray:
    """Quaternion turning +z onto ``direction``."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    axis = np.cross([0.0, 0.0, 1.0], d)
    s, c = np.linalg.norm(axis), d[2]
    if s < 1e-12:
        return np.array([1.0, 0.0, 0.0, 0.0]) if c > 0 else np.array([0.0, 1.0, 0.0, 0.0])
    return axis_quat(axis / s, np.arctan2(s, c))


def write_upper_body() -> None:
    """The paper's robot (``icub_upper_body.xml``), its home and eyes fitted in ``drawing_room``."""
    from shapeshaper.world import layout, model, reach

    _MATERIALS.clear()  # material names depend on what was met before: each file from scratch
    grasp_quat = quat_from_z(layout.GRASP_AXIS_HAND)
    grasps = {"l_hand": (layout.GRASP_POS_HAND, grasp_quat)}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    # pass 1: a provisional home and eyes, to have the kinematics in the scene itself
    provisional = {"l_shoulder_pitch": 0.1, "l_shoulder_roll": 0.4, "l_elbow": 0.9}
    text, eyes_head = build(UPPER_BODY, grasps, {"home": provisional})
    OUT.write_text(text)
    m = model.load_spec().compile()
    # the home pose: brush tip in front of the drawing-area centre, brush within 15 deg of the
    # paper normal, trunk near upright (it moves 0.3x as much), arm joints pulled to mid-range
    target = layout.DRAWING_AREA_CENTER_WORLD - np.array([0.0, layout.HOME_STANDOFF_M, 0.0])
    q0 = np.array([provisional.get(j, 0.0) for j in config.DRIVEN_JOINTS])
    res = reach.solve_tip_ik(m, target, axis_world=(0.0, 1.0, 0.0), q_init=q0, iterations=800,
                             axis_tolerance_rad=np.radians(15.0))
    if res.position_error_m > 1e-4:
        raise RuntimeError(f"home pose not reachable: {res}")
    home = {j: round(float(v), 4) for j, v in zip(config.DRIVEN_JOINTS, res.q)}
    # pass 2: the eyes verged on the drawing area from the home pose
    cameras = verged_cameras(m, home, eyes_head, layout.GAZE_TARGET_WORLD)
    text, _ = build(UPPER_BODY, grasps, {"home": home}, cameras)
    OUT.write_text(text)
    print(f"wrote {OUT.relative_to(ROOT)}; home = {home}")


@contextlib.contextmanager
def ik_over_body_joints():
    """Within: :func:`shapeshaper.world.reach.solve_tip_ik` moves the joints a model names as its
    drawing body's (:func:`shapeshaper.world.bodies.body_info`) instead of the left arm's."""
    from shapeshaper.world import bodies, model, reach

    original = reach.__dict__.get("joint_addresses")

    def addresses(m: mujoco.MjModel, joints: tuple[str, ...] | None = None) -> model.JointAddresses:
        return model.joint_addresses(m, bodies.body_info(m).joints if joints is None else joints)

    reach.joint_addresses = addresses  # a no-op where reach already reads the body's joints
    try:
        yield
    finally:
        if original is None:
            del reach.joint_addresses
        else:
            reach.joint_addresses = original


def write_bimanual() -> None:
    """The bimanual robot (``icub_bimanual.xml``): keyframes and eyes fitted in ``drawing_room_bimanual``.

    The right brush is the left one mirrored (:data:`HAND_MIRROR`). Each arm's home puts its brush
    tip 3 cm in front of its area's centre, brush within 15 deg of the paper normal, trunk upright
    (shared by both arms, so not moved); ``home`` has both arms so, ``home_left`` / ``home_right``
    one of them, the other parked. The eyes verge on the paper between the areas.
    """
    from shapeshaper.world import bimanual, layout, reach

    _MATERIALS.clear()  # material names depend on what was met before: each file from scratch
    axis = layout.GRASP_AXIS_HAND
    grasps = {"l_hand": (layout.GRASP_POS_HAND, quat_from_z(axis)),
              "r_hand": (HAND_MIRROR @ layout.GRASP_POS_HAND, quat_from_z(HAND_MIRROR @ axis))}
    arm_joints = {"left": config.ARM_JOINTS, "right": config.RIGHT_ARM_JOINTS}
    provisional = {"shoulder_pitch": 0.1, "shoulder_roll": 0.4, "elbow": 0.9}
    provisional = {f"{side}_{j}": v for j, v in provisional.items() for side in "lr"}
    text, eyes_head = build(BIMANUAL, grasps, dict.fromkeys(("home", "home_left", "home_right"), provisional))
    OUT_BIMANUAL.write_text(text)
    trunk = dict.fromkeys(config.TRUNK_JOINTS, 0.0)
    arms, centres = {}, {}
    with ik_over_body_joints():
        for side, joints in arm_joints.items():
            m = bimanual.arm_spec(side).compile()
            data = mujoco.MjData(m)
            mujoco.mj_kinematics(m, data)
            centres[side] = data.site("drawing_area").xpos.copy()
            target = centres[side] - np.array([0.0, layout.HOME_STANDOFF_M, 0.0])
            q0 = np.array([0.0, 0.0, 0.0] + [provisional.get(j, 0.0) for j in joints])
            res = reach.solve_tip_ik(m, target, axis_world=(0.0, 1.0, 0.0), q_init=q0, iterations=800,
                                     axis_tolerance_rad=np.radians(15.0), trunk_weight=0.0)
            if res.position_error_m > 1e-4:
                raise RuntimeError(f"{side} home pose not reachable: {res}")
            arms[side] = {j: round(float(v), 4) for j, v in zip(joints, res.q[3:])}
    keys = {"home": trunk | arms["left"] | arms["right"],
            "home_left": trunk | arms["left"] | RIGHT_ARM_PARK_BIMANUAL,
            "home_right": trunk | LEFT_ARM_PARK | arms["right"]}
    cameras = verged_cameras(m, keys["home"], eyes_head, (centres["left"] + centres["right"]) / 2.0)
    text, _ = build(BIMANUAL, grasps, keys, cameras)
    OUT_BIMANUAL.write_text(text)
    print(f"wrote {OUT_BIMANUAL.relative_to(ROOT)}; home = {keys['home']}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robot", choices=("upper_body", "bimanual", "all"), default="all",
                        help="which file to write (default: both)")
    args = parser.parse_args(argv)
    if args.robot in ("upper_body", "all"):
        write_upper_body()
    if args.robot in ("bimanual", "all"):
        write_bimanual()


if __name__ == "__main__":
    main()
