"""Loading the drawing room: the scene MJCF, its robot, and the decimated official meshes.

The model files ship inside the package (``shapeshaper/_data`` in a wheel; the repository's
top-level ``assets/`` and ``scenes/`` in a source checkout) and are found with
:mod:`importlib.resources`. The robot's visual meshes are the official iCub STL files, decimated
into a cache folder on first use (:mod:`shapeshaper.world.meshes`).
"""

from __future__ import annotations

import copy
import functools
import hashlib
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np

from shapeshaper.errors import ModelError
from shapeshaper.world.meshes import ensure_mesh_cache
from shapeshaper.world.scene import BoardPose

__all__ = [
    "data_root",
    "scene_path",
    "robot_path",
    "load_model",
    "load_spec",
    "model_files_fingerprint",
    "JointAddresses",
    "joint_addresses",
]

SCENE = "drawing_room"


def data_root() -> Path:
    """Folder holding ``assets/`` and ``scenes/`` (inside the wheel, or the source checkout)."""
    packaged = resources.files("shapeshaper") / "_data"
    if packaged.is_dir():
        return Path(str(packaged))
    source = Path(__file__).resolve().parents[2]
    if (source / "scenes").is_dir() and (source / "assets").is_dir():
        return source
    raise ModelError("shapeshaper's model files (assets/, scenes/) are missing from the installation")


def scene_path(name: str = SCENE) -> Path:
    """Path of a scene MJCF file (default: the drawing room)."""
    path = data_root() / "scenes" / f"{name}.xml"
    if not path.exists():
        raise ModelError(f"scene {name!r} not found at {path}")
    return path


def robot_path(name: str = SCENE) -> Path:
    """Path of the robot MJCF (derived from the official URDF) that scene ``name`` includes
    (default: the drawing room's, the iCub upper body)."""
    scene = scene_path(name)
    for include in ET.parse(scene).getroot().iter("include"):
        path = (scene.parent / include.attrib["file"]).resolve()
        if path.parent.name == "icub_mjcf":
            return path
    raise ModelError(f"scene {name!r} includes no robot of assets/icub_mjcf")


def _mesh_files(name: str = SCENE) -> list[str]:
    root = ET.parse(robot_path(name)).getroot()
    return sorted({m.attrib["file"] for m in root.iter("mesh") if m.get("file")})


def load_spec(name: str = SCENE, board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The scene as an editable :class:`mujoco.MjSpec`, meshes resolved to the render cache, the
    board (body ``board``: board, sponge, paper and its texture) moved to ``board``
    (:class:`~shapeshaper.world.scene.BoardPose`)."""
    spec = mujoco.MjSpec.from_file(str(scene_path(name)))
    cache = ensure_mesh_cache(_mesh_files(name))
    for mesh in spec.meshes:
        mesh.file = str(cache / Path(mesh.file).name)
    if not board.nominal:
        body = spec.body("board")
        if body is None:
            raise ModelError(f"scene {name!r} has no body 'board' to move")
        if not np.allclose(body.quat, [1.0, 0.0, 0.0, 0.0]):
            raise ModelError(f"scene {name!r}: the board is already rotated; a board pose applies to an upright one")
        body.pos = board.transform(np.asarray(body.pos, float))
        half = -np.radians(board.tilt_deg) / 2.0
        body.quat = [float(np.cos(half)), float(np.sin(half)), 0.0, 0.0]
    return spec


@functools.lru_cache(maxsize=4)
def _compiled(name: str, board: BoardPose) -> mujoco.MjModel:
    try:
        return load_spec(name, board).compile()
    except ValueError as exc:  # MuJoCo's compile errors
        raise ModelError(f"could not compile scene {name!r}: {exc}") from exc


def load_model(name: str = SCENE, board: BoardPose = BoardPose()) -> mujoco.MjModel:
    """The compiled :class:`mujoco.MjModel` of the drawing room (a fresh copy on every call), its
    board where ``board`` puts it (default: as the scene file has it).

    The first call decimates the official meshes into the cache folder (a few seconds).
    """
    return copy.copy(_compiled(name, board))


def model_files_fingerprint(name: str = SCENE, board: BoardPose = BoardPose()) -> str:
    """A hash (16 hex digits) of the scene's MJCF file and the files it includes (the robot's) and of
    the board's pose:
    calibration caches are valid while it is unchanged (the nominal board adds nothing, so the
    nominal scene's hash is the files' alone)."""
    h = hashlib.sha256()
    scene = scene_path(name)
    includes = [(scene.parent / e.attrib["file"]).resolve() for e in ET.parse(scene).getroot().iter("include")]
    for path in (scene, *includes):
        h.update(path.read_bytes())
    if not board.nominal:
        h.update(f"board tilt {board.tilt_deg!r} deg, offset {board.offset_mm!r} mm".encode())
    return h.hexdigest()[:16]


@dataclass(frozen=True, eq=False)
class JointAddresses:
    """Where named joints live in a compiled model (one entry per joint, in the order asked).

    Attributes:
        ids: (n,) joint ids.
        qpos_adr: (n,) their addresses in ``qpos``.
        dof_adr: (n,) their addresses in ``qvel`` / the Jacobian columns.
    """

    ids: np.ndarray
    qpos_adr: np.ndarray
    dof_adr: np.ndarray


def joint_addresses(model: mujoco.MjModel, joints: tuple[str, ...] | None = None) -> JointAddresses:
    """The ids and ``qpos`` / dof addresses of the joints named ``joints`` (default the model's
    driven joints, :func:`shapeshaper.world.bodies.body_info`, in ``q`` order).

    Raises:
        ModelError: a joint that is not in the model.
    """
    if joints is None:
        from shapeshaper.world.body_info import body_info

        joints = body_info(model).joints
    ids = []
    for name in joints:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise ModelError(f"driven joint {name!r} not found in the model")
        ids.append(jid)
    ids_a = np.array(ids, dtype=np.int64)
    return JointAddresses(ids_a, model.jnt_qposadr[ids_a].astype(np.int64), model.jnt_dofadr[ids_a].astype(np.int64))
