import numpy as np

from shapeshaper.shapes.geometry import (
    arc_length,
    densify,
    dot_stroke,
    is_dot,
    rotate,
    smooth_corners,
    spline_through,
    turning_angles,
)


def test_densify_keeps_vertices_and_spacing():
    p = np.array([[0, 0], [3, 0], [3, 4.2]])
    d = densify(p, 0.5)
    assert np.max(np.linalg.norm(np.diff(d, axis=0), axis=1)) <= 0.5 + 1e-12
    for v in p:
        assert np.min(np.linalg.norm(d - v, axis=1)) == 0.0
    assert np.isclose(arc_length(d)[-1], 7.2)


def test_turning_angle_of_a_right_angle_and_a_line():
    p = densify(np.array([[0, 0], [10, 0], [10, 10]]), 0.25)
    a = turning_angles(p, 2.0)
    k = int(np.argmin(np.linalg.norm(p - [10, 0], axis=1)))
    assert np.isclose(a[k], np.pi / 2) and np.argmax(a) == k
    assert np.allclose(turning_angles(densify(np.array([[0, 0], [10, 3]]), 0.5), 2.0), 0)


def test_smooth_corners_keeps_sharp_and_ends():
    zig = np.array([[0, 0], [10, 1], [20, 0], [10, 10]])  # gentle bend at (10,1), sharp at (20,0)
    s = smooth_corners(zig, keep_deg=75)
    assert np.allclose(s[0], zig[0]) and np.allclose(s[-1], zig[-1])
    assert np.min(np.linalg.norm(s - [20, 0], axis=1)) == 0.0  # sharp corner kept
    assert np.min(np.linalg.norm(s - [10, 1], axis=1)) > 0.1  # gentle one rounded


def test_spline_dot_rotate():
    pts = np.array([[0, 0], [10, 5], [20, 0]])
    s = spline_through(pts)
    for v in pts:
        assert np.min(np.linalg.norm(s - v, axis=1)) < 1e-9
    assert is_dot(dot_stroke(1, 2)) and not is_dot(pts)
    assert np.allclose(rotate([[1, 0]], 90), [[0, 1]])


def test_natural_cubic_spline_equals_scipys():
    """Against scipy's CubicSpline (bc_type='natural'), the independent implementation."""
    from scipy.interpolate import CubicSpline

    from shapeshaper.shapes.geometry import arc_length, natural_cubic_spline

    rng = np.random.default_rng(3)
    for n in (2, 3, 4, 9, 25):
        p = rng.normal(size=(n, 2)) * 40.0
        s = arc_length(p)
        t = np.concatenate([np.linspace(0.0, s[-1], 501), s])
        want = CubicSpline(s, p, bc_type="natural", axis=0)(t)
        got = natural_cubic_spline(s, p, t)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-11)
        np.testing.assert_allclose(natural_cubic_spline(s, p, s), p, rtol=0, atol=1e-11)  # through every point
