"""Where a shape lands on the paper (the placement rule).

A trace point (x, y) in mm lands at world (cx + s*x/1000, y_paper, cz + s*y/1000) on an upright
board: the robot sees the shape as written (trace x along world x, to the robot's right; trace y
along world z, up). On a board tilted by ``tilt_rad`` about the world x axis (top edge away from
the robot for a positive tilt) through the paper point (x, ``y_paper``, ``pivot_z``), the trace's
y runs up the paper instead: along e2 = (0, sin tilt, cos tilt), with ``cz`` measured along it as
a height (so that an upright board is the tilt 0 of the same rule).
``(cx, cz)`` is chosen so that the trace's bounding box is centred on the drawing area; the scale
``s`` is the user's (default 1), or the one that makes the longest side of the bounding box the
user's size in mm (``--size``); either is scaled down to fit the drawing area when needed (with a
note).
The world frame is the paper's egocentric frame: origin at the waist, x right, y forward, z up, m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapeshaper.config import BOARD_Y_M
from shapeshaper.errors import UserError
from shapeshaper.shapes.trace import Trace

__all__ = ["DrawingArea", "Placement", "place", "check_scale", "check_size", "check_scale_or_size", "scale_for_size",
           "MIN_SIZE_MM", "MAX_SIZE_MM"]

MIN_SIZE_MM = 1.0
"""The smallest ``--size``, mm: a drawing smaller than the brush's mark is no drawing."""
MAX_SIZE_MM = 1000.0
"""The largest ``--size``, mm (five times the drawing area's width; a larger one is a units mistake,
not a drawing). Sizes between the drawing area and this are scaled down to fit, with a note."""


@dataclass(frozen=True)
class DrawingArea:
    """The rectangle of the paper the teacher may draw in (the scene's ``drawing_area`` site).

    Attributes:
        center_m: (x, z) of the area's centre in the world frame, m.
        half_extents_m: (half width along x, half height along z), m.
        y_m: the paper's front surface at the area's centre, world y, m.
        tilt_rad: the paper's tilt about the world x axis through the area's centre, rad
            (positive: the top edge away from the robot).
    """

    center_m: tuple[float, float]
    half_extents_m: tuple[float, float]
    y_m: float = BOARD_Y_M
    tilt_rad: float = 0.0

    @property
    def size_mm(self) -> tuple[float, float]:
        return 2000.0 * self.half_extents_m[0], 2000.0 * self.half_extents_m[1]


@dataclass(frozen=True)
class Placement:
    """The mapping trace mm -> world m on the paper plane.

    Attributes:
        center_m: (cx, cz): where the trace's origin (0, 0) lands, world x and z, m.
        scale: s, the trace-to-paper scale factor (1 = drawn at the trace's own size).
        y_paper_m: world y of the paper's front surface, m.
        requested_scale: the scale asked for, or made from ``size_mm`` (differs from ``scale``
            when scaled down to fit).
        note: a one-line note (e.g. that the shape was scaled down to fit), or ``""``.
        size_mm: the longest side of the drawing asked for (``--size``), mm; ``None`` when a
            scale was asked for instead.
        tilt_rad: the paper's tilt about the world x axis, rad (positive: top edge away from
            the robot; module docstring).
        pivot_z_m: world z where the tilted paper passes through y = ``y_paper_m``, m.
    """

    center_m: tuple[float, float]
    scale: float
    y_paper_m: float = BOARD_Y_M
    requested_scale: float | None = None
    note: str = ""
    size_mm: float | None = None
    tilt_rad: float = 0.0
    pivot_z_m: float = 0.0

    @property
    def up_world(self) -> np.ndarray:
        """The paper's in-plane up direction e2 (3,), world."""
        return np.array([0.0, math.sin(self.tilt_rad), math.cos(self.tilt_rad)])

    @property
    def normal_world(self) -> np.ndarray:
        """The paper's normal (3,), into the board (away from the robot), world."""
        return np.array([0.0, math.cos(self.tilt_rad), -math.sin(self.tilt_rad)])

    def _pivot(self) -> np.ndarray:
        return np.array([0.0, self.y_paper_m, self.pivot_z_m])

    def distance(self, p_world: np.ndarray) -> np.ndarray:
        """Signed distance (N,) of world points from the paper's front surface, m (negative: in
        front of it, toward the robot)."""
        return (np.atleast_2d(np.asarray(p_world, float)) - self._pivot()) @ self.normal_world

    def to_paper_mm(self, p_world: np.ndarray) -> np.ndarray:
        """In-plane coordinates (N, 2) of world points, mm: world x, and the height along the paper
        (world z on an upright board), the normal component dropped."""
        p = np.atleast_2d(np.asarray(p_world, float))
        v = self.pivot_z_m + (p - self._pivot()) @ self.up_world
        return 1000.0 * np.column_stack([p[:, 0], v])

    def to_world(self, xy_mm: np.ndarray, lift_m: np.ndarray | float | None = None) -> np.ndarray:
        """World points (N, 3), m, of trace points ``xy_mm`` (N, 2).

        Args:
            xy_mm: trace points, mm, y up.
            lift_m: optional distance of the pen off the paper, towards the robot (-y), m; not
                scaled (a physical height, not part of the shape).
        """
        p = np.asarray(xy_mm, dtype=float).reshape(-1, 2)
        cx, cz = self.center_m
        out = np.empty((len(p), 3))
        out[:, 0] = cx + self.scale * p[:, 0] / 1000.0
        if self.tilt_rad == 0.0:
            out[:, 1] = self.y_paper_m
            out[:, 2] = cz + self.scale * p[:, 1] / 1000.0
        else:
            v = cz - self.pivot_z_m + self.scale * p[:, 1] / 1000.0  # up the paper from the pivot
            out[:, 1] = self.y_paper_m + v * math.sin(self.tilt_rad)
            out[:, 2] = self.pivot_z_m + v * math.cos(self.tilt_rad)
        if lift_m is not None:
            lift = np.broadcast_to(np.asarray(lift_m, dtype=float), (len(p),))
            out -= lift[:, None] * self.normal_world
        return out

    def to_trace_mm(self, p_world: np.ndarray) -> np.ndarray:
        """The inverse on the paper plane: world points (N, 3) -> trace mm (N, 2) (the distance
        from the paper ignored)."""
        p = np.asarray(p_world, dtype=float).reshape(-1, 3)
        cx, cz = self.center_m
        v = p[:, 2] if self.tilt_rad == 0.0 else self.to_paper_mm(p)[:, 1] / 1000.0
        return np.column_stack([(p[:, 0] - cx) * 1000.0 / self.scale, (v - cz) * 1000.0 / self.scale])

    def to_json(self) -> dict:
        out = {"center": [float(self.center_m[0]), float(self.center_m[1])], "scale": float(self.scale),
               "y_paper": float(self.y_paper_m)}
        if self.tilt_rad != 0.0:
            out["tilt_deg"] = math.degrees(self.tilt_rad)
            out["pivot_z"] = float(self.pivot_z_m)
        if self.size_mm is not None:
            out["size_mm"] = float(self.size_mm)
        if self.note:
            out["note"] = self.note
        return out


def check_scale(scale: float) -> float:
    """``scale`` as a float; a non-positive or non-finite scale raises UserError."""
    try:
        s = float(scale)
    except (TypeError, ValueError):
        raise UserError(f"--scale must be a number, got {scale!r}") from None
    if not math.isfinite(s) or s <= 0.0:
        raise UserError(f"--scale must be a positive number, got {scale}")
    return s


def check_size(size_mm: float) -> float:
    """``size_mm`` as a float; a size that is not a number of mm in [:data:`MIN_SIZE_MM`,
    :data:`MAX_SIZE_MM`] raises UserError."""
    bad = UserError(f"--size must be a number of mm from {MIN_SIZE_MM:g} to {MAX_SIZE_MM:g}, got {size_mm!r}")
    if isinstance(size_mm, bool):
        raise bad
    try:
        v = float(size_mm)
    except (TypeError, ValueError, OverflowError):
        raise bad from None
    if not (math.isfinite(v) and MIN_SIZE_MM <= v <= MAX_SIZE_MM):
        raise bad
    return v


def check_scale_or_size(scale: float | None, size_mm: float | None) -> tuple[float | None, float | None]:
    """The checked ``(scale, size_mm)``: at most one of them given (``None`` = not given).

    Raises:
        UserError: both given, or the one given is invalid (:func:`check_scale`, :func:`check_size`).
    """
    if scale is not None and size_mm is not None:
        raise UserError("give at most one of --scale and --size")
    return (None if scale is None else check_scale(scale)), (None if size_mm is None else check_size(size_mm))


def _extent_mm(trace: Trace) -> tuple[np.ndarray, np.ndarray]:
    if trace.units != "mm":
        raise UserError(f"a demonstration needs a trace in mm, got units {trace.units!r}")
    pts = trace.points
    if len(pts) == 0:
        raise UserError("the shape has no points")
    return pts.min(axis=0), pts.max(axis=0)


def scale_for_size(trace: Trace, size_mm: float) -> float:
    """The scale that makes the longest side of ``trace``'s bounding box ``size_mm`` long.

    Raises:
        UserError: an invalid size (:func:`check_size`), a trace not in mm or without extent (a dot).
    """
    size = check_size(size_mm)
    lo, hi = _extent_mm(trace)
    longest = float(np.max(hi - lo))
    if not longest > 0.0:
        raise UserError("--size needs a shape with an extent (this one is a single point)")
    return check_scale(size / longest)


def place(trace: Trace, area: DrawingArea, scale: float | None = None, *, size_mm: float | None = None,
          margin_mm: float = 5.0) -> Placement:
    """Centre ``trace``'s bounding box on ``area`` at ``scale`` (default 1) or at the size
    ``size_mm`` (its longest side, mm), scaled down to fit if needed.

    The shape fits when its scaled bounding box lies inside the area shrunk by ``margin_mm`` on
    every side; otherwise the scale is reduced to the largest that fits and the placement's
    ``note`` says so.

    Raises:
        UserError: both ``scale`` and ``size_mm``, a non-positive scale, a size out of bounds,
            a trace not in mm, an empty trace.
    """
    scale, size_mm = check_scale_or_size(scale, size_mm)
    lo, hi = _extent_mm(trace)
    s_req = 1.0 if scale is None else scale
    if size_mm is not None:
        s_req = scale_for_size(trace, size_mm)
    w_mm, h_mm = float(hi[0] - lo[0]), float(hi[1] - lo[1])
    avail_w, avail_h = (max(0.0, a - 2.0 * margin_mm) for a in area.size_mm)
    s = s_req
    note = ""
    fit = min(avail_w / w_mm if w_mm > 0 else math.inf, avail_h / h_mm if h_mm > 0 else math.inf)
    if s > fit:
        s = fit
        asked = f"{s_req:g}" if size_mm is None else f"{s_req:.3g} (--size {size_mm:g} mm)"
        note = (f"scaled down from {asked} to {s:.3g} to fit the {area.size_mm[0]:.0f} x "
                f"{area.size_mm[1]:.0f} mm drawing area (shape {w_mm:.0f} x {h_mm:.0f} mm)")
    mid = 0.5 * (lo + hi)
    cx = area.center_m[0] - s * mid[0] / 1000.0
    cz = area.center_m[1] - s * mid[1] / 1000.0
    return Placement(center_m=(float(cx), float(cz)), scale=float(s), y_paper_m=float(area.y_m),
                     requested_scale=s_req, note=note, size_mm=size_mm, tilt_rad=float(area.tilt_rad),
                     pivot_z_m=float(area.center_m[1]))
