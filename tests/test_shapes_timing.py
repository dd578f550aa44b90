import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.profiles import minimum_jerk
from shapeshaper.shapes import Trace, demonstrate, get_shape
from shapeshaper.shapes.timing import TeacherTiming, key_points


def test_min_jerk_profile():
    s = np.linspace(0, 1, 101)
    x = minimum_jerk(s)
    assert x[0] == 0 and x[-1] == 1 and np.all(np.diff(x) >= 0)
    v = np.gradient(x, s)
    assert np.isclose(v.max(), 1.875, atol=1e-2) and abs(v[0]) < 1e-2  # 15/8 peak, rests at the ends


def test_samples_uniform_and_strokes_follow_geometry():
    sh = get_shape("bump-up")
    tl = demonstrate(sh.trace, rate_hz=30.0)
    assert np.allclose(np.diff(tl.t_s), 1 / 30) and tl.t_s[0] == 0
    down = tl.stroke_samples(0)
    p = sh.trace.strokes[0]
    # every drawn sample is on the stroke, in order, from its start to its end
    d = np.min(np.linalg.norm(down[:, None, :] - p[None], axis=2), axis=1)
    assert d.max() < 0.3
    assert np.allclose(down[0], p[0], atol=0.5) and np.allclose(down[-1], p[-1], atol=1.5)
    assert np.all(np.diff(down[:, 0]) > -1e-9)
    assert np.all(tl.lift_m[tl.down] == 0) and np.all(tl.lift_m >= 0)
    assert np.isclose(tl.lift_m.max(), 0.03)  # approach and retreat from the lift height


def test_pen_lifts_between_strokes():
    tl = demonstrate(get_shape("cross").trace)
    st = tl.stroke
    between = np.nonzero(st == -1)[0]
    mid = between[(between > np.nonzero(st == 0)[0].max()) & (between < np.nonzero(st == 1)[0].min())]
    assert len(mid) > 5 and tl.lift_m[mid].max() == pytest.approx(0.03)
    assert set(np.unique(st)) == {-1, 0, 1}


def test_slower_where_the_path_turns():
    def apex_speed_ratio(radius_mm):
        tl = demonstrate(get_shape("bump-up").trace, rate_hz=600.0, timing=TeacherTiming(curvature_radius_mm=radius_mm))
        xy = tl.stroke_samples(0)
        v = np.linalg.norm(np.diff(xy, axis=0), axis=1)
        k = int(np.argmin(np.abs(xy[:-1, 0])))  # the apex: the sharpest turn of the arc
        near = np.mean(np.abs(xy[:, 0]) < 5.0)  # share of the stroke's time spent in the bend
        return v[k] / v.max(), near

    plain, slowed = apex_speed_ratio(0.0), apex_speed_ratio(60.0)
    assert plain[0] > 0.99  # plain minimum jerk in arc length: the apex is the speed peak
    assert slowed[0] < 0.93  # the teacher slows down through the bend ...
    assert slowed[1] > 1.15 * plain[1]  # ... and spends longer in it


def test_cusp_stops_at_the_spike():
    sh = get_shape("cusp")
    assert len(key_points(sh.trace.strokes[0])) == 3
    tl = demonstrate(sh.trace, rate_hz=240.0)
    xy = tl.stroke_samples(0)
    speed = np.linalg.norm(np.diff(xy, axis=0), axis=1) * 240.0
    k = int(np.argmax(xy[:, 1]))
    assert speed[k - 1 : k + 1].min() < 0.02 * speed.max()
    assert np.allclose(xy[k], [0.0, 25.0], atol=0.05)


def test_dot_is_a_dab_and_recorded_timing_is_kept():
    tl = demonstrate(get_shape("dot").trace, rate_hz=30.0)
    assert tl.down.sum() >= 8 and np.allclose(tl.xy_mm[tl.down], 0.0)
    p = np.column_stack([np.linspace(0, 50, 61), np.zeros(61) + 5.0])
    tr = Trace((p,), rate_hz=60.0)  # 1 s stroke at constant speed
    tl = demonstrate(tr, rate_hz=30.0)
    xy = tl.stroke_samples(0)
    assert 29 <= len(xy) <= 31
    assert np.allclose(np.diff(xy[:, 0]), 50 / 30, atol=1e-9)  # kept the recorded (constant) speed


def test_no_approach_and_refusals():
    tl = demonstrate(get_shape("line").trace, timing=TeacherTiming(approach=False))
    assert tl.down[0] and tl.lift_m.max() == 0
    with pytest.raises(InvalidArgumentError):
        demonstrate(get_shape("line").trace, rate_hz=0)
    with pytest.raises(InvalidArgumentError):
        demonstrate(Trace((np.zeros((2, 2)),), units="px"))


def test_deterministic_and_world_mapping():
    from shapeshaper.shapes import DrawingArea, place

    sh = get_shape("S")
    a, b = demonstrate(sh.trace), demonstrate(sh.trace)
    assert np.array_equal(a.xy_mm, b.xy_mm)
    pl = place(sh.trace, DrawingArea((0.0, 0.1), (0.08, 0.06)))
    w = a.p_world(pl)
    assert w.shape == (a.n_frames, 3) and np.allclose(w[a.down, 1], pl.y_paper_m)
    assert np.all(w[:, 1] <= pl.y_paper_m + 1e-12)  # lifted towards the robot (-y)
