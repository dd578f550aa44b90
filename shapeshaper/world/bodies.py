"""The bodies that can draw in the room: which chain draws, and the model it draws in.

A *body* is the chain the lesson drives: the iCub's left arm (the paper's), its right arm, a
3-DoF planar arm (the paper's own simulations, Fig. 17G) or an arm a user gives as an MJCF
file. Each is built into a scene (:class:`mujoco.MjSpec` edits of the room's files) whose
compiled model says, by itself, which body draws in it:

* the drawing tip is site ``brush_tip``, the geom that leaves ink on the paper is
  ``brush_tip_geom``; for a brush held in a hand, body ``brush`` carries the brush axis
  (its z, handle to tip) and site ``brush_marker`` the calibration marker;
* the drawing area of that body is site ``drawing_area``; the keyframe ``home`` holds every
  joint (the body's own home posture, the others parked out of the eyes' view of the paper);
* ``<custom>`` texts name the driven joints in ``q`` order (``shapeshaper_joints``), those of
  them that are the trunk (``shapeshaper_trunk``: the paper's admittance ``A_T``), the body's
  name (``shapeshaper_body``), whether the tip's approach axis matters
  (``shapeshaper_brush_axis``: ``1`` for a brush in a hand) and where the body's drawing area is
  on the nominal paper (``shapeshaper_area``: centre x y z and half sizes x z, m).

Everything downstream (the room, the internal body model, reaching, the ink) reads these from
the model it is given, so a lesson is the same code whichever body draws. A model without the
texts is the nominal drawing room: the left arm, :data:`shapeshaper.config.DRIVEN_JOINTS`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco

from shapeshaper import config
from shapeshaper.errors import ModelError, UnknownNameError, UserError
from shapeshaper.world.layout import DRAWING_AREA_CENTER_WORLD, DRAWING_AREA_HALF_M
from shapeshaper.world.scene import BoardPose

__all__ = [
    "ARMS",
    "BODIES",
    "BodyChoice",
    "BodyInfo",
    "body_info",
    "body_spec",
    "load_body_model",
    "mark_body",
]

ARMS = ("left", "right", "both")
"""The iCub's arms that can draw (``--arm``): one, or both at once (a symmetric drawing)."""
BODIES = ("icub", "planar3")
"""Named bodies (``--body``); any other value is an MJCF file."""

_TEXT_BODY = "shapeshaper_body"
_TEXT_JOINTS = "shapeshaper_joints"
_TEXT_TRUNK = "shapeshaper_trunk"
_TEXT_AXIS = "shapeshaper_brush_axis"
_TEXT_AREA = "shapeshaper_area"


@dataclass(frozen=True)
class BodyInfo:
    """What a compiled model says about the body that draws in it.

    Attributes:
        name: ``left``, ``right``, ``planar3`` or ``file:<stem>`` of the user's MJCF.
        joints: driven joints, in the order of ``q``.
        trunk_joints: those of ``joints`` that are the trunk (admittance ``A_T``; the rest ``A_J``).
        brush_axis: True if the tip has an approach axis that matters (a brush in a hand: body
            ``brush``'s z); False for a pen held normal to the paper by the mechanism itself.
        area_center_world: centre of the body's drawing area on the nominal scene's paper, m:
            the robot's set-up knowledge of where it draws (where it touches the calibration
            sheet, where it looks for its ink), not the board's true pose.
        area_half_m: half width (x) and half height (z) of that area, m.
    """

    name: str = "left"
    joints: tuple[str, ...] = config.DRIVEN_JOINTS
    trunk_joints: tuple[str, ...] = config.TRUNK_JOINTS
    brush_axis: bool = True
    area_center_world: tuple[float, float, float] = tuple(float(v) for v in DRAWING_AREA_CENTER_WORLD)  # type: ignore[assignment]
    area_half_m: tuple[float, float] = tuple(float(v) for v in DRAWING_AREA_HALF_M)  # type: ignore[assignment]

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    @property
    def is_icub_arm(self) -> bool:
        """One iCub arm (it can babble for the eyes' calibration: it holds a marked brush)."""
        return self.name in ("left", "right")


def _text(model: mujoco.MjModel, name: str) -> str | None:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    if i < 0:
        return None
    adr, size = int(model.text_adr[i]), int(model.text_size[i])
    return bytes(model.text_data[adr: adr + size]).split(b"\0", 1)[0].decode()


def body_info(model: mujoco.MjModel) -> BodyInfo:
    """The body that draws in ``model`` (the nominal left arm if the model does not say)."""
    joints = _text(model, _TEXT_JOINTS)
    if joints is None:
        return BodyInfo()
    trunk = _text(model, _TEXT_TRUNK) or ""
    area = _text(model, _TEXT_AREA)
    extra: dict[str, Any] = {}
    if area:
        v = [float(x) for x in area.split()]
        extra = {"area_center_world": tuple(v[:3]), "area_half_m": tuple(v[3:5])}
    return BodyInfo(name=_text(model, _TEXT_BODY) or "left", joints=tuple(joints.split()),
                    trunk_joints=tuple(trunk.split()), brush_axis=(_text(model, _TEXT_AXIS) or "1") == "1", **extra)


def mark_body(spec: mujoco.MjSpec, info: BodyInfo) -> None:
    """Write ``info`` into ``spec``'s custom texts (what :func:`body_info` reads back)."""
    for name, data in ((_TEXT_BODY, info.name), (_TEXT_JOINTS, " ".join(info.joints)),
                       (_TEXT_TRUNK, " ".join(info.trunk_joints)), (_TEXT_AXIS, "1" if info.brush_axis else "0"),
                       (_TEXT_AREA, " ".join(repr(float(v)) for v in (*info.area_center_world, *info.area_half_m)))):
        text = spec.add_text()
        text.name = name
        text.data = data or " "  # MuJoCo refuses an empty text; read back as empty


@dataclass(frozen=True)
class BodyChoice:
    """Which body draws: ``--arm`` and ``--body`` / ``--tip`` of the command line.

    Attributes:
        arm: ``left``, ``right`` or ``both`` (the iCub's arms; only with ``body="icub"``).
        body: ``icub``, ``planar3``, or the path of an MJCF file holding an arm.
        tip: with an MJCF file, the name of its site at the drawing tip.
    """

    arm: str = "left"
    body: str = "icub"
    tip: str | None = None

    def __post_init__(self) -> None:
        if self.arm not in ARMS:
            raise UnknownNameError("arm", self.arm, ARMS)
        if self.body in BODIES:
            if self.tip is not None:
                raise UserError(f"--tip names a site of an MJCF body; body {self.body!r} has its own tip")
            if self.body != "icub" and self.arm != "left":
                raise UserError(f"--arm chooses an iCub arm; body {self.body!r} is not the iCub")
            return
        path = Path(self.body)
        if path.suffix.lower() != ".xml":
            raise UnknownNameError("body", self.body, BODIES + ("FILE.xml",))
        if not path.is_file():
            raise UserError(f"body file {self.body} not found")
        if not self.tip:
            raise UserError(f"body file {self.body}: say which of its sites is the drawing tip (--tip SITE)")
        if self.arm != "left":
            raise UserError(f"--arm chooses an iCub arm; body {self.body} is not the iCub")

    @property
    def name(self) -> str:
        """``left``, ``right``, ``planar3`` or ``file:<stem>``."""
        if self.body == "icub":
            return self.arm
        if self.body in BODIES:
            return self.body
        return f"file:{Path(self.body).stem}"

    @property
    def is_file(self) -> bool:
        return self.body not in BODIES

    @property
    def scene(self) -> str:
        """The scene file the body draws in (the eyes are this scene's)."""
        from shapeshaper.world.model import SCENE

        return "drawing_room_bimanual" if self.name in ("right", "both") else SCENE

    @property
    def calibration_choice(self) -> BodyChoice:
        """The body that calibrates the eyes of this body's scene: an iCub arm (it holds the marked
        brush); the eyes are the scene's, whichever body then draws."""
        if self.name == "both":
            return BodyChoice(arm="right")
        return self if self.body == "icub" else BodyChoice()

    def key(self) -> tuple:
        """A hashable identity, with a user file's modification time and size (a changed file is
        built again)."""
        if not self.is_file:
            return (self.name,)
        st = Path(self.body).stat()
        return (self.name, str(Path(self.body).resolve()), st.st_mtime_ns, st.st_size, self.tip)


def body_spec(choice: BodyChoice = BodyChoice(), board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The scene with ``choice`` as the drawing body, as an editable spec (see the module doc)."""
    from shapeshaper.world.model import load_spec

    if choice.name == "left":
        return load_spec(board=board)
    if choice.name in ("right", "both"):
        from shapeshaper.world.bimanual import both_arms_spec, right_arm_spec

        return right_arm_spec(board) if choice.name == "right" else both_arms_spec(board)
    from shapeshaper.world.foreign import file_body_spec, planar3_spec

    if choice.body == "planar3":
        return planar3_spec(board)
    assert choice.tip is not None
    return file_body_spec(Path(choice.body), choice.tip, board)


@functools.lru_cache(maxsize=8)
def _compiled(key: tuple, choice: BodyChoice, board: BoardPose) -> mujoco.MjModel:
    spec = body_spec(choice, board)
    try:
        return spec.compile()
    except ValueError as exc:
        what = f"body file {choice.body}" if choice.is_file else f"the scene of body {choice.name!r}"
        raise (UserError if choice.is_file else ModelError)(f"could not compile {what}: {exc}") from exc


def load_body_model(choice: BodyChoice = BodyChoice(), board: BoardPose = BoardPose()) -> mujoco.MjModel:
    """The compiled room with ``choice`` drawing (a fresh copy on every call)."""
    import copy

    if choice.name == "left":
        from shapeshaper.world.model import load_model

        return load_model(board=board)
    return copy.copy(_compiled(choice.key(), choice, board))
