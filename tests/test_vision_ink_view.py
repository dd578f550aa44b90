"""The robot sees its own ink: plane back-projection, thinning, polylines, look pose, reconstruction."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from shapeshaper.metrics import distances_to_polylines, frechet_distance
from shapeshaper.vision.dlt import dlt_from_pinhole, project
from shapeshaper.vision.ink_view import (
    InkViewConfig,
    backproject_to_plane,
    plane_homography,
    see_ink,
)
from shapeshaper.vision.skeleton import skeleton_polylines, thin
from shapeshaper.world import layout
from shapeshaper.world.execute import execute
from shapeshaper.world.ink import Ink
from shapeshaper.world.poses import lift_pose, look_pose

TOL_MM = 1.5


def _true_dlts(room):
    """The DLT of the true cameras (for unit tests; the robot learns its own by babbling)."""
    out = []
    for eye in ("left_eye", "right_eye"):
        cam = room.true_camera(eye)
        R_mj = cam.R_world_cam @ np.diag([1.0, -1.0, -1.0])
        out.append(dlt_from_pinhole(cam.K[0, 0], cam.K[1, 1], cam.K[0, 2], cam.K[1, 2], R_mj, cam.p_cam_world))
    return out


def _go(room, q):
    execute(room, np.array([q, q]), 0.01, hold_s=0.2)


def _look_at(room, ink):
    q = look_pose(room.model)
    _go(room, q)
    ink.upload(room.renderer)
    return room.render_pair()


def _curve_mm():
    """A known curve on the paper (mm): a wave across the drawing area."""
    x = np.linspace(-70.0, 70.0, 400)
    return np.column_stack([x, 25.0 * np.sin(x / 30.0) - 10.0])


def test_plane_backprojection_inverts_the_dlt(room):
    """Pixels of plane points, back-projected with one eye's DLT and the plane, return the points;
    the plane homography maps them to the same pixels."""
    L, _ = _true_dlts(room)
    rng = np.random.default_rng(0)
    c = layout.DRAWING_AREA_CENTER_WORLD
    X = c + np.column_stack([rng.uniform(-0.1, 0.1, 50), np.zeros(50), rng.uniform(-0.07, 0.07, 50)])
    uv = project(L, X)
    assert np.allclose(uv, room.true_camera("left_eye").project(X), atol=1e-9)
    assert np.allclose(backproject_to_plane(L, uv, c[1]), X, atol=1e-12)
    h = np.column_stack([X[:, 0], X[:, 2], np.ones(50)]) @ plane_homography(L, c[1]).T
    assert np.allclose(h[:, :2] / h[:, 2:], uv, atol=1e-9)


def test_thinning_gives_a_one_cell_centreline():
    mask = np.zeros((40, 80), bool)
    mask[15:22, 10:70] = True  # a 7-cell-thick bar
    sk = thin(mask)
    rows = np.nonzero(sk)[0]
    assert np.all(np.abs(rows - 18) <= 1)
    assert sk.sum(axis=0)[14:66].max() == 1 and sk.sum(axis=0)[14:66].min() == 1
    lines = skeleton_polylines(sk)
    assert len(lines) == 1
    assert np.ptp(lines[0][:, 0]) > 50


def test_a_cross_gives_two_crossing_strokes():
    mask = np.zeros((101, 101), bool)
    i = np.arange(10, 91)
    for d in (-1, 0, 1):
        mask[i, np.clip(i + d, 0, 100)] = True
        mask[i, np.clip(100 - i + d, 0, 100)] = True
    lines = skeleton_polylines(thin(mask))
    assert len(lines) == 2
    for ln in lines:  # each runs corner to corner, straight
        assert np.linalg.norm(ln[0] - ln[-1]) > 100
        d = ln[-1] - ln[0]
        assert abs(abs(d[0]) - abs(d[1])) < 6


def _thick_polyline_mask(shape, pts, width):
    """A mask (rows, cols) of a polyline (col, row) painted with a round brush of ``width`` cells."""
    import cv2

    m = np.zeros(shape, np.uint8)
    cv2.polylines(m, [np.rint(np.asarray(pts) * 16).astype(np.int32)], False, 1, thickness=int(width),
                  lineType=cv2.LINE_AA, shift=4)
    return m.astype(bool)


def test_thick_lines_crossing_at_a_shallow_angle_continue_straight_through():
    """Two 8-cell lines crossing at 60 deg thin into two three-way junctions ~14 cells apart;
    with ``merge_cells`` two lines' widths they are one crossing: two straight strokes, side to
    side (without it, the short branch between the junctions breaks the pairing)."""
    a = [(10.0, 25.0), (150.0, 106.0)]  # 30 deg above the horizontal
    b = [(10.0, 106.0), (150.0, 25.0)]
    mask = _thick_polyline_mask((131, 161), a, 8) | _thick_polyline_mask((131, 161), b, 8)
    sk = thin(mask)
    width = mask.sum() / sk.sum()
    assert len(skeleton_polylines(sk)) == 3  # the two junctions left apart: the pairing breaks
    lines = skeleton_polylines(sk, merge_cells=2.0 * width)
    assert len(lines) == 2
    for ln in lines:
        ends = sorted([tuple(ln[0]), tuple(ln[-1])])
        assert ends[0][0] < 20 and ends[1][0] > 140  # from one side to the other
        assert abs(ends[0][1] - ends[1][1]) > 70  # along a diagonal, not turning back at the crossing


def test_two_lines_touching_along_a_stretch_are_two_lines_each_on_its_own_side():
    """Two arcs touching at x = 80 (a contact) drawn 8 cells wide fuse into one band ~40 cells
    long between two junctions. Read as a band, both lines run along it and part on the side they
    came from: two strokes end to end, one above the other, apart along the band (with the ink's
    depth); without bands, the junctions break them into three."""
    import cv2

    x = np.linspace(10.0, 150.0, 141)
    upper = np.column_stack([x, 60.0 - 0.01 * (x - 80.0) ** 2])
    lower = np.column_stack([x, 60.0 + 0.01 * (x - 80.0) ** 2])
    mask = _thick_polyline_mask((121, 161), upper, 8) | _thick_polyline_mask((121, 161), lower, 8)
    sk = thin(mask)
    width = mask.sum() / sk.sum()
    kw = dict(spur_cells=6, min_cells=4, merge_cells=2.0 * width)
    assert len(skeleton_polylines(sk, **kw)) == 3
    depth = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
    lines = skeleton_polylines(sk, **kw, band_cells=3.0 * width, depth=depth)
    assert len(lines) == 2
    mid = []
    for ln in lines:
        ends = sorted([tuple(ln[0]), tuple(ln[-1])])
        assert ends[0][0] < 20 and ends[1][0] > 140  # from one side to the other
        truth = upper if ln[:, 1].mean() < 60.0 else lower
        d = distances_to_polylines(ln, [truth])
        assert np.mean(d) < 1.0 and np.max(d) < 0.4 * width  # each on its own arc
        mid.append(ln[np.argmin(np.abs(ln[:, 0] - 80.0))])
    assert {bool(m[1] < 60.0) for m in mid} == {True, False}  # one above the other where they touch
    assert 0.5 <= abs(mid[0][1] - mid[1][1]) <= 4.0


def test_an_h_is_no_band():
    """An H's bar joins two junctions, but its arms leave it square, on both sides: not two lines
    running together; the band reading leaves it as it was."""
    import cv2

    mask = (_thick_polyline_mask((121, 161), [(30.0, 10.0), (30.0, 110.0)], 8)
            | _thick_polyline_mask((121, 161), [(130.0, 10.0), (130.0, 110.0)], 8)
            | _thick_polyline_mask((121, 161), [(30.0, 60.0), (130.0, 60.0)], 8))
    sk = thin(mask)
    width = mask.sum() / sk.sum()
    kw = dict(spur_cells=6, min_cells=4, merge_cells=2.0 * width)
    depth = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
    plain = skeleton_polylines(sk, **kw)
    banded = skeleton_polylines(sk, **kw, band_cells=3.0 * width, depth=depth)
    assert len(plain) == len(banded) and all(np.array_equal(a, b) for a, b in zip(plain, banded))


def test_an_eight_in_one_stroke_is_read_as_one_stroke():
    """A figure eight drawn in one stroke, its end stopping just short of its start: one polyline
    through its crossing (the ink of the ``eight`` lesson split in two at its crossing before)."""
    t = np.linspace(0.05, 2 * np.pi - 0.25, 400)
    pts = np.column_stack([80 + 30 * np.sin(2 * t), 100 + 70 * np.sin(t)])  # (col, row), a lemniscate
    mask = _thick_polyline_mask((200, 160), pts, 8)
    sk = thin(mask)
    lines = skeleton_polylines(sk, spur_cells=6, min_cells=4, merge_cells=2.0 * mask.sum() / sk.sum())
    assert len(lines) == 1
    assert np.ptp(lines[0][:, 1]) > 120


def test_a_sharp_corner_keeps_its_tip():
    """A V of an 8-cell line with a 41 deg opening (its apex at row 30): thinning leaves its tip
    as a short spur (5 cells), which pruning would cut, rounding the corner 5 cells low; kept as a
    corner's tip, the one polyline runs up to the skeleton's top and back, and ``tip_out`` moves
    that tip out along the spur."""
    mask = _thick_polyline_mask((130, 140), [(40.0, 110.0), (70.0, 30.0), (100.0, 110.0)], 8)
    sk = thin(mask)
    top = int(np.nonzero(sk)[0].min())
    kw = dict(spur_cells=6, min_cells=4, merge_cells=2.0 * mask.sum() / sk.sum())
    lines = skeleton_polylines(sk, **kw)
    assert len(lines) == 1 and lines[0][:, 1].min() == top
    i = int(np.argmin(lines[0][:, 1]))
    assert lines[0][:i, 0].mean() < 70.0 < lines[0][i + 1:, 0].mean()  # one arm, the tip, the other arm
    moved = skeleton_polylines(sk, **kw, tip_out=lambda tip, t: np.asarray(tip) + 5.0 * np.asarray(t))
    assert len(moved) == 1 and moved[0][:, 1].min() == pytest.approx(top - 5.0)


def _read_corner(polys, width=8, shape=(140, 160)):
    """The ink view's cell polylines of thick ``polys`` (col, row), before and after the corners'
    tails are followed."""
    import cv2

    from shapeshaper.vision.ink_view import _corner_tails, _extend_ends, _free_ends

    mask = np.zeros(shape, bool)
    for pts in polys:
        mask |= _thick_polyline_mask(shape, pts, width)
    dark = cv2.GaussianBlur(mask.astype(np.float32), (0, 0), 1.0)
    sk = thin(mask)
    w = mask.sum() / sk.sum()
    free = _free_ends(sk)
    depth = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
    cells = [_extend_ends(c, dark, depth, w, width / 2, free)
             for c in skeleton_polylines(sk, spur_cells=6, min_cells=4, merge_cells=2.0 * w)]
    return cells, _corner_tails(cells, dark, w, width / 2)


@pytest.mark.parametrize("width,tail", [(6, 4), (8, 5), (8, 7), (8, 12), (8, 16), (10, 6), (10, 14)])
def test_a_line_ending_on_another_near_its_end_is_a_tee(width, tail):
    """A bowl ending on a stem that goes on past it (a ``u``), by half a line's width to two:
    two lines, the stem to where its brush's centre ended (row 100 + tail) and the bowl ending on
    the stem's centre line where its own direction meets it (row 100), not where the skeleton
    bent. Thinning leaves the shortest such tails no branch at all (one line turning the corner;
    followed past the corner), and keeps the longer ones as a short branch, which is the stem
    going on, not a corner's tip to be drawn there and back."""
    stem = [(100.0, 20.0), (100.0, 100.0 + tail)]
    bowl = [(40.0, 20.0), (40.0, 80.0), (60.0, 100.0), (100.0, 100.0)]
    cells, out = _read_corner([stem, bowl], width)
    if tail < width:
        assert len(cells) == 1  # what thinning gives: the corner, no tail
    assert len(out) == 2
    s_line = next(c for c in out if np.ptp(c[:, 0]) < 3)
    b_line = next(c for c in out if np.ptp(c[:, 0]) > 50)
    assert abs(s_line[:, 1].max() - (100.0 + tail)) < 1.5 and s_line[:, 1].min() < 25
    end = b_line[0] if abs(b_line[0][1] - 100) < abs(b_line[-1][1] - 100) else b_line[-1]
    assert abs(end[0] - 100.0) < 1.5 and abs(end[1] - 100.0) < 1.5


@pytest.mark.parametrize("turn_deg", [30, 45, 60, 90, 110, 150])
def test_a_plain_corner_stays_one_line(turn_deg):
    """One line turning 30-150 deg has no tail past its corner: it stays one polyline, and a
    stem that stops short of the line it meets by less than half a width (a ``u`` drawn as
    one) too."""
    a = np.radians(180.0 - turn_deg)
    corner = [(40.0, 100.0), (100.0, 100.0), (100.0 + 60.0 * np.cos(a), 100.0 - 60.0 * np.sin(a))]
    assert len(_read_corner([corner])[1]) == 1
    stem = [(100.0, 20.0), (100.0, 103.0)]
    bowl = [(40.0, 20.0), (40.0, 80.0), (60.0, 100.0), (100.0, 100.0)]
    assert len(_read_corner([stem, bowl])[1]) == 1


def test_a_u_drawn_as_a_bowl_and_a_stem_is_seen_with_its_tee(room):
    """The ``u`` of ``iCub`` in ink (a bowl ending on a stem that goes on 5 mm past it), seen
    through the true cameras: two strokes, the stem to within 1.5 mm of its end, and the CT
    analysis finds the T where the bowl ends on it."""
    from shapeshaper.ct import analyze

    ink = Ink(room.model)
    t = np.linspace(0.0, 1.0, 120)
    bowl = np.column_stack([-12.0 + 24.0 * t, -8.0 + 16.0 * (2.0 * t - 1.0) ** 2])
    bowl = bowl[bowl[:, 0] <= 0.0]  # down and up again to the stem at x = 0
    bowl = np.vstack([np.column_stack([np.full(40, -12.0), np.linspace(8.0, bowl[0, 1], 40)]), bowl])
    stem = np.column_stack([np.zeros(100), np.linspace(8.0, bowl[-1, 1] - 5.0, 100)])
    ink.add_stroke(bowl)
    ink.add_stroke(stem)
    left, right = _look_at(room, ink)
    seen = see_ink(left, right, *_true_dlts(room))
    assert len(seen.strokes_mm) == 2
    low = min(float(s[:, 1].min()) for s in seen.strokes_mm)
    assert abs(low - stem[-1, 1]) < TOL_MM
    assert "T" in analyze(seen.strokes_mm).types


@pytest.mark.parametrize("width,scale", [(6, 0.6), (7, 1.0), (8, 1.4)])
def test_a_cusp_whose_arms_leave_its_tip_together_is_one_line_through_its_tip(width, scale):
    """A semicubical cusp, (30 t^3, 25 - 40 t^2) mm at 0.5 mm per cell, drawn with a line of 6-8
    cells: its arms run within a line's width of each other below the tip, so thinning leaves a
    trunk of 5-10 cells (longer than a blot's spur) from the tip to where the arms part, 60-105 deg
    apart there. Read as one line from one arm, up to the tip and back, down the other (it was
    two lines, or a line and a blot, when the trunk was as long as a spur or the arms parted wide)."""
    t = np.linspace(-1.0, 1.0, 400)
    pts = np.column_stack([100 + 60 * scale * t**3, 100 - 2 * scale * (25 - 40 * t**2)])
    mask = _thick_polyline_mask((220, 220), pts, width)
    sk = thin(mask)
    lines = skeleton_polylines(sk, spur_cells=6, min_cells=4, merge_cells=2.0 * mask.sum() / sk.sum())
    assert len(lines) == 1
    ln = lines[0]
    i = int(np.argmin(ln[:, 1]))
    assert ln[i, 1] == np.nonzero(sk)[0].min()  # up to the skeleton's top
    assert np.ptp(ln[:i, 1]) > 40 and np.ptp(ln[i + 1:, 1]) > 40  # an arm on each side of it
    assert np.sign(ln[0, 0] - 100) != np.sign(ln[-1, 0] - 100)


def test_smoothing_keeps_a_corners_apex():
    """A traced line running out to a corner's tip and back along the same cells keeps the tip
    where it was; either side is averaged apart (a moving average across the turn pulls the tip
    back by about half its window, and the turn becomes a rounded bend)."""
    from shapeshaper.vision.ink_view import _smooth

    arm = np.column_stack([np.arange(0.0, 20.0), np.arange(0.0, 20.0)])  # up a diagonal to (19, 19)
    tip = np.column_stack([np.full(4, 19.0), 19.0 + np.arange(1.0, 5.0)])  # then straight up to (19, 23)
    down = np.column_stack([19.0 + np.arange(1.0, 20.0), 19.0 - np.arange(1.0, 20.0)])
    p = np.vstack([arm, tip, tip[-2::-1], arm[-1:], down])
    out = _smooth(p, 3)
    k = len(arm) + len(tip) - 1
    assert np.array_equal(out[k], [19.0, 23.0])
    assert np.array_equal(out[0], p[0]) and np.array_equal(out[-1], p[-1])
    assert np.allclose(out[5:15], p[5:15])  # a straight stretch stays put
    whole = np.column_stack([np.convolve(np.pad(p[:, j], 3, mode="edge"), np.ones(7) / 7, "valid") for j in (0, 1)])
    assert whole[k, 1] < 22.0  # what averaging across the turn would have done


def _tapering_band(shape, p0, p1, w0, w1):
    """A mask (rows, cols) of a straight line from ``p0`` to ``p1`` (col, row) whose round brush
    widens from ``w0`` to ``w1`` cells (a stroke pressed harder as it goes)."""
    import cv2

    m = np.zeros(shape, np.uint8)
    for s in np.linspace(0.0, 1.0, 80):
        c, r = p0 + s * (p1 - p0), 0.5 * (w0 + s * (w1 - w0))
        cv2.circle(m, tuple(int(v) for v in np.rint(c * 16)), int(round(r * 16)), 1, -1, lineType=cv2.LINE_AA, shift=4)
    return m.astype(bool)


def test_a_diagonal_end_eroded_by_thinning_is_seen_where_the_brush_started():
    """Zhang-Suen thinning erodes some diagonal lines from their free end (a two-cell staircase
    losing a cell at every sub-iteration): of these 18 lines at 45 +- 3 deg, six skeletons end 23
    to 47 cells short of where the brush started, their last cells heading off the line (the
    tip sought along that heading alone missed one by 10 cells). Followed along the ink's centre
    line, every seen end is within a cell of the brush's centre."""
    import cv2

    from shapeshaper.vision.ink_view import _extend_ends, _free_ends

    eroded, errs = [], []
    widths, offsets = ((8, 9), (8, 10), (9, 11)), ((0.0, 0.5), (0.6, 0.0))
    for ang, (w0, w1), (ox, oy) in itertools.product((42, 45, 48), widths, offsets):
        d = np.array([np.cos(np.radians(ang)), np.sin(np.radians(ang))])
        p0 = np.array([40.0 + ox, 40.0 + oy])
        mask = _tapering_band((140, 140), p0, p0 + 70.0 * d, w0, w1)
        sk = thin(mask)
        rows, cols = np.nonzero(sk)
        eroded.append(float(((np.column_stack([cols, rows]) - p0) @ d).min()))
        dark = cv2.GaussianBlur(mask.astype(np.float32), (0, 0), 1.0)
        w = mask.sum() / sk.sum()
        depth = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
        (poly,) = skeleton_polylines(sk, spur_cells=6, min_cells=4, merge_cells=2.0 * w)
        c = _extend_ends(poly, dark, depth, w, w0 / 2, _free_ends(sk))
        errs.append(min(np.linalg.norm(c[0] - p0), np.linalg.norm(c[-1] - p0)))
    assert sum(e > 8.0 for e in eroded) >= 4 and max(eroded) > 30.0
    assert max(errs) < 1.0


def test_seen_stroke_ends_are_where_the_brush_centre_was(room):
    """A straight 80 mm line of ink on the paper, seen through the true cameras: the seen stroke
    runs 80 mm within 0.6 mm, end to end (the skeleton alone stops ~1.5 mm short of each end: it
    ends a line's width inside the ink's tip, the brush's centre half a width inside it)."""
    ink = Ink(room.model)
    ink.add_stroke(np.column_stack([np.linspace(-40.0, 40.0, 200), np.full(200, 10.0)]))
    left, right = _look_at(room, ink)
    seen = see_ink(left, right, *_true_dlts(room))
    assert len(seen.strokes_mm) == 1
    s = seen.strokes_mm[0]
    assert abs(float(np.linalg.norm(s[-1] - s[0])) - 80.0) < 0.6
    skeleton_cells = np.argwhere(seen.skeleton)
    assert np.ptp(skeleton_cells[:, 1]) * 0.5 < 78.0  # what thinning alone gives


def test_a_blank_sheet_shows_no_ink(room):
    ink = Ink(room.model)
    left, right = _look_at(room, ink)
    seen = see_ink(left, right, *_true_dlts(room))
    assert seen.strokes_mm == [] and not seen.mask.any()


def test_the_look_pose_hides_nothing_of_the_drawing_area(room):
    """At the look pose the robot's body covers no pixel of the drawing area (+ margin) in either
    eye: its images there equal those rendered without the robot; the trunk (the eyes) did not move."""
    q_look = look_pose(room.model)
    assert np.allclose(q_look[:3], room.q_home[:3])
    _go(room, q_look)
    assert np.abs(room.joint_readings() - q_look).max() < 5e-3
    with_robot = room.render_pair()
    opt = room.renderer._option
    opt.geomgroup[2] = 0  # hide the robot's visual geoms (evaluation only)
    try:
        without = room.render_pair()
    finally:
        opt.geomgroup[2] = 1
    c, h = layout.DRAWING_AREA_CENTER_WORLD, layout.DRAWING_AREA_HALF_M + 0.015
    gx, gz = np.meshgrid(np.linspace(-h[0], h[0], 80), np.linspace(-h[1], h[1], 60))
    grid = c + np.column_stack([gx.ravel(), np.zeros(gx.size), gz.ravel()])
    for eye, a, b in zip(("left_eye", "right_eye"), with_robot, without):
        uv = np.round(room.true_camera(eye).project(grid)).astype(int)
        inside = (uv[:, 0] >= 0) & (uv[:, 0] < 320) & (uv[:, 1] >= 0) & (uv[:, 1] < 240)
        assert inside.all()
        assert np.array_equal(a[uv[:, 1], uv[:, 0]], b[uv[:, 1], uv[:, 0]])


def test_a_known_curve_of_ink_is_reconstructed_within_tolerance(room):
    """A wave painted on the paper, seen from the look pose with the true cameras' DLT: every seen
    point within 1.5 mm of the ink, every ink point within 1.5 mm of the seen stroke (ends
    excepted: the skeleton stops half a brush width short), one stroke, Fréchet < 3 mm."""
    ink = Ink(room.model)
    curve = _curve_mm()
    ink.add_stroke(curve)
    left, right = _look_at(room, ink)
    seen = see_ink(left, right, *_true_dlts(room))
    assert len(seen.strokes_mm) == 1
    s = seen.strokes_mm[0]
    assert distances_to_polylines(s, [curve]).max() < TOL_MM
    inner = curve[(curve[:, 0] > -67) & (curve[:, 0] < 67)]
    assert distances_to_polylines(inner, seen.strokes_mm).max() < TOL_MM
    assert frechet_distance(s, curve, resample=0.5) < 3.0
    # oriented from the top-left: starts at the left end
    assert s[0, 0] < s[-1, 0]
    # world coordinates on the paper plane, consistent with the mm
    w = seen.strokes_world[0]
    assert np.allclose(w[:, 1], InkViewConfig().plane_y_m)
    assert np.allclose(1000 * (w[:, [0, 2]] - layout.DRAWING_AREA_CENTER_WORLD[[0, 2]]), s, atol=1e-9)


def test_drawn_ink_seen_with_the_learned_calibration(room):
    """The real loop: the robot calibrates its eyes by babbling, draws a line on the paper (pen
    down from a lifted start), lifts, looks, and reconstructs the ink as one stroke whose error is
    that of the learned calibration on the paper plane: mean < 3 mm, max < 4 mm. (The babbling
    marker never comes nearer than ~45 mm to the paper, and the DLTs extrapolate there with a
    ~3 mm drift; with exact cameras the same view gives < 1.5 mm, see the test above.)"""
    from shapeshaper.lesson.calibrate import calibrate
    from shapeshaper.world import reach

    calib = calibrate(room).calibration
    room.reset()
    c = layout.DRAWING_AREA_CENTER_WORLD
    knots = [c + np.array([-0.06, -0.005, 0.02])]
    knots += [c + np.array([x, 0.005, 0.02 - 0.5 * (x + 0.06)]) for x in np.linspace(-0.06, 0.06, 25)]
    qs, qi = [], room.q_home
    for p in knots:
        sol = reach.solve_tip_ik(room.model, p, q_init=qi, axis_tolerance_rad=np.radians(15))
        qs.append(sol.q)
        qi = sol.q
    qs = np.asarray(qs)
    s = np.linspace(0, 1, 1200)
    u = (10 * s**3 - 15 * s**4 + 6 * s**5) * (len(qs) - 1)
    q = np.column_stack([np.interp(u, np.arange(len(qs)), qs[:, j]) for j in range(10)])
    ink = Ink(room.model)
    execute(room, q, 2.5 / 1199, ink=ink)
    _go(room, lift_pose(room.model, room.joint_readings()))
    assert len(ink.strokes) == 1
    left, right = _look_at(room, ink)
    assert len(ink.strokes) == 1  # looking left no new ink
    seen = see_ink(left, right, calib.left, calib.right)
    assert len(seen.strokes_mm) == 1
    drawn = ink.strokes[0]
    d = distances_to_polylines(seen.strokes_mm[0], [drawn])
    assert d.mean() < 3.0 and d.max() < 4.0
    inner = np.linalg.norm(drawn - drawn[0], axis=1) > 3.0
    inner &= np.linalg.norm(drawn - drawn[-1], axis=1) > 3.0
    assert distances_to_polylines(drawn[inner], seen.strokes_mm).max() < 4.0
    # and with the true cameras the same images give the ink within 1.5 mm
    exact = see_ink(left, right, *_true_dlts(room))
    assert len(exact.strokes_mm) == 1
    assert distances_to_polylines(exact.strokes_mm[0], [drawn]).max() < TOL_MM
    assert distances_to_polylines(drawn[inner], exact.strokes_mm).max() < TOL_MM


def test_seen_ink_feeds_ct_analysis(room):
    """A seen line is an E-E shape for the CT analysis."""
    from shapeshaper.ct import analyze

    ink = Ink(room.model)
    ink.add_stroke(np.column_stack([np.linspace(-50, 50, 200), np.full(200, 20.0)]))
    left, right = _look_at(room, ink)
    seen = see_ink(left, right, *_true_dlts(room))
    g = analyze(seen.strokes_mm)
    assert g.types.count("E") == 2 and len(g) == 2


def test_bad_config_is_refused():
    from shapeshaper.errors import UserError

    with pytest.raises(UserError):
        InkViewConfig(threshold=1.5)
