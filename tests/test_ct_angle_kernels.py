"""The kernels of the meeting angle and of the vertex at an arc point agree with the numpy they
replace on random curves."""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.kernels import chord_cos_pair_kernel
from shapeshaper.ct.meeting_kernels import nearest_arc_vertex


def _chord(s, q, s0, s1):
    return np.array([np.interp(s1, s, q[:, c]) - np.interp(s0, s, q[:, c]) for c in range(2)])


def test_chord_cos_pair_is_the_numpy_cosine():
    rng = np.random.default_rng(5)
    for _ in range(500):
        curves = []
        for _c in range(2):
            n = int(rng.integers(1, 60))
            s = np.cumsum(rng.random(n)) * 10 ** rng.uniform(-2, 2)
            q = np.cumsum(rng.normal(size=(n, 2)), axis=0)
            if rng.random() < 0.1:  # a curve standing still: a zero chord
                q[:] = q[0]
            a = rng.uniform(-0.2, 1.2) * s[-1]
            curves.append((s, q, a, a + rng.uniform(0, 0.5) * s[-1]))
        (s1, q1, a1, b1), (s2, q2, a2, b2) = curves
        t1, t2 = _chord(s1, q1, a1, b1), _chord(s2, q2, a2, b2)
        want = abs(float(t1 @ t2)) / max(float(np.hypot(*t1) * np.hypot(*t2)), 1e-300)
        assert chord_cos_pair_kernel(s1, q1, a1, b1, s2, q2, a2, b2) == want


def test_nearest_arc_vertex_is_the_first_argmin():
    rng = np.random.default_rng(6)
    for _ in range(500):
        n = int(rng.integers(1, 50))
        s = np.cumsum(rng.integers(0, 3, n)).astype(float)  # repeated arc positions: ties
        v0 = int(rng.integers(0, n))
        v1 = int(rng.integers(v0, n))
        s_val = float(rng.uniform(-1, s[-1] + 1)) if rng.random() < 0.7 else float(s[v0] + 0.5)
        want = v0 + int(np.abs(s[v0 : v1 + 1] - s_val).argmin())
        assert nearest_arc_vertex(s, v0, v1, s_val) == want
