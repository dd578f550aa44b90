import numpy as np
import pytest

from shapeshaper.config import BOARD_Y_M
from shapeshaper.errors import UserError
from shapeshaper.shapes import DrawingArea, Trace, get_shape, place

AREA = DrawingArea(center_m=(-0.05, 0.10), half_extents_m=(0.08, 0.06))


def test_rule_and_bbox_centred():
    tr = Trace((np.array([[0.0, 0.0], [40.0, 20.0]]),))
    pl = place(tr, AREA, scale=1.0)
    w = pl.to_world(tr.points)
    # bbox centre (20, 10) mm lands on the area centre
    assert np.allclose(w.mean(axis=0), [-0.05, BOARD_Y_M, 0.10])
    cx, cz = pl.center_m
    assert np.allclose(w[1], [cx + 0.040, BOARD_Y_M, cz + 0.020])  # x -> world x, y -> world z
    assert pl.note == "" and pl.scale == 1.0


def test_scale_and_lift_and_inverse():
    tr = get_shape("bump-up").trace
    pl = place(tr, AREA, scale=1.5)
    w = pl.to_world(tr.points, lift_m=0.02)
    assert np.allclose(w[:, 1], BOARD_Y_M - 0.02)
    assert np.allclose(np.ptp(w[:, 0]), 1.5 * 0.060)
    assert np.allclose(pl.to_trace_mm(w), tr.points)


def test_too_big_is_scaled_down_with_a_note():
    tr = get_shape("S").trace  # 38 x 60 mm
    pl = place(tr, AREA, scale=4.0, margin_mm=5.0)
    assert pl.scale < 4.0 and "scaled down" in pl.note and pl.requested_scale == 4.0
    w = pl.to_world(tr.points)
    assert np.ptp(w[:, 2]) <= 0.12 - 0.01 + 1e-12 and np.ptp(w[:, 0]) <= 0.16 - 0.01 + 1e-12
    assert pl.to_json()["note"] == pl.note


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "x"])
def test_bad_scale_refused(bad):
    with pytest.raises(UserError, match="--scale"):
        place(get_shape("line").trace, AREA, scale=bad)


def test_px_trace_refused_and_dot_placed():
    with pytest.raises(UserError, match="mm"):
        place(Trace((np.zeros((2, 2)),), units="px"), AREA)
    pl = place(get_shape("dot").trace, AREA, scale=10.0)
    assert pl.scale == 10.0 and np.allclose(pl.to_world([[0, 0]])[0], [-0.05, BOARD_Y_M, 0.10])
