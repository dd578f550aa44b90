"""Colour tracking on synthetic images: discs drawn with cv2 at sub-pixel centres (shift)."""

import cv2
import numpy as np
import pytest

from shapeshaper.errors import UserError
from shapeshaper.masks import runs
from shapeshaper.vision.tracking import GREEN_PEN, RED_MARKER, Track, locate, segment, split_track, track

GREEN = (13, 217, 31)  # rgb of the scene's pen marker, 0-255
RED = (242, 13, 13)
PAPER = (247, 247, 242)
SHIFT = 8


def frame(centres=(), colour=GREEN, r=4.0, aa=True, bg=PAPER, extra=None):
    img = np.empty((240, 320, 3), np.uint8)
    img[:] = bg
    for cu, cv in centres:
        c = (int(round(cu * 2**SHIFT)), int(round(cv * 2**SHIFT)))
        cv2.circle(img, c, int(round(r * 2**SHIFT)), colour, -1, cv2.LINE_AA if aa else cv2.LINE_8, SHIFT)
    if extra is not None:
        extra(img)
    return img


@pytest.mark.parametrize("r", [3.0, 4.0, 6.0])
def test_subpixel_centroid_error_below_a_tenth_of_a_pixel(r):
    rng = np.random.default_rng(int(r))
    errs = []
    for _ in range(40):
        c = rng.uniform([20, 20], [300, 220])
        d = locate(frame([c], r=r))
        assert not d.lost
        errs.append(np.hypot(d.u - c[0], d.v - c[1]))
    assert max(errs) < 0.1, max(errs)


def test_pixel_convention_and_bgr():
    img = frame([(100.0, 50.0)])
    d = locate(img)
    assert abs(d.u - 100.0) < 0.05 and abs(d.v - 50.0) < 0.05  # u = column, v = row
    red = frame([(100.0, 50.0)], colour=RED)[..., ::-1].copy()  # a BGR frame of a red disc
    assert locate(red, RED_MARKER).lost  # read as RGB it is blue ...
    d2 = locate(red, RED_MARKER, bgr=True)  # ... unless told the frame is BGR
    assert not d2.lost and abs(d2.u - 100.0) < 0.05


def test_empty_frame_is_lost_without_nan_in_the_track():
    d = locate(frame())
    assert d.lost
    frames = [frame([(50 + i, 60.0)]) for i in range(3)] + [frame()] * 2 + [frame([(55.0, 60.0)])]
    tr = track(frames)
    assert tr.lost.tolist() == [False, False, False, True, True, False]
    assert np.all(np.isfinite(tr.u)) and np.all(np.isfinite(tr.v))
    assert np.all(tr.area_px[tr.lost] == 0)
    all_lost = track([frame()] * 4)
    assert all_lost.lost.all() and np.all(np.isfinite(all_lost.uv)) and split_track(all_lost) == []


def test_largest_blob_wins_and_speckle_is_removed():
    def speckle(img):
        img[10, 10] = GREEN
        img[200, 300] = GREEN

    d = locate(frame([(150.0, 100.0)], r=5.0, extra=lambda im: cv2.circle(im, (40, 40), 3, GREEN, -1)))
    assert not d.lost and abs(d.u - 150.0) < 0.1  # the bigger disc at 150 (r 5) beats a small one
    m = segment(frame([(150.0, 100.0)], extra=speckle), GREEN_PEN)
    assert m[10, 10] == 0 and m[200, 300] == 0 and m[100, 150] == 255
    only_speckle = frame(extra=speckle)
    assert locate(only_speckle).lost or locate(only_speckle).area_px < 3


def test_colours_are_kept_apart_and_red_wraps():
    img = frame([(80.0, 80.0)], colour=GREEN)
    cv2.circle(img, (200, 150), 5, RED, -1)
    g, r = locate(img, GREEN_PEN), locate(img, RED_MARKER)
    assert abs(g.u - 80) < 0.1 and abs(r.u - 200) < 0.1 and abs(r.v - 150) < 0.1
    magenta_red = frame([(60.0, 60.0)], colour=(240, 10, 40))  # hue just below 180
    assert not locate(magenta_red, RED_MARKER).lost
    sponge = frame([(60.0, 60.0)], colour=(237, 209, 89), r=10)  # the yellow sponge is not red
    assert locate(sponge, RED_MARKER).lost and locate(sponge, GREEN_PEN).lost


def test_split_track_bridges_short_gaps_and_splits_long_ones():
    n = 20
    u = np.arange(n, dtype=float)
    lost = np.zeros(n, bool)
    lost[[0, 5, 6, 12, 13, 14, 15, 19]] = True
    tr = Track(u=u.copy(), v=2 * u, lost=lost, area_px=np.where(lost, 0.0, 10.0))
    pieces = split_track(tr, max_gap=2)
    assert [(p.start, p.stop) for p in pieces] == [(1, 12), (16, 19)]
    p = pieces[0]
    assert p.bridged.tolist() == [i in (5, 6) for i in range(1, 12)]
    assert np.allclose(p.uv[:, 0], np.arange(1, 12)) and np.allclose(p.uv[:, 1], 2 * np.arange(1, 12))
    keep = np.ones(n, bool)
    keep[8] = False  # e.g. the pen is off the paper there
    assert [(q.start, q.stop) for q in split_track(tr, max_gap=2, keep=keep)] == [(1, 8), (9, 12), (16, 19)]
    with pytest.raises(UserError):
        split_track(tr, keep=np.ones(3, bool))


def test_runs_and_frame_validation():
    assert runs(np.array([0, 1, 1, 0, 1], bool)) == [(1, 3), (4, 5)]
    with pytest.raises(UserError):
        locate(np.zeros((10, 10), np.uint8))
    with pytest.raises(UserError):
        locate(np.zeros((10, 10, 3), np.float32))


def test_moving_disc_track():
    t = np.linspace(0, 1, 30)
    path = np.column_stack([60 + 200 * t, 120 + 50 * np.sin(3 * t)])
    tr = track(frame([c]) for c in path)
    assert not tr.lost.any()
    assert np.max(np.linalg.norm(tr.uv - path, axis=1)) < 0.1


def test_mostly_hidden_marker_counts_as_lost():
    def occlude(img):
        img[:, :103] = (40, 40, 45)  # a dark stick hides all but a sliver of the disc at u = 100

    frames = [frame([(100.0 + 0.1 * i, 80.0)], r=5) for i in range(5)]
    frames.append(frame([(100.0, 80.0)], r=5, extra=occlude))
    d = locate(frames[-1])
    assert not d.lost and d.u > 100.5  # seen, but its centroid is biased ...
    tr = track(frames)
    assert tr.lost.tolist() == [False] * 5 + [True]  # ... so the track calls it lost
    assert not track(frames, partial_fraction=0.0).lost[-1]


def test_the_window_gives_what_the_whole_image_gives():
    """segment and locate clean up and label only a window around the colour's pixels: the mask
    and the blob's area are those of the opening and the connected components of the whole
    image, with blobs at the image's edges and corners, several blobs, bars 1-4 pixels thick."""
    rng = np.random.default_rng(5)
    H, W = 240, 320
    yy, xx = np.ogrid[:H, :W]
    for _ in range(300):
        f = np.full((H, W, 3), 210, np.uint8)
        for _ in range(int(rng.integers(1, 4))):
            cx, cy, r = int(rng.integers(-4, W + 4)), int(rng.integers(-4, H + 4)), int(rng.integers(0, 7))
            if rng.random() < 0.6:
                m = (xx - cx) ** 2 + (yy - cy) ** 2 <= r * r
            else:  # a bar 1-4 pixels thick, either way: a 2-pixel one is what an opening cut short keeps
                w, h = (3 * r + 1, int(rng.integers(1, 5)))[:: 1 if rng.random() < 0.5 else -1]
                m = (xx >= cx) & (xx < cx + w) & (yy >= cy) & (yy < cy + h)
            f[m] = (30, int(rng.integers(150, 230)), 40)
        hsv = cv2.cvtColor(f, cv2.COLOR_RGB2HSV)
        lo, hi = GREEN_PEN.hue_ranges[0]
        whole = cv2.inRange(hsv, np.array([lo, GREEN_PEN.s_min, GREEN_PEN.v_min], np.uint8),
                            np.array([hi, 255, 255], np.uint8))
        opened = cv2.morphologyEx(whole, cv2.MORPH_OPEN, np.ones((GREEN_PEN.open_px,) * 2, np.uint8))
        expect = opened if opened.any() else whole
        np.testing.assert_array_equal(segment(f, GREEN_PEN), expect)
        n, _, stats, _ = cv2.connectedComponentsWithStats(expect, connectivity=8)
        d = locate(f, GREEN_PEN)
        if n <= 1:
            assert d.lost
        else:
            assert d.area_px == float(stats[1:, cv2.CC_STAT_AREA].max())
