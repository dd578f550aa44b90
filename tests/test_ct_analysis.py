"""Critical points of constructed shapes whose CPs are known from their formulas."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from shapeshaper.ct import analyze
from shapeshaper.ct.sizes import shape_size
from shapeshaper.errors import ShapeAnalysisError


def arc(r, a0, a1, n=120, c=(0.0, 0.0)):
    t = np.linspace(a0, a1, n)
    return np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)]


def cycloid(t0, t1, n=200, r=10.0):
    t = np.linspace(t0, t1, n)
    return np.c_[r * (t - np.sin(t)), r * (1 - np.cos(t))]


def types_of(g, typ):
    return [cp for cp in g.points if cp.type == typ]


def near(g, typ, pos, tol):
    return any(np.hypot(*(cp.pos - np.asarray(pos))) <= tol for cp in types_of(g, typ))


# --- single-stroke types ------------------------------------------------------------------------


def test_arc_has_ends_and_the_bumps_at_its_axis_angles():
    # from 30 to 300 degrees: extrema of y at 90 (max) and 270 (min), of x at 180 (min)
    g = analyze([arc(25.0, math.radians(30), math.radians(300))])
    assert g.types == ("E", "B", "B", "B", "E")
    assert [cp.orientation for cp in types_of(g, "B")] == ["Vmax", "Umin", "Vmin"]
    for p in [(0, 25), (-25, 0), (0, -25)]:
        assert near(g, "B", p, 1.0)
    assert near(g, "E", (25 * math.cos(math.radians(30)), 25 * math.sin(math.radians(30))), 1e-9)


def test_sample_index_is_the_input_sample():
    a = arc(25.0, math.radians(20), math.radians(160), n=141)  # 1 degree per sample
    g = analyze([a])
    (b,) = types_of(g, "B")
    assert abs(b.index - 70) <= 1 and b.stroke == 0  # the sample at 90 degrees


def test_closed_circle_is_an_angle_and_four_bumps():
    g = analyze([arc(30.0, math.radians(45), math.radians(405), n=200)])
    assert sorted(g.types) == ["A", "B", "B", "B", "B"]
    assert sorted(cp.orientation for cp in types_of(g, "B")) == ["Umax", "Umin", "Vmax", "Vmin"]


def test_cycloid_cusp_and_its_bumps():
    g = analyze([cycloid(0.5 * math.pi, 3.5 * math.pi)])
    assert g.types == ("E", "B", "C", "B", "E")
    assert near(g, "C", (20 * math.pi, 0.0), 1.0)
    assert near(g, "B", (10 * math.pi, 20.0), 1.0)


def test_cusp_where_the_pen_rests_maps_to_the_middle_of_the_rest():
    a = cycloid(1.5 * math.pi, 2.5 * math.pi, n=101)
    rest = np.repeat(a[50:51], 9, axis=0)  # the pen stays 9 samples at the tip
    stroke = np.concatenate((a[:50], rest, a[51:]))
    g = analyze([stroke])
    (c,) = types_of(g, "C")
    assert abs(c.index - 54) <= 1


def test_cubic_has_a_wiggle_and_its_perturbations_split_or_vanish():
    x = np.linspace(-1, 1, 200)
    assert analyze([np.c_[40 * x, 30 * x**3]]).types == ("E", "W", "E")
    # y = x^3 - e x: two bumps; y = x^3 + e x: nothing (Fig. 3)
    assert analyze([np.c_[40 * x, 30 * (x**3 - 0.5 * x)]]).types == ("E", "B", "B", "E")
    assert analyze([np.c_[40 * x, 30 * (x**3 + 0.5 * x)]]).types == ("E", "E")


def test_straight_lines_have_only_end_points():
    for ang in (0.0, 0.3, math.pi / 2, 2.0):
        d = np.array([math.cos(ang), math.sin(ang)])
        g = analyze([np.linspace(0, 1, 50)[:, None] * 60 * d])
        assert g.types == ("E", "E")


def test_sharp_corner_is_a_bump_not_a_cusp():
    v = np.concatenate((np.linspace([0, 40], [20, 0], 40), np.linspace([20, 0], [40, 40], 40)[1:]))
    g = analyze([v])
    assert g.types == ("E", "B", "E") and types_of(g, "B")[0].orientation == "Vmin"


def test_reversal_is_a_cusp():
    v = np.concatenate((np.linspace([0, 0], [30, 30], 40), np.linspace([30, 30], [4, 10], 40)[1:]))  # 172 deg
    assert analyze([v]).types == ("E", "C", "E")


# --- meetings -------------------------------------------------------------------------------------


def test_crossing_strokes():
    g = analyze([np.linspace([0, 0], [40, 30], 30), np.linspace([0, 30], [40, 0], 30)])
    assert sorted(g.types) == ["E", "E", "E", "E", "X"]
    assert near(g, "X", (20, 15), 0.5)


def test_loop_in_one_stroke_crosses_itself():
    t = np.linspace(-2.4, 2.4, 300)
    g = analyze([np.c_[10 * (t - 2 * np.sin(t)), -20 * np.cos(t)]])
    ts = 1.8954942670339809  # t - 2 sin t = 0
    assert types_of(g, "X") and near(g, "X", (0.0, -20 * math.cos(ts)), 1.0)


def test_tee_angle_and_star():
    tee = analyze([np.linspace([0, 0], [40, 0], 30), np.linspace([20, 0.3], [20, 30], 30)])
    assert sorted(tee.types) == ["E", "E", "E", "T"] and near(tee, "T", (20, 0.3), 1e-9)
    vee = analyze([np.linspace([0, 30], [15, 0], 30), np.linspace([15, 0], [30, 30], 30)])
    assert sorted(vee.types) == ["A", "E", "E"]
    lines = [np.linspace(-30 * d, 30 * d, 40)
             for d in (np.array([1, 0]), np.array([0.5, 0.866]), np.array([-0.5, 0.866]))]
    star = analyze(lines)
    assert sorted(star.types) == ["E"] * 6 + ["S"] and near(star, "S", (0, 0), 1.0)


# A letter drawn beside others: the bar and stem are 20 mm, the far stroke 60 mm away makes the
# drawing ~90 mm across, so 5 % of the drawing (4.6 mm) is far more than 5 % of the letter (1.4 mm).
_FAR = np.linspace([70.0, 0.0], [80.0, 20.0], 30)


def _cp_at(g, pos, tol=1e-6):
    return [cp.type for cp in g.points if np.hypot(*(cp.pos - np.asarray(pos))) <= tol]


@pytest.mark.parametrize("far", [False, True], ids=["alone", "beside-a-far-stroke"])
def test_stem_ending_short_of_a_bar_is_an_end_whatever_else_is_drawn(far):
    # the stem stops 2.5 mm (1/8 of its length) above the bar: its end touches nothing (E, Sect. 3);
    # a stem ending 0.5 mm from the bar is on it (T)
    bar = np.linspace([-10.0, 0.0], [10.0, 0.0], 30)
    short = analyze([bar, np.linspace([0.0, 20.0], [0.0, 2.5], 30)] + ([_FAR] if far else []))
    assert _cp_at(short, (0.0, 2.5)) == ["E"] and not types_of(short, "T") and not types_of(short, "A")
    on = analyze([bar, np.linspace([0.0, 20.0], [0.0, 0.5], 30)] + ([_FAR] if far else []))
    assert _cp_at(on, (0.0, 0.5)) == ["T"]


@pytest.mark.parametrize("far", [False, True], ids=["alone", "beside-a-far-stroke"])
def test_u_stem_below_the_bowl_joint_ends_in_an_end_whatever_else_is_drawn(far):
    # a u's bowl ends on its right stem, overshooting it by 0.3 mm; the stem goes on 4.2 mm below
    # that joint (crossing at y = 12 - 8 * 12 / 12.3): the bowl's end is a T, the stem's end an E
    bowl = np.linspace([-12.0, 12.0], [0.3, 4.0], 40)
    stem = np.linspace([0.0, 20.0], [0.0, 0.0], 40)
    g = analyze([bowl, stem] + ([_FAR] if far else []))
    assert _cp_at(g, (0.3, 4.0)) == ["T"]
    assert _cp_at(g, (0.0, 0.0)) == ["E"] and not types_of(g, "A")


def test_tangent_line_touching_a_circle_is_a_contact():
    circle = arc(20.0, math.radians(-60), math.radians(200), n=200)
    phc = math.radians(45)
    p = 20.0 * np.array([math.cos(phc), math.sin(phc)])
    tg = np.array([-math.sin(phc), math.cos(phc)])
    line = np.linspace(p - 15 * tg, p + 15 * tg, 40)
    g = analyze([circle, line])
    assert types_of(g, "Co") and near(g, "Co", p, 1.5)
    assert not types_of(g, "X")


def test_cusp_resting_on_a_line_is_a_peck():
    c = cycloid(1.5 * math.pi, 2.5 * math.pi, n=120)
    base = np.linspace([20 * math.pi - 15, 0.0], [20 * math.pi + 15, 0.0], 40)
    g = analyze([c, base])
    assert types_of(g, "P") and near(g, "P", (20 * math.pi, 0.0), 1.0)
    assert not types_of(g, "C")


def test_small_stroke_is_a_dot():
    g = analyze([np.linspace([0, 0], [0, -40], 40), np.array([[3.0, 8.0], [3.2, 8.1], [3.1, 7.9]])])
    assert sorted(g.types) == ["D", "E", "E"]
    assert near(g, "D", (3.1, 8.0), 0.2)


# --- invariance and robustness ------------------------------------------------------------------


def _shape():
    return [arc(25.0, math.radians(30), math.radians(300)), np.linspace([-30, -30], [30, 30], 50)]


@pytest.mark.parametrize("k, t", [(0.01, (3.0, -2.0)), (1.0, (500.0, 500.0)), (40.0, (-1e4, 3e3))])
def test_translation_and_scale_invariance(k, t):
    base = analyze(_shape())
    moved = analyze([k * s + np.asarray(t) for s in _shape()])
    assert moved.types == base.types
    np.testing.assert_allclose(moved.positions, k * base.positions + np.asarray(t),
                               atol=1e-6 * k * shape_size(_shape()))


def test_image_coordinates_flip_bump_orientation():
    a = arc(25.0, math.radians(20), math.radians(160))  # top bump with y up
    g_mm = analyze([a])
    g_px = analyze([a * [1, -1]], y_up=False, units="px")
    assert [cp.orientation for cp in types_of(g_mm, "B")] == ["Vmax"]
    assert [cp.orientation for cp in types_of(g_px, "B")] == ["Vmin"]  # v grows downwards
    assert g_px.y_up is False and g_px.units == "px"


@pytest.mark.parametrize("seed", range(6))
def test_stable_shape_keeps_its_avp_under_tremor(seed):
    rng = np.random.default_rng(seed)
    base = analyze(_shape())
    noisy = [s + rng.normal(0, 0.2, s.shape) for s in _shape()]  # 0.2 mm on a ~90 mm shape
    assert analyze(noisy).types == base.types


def test_uneven_pen_speed_does_not_change_the_avp():
    t = np.linspace(0, 1, 150)
    for u in (t, t**2, 10 * t**3 - 15 * t**4 + 6 * t**5, t + 0.4 * np.sin(2 * math.pi * 2 * t) / (2 * math.pi * 2)):
        ang = math.radians(30) + u * math.radians(270)
        assert analyze([np.c_[25 * np.cos(ang), 25 * np.sin(ang)]]).types == ("E", "B", "B", "B", "E")


def test_camera_track_of_a_circle():
    """30 fps, 1 px quantisation, v down: the 60 px circle still has A + 4 B."""
    rng = np.random.default_rng(3)
    ang = math.radians(40) + np.linspace(0, 2 * math.pi, 70)
    uv = np.c_[160 + 30 * np.cos(ang), 120 - 30 * np.sin(ang)] + rng.normal(0, 0.2, (70, 2))
    g = analyze([np.round(uv)], y_up=False, units="px")
    assert sorted(g.types) == ["A", "B", "B", "B", "B"]


def test_degenerate_inputs():
    assert analyze([np.zeros((5, 2))]).types == ("D",)
    assert analyze([np.array([[0.0, 0.0], [10.0, 0.0]])]).types == ("E", "E")
    with pytest.raises(ShapeAnalysisError, match="non-finite"):
        analyze([np.array([[0.0, 0.0], [np.nan, 1.0]])])
    with pytest.raises(ShapeAnalysisError, match="at least one stroke"):
        analyze([])


def test_trace_objects_are_accepted():
    from shapeshaper.shapes.trace import Trace

    g = analyze(Trace(strokes=(arc(25.0, 0.5, 2.6),), units="px"))
    assert g.units == "px" and g.y_up is False


def test_dense_predicted_path_is_fast():
    """A 7500-sample brush path (the paper's 'S' command length): CI bound is loose, see README."""
    t = np.linspace(0.5 * math.pi, 3.5 * math.pi, 7500)
    s = np.c_[10 * (t - np.sin(t)), 10 * (1 - np.cos(t))]
    analyze([s])
    t0 = time.perf_counter()
    for _ in range(20):
        g = analyze([s])
    dt = (time.perf_counter() - t0) / 20
    assert g.types == ("E", "B", "C", "B", "E")
    assert dt < 0.02
