"""The built-in shapes: geometry checked against their intended AVPs, derived independently
(sign changes of dx and dy along the densely sampled strokes, distances between strokes)."""

import numpy as np
import pytest

from shapeshaper.shapes.geometry import is_dot
from shapeshaper.shapes.library import BUILTIN_NAMES, CP_TYPES, builtin, builtin_shapes

EXPECTED = ["line", "bump-up", "bump-down", "bump-left", "bump-right", "cusp", "wiggle", "dot", "cross", "tee",
            "star", "contact", "peck", "angle", "S", "eight", "iCub", "gandhi"]


def extrema(p):
    """Points where x or y changes direction along a polyline (flat runs -> their middle)."""
    d = np.diff(p, axis=0)
    out = []
    for ax in (0, 1):
        nz = np.nonzero(np.abs(d[:, ax]) > 1e-9)[0]
        sg = np.sign(d[nz, ax])
        for a, b in zip(nz[np.nonzero(sg[:-1] != sg[1:])[0]], nz[np.nonzero(sg[:-1] != sg[1:])[0] + 1]):
            out.append(p[(a + b + 1) // 2])
    return np.array(out).reshape(-1, 2)


def dist_to_stroke(q, p):
    """Distance from point q to the polyline p (to its segments, not only its vertices)."""
    q = np.asarray(q, dtype=float)
    a, b = p[:-1], p[1:]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1)
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - q, axis=1)))


def test_names_and_order():
    assert list(BUILTIN_NAMES) == EXPECTED


@pytest.mark.parametrize("name", EXPECTED)
def test_shape_is_dense_mm_trace_of_the_right_size(name):
    sh = builtin(name)
    assert sh.name == name and sh.trace.units == "mm" and sh.trace.rate_hz is None
    for s in sh.trace.strokes:
        assert len(s) >= 2 and np.all(np.isfinite(s))
        if not is_dot(s):
            assert np.max(np.linalg.norm(np.diff(s, axis=0), axis=1)) <= 0.5 + 1e-9
    lo, hi = sh.trace.bbox()
    if name != "dot":
        assert 40.0 <= float(np.max(hi - lo)) <= 90.0
    assert sh.avp and all(t in CP_TYPES for t, _ in sh.avp)


@pytest.mark.parametrize("name", EXPECTED)
def test_every_intended_bump_is_an_extremum_and_every_extremum_is_intended(name):
    sh = builtin(name)
    found = np.concatenate([extrema(s) for s in sh.trace.strokes if len(s) > 2] or [np.zeros((0, 2))])
    intended_b = np.array([p for t, p in sh.avp if t in ("B",)]).reshape(-1, 2)
    # every intended B sits on an extremum of x or y
    for q in intended_b:
        assert len(found) and np.min(np.linalg.norm(found - q, axis=1)) < 1.0, (name, q)
    # every extremum is an intended B, or lies at an intended C / P / T (a spike or a hinge)
    anchors = np.array([p for t, p in sh.avp if t in ("B", "C", "P", "T")]).reshape(-1, 2)
    for q in found:
        assert len(anchors) and np.min(np.linalg.norm(anchors - q, axis=1)) < 1.0, (name, q)


@pytest.mark.parametrize("name", EXPECTED)
def test_end_points_are_stroke_ends(name):
    sh = builtin(name)
    ends = np.array([e for s in sh.trace.strokes for e in (s[0], s[-1])])
    for t, p in sh.avp:
        if t in ("E", "A", "D"):
            assert np.min(np.linalg.norm(ends - np.asarray(p), axis=1)) < 1e-6, (name, t, p)
    n_e = sum(t == "E" for t, _ in sh.avp)
    n_free_ends = sum(1 for s in sh.trace.strokes if not is_dot(s) for _ in (0, 1))
    # a T uses up one stroke end and an A two; a peck's spike is interior to its own stroke
    n_joined = sum(2 if t == "A" else 1 for t, _ in sh.avp if t in ("T", "A"))
    assert n_e == n_free_ends - n_joined


def test_bump_orientations():
    up, down = builtin("bump-up"), builtin("bump-down")
    left, right = builtin("bump-left"), builtin("bump-right")
    apex = lambda sh: np.array([p for t, p in sh.avp if t == "B"][0])  # noqa: E731
    pts = lambda sh: sh.trace.strokes[0]  # noqa: E731
    assert np.isclose(apex(up)[1], pts(up)[:, 1].max())
    assert np.isclose(apex(down)[1], pts(down)[:, 1].min())
    assert np.isclose(apex(left)[0], pts(left)[:, 0].min())
    assert np.isclose(apex(right)[0], pts(right)[:, 0].max())


def test_cusp_velocity_vanishes_at_the_spike_and_wiggle_is_flat():
    p = builtin("cusp").trace.strokes[0]
    i = int(np.argmax(p[:, 1]))
    # both arms leave the spike vertically: the chord directions on both sides point down
    for j in (i - 10, i + 10):
        d = p[j] - p[i]
        assert abs(d[0]) < 0.2 * abs(d[1]) and d[1] < 0
    w = builtin("wiggle").trace.strokes[0]
    k = int(np.argmin(np.linalg.norm(w, axis=1)))
    slope = np.gradient(w[:, 1], w[:, 0])
    assert abs(slope[k]) < 1e-2 and np.all(slope > -1e-9)  # monotone, flat at the origin: no B


def test_multi_stroke_junctions():
    cross = builtin("cross").trace.strokes
    assert dist_to_stroke((0, 0), cross[0]) < 1e-6 and dist_to_stroke((0, 0), cross[1]) < 1e-6
    tee = builtin("tee")
    t = [p for ty, p in tee.avp if ty == "T"][0]
    bar, stem = tee.trace.strokes
    assert np.allclose(stem[0], t) and dist_to_stroke(t, bar) < 1e-6
    assert np.linalg.norm(t - bar[0]) > 10 and np.linalg.norm(t - bar[-1]) > 10  # interior of the bar
    for s in builtin("star").trace.strokes:
        assert dist_to_stroke((0, 0), s) < 1e-6
    ang = builtin("angle").trace.strokes
    assert np.allclose(ang[0][-1], ang[1][0])


def test_contact_is_tangent_without_crossing():
    line, arc = builtin("contact").trace.strokes
    e2 = np.array([-1.0, 1.0]) / np.sqrt(2)
    side = arc @ e2  # signed distance from the line
    assert side.min() > -1e-9 and abs(side[np.argmin(np.abs(arc).sum(1))]) < 1e-9
    k = int(np.argmin(np.linalg.norm(arc, axis=1)))
    t_arc = arc[k + 1] - arc[k - 1]
    t_line = line[-1] - line[0]
    cos = abs(t_arc @ t_line) / np.linalg.norm(t_arc) / np.linalg.norm(t_line)
    assert cos > 0.9999


def test_peck_spike_lands_on_the_bark_interior():
    bark, beak = builtin("peck").trace.strokes
    k = int(np.argmax(beak[:, 0]))
    assert np.allclose(beak[k], 0.0, atol=1e-9) and dist_to_stroke(beak[k], bark) < 1e-6
    # the rest of the beak stays on one side of the bark
    e1 = bark[-1] - bark[0]
    cross = e1[0] * beak[:, 1] - e1[1] * beak[:, 0]
    assert np.all(np.delete(cross, k) > 0)


def test_s_and_eight():
    s = builtin("S")
    assert [t for t, _ in s.avp] == ["E", "B", "B", "B", "B", "E"] and s.n_strokes == 1
    e = builtin("eight")
    p = e.trace.strokes[0]
    # the stroke passes the origin twice (the crossing), far apart in time
    near = np.nonzero(np.linalg.norm(p, axis=1) < 0.6)[0]
    assert near.max() - near.min() > len(p) // 3


def test_gandhi_has_five_strokes_with_hinges_on_other_strokes():
    g = builtin("gandhi")
    assert g.n_strokes == 5
    profile, lens, temple, stick, hand = g.trace.strokes
    assert np.allclose(temple[0], lens[np.argmin(lens[:, 0])])
    assert dist_to_stroke(hand[0], stick) < 1e-6 and dist_to_stroke(hand[-1], stick) < 1e-6
    assert sum(t == "C" for t, _ in g.avp) == 1 and sum(t == "T" for t, _ in g.avp) == 3


def test_icub_strokes_per_letter():
    sh = builtin("iCub")
    assert sh.n_strokes == 7 and is_dot(sh.trace.strokes[0])
    assert [t for t, _ in sh.avp].count("T") == 3 and [t for t, _ in sh.avp].count("D") == 1


def test_builtins_are_cached_and_listed():
    assert builtin("S") is builtin("S")
    assert [s.name for s in builtin_shapes()] == EXPECTED
