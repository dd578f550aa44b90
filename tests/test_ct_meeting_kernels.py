"""The meeting kernels agree with their definitions on random polylines."""

from __future__ import annotations

import math

import numpy as np

from shapeshaper.ct.meeting_kernels import coarse_matrices, reach_far


def _reach_far_by_definition(k, s, vx, vy, exc, away, meet, tip_k, tip_s, tip_x, tip_y):
    n = len(k)
    far = (k[:, None] != k[None, :]) | (exc > away)
    for i in range(n):
        for j in range(n):
            if i == j or k[i] != k[j]:
                continue
            lo, hi = min(s[i], s[j]), max(s[i], s[j])
            between = [c for c in range(len(tip_k)) if tip_k[c] == k[i] and lo <= tip_s[c] <= hi]
            if len(between) == 1:
                c = between[0]
                if exc[i, j] <= 1.25 * math.hypot(vx[i] - tip_x[c], vy[i] - tip_y[c]) + 2 * meet:
                    far[i, j] = False
    return far


def test_reach_far_is_its_definition():
    rng = np.random.default_rng(3)
    for _ in range(200):
        n_st = int(rng.integers(1, 4))
        k = np.concatenate([np.full(int(rng.integers(2, 40)), r) for r in range(n_st)]).astype(np.int64)
        s = np.zeros(len(k))
        for r in range(n_st):
            w = np.flatnonzero(k == r)
            s[w] = np.cumsum(rng.random(len(w)))
        vx, vy = np.cumsum(rng.normal(size=len(k))), np.cumsum(rng.normal(size=len(k)))
        first = np.array([np.flatnonzero(k == r)[0] for r in range(n_st)])
        last = np.array([np.flatnonzero(k == r)[-1] for r in range(n_st)])
        _, exc = coarse_matrices(vx, vy, first, last)
        nt = int(rng.integers(0, 6))
        tip_k = rng.integers(0, n_st, nt).astype(np.int64)
        # some tips exactly at a vertex's arc position
        tip_s = np.array([rng.choice(s[k == t]) if rng.random() < 0.3 else rng.random() * s[k == t].max()
                          for t in tip_k])
        tip_x, tip_y = 3 * rng.normal(size=nt), 3 * rng.normal(size=nt)
        away, meet = 3 * rng.random(), rng.random()
        args = (k, s, vx, vy, exc, away, meet, tip_k, tip_s, tip_x, tip_y)
        assert (reach_far(*args) == _reach_far_by_definition(*args)).all()
