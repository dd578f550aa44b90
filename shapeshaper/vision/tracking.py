"""Colour tracking of a marker in each eye: U(t), V(t) (paper, Eq. 1).

Per frame: HSV segmentation (OpenCV, hue 0-179, ranges may wrap for red), a morphological
opening that removes speckle (skipped when it would erase a marker only a few pixels wide), the
largest connected blob, then a sub-pixel centroid from image moments weighted by chroma
(max(R,G,B) - min(R,G,B)): an anti-aliased edge pixel mixed with a neutral background has a chroma
proportional to its coverage, so the centroid is not quantised to whole pixels. An empty mask
(m00 == 0) or a blob below ``min_area_px`` is *lost*.

Pixel convention: pixel (column i, row j) has its centre at (u, v) = (i, j), v down.
Frames are RGB (as MuJoCo renders them) unless ``bgr=True``.

Lost frames never leak NaN: :class:`Track` stores a lost mask, its ``u``/``v`` hold the nearest
seen value there, and :func:`split_track` turns lost stretches into bridged samples (short gaps,
linear interpolation) or stroke splits (long gaps).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from shapeshaper.errors import UserError
from shapeshaper.masks import runs

__all__ = [
    "ColorSpec",
    "GREEN_PEN",
    "RED_MARKER",
    "BRUSH_MARKER",
    "Detection",
    "Track",
    "TrackPiece",
    "segment",
    "locate",
    "track",
    "split_track",
]


@dataclass(frozen=True)
class ColorSpec:
    """A named colour in OpenCV HSV (H 0-179, S and V 0-255).

    Attributes:
        name: for messages.
        hue_ranges: ((lo, hi), ...) inclusive hue intervals (two for red, which wraps at 0).
        s_min, v_min: least saturation and value of a marker pixel.
        min_area_px: a blob smaller than this (after clean-up) counts as not seen.
        open_px: side of the square opening kernel (0 = no opening).
    """

    name: str
    hue_ranges: tuple[tuple[int, int], ...]
    s_min: int = 90
    v_min: int = 60
    min_area_px: int = 3
    open_px: int = 3


GREEN_PEN = ColorSpec("green pen", ((40, 85),))
"""The teacher's green marker (rgb ~ (0.05, 0.85, 0.12): OpenCV hue ~ 62)."""
RED_MARKER = ColorSpec("red marker", ((0, 8), (172, 179)))
"""The red ball on the robot's brush, tracked while babbling (calibration)."""
BRUSH_MARKER = ColorSpec("magenta brush marker", ((140, 166),), s_min=120, v_min=60, min_area_px=4)
"""The magenta ball on the robot's brush handle (OpenCV hue ~153), tracked while babbling to
calibrate; nothing else in the room is magenta (the robot's own shells are red)."""


@dataclass(frozen=True)
class Detection:
    """One frame's result: centroid (u, v) in px (NaN only when lost), blob area in px, lost."""

    u: float
    v: float
    area_px: float
    lost: bool


@dataclass(frozen=True)
class Track:
    """U(t), V(t) of a marker in one eye, one sample per frame.

    Attributes:
        u, v: (N,) centroids, px; where ``lost`` they hold the nearest seen sample (never NaN;
            0 if the marker was never seen).
        lost: (N,) bool, the marker was not seen.
        area_px: (N,) blob area (0 where lost).
    """

    u: np.ndarray
    v: np.ndarray
    lost: np.ndarray
    area_px: np.ndarray

    @property
    def uv(self) -> np.ndarray:
        return np.column_stack([self.u, self.v])

    def __len__(self) -> int:
        return len(self.u)


@dataclass(frozen=True)
class TrackPiece:
    """A stretch of consecutive frames ``[start, stop)`` with every sample usable.

    Attributes:
        start, stop: frame indices.
        uv: (stop - start, 2) pixels, bridged samples interpolated.
        bridged: (stop - start,) bool, the sample was interpolated across a short loss.
    """

    start: int
    stop: int
    uv: np.ndarray
    bridged: np.ndarray


def _as_rgb(frame: np.ndarray, bgr: bool) -> np.ndarray:
    f = np.asarray(frame)
    if f.ndim != 3 or f.shape[2] not in (3, 4):
        raise UserError(f"a frame must be an H x W x 3 image, got shape {f.shape}")
    if f.dtype != np.uint8:
        raise UserError(f"a frame must be 8-bit (uint8), got {f.dtype}")
    f = f[..., :3]
    return f[..., ::-1] if bgr else f


def segment(frame: np.ndarray, spec: ColorSpec, *, bgr: bool = False) -> np.ndarray:
    """The (H, W) uint8 mask (0/255) of pixels of colour ``spec``, after clean-up."""
    rgb = _as_rgb(frame, bgr)
    mask = np.zeros(rgb.shape[:2], dtype=np.uint8)
    x0, y0, sub = _segment_window(rgb, spec)
    if sub is not None:
        mask[y0 : y0 + sub.shape[0], x0 : x0 + sub.shape[1]] = sub
    return mask


def _segment_window(rgb: np.ndarray, spec: ColorSpec) -> tuple[int, int, np.ndarray | None]:
    """The cleaned-up mask of colour ``spec`` in a window of ``rgb`` that holds all its pixels:
    (x0, y0, the window's mask), or (0, 0, None) when no pixel has the colour.

    The window is the colour's pixels' bounding box grown by twice the opening's side on each side
    (clipped to the image). The opening, and in :func:`locate` the connected components, give
    there what they give on the whole image (whether a pixel survives the opening depends on its
    neighbours within the opening's side; outside the window the mask is empty), at a fraction of
    the cost (the pen is ~50 of 76,800 pixels)."""
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV)
    mask = np.zeros(hsv.shape[:2], dtype=np.uint8)
    for lo, hi in spec.hue_ranges:
        mask |= cv2.inRange(hsv, np.array([lo, spec.s_min, spec.v_min], np.uint8), np.array([hi, 255, 255], np.uint8))
    bx, by, bw, bh = cv2.boundingRect(mask)
    if bw == 0 or bh == 0:
        return 0, 0, None
    H, W = mask.shape
    pad = 2 * max(spec.open_px, 1)
    x0, y0, x1, y1 = max(0, bx - pad), max(0, by - pad), min(W, bx + bw + pad), min(H, by + bh + pad)
    sub = mask[y0:y1, x0:x1]
    if spec.open_px > 1:
        opened = cv2.morphologyEx(sub, cv2.MORPH_OPEN, np.ones((spec.open_px, spec.open_px), np.uint8))
        if opened.any():  # a marker only a couple of pixels wide survives as it is
            sub = opened
    return x0, y0, sub


def locate(frame: np.ndarray, spec: ColorSpec = GREEN_PEN, *, bgr: bool = False) -> Detection:
    """The marker's sub-pixel centroid in one frame (or lost)."""
    rgb = _as_rgb(frame, bgr)
    wx, wy, sub = _segment_window(rgb, spec)
    if sub is None:
        return Detection(float("nan"), float("nan"), 0.0, True)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(sub, connectivity=8)
    if n <= 1:
        return Detection(float("nan"), float("nan"), 0.0, True)
    k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    area = float(stats[k, cv2.CC_STAT_AREA])
    if area < spec.min_area_px:
        return Detection(float("nan"), float("nan"), area, True)
    x0, y0 = stats[k, cv2.CC_STAT_LEFT] + wx, stats[k, cv2.CC_STAT_TOP] + wy
    w, h = stats[k, cv2.CC_STAT_WIDTH], stats[k, cv2.CC_STAT_HEIGHT]
    # a 1-pixel ring around the blob catches its anti-aliased rim
    H, W = rgb.shape[:2]
    xa, ya, xb, yb = max(0, x0 - 2), max(0, y0 - 2), min(W, x0 + w + 2), min(H, y0 + h + 2)
    blob = np.zeros((yb - ya, xb - xa), np.uint8)  # the blob's pixels; the window holds all of them
    sy0, sx0 = max(ya, wy), max(xa, wx)
    sy1, sx1 = min(yb, wy + sub.shape[0]), min(xb, wx + sub.shape[1])
    blob[sy0 - ya : sy1 - ya, sx0 - xa : sx1 - xa] = labels[sy0 - wy : sy1 - wy, sx0 - wx : sx1 - wx] == k
    region = cv2.dilate(blob, np.ones((3, 3), np.uint8)).astype(bool)
    patch = rgb[ya:yb, xa:xb].astype(np.float32)
    chroma = patch.max(axis=2) - patch.min(axis=2)
    core = float(np.median(chroma[blob.astype(bool)]))
    weight = np.where(region, np.clip(chroma / max(core, 1.0), 0.0, 1.0), 0.0).astype(np.float64)
    m = cv2.moments(weight, binaryImage=False)
    if m["m00"] <= 0.0:
        return Detection(float("nan"), float("nan"), 0.0, True)
    return Detection(xa + m["m10"] / m["m00"], ya + m["m01"] / m["m00"], area, False)


def track(frames, spec: ColorSpec = GREEN_PEN, *, bgr: bool = False, partial_fraction: float = 0.35) -> Track:
    """Track the marker through ``frames`` (an iterable of H x W x 3 uint8 images, or an
    (N, H, W, 3) array). Lost samples hold the nearest seen value (see :class:`Track`).

    A blob smaller than ``partial_fraction`` times the track's median blob area is a marker
    mostly hidden (e.g. behind the brush): its centroid would be biased, so it counts as lost."""
    dets = [locate(f, spec, bgr=bgr) for f in frames]
    n = len(dets)
    u = np.array([d.u for d in dets], dtype=float).reshape(n)
    v = np.array([d.v for d in dets], dtype=float).reshape(n)
    lost = np.array([d.lost for d in dets], dtype=bool).reshape(n)
    areas = np.array([d.area_px for d in dets], dtype=float).reshape(n)
    if partial_fraction > 0 and (~lost).any():
        lost |= areas < partial_fraction * float(np.median(areas[~lost]))
    area = np.array([0.0 if d.lost else d.area_px for d in dets], dtype=float).reshape(n)
    return Track(u=_fill_nearest(u, lost), v=_fill_nearest(v, lost), lost=lost, area_px=area)


def _fill_nearest(x: np.ndarray, lost: np.ndarray) -> np.ndarray:
    out = x.copy()
    seen = np.nonzero(~lost)[0]
    if len(seen) == 0:
        return np.zeros_like(x)
    idx = np.arange(len(x))
    pos = np.clip(np.searchsorted(seen, idx), 0, len(seen) - 1)
    prev = seen[np.clip(pos - 1, 0, len(seen) - 1)]
    nxt = seen[pos]
    nearest = np.where(np.abs(idx - prev) <= np.abs(nxt - idx), prev, nxt)
    out[lost] = x[nearest[lost]]
    return out


def split_track(tr: Track, *, max_gap: int = 3, keep: np.ndarray | None = None, min_len: int = 2) -> list[TrackPiece]:
    """Usable pieces of a track: lost stretches of at most ``max_gap`` frames between seen
    frames are bridged by linear interpolation; longer ones (and lost frames at either end)
    split the track. ``keep`` (N,) optionally restricts it further (e.g. frames where the pen
    is on the paper); pieces shorter than ``min_len`` frames are dropped. Never yields NaN."""
    n = len(tr)
    ok = ~tr.lost
    if keep is not None:
        keep = np.asarray(keep, dtype=bool)
        if keep.shape != (n,):
            raise UserError(f"keep mask has shape {keep.shape}, expected ({n},)")
    bridged = np.zeros(n, dtype=bool)
    for a, b in runs(tr.lost):
        if a > 0 and b < n and (b - a) <= max_gap:
            bridged[a:b] = True
    usable = ok | bridged
    if keep is not None:
        usable &= keep
    uv = tr.uv.copy()
    seen = np.nonzero(ok)[0]
    if len(seen) and bridged.any():
        for c in (0, 1):
            uv[bridged, c] = np.interp(np.nonzero(bridged)[0], seen, uv[seen, c])
    pieces = []
    for a, b in runs(usable):
        # a piece must start and end on a seen frame (bridges only inside)
        while a < b and not ok[a]:
            a += 1
        while b > a and not ok[b - 1]:
            b -= 1
        if b - a >= min_len:
            pieces.append(TrackPiece(start=a, stop=b, uv=uv[a:b].copy(), bridged=bridged[a:b].copy()))
    return pieces
