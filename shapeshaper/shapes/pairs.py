"""Drawings symmetric about a vertical axis, for two hands at once (``teach --arm both``).

Each is two strokes, the second the mirror image of the first about the vertical line x = 0
(mm, y up): the teacher draws the left half, then the right half, each from the top down (or, for
the arch, from the ground up). The halves keep at least 14 mm apart, so that the two brushes
never meet. Named ``pair:heart``, ``pair:vase`` and ``pair:arch``.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.errors import UnknownNameError
from shapeshaper.shapes.geometry import densify, spline_through
from shapeshaper.shapes.library import Shape
from shapeshaper.shapes.trace import Trace

__all__ = ["PAIR_PREFIX", "PAIR_NAMES", "is_pair_name", "pair_shape", "mirrored"]

PAIR_PREFIX = "pair:"
_STEP_MM = 0.5


def mirrored(stroke: np.ndarray) -> np.ndarray:
    """A stroke (N, 2) mirrored about the vertical line x = 0."""
    return np.asarray(stroke, float) * np.array([-1.0, 1.0])


def _heart_left() -> np.ndarray:
    # the classic heart curve (x = 16 sin^3 t, y = 13 cos t - 5 cos 2t - 2 cos 3t - cos 4t),
    # 2 mm per unit: its left half from the dip at the top to the point at the bottom, moved 7 mm
    # out to the left (the two halves 14 mm apart down the middle)
    t = np.linspace(0.0, np.pi, 600)
    x = -16.0 * np.sin(t) ** 3
    y = 13.0 * np.cos(t) - 5.0 * np.cos(2 * t) - 2.0 * np.cos(3 * t) - np.cos(4 * t)
    return densify(2.0 * np.column_stack([x, y]) - np.array([7.0, 0.0]), _STEP_MM)


def _vase_left() -> np.ndarray:
    # the rim's lip, the neck, the round belly, the foot: top to bottom
    pts = np.array([(-14.0, 32.0), (-9.0, 26.0), (-8.0, 18.0), (-15.0, 8.0), (-21.0, -4.0), (-19.0, -18.0),
                    (-11.0, -28.0), (-13.0, -33.0)])
    return spline_through(pts, _STEP_MM)


def _arch_left() -> np.ndarray:
    # a round arch on two feet: from the left foot up to the keystone's side (15 mm gap at the top)
    a = np.linspace(np.pi, np.pi / 2.0 + 0.25, 400)
    return densify(np.column_stack([30.0 * np.cos(a), -25.0 + 50.0 * np.sin(a)]), _STEP_MM)


_BUILDERS = {"heart": (_heart_left, "a heart: two lobes, from the dip at the top to the point"),
             "vase": (_vase_left, "a vase's two profiles, rim to foot"),
             "arch": (_arch_left, "a round arch, each half from its foot to the keystone")}
PAIR_NAMES: tuple[str, ...] = tuple(PAIR_PREFIX + n for n in _BUILDERS)


def is_pair_name(name: str) -> bool:
    return name.startswith(PAIR_PREFIX)


def pair_shape(name: str) -> Shape:
    """The symmetric drawing ``pair:NAME`` (two strokes, left half then its mirror image)."""
    key = name[len(PAIR_PREFIX):] if is_pair_name(name) else name
    if key not in _BUILDERS:
        raise UnknownNameError("symmetric drawing", name, PAIR_NAMES)
    build, what = _BUILDERS[key]
    left = build()
    return Shape(PAIR_PREFIX + key, what + " (two strokes, mirror images)",
                 Trace((left, mirrored(left)), name=PAIR_PREFIX + key), source="builtin")
