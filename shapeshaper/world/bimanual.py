"""The bimanual drawing room: both iCub arms free, a brush in each hand, one drawing area per arm.

``scenes/drawing_room_bimanual.xml`` (robot ``assets/icub_mjcf/icub_bimanual.xml``) names its
two brushes' items with a prefix (``l_brush``, ``l_brush_tip``, ``r_brush_tip_geom`` ...) and its
two areas ``drawing_area_left`` / ``drawing_area_right``, mirrored about the robot's mid-plane
x = 0 on the paper plane y = ``BOARD_Y_M``. Its keyframes are ``home`` (both brushes 3 cm in
front of their areas' centres) and ``home_left`` / ``home_right`` (that arm so, the other parked
at the robot's side, out of the eyes' view of the paper).

Making one arm the drawing body (:mod:`shapeshaper.world.bodies`) renames that arm's brush items
and area to the canonical names (``brush``, ``brush_tip``, ``brush_tip_geom``, ``brush_marker``,
``drawing_area``) and its keyframe to ``home`` (the file's ``home`` becomes ``home_both``); the
other arm keeps its prefixed names and is parked.
"""

from __future__ import annotations

import mujoco

from shapeshaper import config
from shapeshaper.errors import ModelError
from shapeshaper.world.body_info import BodyInfo, mark_body
from shapeshaper.world.model import load_spec
from shapeshaper.world.scene import BoardPose

__all__ = [
    "SCENE_BIMANUAL",
    "SIDES",
    "BRUSH_ITEMS",
    "arm_spec",
    "left_arm_bimanual_spec",
    "right_arm_spec",
]

SCENE_BIMANUAL = "drawing_room_bimanual"
"""The scene file's name (``scenes/drawing_room_bimanual.xml``)."""
SIDES = ("left", "right")
"""The arms, as in the areas' names; their brush items are prefixed ``l_`` / ``r_``."""
BRUSH_ITEMS = {
    "body": ("brush", "brush_bristles"),
    "geom": ("brush_handle", "brush_handle_visual", "brush_ferrule", "brush_marker", "brush_bristles_visual",
             "brush_tip_geom"),
    "joint": ("brush_bristle_slide",),
    "site": ("brush_marker", "brush_tip"),
}
"""Canonical names of a brush's items, by kind of spec element (the file prefixes each)."""

_ARM_JOINTS = {"left": config.ARM_JOINTS, "right": config.RIGHT_ARM_JOINTS}
_BODY_NAMES = {"left": "left-bimanual", "right": "right"}


def _rename(spec: mujoco.MjSpec, kind: str, old: str, new: str) -> None:
    element = getattr(spec, kind)(old)
    if element is None:
        raise ModelError(f"scene {SCENE_BIMANUAL!r} has no {kind} {old!r}")
    element.name = new


def arm_spec(side: str, board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The bimanual room with the ``side`` arm (``left`` / ``right``) drawing, as an editable spec:
    its brush and area under the canonical names, keyframe ``home`` with it in front of its area
    and the other arm parked, and the body's custom texts (:func:`~shapeshaper.world.bodies.mark_body`).
    The board stands where ``board`` puts it (as :func:`~shapeshaper.world.model.load_spec`).

    Raises:
        ModelError: an unknown side, or a scene without the items named above.
    """
    if side not in SIDES:
        raise ModelError(f"the bimanual room has arms {SIDES}, not {side!r}")
    spec = load_spec(SCENE_BIMANUAL, board)
    center, half = _area_nominal(side)
    prefix = side[0] + "_"
    for kind, names in BRUSH_ITEMS.items():
        for name in names:
            _rename(spec, kind, prefix + name, name)
    _rename(spec, "site", f"drawing_area_{side}", "drawing_area")
    _rename(spec, "key", "home", "home_both")
    _rename(spec, "key", f"home_{side}", "home")
    mark_body(spec, BodyInfo(_BODY_NAMES[side], config.TRUNK_JOINTS + _ARM_JOINTS[side], config.TRUNK_JOINTS, True,
                             area_center_world=center, area_half_m=half))
    return spec


def both_arms_spec(board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The bimanual room with both arms drawing at once (body ``both``): the left brush under the
    canonical names, the right one keeping its ``r_`` prefix (``r_brush_tip``,
    ``r_brush_tip_geom``); the driven joints are the trunk, the left arm and the right arm; the
    keyframe ``home`` has both brushes in front of their areas; site ``drawing_area`` spans both
    areas (the teacher draws across them, centred between)."""
    spec = load_spec(SCENE_BIMANUAL, board)
    for kind, names in BRUSH_ITEMS.items():
        for name in names:
            _rename(spec, kind, "l_" + name, name)
    (cl, hl), (cr, _) = _area_nominal("left"), _area_nominal("right")
    left, right = spec.site("drawing_area_left"), spec.site("drawing_area_right")
    area = left.parent.add_site()
    area.name = "drawing_area"
    area.type = mujoco.mjtGeom.mjGEOM_BOX
    area.pos = 0.5 * (left.pos + right.pos)
    area.size = [0.5 * abs(right.pos[0] - left.pos[0]) + left.size[0], left.size[1], left.size[2]]
    area.group = 5
    center = tuple(0.5 * (a + b) for a, b in zip(cl, cr))
    half = (0.5 * abs(cr[0] - cl[0]) + hl[0], hl[1])
    mark_body(spec, BodyInfo("both", config.TRUNK_JOINTS + config.ARM_JOINTS + config.RIGHT_ARM_JOINTS,
                             config.TRUNK_JOINTS, True, area_center_world=center, area_half_m=half))  # type: ignore[arg-type]
    return spec


def _area_nominal(side: str) -> tuple[tuple[float, float, float], tuple[float, float]]:
    """Centre (world m) and half size (x, z; m) of the ``side`` area on the nominal board (the
    robot's set-up knowledge: the board upright, its bodies unrotated)."""
    spec = load_spec(SCENE_BIMANUAL)
    site = spec.site(f"drawing_area_{side}")
    p = list(site.pos)
    body = site.parent
    while body is not None and body.name != "world":
        p = [a + b for a, b in zip(p, body.pos)]
        body = body.parent
    return (float(p[0]), float(p[1]), float(p[2])), (float(site.size[0]), float(site.size[2]))


def right_arm_spec(board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The bimanual room with the right arm drawing (body ``right``; see :func:`arm_spec`)."""
    return arm_spec("right", board)


def left_arm_bimanual_spec(board: BoardPose = BoardPose()) -> mujoco.MjSpec:
    """The bimanual room with the left arm drawing (body ``left-bimanual``; see :func:`arm_spec`)."""
    return arm_spec("left", board)
