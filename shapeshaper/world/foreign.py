"""Bodies other than the iCub's arms drawing in the room: the planar 3-DoF arm and an MJCF arm.

Both are scenes built from the default room (:func:`shapeshaper.world.model.load_spec`): the iCub
stays, its torso at its home (so its eyes see the paper exactly as they did when they were
calibrated), its left arm parked down at its side, out of both eyes' view (:data:`PARK_LEFT_ARM`,
held there by its own actuators) with its brush renamed ``l_brush*`` (it touches nothing). The
new arm is attached (``MjSpec.attach``) in a frame on the board, so it moves with the board (a
tilted or moved board carries its plotter along):

* its *mount frame*: x along the paper's rows (the robot's right), y the paper's normal into
  the board, z up the paper (for the nominal board: the world's axes), origin in front of and
  below the drawing area, at the drawing-area centre + :data:`PLANAR3_MOUNT_IN_AREA` (the
  plotter) or + :data:`FILE_MOUNT_IN_AREA` (an arm from a file), m;
* the arm's tip site becomes the canonical ``brush_tip`` (its z out of the tip, toward the
  paper; a site without orientation has its body's); the inking ball ``brush_tip_geom`` has the
  contact of the iCub's bristle ball (class ``tip``: it collides with the paper only). The
  plotter's pen is held normal to the paper by its mechanism: a 3 mm ball 3 mm behind the site
  along z (the site on its surface along the approach, as the iCub's brush). An arm from a file
  holds its pen at whatever tilt its posture gives (its internal model places the tip, not the
  pen's axis; arm6 draws with the pen 50-105 deg from the paper's normal): a ball behind the
  site would ink ``r sin(tilt)`` beside it (2.3-3 mm for 3 mm), so its ball, of radius
  :data:`FILE_TIP_BALL_M`, is centred on the site: the ink falls under the site at any tilt;
* every joint on the chain from the arm's base to its tip is driven, by a position actuator
  named as the joint; the arm's own geoms collide with nothing (the eyes see them; only the
  inking ball touches the paper) and its bodies are gravity-compensated, as the iCub's.

The scene's ``home`` keyframe holds every joint (the actuated ones' ``ctrl`` = their ``qpos``).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from shapeshaper import config
from shapeshaper.errors import ModelError, UserError
from shapeshaper.world.area_reach import check_area_reach, tip_ik
from shapeshaper.world.body_info import BodyInfo, mark_body
from shapeshaper.world.model import data_root, load_model, load_spec
from shapeshaper.world.scene import BoardPose

__all__ = [
    "PARK_LEFT_ARM",
    "PLANAR3_JOINTS",
    "PLANAR3_HOME",
    "PLANAR3_MOUNT_IN_AREA",
    "FILE_MOUNT_IN_AREA",
    "FILE_REST_IN_AREA",
    "FILE_PREFIX",
    "TIP_STIFFNESS_N_PER_M",
    "DRIVE_BANDWIDTH_RAD_S",
    "FILE_TIP_BALL_M",
    "planar3_spec",
    "file_body_spec",
    "check_area_reach",
]

PARK_LEFT_ARM = (0.17, 0.2, 0.0, 0.27, -1.0, -1.0, 0.0)
"""The iCub's left arm (``config.DRIVEN_JOINTS[3:]`` order) hanging at its side, the brush turned
back: out of both eyes' images (its hand, wrist and brush > 150 px outside them), rad."""
PLANAR3_JOINTS = ("planar3_shoulder", "planar3_elbow", "planar3_wrist", "planar3_pen_lift")
"""The plotter's driven joints: three hinges about the paper's normal, then the pen lift (a
slide along the normal, positive toward the paper; 0.02 m puts the pen on the paper)."""
PLANAR3_HOME = (-1.745, 2.443, 0.873, 0.0)
"""The plotter folded below the drawing area (tip 5 cm below its bottom edge, pen 20 mm off the
paper): out of the eyes' view of the area, rad and m."""
PLANAR3_MOUNT_IN_AREA = (0.0, -0.06, -0.21)
"""The plotter's base (first hinge) from the drawing-area centre, mount frame, m: 0.21 m below the
centre, its links' plane 60 mm in front of the paper."""
FILE_MOUNT_IN_AREA = (0.0, -0.15, -0.28)
"""An arm from a file: where its world frame is placed, from the drawing-area centre, mount
frame, m (0.15 m in front of the paper, 0.28 m below the area's centre)."""
FILE_REST_IN_AREA = (0.0, -0.06, -0.14)
"""An arm from a file: where its tip rests at ``home``, from the drawing-area centre, mount frame,
m (below the area, 60 mm off the paper)."""
FILE_PREFIX = "body_"
"""Prefix of every name of an arm from a file (its joints are ``body_<name>``)."""
TIP_STIFFNESS_N_PER_M = 10000.0
"""The stiffness an arm from a file is given at its tip: joint ``i``'s position gain is this times
the square of its distance to the tip at home (at least 50 mm), N m/rad (N/m for a slide). A
stiff position-controlled arm (the iCub's tip: about 2000-3000 N/m): each joint's lag under the
drawing's loads (the paper's friction, the joint's own damping) is a tenth of what 1000 N/m
leaves (arm6 drawing ``S``: the ink 0.4 mm Fréchet from its imagined path, 1.4 mm at 1000 N/m)."""
DRIVE_BANDWIDTH_RAD_S = 60.0
"""An arm from a file: a joint's armature is raised (if lower) to its gain / this squared, so that
no joint rings faster than this under its position gain (the iCub's shoulder: 63 rad/s); the
velocity gain makes each joint critically damped at home, rad/s. The joint's own viscous damping
(the file's ``damping``) is moved into the drive's velocity gain (the same force, ``-d q'``, the
same implicit integration): the controller's velocity lead ``kv / kp``
(:class:`~shapeshaper.world.servo.ServoController`) then compensates it too."""
FILE_TIP_BALL_M = 0.0015
"""Radius of the inking ball of an arm from a file, centred on its tip site, m: with the tip
pressed ``config.PRESS_DEPTH_M`` past the paper's face it overlaps the paper by that + this."""
_TIP_BALL_M = 0.003
_BRUSH_PARTS = ("brush",)


def _room(board: BoardPose) -> tuple[mujoco.MjSpec, np.ndarray]:
    """The default room with the iCub's brush renamed, and the drawing-area centre in the board's
    frame, m."""
    spec = load_spec(board=board)
    for items in (spec.bodies, spec.geoms, spec.sites, spec.joints):
        for item in items:
            item.name = _renamed(item.name)
    sheet, area = spec.body("sheet"), spec.site("drawing_area")
    if sheet is None or area is None:
        raise ModelError("the drawing room has no body 'sheet' with site 'drawing_area'")
    return spec, np.asarray(sheet.pos, float) + np.asarray(area.pos, float)


def _renamed(name: str) -> str:
    """The name of a part of the default room in the scenes here (the iCub's brush: ``l_brush*``)."""
    return "l_" + name if name.startswith(_BRUSH_PARTS) else name


def _attach(spec: mujoco.MjSpec, child: mujoco.MjSpec, mount_board: np.ndarray, prefix: str) -> None:
    board = spec.body("board")
    frame = board.add_frame(pos=[float(v) for v in mount_board])
    spec.attach(child, prefix=prefix, frame=frame)


def _add_tip(spec: mujoco.MjSpec, child_model: mujoco.MjModel, tip: str, prefix: str, *,
             radius_m: float = _TIP_BALL_M, behind_m: float = _TIP_BALL_M) -> None:
    """The canonical ``brush_tip`` site and ``brush_tip_geom`` ball (``radius_m``, its centre
    ``behind_m`` behind the site along the site's z) at the attached arm's site ``tip`` (its frame
    as ``child_model``, the arm's file compiled alone, resolves it)."""
    sid = child_model.site(tip).id
    pos, quat = child_model.site_pos[sid].copy(), child_model.site_quat[sid].copy()
    z = np.zeros(3)
    mujoco.mju_rotVecQuat(z, np.array([0.0, 0.0, 1.0]), quat)
    body = spec.body(prefix + child_model.body(int(child_model.site_bodyid[sid])).name)
    body.add_site(name="brush_tip", pos=list(pos), quat=list(quat), size=[0.002, 0, 0], rgba=[1, 0, 1, 1])
    body.add_geom(spec.find_default("tip"), name="brush_tip_geom", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                  pos=list(pos - behind_m * z), size=[radius_m, 0, 0], material="brush_ink")


def _set_home(spec: mujoco.MjSpec, body_home: dict[str, float]) -> mujoco.MjModel:
    """Write keyframe ``home``: the default room's home, the left arm parked, the body's joints at
    ``body_home``; every actuator's ctrl at its joint's qpos. Returns the compiled model."""
    default = load_model()
    model = _compile(spec)
    qpos = model.qpos0.copy()
    key = default.key("home").id
    for j in range(default.njnt):
        name = _renamed(default.joint(j).name)
        qpos[model.joint(name).qposadr[0]] = default.key_qpos[key][default.jnt_qposadr[j]]
    for name, value in [*zip(config.DRIVEN_JOINTS[3:], PARK_LEFT_ARM), *body_home.items()]:
        qpos[model.joint(name).qposadr[0]] = value
    ctrl = np.zeros(model.nu)
    for a in range(model.nu):
        if model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT:
            raise ModelError(f"actuator {model.actuator(a).name!r} does not drive a joint")
        ctrl[a] = qpos[model.jnt_qposadr[model.actuator_trnid[a, 0]]]
    home = spec.key("home")
    home.qpos, home.ctrl = list(qpos), list(ctrl)
    return _compile(spec)


def _compile(spec: mujoco.MjSpec) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"could not compile the scene: {_first_line(exc)}") from exc


def _first_line(exc: BaseException) -> str:
    """MuJoCo's message on one line."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    return " ".join(lines) if lines else type(exc).__name__


def planar3_spec(board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The room with the 3-DoF planar plotter (``assets/planar3/planar3.xml``) drawing: three
    hinges about the paper's normal and a pen lift, base :data:`PLANAR3_MOUNT_IN_AREA` from the
    drawing-area centre, home :data:`PLANAR3_HOME` (see the module doc)."""
    spec, area_board = _room(board)
    child = mujoco.MjSpec.from_file(str(data_root() / "assets" / "planar3" / "planar3.xml"))
    child_model = child.compile()
    _attach(spec, child, area_board + np.asarray(PLANAR3_MOUNT_IN_AREA), prefix="planar3_")
    _add_tip(spec, child_model, "pen_tip", "planar3_")
    mark_body(spec, BodyInfo("planar3", PLANAR3_JOINTS, (), brush_axis=False))
    _set_home(spec, dict(zip(PLANAR3_JOINTS, PLANAR3_HOME)))
    return spec


def _read_arm(path: Path) -> tuple[mujoco.MjSpec, mujoco.MjModel]:
    """The user's MJCF, its asset files made absolute, and its model compiled alone.

    Raises:
        UserError: an unreadable file, not MJCF, a missing asset file, a model that does not compile.
    """
    what = f"body file {path}"
    try:
        child = mujoco.MjSpec.from_file(str(path))
    except (ValueError, OSError) as exc:
        raise UserError(f"{what} is not a readable MJCF model: {_first_line(exc)}") from None
    base = Path(child.modelfiledir or path.parent)
    for kind, items, folder in (("mesh", child.meshes, child.meshdir), ("texture", child.textures, child.texturedir),
                                ("height field", child.hfields, child.meshdir), ("skin", child.skins, child.meshdir)):
        for item in items:
            if not item.file:
                continue
            file = Path(item.file)
            if not file.is_absolute():
                file = base / (folder or "") / file
            if not file.is_file():
                raise UserError(f"{what}: {kind} file {item.file} not found (looked for {file})")
            item.file = str(file.resolve())
    try:
        model = child.compile()
    except ValueError as exc:
        raise UserError(f"{what} does not compile: {_first_line(exc)}") from None
    return child, model


def _tip_chain(model: mujoco.MjModel, tip: str, what: str) -> list[int]:
    """Ids of the hinge and slide joints from the arm's base to site ``tip``, base first.

    Raises:
        UserError: no such site, a ball or free joint on the chain, no joint on it, one without a range.
    """
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, tip) < 0:
        sites = [model.site(i).name or f"#{i}" for i in range(model.nsite)]
        raise UserError(f"{what} has no site {tip!r} (its sites: {', '.join(sites) or 'none'})")
    chain: list[int] = []
    b = int(model.site_bodyid[model.site(tip).id])
    while b != 0:
        adr, n = int(model.body_jntadr[b]), int(model.body_jntnum[b])
        chain[:0] = range(adr, adr + n)
        b = int(model.body_parentid[b])
    names = {j: model.joint(j).name or f"#{j}" for j in chain}
    for j in chain:
        jtype = int(model.jnt_type[j])
        if jtype in (int(mujoco.mjtJoint.mjJNT_BALL), int(mujoco.mjtJoint.mjJNT_FREE)):
            kind = "ball" if jtype == int(mujoco.mjtJoint.mjJNT_BALL) else "free"
            raise UserError(f"{what}: joint {names[j]!r} on the chain to site {tip!r} is a {kind} joint "
                            "(only hinges and slides can be driven)")
        if not model.jnt_limited[j]:
            raise UserError(f"{what}: joint {names[j]!r} on the chain to site {tip!r} has no range "
                            "(give it one: range=\"lo hi\")")
        if not model.joint(j).name:
            raise UserError(f"{what}: a joint on the chain to site {tip!r} has no name")
    if not chain:
        raise UserError(f"{what}: no hinge or slide joint on the chain from its base to site {tip!r}")
    return chain


def _drive_gains(model: mujoco.MjModel, joints: list[str]) -> dict[str, tuple[float, float, float]]:
    """(kp, kv, armature) per joint of the attached arm at ``home`` (see
    :data:`TIP_STIFFNESS_N_PER_M`, :data:`DRIVE_BANDWIDTH_RAD_S`); kv includes the joint's own
    damping, which the caller then sets to 0."""
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    mass = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass)
    p_tip = data.site("brush_tip").xpos
    out = {}
    for name in joints:
        j = model.joint(name)
        dof = int(j.dofadr[0])
        if int(model.jnt_type[j.id]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
            kp = TIP_STIFFNESS_N_PER_M
        else:
            r = float(np.linalg.norm(np.cross(data.xaxis[j.id], p_tip - data.xanchor[j.id])))
            kp = TIP_STIFFNESS_N_PER_M * max(r, 0.05) ** 2
        armature = max(float(model.dof_armature[dof]), kp / DRIVE_BANDWIDTH_RAD_S ** 2)
        inertia = float(mass[dof, dof]) - float(model.dof_armature[dof]) + armature
        out[name] = (kp, 2.0 * np.sqrt(kp * inertia) + float(model.dof_damping[dof]), armature)
    return out


def file_body_spec(path: Path, tip: str, board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The room with the arm of an MJCF file drawing, its site ``tip`` the drawing tip.

    Mount: the file's world frame at :data:`FILE_MOUNT_IN_AREA` from the drawing-area centre in
    the board's frame (0.15 m in front of the paper, 0.28 m below the area's centre), its +z up the
    paper, its +y toward the paper (into the board), its +x along the paper's rows (the robot's
    right). Every name of the file gets the prefix :data:`FILE_PREFIX`.

    Joints: the hinges and slides on the chain from the arm's base to ``tip`` are the driven
    joints (base first), each with a position actuator named as the joint, ctrl range = its range,
    gains by :data:`TIP_STIFFNESS_N_PER_M` and :data:`DRIVE_BANDWIDTH_RAD_S` (the joint's own
    linear damping moved into the drive's velocity gain); the inking ball (:data:`FILE_TIP_BALL_M`)
    centred on the tip site. The file's own
    actuators, sensors and contact pairs are dropped, its keyframes too (its ``home``, if any,
    starts the search for the arm's home); its geoms collide with nothing, its bodies are
    gravity-compensated. Home: the tip at :data:`FILE_REST_IN_AREA` from the area's centre (below
    the area, 60 mm off the paper) or, if the arm cannot get there within 5 mm, as near as it gets
    to the point 60 mm off the area's centre.

    Raises:
        UserError: (one line) the file cannot be read as MJCF or does not compile, a mesh (or other
            asset) file is missing, it has no site ``tip`` (the message lists its sites), a ball or
            free joint on the chain to the tip, no hinge or slide on it, a joint there without a
            range, or a tip that cannot reach the drawing area (:func:`check_area_reach`).
    """
    path = Path(path)
    what = f"body file {path}"
    child, child_model = _read_arm(path)
    chain = _tip_chain(child_model, tip, what)
    start = dict.fromkeys((child_model.joint(j).name for j in chain), 0.0)
    for j in chain:
        lo, hi = child_model.jnt_range[j]
        start[child_model.joint(j).name] = float(np.clip(child_model.qpos0[child_model.jnt_qposadr[j]], lo, hi))
    if child_model.nkey and mujoco.mj_name2id(child_model, mujoco.mjtObj.mjOBJ_KEY, "home") >= 0:
        key = child_model.key("home").id
        for j in chain:
            start[child_model.joint(j).name] = float(child_model.key_qpos[key][child_model.jnt_qposadr[j]])
    for items in (list(child.actuators), list(child.sensors), list(child.pairs), list(child.keys)):
        for item in items:
            child.delete(item)
    for geom in child.geoms:
        geom.contype, geom.conaffinity = 0, 0
    for body in child.bodies:
        if body.name != "world":
            body.gravcomp = 1.0

    spec, area_board = _room(board)
    _attach(spec, child, area_board + np.asarray(FILE_MOUNT_IN_AREA), prefix=FILE_PREFIX)
    _add_tip(spec, child_model, tip, FILE_PREFIX, radius_m=FILE_TIP_BALL_M, behind_m=0.0)
    joints = [FILE_PREFIX + name for name in start]
    for name in joints:
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=1.0, inheritrange=True)
    info = BodyInfo(f"file:{path.stem}", tuple(joints), (), brush_axis=False)
    mark_body(spec, info)
    model = _set_home(spec, {FILE_PREFIX + name: v for name, v in start.items()})
    for name, (kp, kv, armature) in _drive_gains(model, joints).items():
        spec.actuator(name).set_to_position(kp=kp, kv=kv, inheritrange=True)
        spec.joint(name).armature = armature
        damping = list(spec.joint(name).damping)
        spec.joint(name).damping = [0.0, *damping[1:]]  # its linear term is now in the drive's kv
    model = _compile(spec)
    check_area_reach(model)
    q_home, err = tip_ik(model, _board_point(model, area_board + np.asarray(FILE_REST_IN_AREA)), info.joints)
    if err > 0.005:
        centre_off = _board_point(model, area_board + np.array([0.0, FILE_REST_IN_AREA[1], 0.0]))
        q_home = min((q_home, err), tip_ik(model, centre_off, info.joints), key=lambda r: r[1])[0]
    _set_home(spec, dict(zip(joints, (float(v) for v in q_home))))
    return spec


def _board_point(model: mujoco.MjModel, p_board: np.ndarray) -> np.ndarray:
    """A point given in body ``board``'s frame, in the world, m."""
    b = model.body("board").id
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    return data.xpos[b] + data.xmat[b].reshape(3, 3) @ p_board
