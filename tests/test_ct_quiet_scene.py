"""A one-stroke drawing whose parts never come close gets the rows of far and exc its meeting
steps read without the (V, V) matrices, and they are the full computation's."""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.meeting_kernels import _far_pair, coarse_matrices, quiet_reach_rows, reach_close, reach_far


def _polyline(rng, n):
    """A random smooth-ish path of ``n`` vertices and its arc positions."""
    turn = np.cumsum(rng.normal(scale=0.35, size=n))
    step = 0.5 + rng.random(n)
    vx, vy = np.cumsum(step * np.cos(turn)), np.cumsum(step * np.sin(turn))
    s = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(vx), np.diff(vy)))))
    return vx, vy, s


def test_quiet_rows_are_the_full_ones():
    rng = np.random.default_rng(5)
    quiet_seen = loud_seen = 0
    for _ in range(300):
        n = int(rng.integers(3, 120))
        vx, vy, s = _polyline(rng, n)
        k = np.zeros(n, dtype=np.int64)
        nt = int(rng.integers(0, 4))
        tip_s = np.sort(rng.random(nt) * s[-1])
        tip_k = np.zeros(nt, dtype=np.int64)
        tip_x, tip_y = np.interp(tip_s, s, vx), np.interp(tip_s, s, vy)
        seg_len = float(np.hypot(np.diff(vx), np.diff(vy)).max())
        away, meet = float(rng.uniform(1.0, 8.0)), float(rng.uniform(0.2, 2.0))
        quiet, exc_q, far_q = quiet_reach_rows(k, s, vx, vy, away, meet, seg_len, tip_k, tip_s, tip_x, tip_y)
        d, exc = coarse_matrices(vx, vy, np.array([0]), np.array([n - 1]))
        far, close = reach_close(k, s, vx, vy, exc, d, away, meet, seg_len, tip_k, tip_s, tip_x, tip_y)
        assert quiet == (not close)
        if not quiet:
            loud_seen += 1
            continue
        quiet_seen += 1
        rows = {0, n - 1} | {int(np.abs(s - t).argmin()) for t in tip_s}
        for r in range(n):
            if r in rows:
                assert (exc_q[r] == exc[r]).all() and (far_q[r] == far[r]).all()
            else:
                assert not exc_q[r].any() and not far_q[r].any()
    assert quiet_seen > 30 and loud_seen > 30


def test_the_branches_of_a_narrow_cusp_leave_a_stroke_quiet():
    """A hairpin whose branches stay within a segment of each other well beyond ``away``: quiet
    only because the two branches of one cusp never meet; without the tip, loud."""
    rng = np.random.default_rng(8)
    seen = 0
    for _ in range(100):
        m = int(rng.integers(10, 40))
        gap = float(rng.uniform(0.05, 0.4))
        out = np.arange(m, dtype=float)
        vx = np.concatenate((out, out[::-1][1:]))
        vy = np.concatenate((np.zeros(m), gap * np.minimum(1.0, out[::-1][1:] / 3.0)))
        vx, vy = vx + rng.normal(scale=0.01, size=len(vx)), vy + rng.normal(scale=0.01, size=len(vy))
        n = len(vx)
        s = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(vx), np.diff(vy)))))
        k = np.zeros(n, dtype=np.int64)
        seg_len = float(np.hypot(np.diff(vx), np.diff(vy)).max())
        away, meet = float(rng.uniform(2.0, 5.0)), 0.5
        d, exc = coarse_matrices(vx, vy, np.array([0]), np.array([n - 1]))
        for tip in (np.array([s[m - 1]]), np.zeros(0)):
            tips = (np.zeros(len(tip), dtype=np.int64), tip, vx[m - 1 : m - 1 + len(tip)], vy[m - 1 : m - 1 + len(tip)])
            quiet, exc_q, far_q = quiet_reach_rows(k, s, vx, vy, away, meet, seg_len, *tips)
            far, close = reach_close(k, s, vx, vy, exc, d, away, meet, seg_len, *tips)
            assert quiet == (not close)
            assert quiet == bool(len(tip))
            if quiet:
                seen += 1
                for r in {0, n - 1, m - 1}:
                    assert (exc_q[r] == exc[r]).all() and (far_q[r] == far[r]).all()
    assert seen > 50


def test_far_of_one_pair_is_reach_far():
    rng = np.random.default_rng(12)
    for _ in range(60):
        n = int(rng.integers(3, 60))
        vx, vy, s = _polyline(rng, n)
        k = np.zeros(n, dtype=np.int64)
        nt = int(rng.integers(0, 5))
        # some tips exactly at a vertex's arc position
        tip_s = np.sort([rng.choice(s) if rng.random() < 0.3 else rng.random() * s[-1] for _ in range(nt)])
        tip_k = np.zeros(nt, dtype=np.int64)
        tip_x, tip_y = np.interp(tip_s, s, vx), np.interp(tip_s, s, vy)
        away, meet = float(rng.uniform(0.5, 6.0)), float(rng.uniform(0.2, 2.0))
        _, exc = coarse_matrices(vx, vy, np.array([0]), np.array([n - 1]))
        far = reach_far(k, s, vx, vy, exc, away, meet, tip_k, tip_s, tip_x, tip_y)
        for i in range(n):
            for j in range(n):
                assert _far_pair(i, j, exc[i, j], k, s, vx, vy, away, meet, tip_k, tip_s, tip_x, tip_y) == far[i, j]
