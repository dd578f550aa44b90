"""What a compiled model says about the body that draws in it.

A scene built for a body (:mod:`shapeshaper.world.bodies`) names that body's items canonically
and writes what downstream code needs to know in ``<custom>`` texts:

* the drawing tip is site ``brush_tip``, the geom that leaves ink on the paper is
  ``brush_tip_geom``; for a brush held in a hand, body ``brush`` carries the brush axis
  (its z, handle to tip) and site ``brush_marker`` the calibration marker;
* the drawing area of that body is site ``drawing_area``; the keyframe ``home`` holds every
  joint (the body's own home posture, the others parked out of the eyes' view of the paper);
* the texts name the driven joints in ``q`` order (``shapeshaper_joints``), those of them that
  are the trunk (``shapeshaper_trunk``: the paper's admittance ``A_T``), the body's name
  (``shapeshaper_body``), whether the tip's approach axis matters (``shapeshaper_brush_axis``:
  ``1`` for a brush in a hand) and where the body's drawing area is on the nominal paper
  (``shapeshaper_area``: centre x y z and half sizes x z, m).

Everything downstream (the room, the internal body model, reaching, the ink) reads these from
the model it is given (:func:`body_info`), so a lesson is the same code whichever body draws. A
model without the texts is the nominal drawing room: the left arm,
:data:`shapeshaper.config.DRIVEN_JOINTS`.
"""


from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco

from shapeshaper import config
from shapeshaper.world.layout import DRAWING_AREA_CENTER_WORLD, DRAWING_AREA_HALF_M

__all__ = ["BodyInfo", "body_info", "mark_body"]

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
