"""Drawing metrics: discrete Fréchet (vs a brute-force reference and hand cases), coverage, gaps,
planarity."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.metrics import (
    backtracks,
    coverage,
    distances_to_polylines,
    frechet_distance,
    ink_breaks,
    ink_gaps,
    planarity,
    resample_polyline,
)


def _frechet_brute(P, Q):
    """Eiter & Mannila's recursive definition, memoised (the textbook reference)."""
    P, Q = np.asarray(P, float), np.asarray(Q, float)

    @functools.cache
    def c(i, j):
        d = float(np.linalg.norm(P[i] - Q[j]))
        if i == 0 and j == 0:
            return d
        if i == 0:
            return max(c(0, j - 1), d)
        if j == 0:
            return max(c(i - 1, 0), d)
        return max(min(c(i - 1, j), c(i - 1, j - 1), c(i, j - 1)), d)

    return c(len(P) - 1, len(Q) - 1)


@pytest.mark.parametrize("seed", range(12))
def test_frechet_matches_brute_force(seed):
    rng = np.random.default_rng(seed)
    d = 2 if seed % 2 == 0 else 3
    P = np.cumsum(rng.normal(size=(rng.integers(1, 40), d)), axis=0)
    Q = np.cumsum(rng.normal(size=(rng.integers(1, 40), d)), axis=0)
    assert frechet_distance(P, Q) == pytest.approx(_frechet_brute(P, Q), abs=1e-12)
    assert frechet_distance(Q, P) == pytest.approx(frechet_distance(P, Q), abs=1e-12)


def test_frechet_hand_cases():
    line = np.column_stack([np.linspace(0, 10, 11), np.zeros(11)])
    assert frechet_distance(line, line) == 0.0
    assert frechet_distance(line, line + [0.0, 3.0]) == pytest.approx(3.0)  # parallel, 3 apart
    assert frechet_distance(line, line[::-1]) == pytest.approx(10.0)  # the ends must be matched
    # a path that doubles back: within 0 of the line everywhere (Hausdorff 0), yet Fréchet > 0
    x = np.r_[np.arange(0, 11), np.arange(9, 4, -1), np.arange(6, 11)].astype(float)
    back = np.column_stack([x, np.zeros_like(x)])
    assert distances_to_polylines(back, line).max() == 0.0
    f = frechet_distance(line, back)
    assert f == pytest.approx(_frechet_brute(line, back))
    assert 2.0 <= f <= 3.0  # continuous value: half the 5-unit backtrack
    assert frechet_distance(line, back, resample=0.01) == pytest.approx(2.5, abs=0.01)
    # one point against a curve: its farthest point
    assert frechet_distance(line[:1], line) == pytest.approx(10.0)


def _frechet_rows(P, Q):
    """The whole coupling table, one row at a time (numpy, no pruning)."""
    D = np.linalg.norm(P[:, None, :] - Q[None, :, :], axis=2)
    row = np.maximum.accumulate(D[0])
    for i in range(1, len(P)):
        new = np.empty_like(row)
        new[0] = max(row[0], D[i, 0])
        for j in range(1, len(Q)):
            new[j] = max(min(row[j], row[j - 1], new[j - 1]), D[i, j])
        row = new
    return float(row[-1])


@pytest.mark.parametrize("case", ["near", "reversed", "spiral"])
def test_frechet_pruned_to_one_coupling_equals_the_whole_table(case):
    """The kernel visits only pairs within one coupling's largest distance; on near curves (most
    pairs pruned), a reversed copy (the greedy coupling a poor bound) and a spiral against a
    shifted spiral (far pairs that come near again) it equals the whole table bit for bit."""
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 6.0, 300)
    P = np.column_stack([np.cos(t) * t, np.sin(t) * t])
    if case == "near":
        Q = P[::2] + rng.normal(scale=0.05, size=(150, 2))
    elif case == "reversed":
        Q = P[::-1] + rng.normal(scale=0.05, size=P.shape)
    else:
        Q = 1.1 * P[::3] + [0.3, 0.0]
    assert frechet_distance(P, Q) == _frechet_rows(P, Q)
    assert frechet_distance(Q, P) == _frechet_rows(Q, P)


def test_distances_to_polylines_equal_every_segment_tried():
    """The block-pruned kernel against every point-segment distance (numpy), bit for bit, with
    many near ties: points on the polyline's own vertices and segments."""
    rng = np.random.default_rng(3)
    line = np.cumsum(rng.normal(size=(400, 2)), axis=0)
    pts = np.vstack([line[::7], 0.5 * (line[1::5] + line[:-1:5]), rng.normal(scale=8.0, size=(200, 2))])
    A, B = line[:-1], line[1:]
    ab = B - A
    t = np.clip(np.einsum("pmk,mk->pm", pts[:, None, :] - A[None], ab) / np.einsum("mk,mk->m", ab, ab), 0.0, 1.0)
    d2 = np.sum((pts[:, None, :] - (A[None] + t[..., None] * ab[None])) ** 2, axis=2)
    assert np.array_equal(distances_to_polylines(pts, [line]), np.sqrt(d2.min(axis=1)))


def test_resample_polyline_spacing_and_ends():
    p = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 5.0], [10.0, 5.0]])
    r = resample_polyline(p, 0.5)
    assert np.allclose(r[0], p[0]) and np.allclose(r[-1], p[-1])
    assert np.allclose(np.linalg.norm(np.diff(r, axis=0), axis=1), 0.5)
    assert distances_to_polylines(r, p).max() < 1e-12


def test_distances_to_polylines_exact():
    seg = np.array([[0.0, 0.0], [10.0, 0.0]])
    pts = np.array([[5.0, 2.0], [-3.0, 4.0], [12.0, 0.0]])
    assert np.allclose(distances_to_polylines(pts, [seg]), [2.0, 5.0, 2.0])
    assert np.allclose(distances_to_polylines(pts, [seg, np.array([[5.0, 2.5]])]), [0.5, 5.0, 2.0])


def test_coverage():
    demo = np.column_stack([np.linspace(0, 100, 201), np.zeros(201)])
    half = demo[demo[:, 0] <= 50.0] + [0.0, 1.0]  # ink along the first half, 1 mm off
    assert coverage(demo, [demo], 0.5) == 1.0
    assert coverage(demo, [half], 1.5) == pytest.approx(0.5 + 1.5 / 100 * np.sqrt(1 - (1 / 1.5) ** 2), abs=0.01)
    assert coverage(demo, [half], 0.9) == 0.0  # everything is 1 mm away: outside 0.9
    assert coverage(demo, [], 1.0) == 0.0


def test_ink_gaps_interior_and_ends():
    demo = np.column_stack([np.linspace(0, 100, 201), np.zeros(201)])
    ink = [demo[(demo[:, 0] >= 5) & (demo[:, 0] <= 40)], demo[(demo[:, 0] >= 52) & (demo[:, 0] <= 97)]]
    g = ink_gaps(demo, ink, tol=1.0)
    # a point is inked within 1 mm of the ink: the interior gap runs from 41 to 51 (10 mm between
    # the last and first inked reference points: 41 - 1 mm ... 51 + 1 mm edges -> 12 - 2*1 = 10)
    assert g.n_gaps == 1
    assert g.longest == pytest.approx(10.0, abs=0.3)
    assert g.start_miss == pytest.approx(4.0, abs=0.3)
    assert g.end_miss == pytest.approx(2.0, abs=0.3)
    full = ink_gaps(demo, [demo], tol=1.0)
    assert full.longest == 0.0 and full.n_gaps == 0 and full.start_miss == 0.0 and full.end_miss == 0.0
    none = ink_gaps(demo, [], tol=1.0)
    assert none.start_miss == pytest.approx(100.0) and none.n_gaps == 0


def test_planarity():
    t = np.linspace(0, 1, 101)
    p = np.column_stack([t * 0.1, 0.32 + 0.002 * np.sin(2 * np.pi * t), np.zeros_like(t)])
    r = planarity(p, [0, 0.32, 0], [0, 1, 0])
    assert r.mean_mm == pytest.approx(0.0, abs=1e-9)
    assert r.max_abs_mm == pytest.approx(2.0, abs=1e-3)
    assert r.peak_to_peak_mm == pytest.approx(4.0, abs=2e-3)
    assert r.rms_mm == pytest.approx(2.0 / np.sqrt(2), rel=0.02)
    front = planarity(p - [0, 0.003, 0], [0, 0.32, 0], [0, 2, 0], mask=t < 0.5)
    want = 2.0 * np.sin(2 * np.pi * t[t < 0.5]) - 3.0  # in front of the paper: negative
    assert front.n == 50 and front.mean_mm == pytest.approx(want.mean())
    assert front.max_abs_mm == pytest.approx(3.0) and front.peak_to_peak_mm == pytest.approx(np.ptp(want))


@pytest.mark.parametrize("bad", [np.zeros((0, 2)), np.zeros((3, 4)), np.full((3, 2), np.nan)])
def test_bad_curves_are_refused(bad):
    with pytest.raises(InvalidArgumentError):
        frechet_distance(bad, np.zeros((2, 2)))


def test_centreline_removes_sub_width_back_steps_and_keeps_the_shape():
    """A bump traced the way a brush's contact point moves: tiny back-steps (0.05 mm) along the way.
    Its centre line at 1 mm detail never steps back, has exactly the bump, at the same place, with
    the ends where they were, evenly spaced."""
    from shapeshaper.ct import analyze
    from shapeshaper.metrics import centreline

    t = np.linspace(0.0, 1.0, 1500)
    x = 60.0 * t - 30.0
    y = 20.0 * (1.0 - (x / 30.0) ** 2)
    p = np.column_stack([x, y])
    tangent = np.gradient(p, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    wobble = 0.05 * np.sign(np.sin(np.arange(len(t)) * 0.9))  # forward / back along the path
    jittered = p + wobble[:, None] * tangent
    line = centreline(jittered, 1.0)
    clean = analyze([line], y_up=True, units="mm")
    assert clean.types == ("E", "B", "E"), clean.types

    def back_steps(q):
        d = np.diff(q, axis=0)
        return int(np.sum(np.sum(d[1:] * d[:-1], axis=1) < 0))

    assert back_steps(jittered) > 100 and back_steps(line) == 0
    np.testing.assert_allclose(line[0], jittered[0])
    np.testing.assert_allclose(line[-1], jittered[-1])
    assert np.linalg.norm(clean.points[1].pos - np.array([0.0, 20.0])) < 0.3
    assert np.max(np.abs(np.diff(np.linalg.norm(np.diff(line, axis=0), axis=1)))) < 1e-4  # even spacing (0.5 mm)


def test_centreline_refuses_a_bad_scale():
    from shapeshaper.errors import InvalidArgumentError
    from shapeshaper.metrics import centreline

    with pytest.raises(InvalidArgumentError):
        centreline(np.array([[0.0, 0.0], [1.0, 0.0]]), 0.0)


def test_ink_breaks_measure_interruptions_not_offsets():
    plan = np.column_stack([np.linspace(0, 40, 81), np.zeros(81)])
    beside = plan + [0.0, 2.0]  # a continuous line of ink 2 mm beside the plan: no break
    assert ink_breaks(plan, [beside], max_offset=3.0).longest == 0.0
    assert ink_gaps(plan, [beside], tol=1.5).start_miss == pytest.approx(40.0)  # ink_gaps: all off the plan
    a = plan[plan[:, 0] <= 10] + [0.0, 1.0]  # ink broken between x = 10 and x = 15
    b = plan[plan[:, 0] >= 15] + [0.0, -1.0]
    r = ink_breaks(plan, [a, b], max_offset=3.0)
    assert r.n_gaps == 1 and r.longest == pytest.approx(5.0, abs=0.5)
    late = ink_breaks(plan, [plan[plan[:, 0] >= 4]], max_offset=3.0)  # the brush landed 4 mm late
    assert late.n_gaps == 0 and late.start_miss == pytest.approx(4.0, abs=0.5)
    far = ink_breaks(plan, [plan + [0.0, 5.0]], max_offset=3.0)  # ink elsewhere is no ink here
    assert far.start_miss == pytest.approx(40.0)
    with pytest.raises(InvalidArgumentError):
        ink_breaks(plan, [a], max_offset=0.0)


def test_ink_breaks_follow_their_own_branch_through_a_crossing():
    t = np.linspace(0, 2 * np.pi, 721)
    eight = np.column_stack([20 * np.sin(t), 20 * np.sin(t) * np.cos(t)])  # crosses itself at the origin
    assert ink_breaks(eight, [eight + [0.0, 0.8]], max_offset=3.0).n_gaps == 0  # continuous ink, offset
    pieces = [eight[t < 2.0], eight[t > 2.1]]  # two lines of ink: a break of ~1.5 mm, off the crossing
    r = ink_breaks(eight, pieces, max_offset=3.0)
    arc = 20 * 0.1 * np.hypot(np.cos(2.05), np.cos(4.1))  # |d(eight)/dt| times the missing 0.1 of t
    assert r.n_gaps == 1 and arc <= r.longest <= arc + 2 * 3.0 / 8  # up to a resampling step each side


def test_a_path_that_follows_its_line_forward_never_runs_back():
    x = np.linspace(0.0, 100.0, 101)
    line = np.column_stack([x, np.zeros_like(x)])
    assert len(backtracks(line[::3] + [0.0, 0.4], line)) == 0
    # where the line passes the same place twice, the part the path has reached is the one it is
    # measured against: the way out and the way back here run 0.5 mm apart, the path 0.3 mm off
    # the way out is nearer the way back, which runs the other way
    corners = np.array([[0.0, 0.0], [50.0, 0.0], [50.0, 60.0], [60.0, 60.0], [60.0, 0.5], [0.0, 0.5]])
    there_and_back = resample_polyline(corners, 0.5)
    assert len(backtracks(there_and_back + [0.0, 0.3], there_and_back)) == 0
    assert np.sum(backtracks(there_and_back + [0.0, 0.3], there_and_back, window=1.0)) > 40.0
    s = np.linspace(0.0, 2 * np.pi, 400)
    eight = np.column_stack([20 * np.sin(s), 20 * np.sin(s) * np.cos(s)])
    assert len(backtracks(eight[::3] + [0.2, 0.0], eight)) == 0


def test_a_hook_is_one_run_as_long_as_its_overshoot():
    x = np.linspace(0.0, 100.0, 101)
    line = np.column_stack([x, 2.0 * np.sin(x / 15.0)])
    over = np.column_stack([np.linspace(50.0, 51.5, 7)[1:], 2.0 * np.sin(np.linspace(50.0, 51.5, 7)[1:] / 15.0)])
    path = np.concatenate([line[:51], over, over[::-1][1:], line[50:]])  # past x = 50 by 1.5 and back
    runs = backtracks(path, line)
    back = float(np.sum(np.hypot(*np.diff(np.vstack([line[50], over]), axis=0).T)))  # the overshoot's arc
    assert len(runs) == 1 and runs[0] == pytest.approx(back, rel=1e-3)
    with pytest.raises(InvalidArgumentError):
        backtracks(np.array([[0.0, np.nan], [1.0, 0.0]]), line)


def _backtracks_by_every_segment(path, line, window):
    """The definition of :func:`backtracks`, searching every segment of the window in order."""
    sp = np.r_[0.0, np.cumsum(np.hypot(*np.diff(path, axis=0).T))]
    sq = np.r_[0.0, np.cumsum(np.hypot(*np.diff(line, axis=0).T))]
    runs, starts, run = [], [], 0.0
    for i in range(len(path) - 1):
        f = 0.5 * (sp[i] + sp[i + 1]) / sp[-1]
        mid = 0.5 * (path[i] + path[i + 1])
        best, along = np.inf, 0.0
        for j in range(len(line) - 1):
            if sq[j + 1] / sq[-1] < f - window and j < len(line) - 2 or sq[j] / sq[-1] > f + window:
                continue
            u = line[j + 1] - line[j]
            u2 = float(u @ u)
            if u2 <= 0.0:
                continue
            t = min(1.0, max(0.0, float((mid - line[j]) @ u) / u2))
            e = mid - (line[j] + t * u)
            if float(e @ e) < best:
                best, along = float(e @ e), float((path[i + 1] - path[i]) @ u) / np.sqrt(u2)
        if along < 0.0:
            if run == 0.0:
                starts.append(i)
            run -= along
        elif run > 0.0:
            runs.append(run)
            run = 0.0
    if run > 0.0:
        runs.append(run)
    return np.array(runs), np.array(starts, dtype=int)


@pytest.mark.parametrize("seed", range(6))
def test_backtracks_find_the_runs_a_search_of_every_segment_finds(seed):
    """The compiled search skips blocks of segments by their bounding boxes: the same runs and
    turning points as the definition, on noisy paths with hooks along lines that turn back, cross
    and repeat points (zero-length segments)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, 150)
    lines = [np.column_stack([30 * np.cos(6 * t), 20 * np.sin(4 * t)]),
             np.repeat(np.column_stack([60 * np.abs(t - 0.5), 40 * t]), 2, axis=0)]
    line = lines[seed % 2]
    s = np.sort(rng.uniform(0.0, 1.0, 400))
    k = np.linspace(0.0, 1.0, len(line))
    path = np.column_stack([np.interp(s, k, line[:, 0]), np.interp(s, k, line[:, 1])])
    path += rng.normal(scale=[0.05, 0.8, 2.0][seed % 3], size=path.shape)
    for window in (0.1, 0.25):
        runs, at = backtracks(path, line, window=window, starts=True)
        ref_runs, ref_at = _backtracks_by_every_segment(path, line, window)
        assert len(runs) > 0
        assert np.array_equal(at, ref_at)
        assert np.allclose(runs, ref_runs, rtol=1e-12, atol=1e-12)
