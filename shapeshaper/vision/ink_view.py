"""The robot looks at its own drawing: ink segmented in both eyes, put back on the paper plane.

The paper plane is the one the robot perceived (:class:`shapeshaper.goal.PaperPlane`, the CMG's:
a point and a normal, any tilt); each eye's learned DLT (Appendix A) restricted to that plane is
a homography. With the plane's in-plane axes e1, e2 (:meth:`PaperPlane.basis`) and a point O on
it, a plane point X = O + a e1 + b e2 projects to

    (u w, v w, w) = P (O + a e1 + b e2, 1),   P = [[L1 L2 L3 L4], [L5 L6 L7 L8], [L9 L10 L11 1]],

three equations in (a, b) (:func:`backproject_to_plane` solves the upright case y = y0 for given
pixels). Instead of back-projecting the
segmented ink pixels one by one, each eye's image is resampled onto a grid of the plane
(``resolution_mm`` per cell, bilinear) through that homography - the same equations, evaluated
densely and with sub-pixel interpolation. On the plane grid:

1. *Darkness*: 1 - grey / local paper white (a max filter wider than the brush), so lighting
   gradients do not matter; cells an eye does not see are left to the other eye.
2. *Plane sweep*: a learned DLT is fitted where the arm babbled, in front of the paper, and
   extrapolates to the paper plane with a drift along each eye's viewing ray (measured: ~3 mm
   on the sheet). The plane (the perceived one moved along its normal) on which the two eyes'
   back-projected ink agrees best (normalised correlation) is where stereo puts the ink - a dense
   triangulation needing no point correspondences; with exact cameras it is the paper plane
   itself. The strokes are reported at their swept in-plane coordinates, on the perceived plane.
3. *Fusion*: the two eyes' darkness maps are averaged where both see the cell (a disagreement,
   e.g. the arm in front of the paper in one eye, only lightens the cell).
4. *Segmentation*: darkness above ``threshold``, tiny specks removed.
5. *Skeleton*: Zhang-Suen thinning to a one-cell-wide centreline.
6. *Polylines*: the skeleton's graph (8-neighbours) is cut at end points and junctions into
   branches; spurs shorter than ``spur_mm`` are pruned; junctions joined by a branch shorter than
   two line widths (the ink's area over its skeleton's length) are one junction, as two lines
   crossing thin into two three-way junctions; a short spur at the tip of a corner sharper than a
   right angle is kept, moved out to the apex, and drawn there and back; a band where two lines
   run together (at least :data:`BAND_WIDTHS` line widths between two junctions, the lines parting
   at a shallow angle on opposite sides at both) is drawn by both; at each junction the
   branches are joined pairwise by the straightest continuation (so an X gives two crossing
   strokes). Each free end is moved
   out to where the brush's centre was: the skeleton stops a line's width inside the ink's tip,
   the brush's centre lies ``brush_radius_mm`` inside it (the tip found where the darkness along
   the stroke falls to half the line's). A corner past which one arm's ink goes on (a line
   ending on another near that one's end, the bit beyond lost in thinning) is cut into a T
   (:func:`_corner_tails`; where the bit beyond thins into a short branch carrying one arm
   straight on, the skeleton reads the T itself). Each stroke is smoothed along its length. Strokes are
   ordered and oriented from ``start_hint_mm`` (default the top-left: how a writer starts; a
   lesson passes where its own plan put the pen down), nearest end first, since the ink itself
   has no time.

Output: :class:`SeenInk`, strokes in world metres on the plane and in mm in the plane frame
(origin at ``origin_world`` moved onto the plane, default the drawing-area centre = the sheet's
centre; x along e1 (right), y along e2 (up): on an upright sheet the frame of
:class:`shapeshaper.world.ink.Ink`), ready for :func:`shapeshaper.ct.analyze`. Without a
perceived plane (``plane=None``, tests and tools) the plane is upright at ``plane_y_m``.

The arm must be out of the eyes' view when they look: at the home pose the hand and brush hide
part of the lower-left drawing area (and the dark bristles would read as ink). The arm's poses
for looking and lifting are the world's (:mod:`shapeshaper.world.poses`); the eyes only look.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.goal import PaperPlane
from shapeshaper.vision.skeleton import skeleton_polylines, thin

__all__ = [
    "InkViewConfig",
    "SeenInk",
    "see_ink",
    "see_ink_views",
    "plane_homography",
    "backproject_to_plane",
    "darkness_on_plane",
    "BAND_WIDTHS",
    "CORNER_TURN_DEG",
    "TAIL_WIDTHS",
]

BAND_WIDTHS = 3.0
"""A branch between two junctions at least this many line widths long, where two lines come
together and part at a shallow angle, is a band both run along
(:func:`~shapeshaper.vision.skeleton.skeleton_polylines`): shorter, two lines crossing."""
CORNER_TURN_DEG = 60.0
"""A seen line turning by at least this over a line's width turns a corner, deg (where another
line may end on it: :func:`_corner_tails`)."""
TAIL_WIDTHS = 0.5
"""Ink running on past a corner by more than this many line widths beyond where a plain corner's
brush centre would stop is one arm's line going on: the other ends on it (a T)."""


@dataclass(frozen=True)
class InkViewConfig:
    """How the ink is found on the plane.

    Attributes:
        resolution_mm: plane grid cell, mm.
        half_extent_mm: (half width, half height) of the plane region examined around the
            origin, mm (default: the 200 x 150 mm drawing area plus 15 mm).
        white_window_mm: width of the local paper-white max filter, mm (> 2 brush widths).
        threshold: darkness (0 paper .. 1 black) above which a cell is ink.
        min_blob_mm2: connected ink regions smaller than this are noise, mm^2.
        spur_mm: skeleton branches ending free and shorter than this are pruned, mm, but for a
            corner's tip (a cusp's, or where two strokes meet: a spur pointing away from two arms
            less than 90 deg apart), which is kept and moved out to the corner's apex.
        smooth_mm: half-width of the moving average along each stroke, mm.
        brush_radius_mm: half the width of the line the robot's brush paints, mm (its own tool:
            a stroke's seen end lies this far inside the ink's tip).
        plane_y_m: the paper plane's world y when no perceived plane is given (an upright sheet), m.
        depth_search_mm: half-range of the plane sweep along the plane's normal, mm (0: no sweep).
        depth_step_mm: final step of the (coarse-to-fine) sweep, mm.
    """

    resolution_mm: float = 0.5
    half_extent_mm: tuple[float, float] = (115.0, 90.0)
    white_window_mm: float = 12.0
    threshold: float = 0.35
    min_blob_mm2: float = 4.0
    spur_mm: float = 3.0
    smooth_mm: float = 1.5
    brush_radius_mm: float = 1.75
    plane_y_m: float = config.BOARD_Y_M
    depth_search_mm: float = 20.0
    depth_step_mm: float = 0.25

    def __post_init__(self) -> None:
        if not (self.resolution_mm > 0 and min(self.half_extent_mm) > 0):
            raise UserError("ink view resolution and extent must be > 0")
        if not (self.brush_radius_mm >= 0):
            raise UserError(f"brush radius must be >= 0 mm, got {self.brush_radius_mm}")
        if not (0.0 < self.threshold < 1.0):
            raise UserError(f"ink darkness threshold must be in (0, 1), got {self.threshold}")


@dataclass(frozen=True, eq=False)
class SeenInk:
    """The ink as the robot sees it.

    Attributes:
        strokes_mm: polylines (N_i, 2) in the plane frame, mm (x right, y up).
        strokes_world: the same (N_i, 3) in the world, on the plane, m.
        darkness: (H, W) fused darkness on the plane grid (row 0 at the top), 0..1.
        mask: (H, W) the segmented ink.
        skeleton: (H, W) its centreline.
        coverage_px: (left, right) fraction of the examined region each eye sees.
        plane_y_seen_m: world y of the mm frame's origin on the plane where the two eyes' ink
            agrees best (the sweep), m.
        agreement: normalised correlation of the two eyes' darkness there (1 = identical).
        plane_offset_seen_m: that plane's distance from the given one along its normal, m.
    """

    strokes_mm: list[np.ndarray]
    strokes_world: list[np.ndarray]
    darkness: np.ndarray
    mask: np.ndarray
    skeleton: np.ndarray
    coverage_px: tuple[float, float]
    plane_y_seen_m: float = float("nan")
    agreement: float = float("nan")
    plane_offset_seen_m: float = float("nan")


# -- geometry ------------------------------------------------------------------------------------
def plane_homography(L: np.ndarray, plane_y_m: float) -> np.ndarray:
    """3x3 H with (u w, v w, w) = H (x, z, 1) for world points (x, plane_y_m, z) (one eye's DLT)."""
    L = np.asarray(L, float).reshape(11)
    y = float(plane_y_m)
    return np.array([
        [L[0], L[2], L[1] * y + L[3]],
        [L[4], L[6], L[5] * y + L[7]],
        [L[8], L[10], L[9] * y + 1.0],
    ])


def backproject_to_plane(L: np.ndarray, uv: np.ndarray, plane_y_m: float) -> np.ndarray:
    """World points (N, 3) on the plane y = ``plane_y_m`` seen at pixels ``uv`` (N, 2) by one eye:
    the eye's two DLT equations (Eq. A.4) with y known, solved for (x, z)."""
    L = np.asarray(L, float).reshape(11)
    uv = np.atleast_2d(np.asarray(uv, float))
    u, v = uv[:, 0], uv[:, 1]
    y = float(plane_y_m)
    a11, a12 = L[0] - u * L[8], L[2] - u * L[10]
    a21, a22 = L[4] - v * L[8], L[6] - v * L[10]
    b1 = u - L[3] - (L[1] - u * L[9]) * y
    b2 = v - L[7] - (L[5] - v * L[9]) * y
    det = a11 * a22 - a12 * a21
    x = (b1 * a22 - a12 * b2) / det
    z = (a11 * b2 - a21 * b1) / det
    return np.column_stack([x, np.full_like(x, y), z])


def _plane(cfg: InkViewConfig, origin_world: np.ndarray, plane: PaperPlane | None) -> PaperPlane:
    """The plane looked at, its point the mm frame's origin (``origin_world`` moved onto it)."""
    if plane is None:
        return PaperPlane(np.array([origin_world[0], cfg.plane_y_m, origin_world[2]]), np.array([0.0, 1.0, 0.0]))
    n = np.asarray(plane.normal, float) / np.linalg.norm(plane.normal)
    o = np.asarray(origin_world, float) - float(plane.distance(origin_world)[0]) * n
    return PaperPlane(o, n)


def _grid(cfg: InkViewConfig, plane: PaperPlane):
    r = cfg.resolution_mm
    w = int(round(2 * cfg.half_extent_mm[0] / r)) + 1
    h = int(round(2 * cfg.half_extent_mm[1] / r)) + 1
    x0, y1 = -cfg.half_extent_mm[0], cfg.half_extent_mm[1]
    e1, e2 = plane.basis()
    # (col i, row j, 1) -> world (X, 1): X = O + e1 (x0 + r i) / 1000 + e2 (y1 - r j) / 1000
    M = np.zeros((4, 3))
    M[:3, 0] = e1 * r / 1000.0
    M[:3, 1] = -e2 * r / 1000.0
    M[:3, 2] = plane.point + e1 * x0 / 1000.0 + e2 * y1 / 1000.0
    M[3, 2] = 1.0
    return w, h, x0, y1, M


def _cells_to_mm(cells: np.ndarray, cfg: InkViewConfig, x0: float, y1: float) -> np.ndarray:
    """(col, row) grid cells (N, 2) -> plane mm (N, 2)."""
    return np.column_stack([x0 + cfg.resolution_mm * cells[:, 0], y1 - cfg.resolution_mm * cells[:, 1]])


def darkness_on_plane(image: np.ndarray, L: np.ndarray, cfg: InkViewConfig = InkViewConfig(),
                      origin_world: np.ndarray | None = None, plane: PaperPlane | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """One eye's image resampled on the plane grid: (darkness (H, W) 0..1, seen (H, W) bool).

    ``plane``: the paper plane (None: upright at ``cfg.plane_y_m``); ``origin_world``: the grid's
    centre, moved onto the plane (default the drawing-area centre)."""
    pl = _plane(cfg, _origin(origin_world), plane)
    w, h, _, _, M = _grid(cfg, pl)
    L11 = np.asarray(L, float).reshape(11)
    P = np.vstack([L11[0:4], L11[4:8], np.r_[L11[8:11], 1.0]])
    H = P @ M
    img = np.asarray(image)
    if img.ndim != 3 or img.shape[2] != 3:
        raise UserError(f"an eye image must be (H, W, 3) RGB, got shape {img.shape}")
    grey = img.astype(np.float32).mean(axis=2)
    warped = cv2.warpPerspective(grey, H, (w, h), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                                 borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0)
    # a cell is seen when its bilinear footprint lies inside the image (no border value mixed in)
    seen = warped >= 0.0
    seen = cv2.erode(seen.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    k = max(3, int(round(cfg.white_window_mm / cfg.resolution_mm)) | 1)
    white = cv2.dilate(np.where(seen, warped, 0.0).astype(np.float32),
                       cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k)))
    dark = np.where(seen & (white > 1.0), 1.0 - warped / np.maximum(white, 1.0), 0.0)
    return np.clip(dark, 0.0, 1.0).astype(np.float32), seen


def _origin(origin_world) -> np.ndarray:
    if origin_world is None:
        from shapeshaper.world.layout import DRAWING_AREA_CENTER_WORLD

        return DRAWING_AREA_CENTER_WORLD.copy()
    return np.asarray(origin_world, float).reshape(3)


# -- skeleton ------------------------------------------------------------------------------------
def _smooth(p: np.ndarray, half: int) -> np.ndarray:
    """A moving average of ``2 half + 1`` points along a traced line, its ends kept; and its
    corners' apexes kept like ends: where the line runs out to a corner's tip and back along the
    same cells (:func:`~shapeshaper.vision.skeleton.skeleton_polylines`), the two sides are
    averaged apart, so the turn is not averaged away into a rounded bend."""
    if half < 1 or len(p) < 3:
        return p
    apex = [i for i in range(1, len(p) - 1) if np.array_equal(p[i - 1], p[i + 1])]
    if apex:
        cuts = [0, *apex, len(p) - 1]
        parts = [_smooth_piece(p[a: z + 1], half) for a, z in zip(cuts[:-1], cuts[1:])]
        return np.concatenate([parts[0]] + [q[1:] for q in parts[1:]])
    return _smooth_piece(p, half)


def _smooth_piece(p: np.ndarray, half: int) -> np.ndarray:
    if len(p) < 3:
        return p
    closed = len(p) > 3 and np.allclose(p[0], p[-1])
    if closed:
        ext = np.concatenate([p[-half - 1:-1], p, p[1:half + 1]])
    else:
        ext = np.concatenate([np.repeat(p[:1], half, 0), p, np.repeat(p[-1:], half, 0)])
    k = np.ones(2 * half + 1) / (2 * half + 1)
    out = np.column_stack([np.convolve(ext[:, j], k, mode="valid") for j in range(p.shape[1])])
    if not closed:
        out[0], out[-1] = p[0], p[-1]
    return out


def _order(strokes: list[np.ndarray], start: np.ndarray) -> list[np.ndarray]:
    """Nearest-end-first ordering from ``start``, each stroke oriented from its nearer end."""
    left = list(strokes)
    out = []
    here = np.asarray(start, float)
    while left:
        d = [(min(np.linalg.norm(s[0] - here), np.linalg.norm(s[-1] - here)), i) for i, s in enumerate(left)]
        _, i = min(d)
        s = left.pop(i)
        if np.linalg.norm(s[-1] - here) < np.linalg.norm(s[0] - here):
            s = s[::-1].copy()
        out.append(s)
        here = s[-1]
    return out


# -- the whole view ------------------------------------------------------------------------------
def see_ink(left: np.ndarray, right: np.ndarray, L_left: np.ndarray, L_right: np.ndarray,
            cfg: InkViewConfig = InkViewConfig(), *, origin_world: np.ndarray | None = None,
            start_hint_mm: tuple[float, float] | None = None, plane: PaperPlane | None = None) -> SeenInk:
    """Find the ink in both eyes' images and reconstruct it on the paper plane.

    Args:
        left, right: (H, W, 3) RGB images of the eyes.
        L_left, L_right: the eyes' (11,) DLT parameters (learned by babbling).
        cfg: grid, thresholds.
        origin_world: origin of the mm frame, moved onto the plane (default the drawing-area centre).
        start_hint_mm: where the first stroke should start (default the region's top-left).
        plane: the paper plane as the robot perceived it (the CMG's); None: upright at
            ``cfg.plane_y_m``.
    """
    pl = _plane(cfg, _origin(origin_world), plane)
    d_seen, agreement, (dl, sl, dr, sr) = _sweep(left, right, L_left, L_right, cfg, pl)
    both = sl & sr
    dark = np.where(both, 0.5 * (dl + dr), np.where(sl, dl, dr)).astype(np.float32)
    strokes_mm, strokes_world, mask, sk = _strokes(dark, sl | sr, cfg, pl, start_hint_mm)
    y_seen = float(pl.point[1] + d_seen * pl.normal[1])
    return SeenInk(strokes_mm, strokes_world, dark, mask, sk, (float(sl.mean()), float(sr.mean())),
                   y_seen, float(agreement), float(d_seen))


def see_ink_views(images, Ls, cfg: InkViewConfig = InkViewConfig(), *, weights=None,
                  origin_world: np.ndarray | None = None, start_hint_mm: tuple[float, float] | None = None,
                  plane: PaperPlane | None = None) -> SeenInk:
    """The ink seen by several views at once (eyes at several gazes), on the plane itself.

    Each image (H, W, 3) with its eye's DLT (11,) at the posture it was taken from is resampled
    onto the plane grid (:func:`darkness_on_plane`); the darkness maps are averaged where they see
    each cell, with ``weights`` (one per view, default equal: e.g. a view's pixels per mm^2 on the
    paper, so a closer view counts more), then segmented and thinned as in :func:`see_ink`. No
    plane sweep: the DLTs are taken to hold on ``plane`` (the paper the brush felt).
    ``coverage_px`` holds the fraction of the region each view sees; ``agreement`` the normalised
    correlation of the first two views' darkness where both see.
    """
    images, Ls = list(images), list(Ls)
    if not images or len(images) != len(Ls):
        raise UserError(f"see_ink_views needs one DLT per image, got {len(images)} images and {len(Ls)} DLTs")
    w = np.ones(len(images)) if weights is None else np.asarray(weights, float).reshape(len(images))
    if not (np.all(np.isfinite(w)) and np.all(w > 0)):
        raise UserError("view weights must be finite and > 0")
    pl = _plane(cfg, _origin(origin_world), plane)
    maps = [darkness_on_plane(img, L, cfg, pl.point, pl) for img, L in zip(images, Ls)]
    num = np.zeros_like(maps[0][0], dtype=np.float64)
    den = np.zeros_like(num)
    for (d, seen), wk in zip(maps, w):
        num += np.where(seen, wk * d, 0.0)
        den += np.where(seen, wk, 0.0)
    seen_any = den > 0
    dark = np.where(seen_any, num / np.maximum(den, 1e-12), 0.0).astype(np.float32)
    strokes_mm, strokes_world, mask, sk = _strokes(dark, seen_any, cfg, pl, start_hint_mm)
    agreement = _agreement(*maps[0], *maps[1]) if len(maps) > 1 else float("nan")
    return SeenInk(strokes_mm, strokes_world, dark, mask, sk, tuple(float(m[1].mean()) for m in maps),  # type: ignore[arg-type]
                   float(pl.point[1]), float(agreement), 0.0)


def _strokes(dark: np.ndarray, seen: np.ndarray, cfg: InkViewConfig, pl: PaperPlane, start_hint_mm):
    """Segment, thin and trace fused darkness on the plane grid: (strokes mm, strokes world, mask,
    skeleton)."""
    mask = (dark > cfg.threshold) & seen
    mask = cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
    n, lab, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    min_cells = cfg.min_blob_mm2 / cfg.resolution_mm**2
    keep = np.zeros(n, bool)
    keep[1:] = stats[1:, cv2.CC_STAT_AREA] >= min_cells
    mask = keep[np.asarray(lab)]
    sk = thin(mask)
    w, h, x0, y1, _ = _grid(cfg, pl)
    # the line's width, from the ink itself: its area over its centreline's length
    width_cells = float(mask.sum()) / max(float(sk.sum()), 1.0)
    radius_cells = cfg.brush_radius_mm / cfg.resolution_mm

    def tip_out(tip, t):  # a corner's apex: where the brush's centre was, as at a stroke's end
        tip, t = np.asarray(tip, float), np.asarray(t, float)
        core = _bilinear(dark, tip)
        ext = _half_max_reach(dark, tip, t, 0.5 * core, 4.0 * width_cells) - radius_cells
        return tip + t * ext if ext > 0.25 else tip

    depth = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
    cells = skeleton_polylines(sk, spur_cells=cfg.spur_mm / cfg.resolution_mm,
                               min_cells=2.0 / cfg.resolution_mm, merge_cells=2.0 * width_cells,
                               band_cells=BAND_WIDTHS * width_cells,
                               depth=depth, tip_out=tip_out)
    free = _free_ends(sk)
    cells = [_extend_ends(c, dark, depth, width_cells, radius_cells, free) for c in cells]
    cells = _corner_tails(cells, dark, width_cells, radius_cells)
    half = int(round(cfg.smooth_mm / cfg.resolution_mm))
    strokes_mm = [_smooth(_cells_to_mm(c, cfg, x0, y1), half) for c in cells]
    strokes_mm += _dots(mask, cells, cfg, x0, y1)
    hint = np.array([x0, y1]) if start_hint_mm is None else np.asarray(start_hint_mm, float)
    strokes_mm = _order(strokes_mm, hint)
    e1, e2 = pl.basis()
    strokes_world = [pl.point + np.outer(s[:, 0] / 1000.0, e1) + np.outer(s[:, 1] / 1000.0, e2) for s in strokes_mm]
    return strokes_mm, strokes_world, mask, sk


def _bilinear(img: np.ndarray, p: np.ndarray) -> float:
    """``img`` at the (col, row) point ``p``, bilinear; 0 outside."""
    h, w = img.shape
    c, r = float(p[0]), float(p[1])
    if not (0.0 <= c <= w - 1 and 0.0 <= r <= h - 1):
        return 0.0
    c0, r0 = min(int(c), w - 2), min(int(r), h - 2)
    fc, fr = c - c0, r - r0
    top = (1 - fc) * img[r0, c0] + fc * img[r0, c0 + 1]
    bot = (1 - fc) * img[r0 + 1, c0] + fc * img[r0 + 1, c0 + 1]
    return float((1 - fr) * top + fr * bot)


def _half_max_reach(dark: np.ndarray, p: np.ndarray, t: np.ndarray, level: float, limit: float) -> float:
    """How far from ``p`` along ``t`` (cells) the darkness falls below ``level`` (interpolated
    within the last quarter-cell step; ``limit`` at most)."""
    prev, s = _bilinear(dark, p), 0.0
    while s < limit:
        cur = _bilinear(dark, p + t * (s + 0.25))
        if cur < level:
            return s + 0.25 * (prev - level) / max(prev - cur, 1e-9)
        prev, s = cur, s + 0.25
    return limit


def _free_ends(sk: np.ndarray) -> set[tuple[int, int]]:
    """The (col, row) cells where the skeleton ends: one skeleton neighbour at most."""
    s = sk.astype(np.uint8)
    nb = cv2.filter2D(s, -1, np.ones((3, 3), np.float32), borderType=cv2.BORDER_CONSTANT) - s
    rows, cols = np.nonzero(sk & (nb <= 1))
    return {(int(c), int(r)) for r, c in zip(rows, cols)}


def _follow_ridge(depth: np.ndarray, trail: np.ndarray, width_cells: float,
                  limit: float) -> tuple[list[np.ndarray], np.ndarray]:
    """From a skeleton's free end, the last of the (col, row) cells ``trail`` leading to it,
    follow the ink's centre line on while it stays as deep as the line (``depth``: the ink mask's
    distance transform, cells): (the centres reached beyond the end, the heading at the last).

    Zhang-Suen thinning erodes a diagonal band from its free end as a staircase two cells thick,
    which goes on losing a cell at every sub-iteration after the rest of the skeleton is done:
    such an end stops up to several line widths inside the ink, and heads off the band's own line
    (the staircase lies along one side of it). Each step goes one cell on and moves across the
    heading to the deepest point within half a line width (the band's centre, to a quarter
    cell); the heading is the chord from the point two line widths back (along the trail, then
    the centres). Where the line's round end begins, the depth falls a cell per cell: the walk
    stops where it is a cell shallower than at the skeleton's end, and at most ``limit`` steps
    on. From a skeleton that ends where the ink's end begins (thinning's usual end) it goes a
    step or two into the round end, which :func:`_extend_ends` takes back to the brush's centre."""
    path = [np.asarray(q, float) for q in trail]
    start = len(path)
    ref = _bilinear(depth, path[-1])
    half = 0.5 * width_cells
    offsets = np.arange(-half, half + 1e-9, 0.25)
    back = int(max(2, round(2.0 * width_cells)))

    def heading_at() -> np.ndarray:
        d = path[-1] - path[max(0, len(path) - 1 - back)]
        return d / max(float(np.hypot(*d)), 1e-12)

    heading = heading_at()
    while len(path) - start < limit and np.any(heading):  # no heading: nowhere to go on
        c = path[-1] + heading
        n = np.array([-heading[1], heading[0]])
        vals = [_bilinear(depth, c + o * n) for o in offsets]
        c = c + offsets[int(np.argmax(vals))] * n
        if _bilinear(depth, c) < ref - 1.0:
            break
        path.append(c)
        heading = heading_at()
    return path[start:], heading


def _extend_ends(cells: np.ndarray, dark: np.ndarray, depth: np.ndarray, width_cells: float, radius_cells: float,
                 free: set[tuple[int, int]] | None = None) -> np.ndarray:
    """A polyline of (col, row) cells with each end moved out to where the brush's centre was.

    Thinning stops short of a line's end: the skeleton ends about a line's width inside the ink's
    tip, but a round brush leaves its centre one brush radius (``radius_cells``) inside it. Each
    end first follows the ink's centre line on (:func:`_follow_ridge`; ``depth``: the ink mask's
    distance transform, cells) to where its round end begins. From there, along the heading
    followed (the stroke's own direction over two widths where it did not move), the ink's tip
    is where the darkness falls to half the line's (a blurred edge's own place; across the line
    the eyes blur more than along it, so the radius is the brush's, not measured); the end moves
    out to the tip less the radius. Only the skeleton's own ends move (``free``: (col, row) cells; None: both
    ends): an end at a junction, where another line goes on, and a closed stroke stay as they are.
    """
    c = np.asarray(cells, float)
    if len(c) < 3 or np.allclose(c[0], c[-1]) or width_cells <= 0:
        return c
    reach = int(max(2, round(2.0 * width_cells)))
    ends: list[np.ndarray | None] = []
    for e in (c, c[::-1]):
        p, q = e[0], e[min(len(e) - 1, reach)]
        if free is not None and (int(round(p[0])), int(round(p[1]))) not in free:
            ends.append(None)
            continue
        d = p - q
        norm = float(np.hypot(*d))
        if norm < 1e-9:
            ends.append(None)
            continue
        t = d / norm
        core = max(_bilinear(dark, p), _bilinear(dark, q))
        t0 = t
        on, t = _follow_ridge(depth, e[reach::-1] if len(e) > reach else e[::-1], width_cells, 8.0 * width_cells)
        p = on[-1] if on else p
        end = p + t * (_half_max_reach(dark, p, t, 0.5 * core, 4.0 * width_cells) - radius_cells)
        if float((end - e[0]) @ t0) <= 0.25:  # the brush's centre not beyond the skeleton's end
            ends.append(None)
            continue
        ends.append(np.array([o for o in on if float((end - o) @ t) > 0.0] + [end]))
    head, tail = ends
    parts = ([head[::-1]] if head is not None else []) + [c] + ([tail] if tail is not None else [])
    return np.vstack(parts)


def _corners(c: np.ndarray, k: int, min_turn_deg: float) -> list[int]:
    """Indices of a cell polyline's corners: where the chords ``k`` cells back and ahead turn by
    at least ``min_turn_deg`` (local maxima, at least ``k`` cells apart, ``k`` from either end)."""
    n = len(c)
    if n < 2 * k + 1:
        return []
    d_in = c[k : n - k] - c[: n - 2 * k]
    d_out = c[2 * k :] - c[k : n - k]
    cos = np.einsum("ij,ij->i", d_in, d_out) / np.maximum(np.hypot(*d_in.T) * np.hypot(*d_out.T), 1e-12)
    turn = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    chosen: list[int] = []
    for j in np.argsort(-turn, kind="stable"):
        if turn[j] < min_turn_deg:
            break
        if all(abs(int(j) - i) >= k for i in chosen):
            chosen.append(int(j))
    return sorted(i + k for i in chosen)


def _end_on_line(arm: np.ndarray, p: np.ndarray, u: np.ndarray, half: float, k: int, dark: np.ndarray,
                 level: float) -> np.ndarray:
    """An arm (cells from a corner outward) cut where it enters the line through ``p`` along
    ``u``, ``half`` cells wide, and run straight on to that line's centre: a line's skeleton bends
    into the line it ends on (thinning rounds the corner), its ink does not. The straight run
    keeps to ink (darkness at least ``level`` at every cell along it), else the arm stays as it
    was."""
    n_u = np.array([-u[1], u[0]])
    off = np.abs((arm - p) @ n_u)
    outside = np.nonzero(off > half)[0]
    if len(outside) == 0 or len(arm) - outside[0] < 2:
        return arm
    j = int(outside[0])
    a, b = arm[j], arm[min(len(arm) - 1, j + k)]
    d = a - b  # the arm's direction toward the line, from beyond the bend
    den = float(d @ n_u)
    s = -float((a - p) @ n_u) / den if abs(den) > 1e-9 else -1.0
    end = a + s * d if 0.0 <= s * float(np.hypot(*d)) <= 2.0 * half + k else p + float((a - p) @ u) * u
    run = np.linspace(0.0, 1.0, max(2, int(np.ceil(float(np.hypot(*(end - a))))) + 1))
    if any(_bilinear(dark, a + f * (end - a)) < level for f in run):
        return arm
    return np.vstack([end[None], arm[j:]])


def _corner_tails(cells: list[np.ndarray], dark: np.ndarray, width_cells: float,
                  radius_cells: float) -> list[np.ndarray]:
    """Polylines with each corner where one arm's line goes on past the other's end cut into
    two lines: that arm run out to the end of its ink, the other ending on it (a T).

    Where a line ends on another near that one's end (the bowl of a ``u`` on its stem, the stem
    drawn on past it by one or two line widths), thinning joins the two into one line turning a
    corner and leaves no branch for the bit beyond. At each corner (a turn of
    :data:`CORNER_TURN_DEG` over a line's width), the ink is followed beyond it along each arm's
    own direction; where it runs on more than :data:`TAIL_WIDTHS` line widths past where a plain
    corner's brush centre would be (the darkness falling to half the corner's, less
    ``radius_cells``, as at a stroke's end) along one arm and not the other (a sharp corner's
    apex, rounded by thinning, runs on along both), and no other line lies there, that arm goes
    on to there, and the other arm ends where its own direction meets that arm's centre line (its
    skeleton bent into the other's ink). Only ink the eyes saw is followed. Cells are (col, row).
    """
    if width_cells <= 0 or not cells:
        return cells
    k = int(max(3, round(width_cells)))
    every = [np.asarray(c, float) for c in cells]
    owner = np.concatenate([np.full(len(c), j) for j, c in enumerate(every)])
    index = np.concatenate([np.arange(len(c)) for c in every])
    pts = np.concatenate(every)
    out: list[np.ndarray] = []
    for j, c in enumerate(every):
        cuts: list[tuple[int, bool, np.ndarray]] = []  # (corner index, tail on the incoming arm, tail end)
        for i in _corners(c, k, CORNER_TURN_DEG):
            p = c[i]
            core = _bilinear(dark, p)
            chords = ((True, c[i] - c[i - k]), (False, c[i] - c[i + k]))
            if min(float(np.hypot(*d)) for _, d in chords) < 0.6 * k:
                continue  # the line folds back on itself: a corner's tip drawn there and back
            runs = []
            for incoming, chord in chords:
                t = chord / float(np.hypot(*chord))
                runs.append((_half_max_reach(dark, p, t, 0.5 * core, 6.0 * width_cells) - radius_cells, incoming, t))
            (ext, incoming, t), (other, _, _) = sorted(runs, key=lambda r: -r[0])
            # one arm goes on, the other stops as at a plain corner (a sharp corner's apex, which
            # thinning rounds, runs on along both)
            if ext < TAIL_WIDTHS * width_cells or other >= TAIL_WIDTHS * width_cells:
                continue
            # no seen line there (a T's stem, a crossing line, this line further on): the ink
            # beyond the corner is this arm's own
            rest = pts[~((owner == j) & (np.abs(index - i) <= k))]
            along = p + np.outer(np.arange(0.75 * width_cells, ext + 1e-9, 1.0), t)
            if len(rest) and len(along) and np.any(
                    np.min(np.hypot(along[:, None, 0] - rest[None, :, 0], along[:, None, 1] - rest[None, :, 1]),
                           axis=1) < 0.75 * width_cells):
                continue
            if not cuts or i - cuts[-1][0] >= 2 * k:
                cuts.append((i, incoming, p + t * ext))
        if not cuts:
            out.append(c)
            continue
        bounds = [0] + [i for i, _, _ in cuts] + [len(c) - 1]
        pieces = [c[bounds[m] : bounds[m + 1] + 1] for m in range(len(cuts) + 1)]
        for m, (i, incoming, end) in enumerate(cuts):
            p = c[i]
            level = 0.5 * _bilinear(dark, p)  # the ink, as the tail was followed
            u = (end - p) / max(float(np.hypot(*(end - p))), 1e-12)
            steps = max(2, int(np.ceil(float(np.hypot(*(end - p))))) + 1)
            tail = p + np.linspace(0.0, 1.0, steps)[1:, None] * (end - p)
            if incoming:  # the line before the corner goes on; the one after ends on it
                pieces[m] = np.vstack([pieces[m], tail])
                pieces[m + 1] = _end_on_line(pieces[m + 1], p, u, 0.5 * width_cells, k, dark, level)
            else:  # the line after the corner began further back; the one before ends on it
                pieces[m + 1] = np.vstack([tail[::-1], pieces[m + 1]])
                pieces[m] = _end_on_line(pieces[m][::-1], p, u, 0.5 * width_cells, k, dark, level)[::-1]
        out.extend(pieces)
    return out


def _dots(mask: np.ndarray, cells: list[np.ndarray], cfg: InkViewConfig, x0: float, y1: float) -> list[np.ndarray]:
    """Blobs of ink that no skeleton polyline passes through (too small to thin into a line): a
    dot, returned as a two-point stroke at the blob's centroid (mm)."""
    n, lab, _, cents = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    covered: set[int] = set()
    for c in cells:
        cr = np.rint(np.asarray(c, float)).astype(int).reshape(-1, 2)  # (col, row)
        covered.update(int(v) for v in lab[cr[:, 1], cr[:, 0]])
    out = []
    for k in range(1, n):
        if k in covered:
            continue
        col, row = cents[k]
        p = _cells_to_mm(np.array([[col, row], [col, row]], float), cfg, x0, y1)
        out.append(p)
    return out


def _agreement(dl, sl, dr, sr) -> float:
    both = sl & sr
    a, b = dl[both].astype(np.float64), dr[both].astype(np.float64)
    den = np.sqrt(np.sum(a * a) * np.sum(b * b))
    return float(np.sum(a * b) / den) if den > 0 else 0.0


def _sweep(left, right, L_left, L_right, cfg: InkViewConfig, plane: PaperPlane):
    """Plane sweep: the offset along the plane's normal (near the paper's) where the two eyes'
    darkness maps agree best; returns (offset m, agreement, the four maps there).

    A learned DLT is fitted where the arm babbled, in front of the paper; on the paper plane it
    extrapolates, and each eye's back-projection drifts along its own viewing ray. Where the two
    eyes' back-projected ink coincides is where stereo puts it (a dense, correspondence-free
    triangulation); with exact cameras that is the paper plane itself.
    """

    def at(d):
        moved = PaperPlane(plane.point + d * plane.normal, plane.normal)
        dl, sl = darkness_on_plane(left, L_left, cfg, moved.point, moved)
        dr, sr = darkness_on_plane(right, L_right, cfg, moved.point, moved)
        return _agreement(dl, sl, dr, sr), (dl, sl, dr, sr)

    if cfg.depth_search_mm <= 0:
        a, maps = at(0.0)
        return 0.0, a, maps
    best_d, best = 0.0, at(0.0)
    half, step = cfg.depth_search_mm / 1000.0, max(cfg.depth_search_mm / 10.0, cfg.depth_step_mm) / 1000.0
    centre = 0.0
    while True:
        for d in centre + np.arange(-half, half + 1e-12, step):
            r = at(d)
            if r[0] > best[0]:
                best_d, best = d, r
        if step <= cfg.depth_step_mm / 1000.0 + 1e-12:
            break
        centre, half, step = best_d, step, max(step / 4.0, cfg.depth_step_mm / 1000.0)
    return best_d, best[0], best[1]
