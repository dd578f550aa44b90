"""Numba kernels of where parts of a drawing meet: the coarse polyline's distances and
excursions, which of its parts can meet, the nearest segment to a point.

As :mod:`shapeshaper.ct.kernels`: each computes exactly what the numpy code it replaces computed
(bit-identical critical points, ``tests/test_ct_golden.py``); compiled with ``cache=True``.
Lengths are in the input's units.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["coarse_matrices", "reach_far", "cusp_branches", "nearest_segment", "nearest_segments", "segment_hits"]


@njit(cache=True)
def coarse_matrices(vx, vy, first, last):
    """Distances ``d`` (V, V) between the coarse vertices and the excursions ``exc`` (V, V): for
    two vertices of one stroke (runs ``first[r] .. last[r]``), the farthest the path between them
    goes from the first; zero across strokes."""
    n = vx.shape[0]
    d = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            dx = vx[i] - vx[j]
            dy = vy[i] - vy[j]
            d[i, j] = math.sqrt(dx * dx + dy * dy)
    exc = np.zeros((n, n))
    for r in range(first.shape[0]):
        a0 = first[r]
        a1 = last[r] + 1
        for i in range(a0, a1):
            run = 0.0
            for j in range(i, a1):
                if d[i, j] > run:
                    run = d[i, j]
                exc[i, j] = run
            run = 0.0
            for j in range(i, a0 - 1, -1):
                if d[i, j] > run:
                    run = d[i, j]
                exc[i, j] = run
    return d, exc


@njit(cache=True)
def reach_far(k, exc, away):
    """``far[v, w]`` before the cusp exception: across strokes, or the path went beyond ``away``."""
    n = k.shape[0]
    far = np.empty((n, n), dtype=np.bool_)
    for i in range(n):
        for j in range(n):
            far[i, j] = k[i] != k[j] or exc[i, j] > away
    return far


@njit(cache=True)
def cusp_branches(far, k, s, vx, vy, exc, meet, tip_k, tip_s, tip_x, tip_y):
    """Clears ``far[v, w]`` (in place) where ``v`` and ``w`` are the two branches of one cusp:
    they lie on either side of exactly one cusp tip of their stroke (tips ``tip_k``, at arc
    position ``tip_s``, at ``(tip_x, tip_y)``) and the path between them goes no farther from
    ``v`` than 1.25 times its distance to some such tip plus 2 ``meet``."""
    n = k.shape[0]
    n_between = np.zeros((n, n), dtype=np.int8)
    branch = np.zeros((n, n), dtype=np.bool_)
    dv = np.empty(n)
    side = np.empty(n)
    for c in range(tip_k.shape[0]):
        kc = tip_k[c]
        for i in range(n):
            ds = s[i] - tip_s[c]
            side[i] = 1.0 if ds > 0 else (-1.0 if ds < 0 else 0.0)
            dv[i] = math.hypot(vx[i] - tip_x[c], vy[i] - tip_y[c])
        for i in range(n):
            if k[i] != kc:
                continue
            lim = 1.25 * dv[i] + 2 * meet
            for j in range(n):
                if k[j] != kc or side[i] * side[j] > 0:
                    continue
                n_between[i, j] += 1
                if exc[i, j] <= lim:
                    branch[i, j] = True
    for i in range(n):
        for j in range(n):
            if branch[i, j] and n_between[i, j] == 1:
                far[i, j] = False


@njit(cache=True)
def nearest_segment(px, py, ax, ay, bx, by, ok):
    """Of the segments ``a -> b`` where ``ok``, the one nearest to the point ``(px, py)``: its index
    (-1 if none), the distance and the segment parameter of the nearest point (as
    :func:`~shapeshaper.ct.coarse.point_segment_distance` computes them; the first of equals)."""
    best = math.inf
    jb = -1
    tb = 0.0
    for j in range(ax.shape[0]):
        if not ok[j]:
            continue
        abx = bx[j] - ax[j]
        aby = by[j] - ay[j]
        ll = abx * abx + aby * aby
        inv = 1.0 / (ll if ll > 0 else 1.0)
        apx = px - ax[j]
        apy = py - ay[j]
        t = (apx * abx + apy * aby) * inv
        t = min(max(t, 0.0), 1.0)
        dx = apx - t * abx
        dy = apy - t * aby
        d = math.sqrt(dx * dx + dy * dy)
        if d < best:
            best = d
            jb = j
            tb = t
    return jb, best, tb


@njit(cache=True)
def nearest_segments(px, py, ax, ay, bx, by, ok):
    """:func:`nearest_segment` for every point ``(px[r], py[r])`` over the segments where
    ``ok[r]``: arrays of the index (-1 if none), distance and segment parameter."""
    n = px.shape[0]
    jb = np.empty(n, dtype=np.int64)
    db = np.empty(n)
    tb = np.empty(n)
    for r in range(n):
        jb[r], db[r], tb[r] = nearest_segment(px[r], py[r], ax, ay, bx, by, ok[r])
    return jb, db, tb


@njit(cache=True)
def segment_hits(ax, ay, bx, by, seg_v, far):
    """Every crossing of two segments ``a -> b`` (``i < j``, in that order) that ``far`` lets meet
    (``far[seg_v[i], seg_v[j]]``): arrays ``(i, j, t, u)``, ``t`` and ``u`` in [0, 1) the crossing's
    parameter on each segment."""
    n = ax.shape[0]
    cap = 16
    hi_ = np.empty(cap, dtype=np.int64)
    hj = np.empty(cap, dtype=np.int64)
    ht = np.empty(cap)
    hu = np.empty(cap)
    m = 0
    for i in range(n):
        x_lo_i = min(ax[i], bx[i])
        x_hi_i = max(ax[i], bx[i])
        y_lo_i = min(ay[i], by[i])
        y_hi_i = max(ay[i], by[i])
        for j in range(i + 1, n):
            if not far[seg_v[i], seg_v[j]]:
                continue
            if not (x_lo_i <= max(ax[j], bx[j]) and min(ax[j], bx[j]) <= x_hi_i):
                continue
            if not (y_lo_i <= max(ay[j], by[j]) and min(ay[j], by[j]) <= y_hi_i):
                continue
            rx = bx[i] - ax[i]
            ry = by[i] - ay[i]
            sx = bx[j] - ax[j]
            sy = by[j] - ay[j]
            den = rx * sy - ry * sx
            if den == 0:
                continue
            qx = ax[j] - ax[i]
            qy = ay[j] - ay[i]
            t = (qx * sy - qy * sx) / den
            u = (qx * ry - qy * rx) / den
            if not (t >= 0 and t < 1 and u >= 0 and u < 1):
                continue
            if m == cap:
                cap *= 2
                hi_ = np.concatenate((hi_, np.empty(m, dtype=np.int64)))
                hj = np.concatenate((hj, np.empty(m, dtype=np.int64)))
                ht = np.concatenate((ht, np.empty(m)))
                hu = np.concatenate((hu, np.empty(m)))
            hi_[m] = i
            hj[m] = j
            ht[m] = t
            hu[m] = u
            m += 1
    return hi_[:m].copy(), hj[:m].copy(), ht[:m].copy(), hu[:m].copy()
