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

__all__ = [
    "coarse_vertices",
    "coarse_segments",
    "coarse_matrices",
    "coarse_polyline_kernel",
    "reach_far",
    "any_close",
    "reach_close",
    "quiet_reach_rows",
    "lone_stroke_kernel",
    "nearest_arc_vertex",
    "nearest_segment",
    "nearest_segment_below",
    "nearest_segments_below",
    "nearest_nonlocal_segments",
    "nearest_segments",
    "touch_candidates",
    "segment_hits",
]


@njit(cache=True)
def coarse_vertices(q, s, stride):
    """Every ``stride``-th point of a stroke's points ``q`` (n >= 1, 2) at arc positions ``s``,
    and its last point: ``(sel, v, vs)``, the indices, points and arc positions."""
    m = q.shape[0]
    cnt = (m - 1) // stride + 1
    extra = 1 if (cnt - 1) * stride != m - 1 else 0
    sel = np.empty(cnt + extra, dtype=np.int64)
    for r in range(cnt):
        sel[r] = r * stride
    if extra:
        sel[cnt] = m - 1
    nv = cnt + extra
    v = np.empty((nv, 2))
    vs = np.empty(nv)
    for r in range(nv):
        v[r, 0] = q[sel[r], 0]
        v[r, 1] = q[sel[r], 1]
        vs[r] = s[sel[r]]
    return sel, v, vs


@njit(cache=True)
def coarse_segments(v, s, k):
    """The segments between consecutive vertices ``v`` of one stroke (``k``: stroke of each, at
    arc positions ``s``): ``(seg_v, a, b, sk, s0, s1, seg_len)``, the first vertex of each, its
    ends, stroke and ends' arc positions, and the longest segment's length (0 if none)."""
    n = v.shape[0]
    cnt = 0
    for i in range(n - 1):
        if k[i + 1] == k[i]:
            cnt += 1
    seg = np.empty(cnt, dtype=np.int64)
    a = np.empty((cnt, 2))
    b = np.empty((cnt, 2))
    sk = np.empty(cnt, dtype=k.dtype)
    s0 = np.empty(cnt)
    s1 = np.empty(cnt)
    longest = 0.0
    j = 0
    for i in range(n - 1):
        if k[i + 1] == k[i]:
            seg[j] = i
            a[j, 0] = v[i, 0]
            a[j, 1] = v[i, 1]
            b[j, 0] = v[i + 1, 0]
            b[j, 1] = v[i + 1, 1]
            sk[j] = k[i]
            s0[j] = s[i]
            s1[j] = s[i + 1]
            d = math.hypot(v[i + 1, 0] - v[i, 0], v[i + 1, 1] - v[i, 1])
            if j == 0 or d > longest:
                longest = d
            j += 1
    return seg, a, b, sk, s0, s1, longest


@njit(cache=True)
def _excursions4(d, exc, i, a0, a1):
    """Rows ``i .. i + 3`` of the excursions of :func:`coarse_matrices` (of the stroke whose
    vertices are ``a0 .. a1 - 1``): the running maximum of each row of ``d`` from its own vertex
    on and back, the four rows' running maxima side by side (independent, so they overlap)."""
    i1, i2, i3 = i + 1, i + 2, i + 3
    # on: each row starts at its own vertex
    r0 = r1 = r2 = r3 = 0.0
    for j in range(i, i3):
        if j >= i:
            v = d[i, j]
            r0 = v if v > r0 else r0
            exc[i, j] = r0
        if j >= i1:
            v = d[i1, j]
            r1 = v if v > r1 else r1
            exc[i1, j] = r1
        if j >= i2:
            v = d[i2, j]
            r2 = v if v > r2 else r2
            exc[i2, j] = r2
    for j in range(i3, a1):
        v = d[i, j]
        r0 = v if v > r0 else r0
        exc[i, j] = r0
        v = d[i1, j]
        r1 = v if v > r1 else r1
        exc[i1, j] = r1
        v = d[i2, j]
        r2 = v if v > r2 else r2
        exc[i2, j] = r2
        v = d[i3, j]
        r3 = v if v > r3 else r3
        exc[i3, j] = r3
    # back: row i + 3 starts first
    r0 = r1 = r2 = r3 = 0.0
    for j in range(i3, i, -1):
        if j <= i3:
            v = d[i3, j]
            r3 = v if v > r3 else r3
            exc[i3, j] = r3
        if j <= i2:
            v = d[i2, j]
            r2 = v if v > r2 else r2
            exc[i2, j] = r2
        if j <= i1:
            v = d[i1, j]
            r1 = v if v > r1 else r1
            exc[i1, j] = r1
    for j in range(i, a0 - 1, -1):
        v = d[i, j]
        r0 = v if v > r0 else r0
        exc[i, j] = r0
        v = d[i1, j]
        r1 = v if v > r1 else r1
        exc[i1, j] = r1
        v = d[i2, j]
        r2 = v if v > r2 else r2
        exc[i2, j] = r2
        v = d[i3, j]
        r3 = v if v > r3 else r3
        exc[i3, j] = r3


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
        rest = a0
        while rest + 4 <= a1:
            _excursions4(d, exc, rest, a0, a1)
            rest += 4
        for i in range(rest, a1):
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
def coarse_polyline_kernel(q, s, starts, strides, ks):
    """The vertices and segments of the :class:`~shapeshaper.ct.coarse.CoarsePolyline` of
    strokes ``ks`` whose points ``q`` (n, 2) at arc positions ``s`` are rows ``starts[r] ..
    starts[r + 1] - 1``, every ``strides[r]``-th point kept (:func:`coarse_vertices`,
    :func:`coarse_segments`).

    Returns ``(fv, fs, ints, seg_len)``, packed (one array boxed for Python is dearer than its
    views): ``fv`` (3, V), the vertices' coordinates and arc positions; ``fs`` (6, S), the
    segments' ends ``ax, ay, bx, by`` and their arc positions ``s0, s1``; ``ints``, the vertices'
    strokes (V), :func:`coarse_segments`' ``seg_v`` and ``sk`` (S each), and each run's first and
    last vertex (R each), one after the other; and the longest segment's length (the distances
    and excursions are :func:`coarse_matrices`')."""
    n_runs = ks.shape[0]
    counts = np.empty(n_runs, dtype=np.int64)
    total = 0
    for r in range(n_runs):
        m = starts[r + 1] - starts[r]
        cnt = (m - 1) // strides[r] + 1
        counts[r] = cnt + (1 if (cnt - 1) * strides[r] != m - 1 else 0)
        total += counts[r]
    v = np.empty((total, 2))
    vs = np.empty(total)
    vk = np.empty(total, dtype=np.int64)
    first = np.empty(n_runs, dtype=np.int64)
    last = np.empty(n_runs, dtype=np.int64)
    at = 0
    for r in range(n_runs):
        _, vr, sr = coarse_vertices(q[starts[r] : starts[r + 1]], s[starts[r] : starts[r + 1]], strides[r])
        first[r] = at
        last[r] = at + counts[r] - 1
        for i in range(counts[r]):
            v[at + i, 0] = vr[i, 0]
            v[at + i, 1] = vr[i, 1]
            vs[at + i] = sr[i]
            vk[at + i] = ks[r]
        at += counts[r]
    seg_v, a, b, sk, s0, s1, seg_len = coarse_segments(v, vs, vk)
    fv = np.empty((3, total))
    fv[0] = v[:, 0]
    fv[1] = v[:, 1]
    fv[2] = vs
    n_seg = seg_v.shape[0]
    fs = np.empty((6, n_seg))
    fs[0] = a[:, 0]
    fs[1] = a[:, 1]
    fs[2] = b[:, 0]
    fs[3] = b[:, 1]
    fs[4] = s0
    fs[5] = s1
    ints = np.empty(total + 2 * n_seg + 2 * n_runs, dtype=np.int64)
    ints[:total] = vk
    ints[total : total + n_seg] = seg_v
    ints[total + n_seg : total + 2 * n_seg] = sk
    ints[total + 2 * n_seg : total + 2 * n_seg + n_runs] = first
    ints[total + 2 * n_seg + n_runs :] = last
    return fv, fs, ints, seg_len


@njit(cache=True)
def reach_far(k, s, vx, vy, exc, away, meet, tip_k, tip_s, tip_x, tip_y):
    """``far[v, w]``: can coarse vertex ``v`` meet the segment starting at vertex ``w``? Vertices
    ``(vx, vy)`` of strokes ``k`` (each stroke's vertices consecutive, arc positions ``s`` increasing) can meet
    across strokes, or within one where the path went beyond ``away`` (``exc``: the excursions),
    except for the two branches of one cusp: exactly one cusp tip of their stroke lies between
    them (tips ``tip_k``, at arc position ``tip_s``, at ``(tip_x, tip_y)``; a tip at either
    vertex's arc position counts), and the path between them goes no farther from ``v`` than 1.25
    times its distance to that tip plus 2 ``meet``.

    The tips between two vertices are counted modulo 256 (an 8-bit counter); with fewer than 256
    tips that count is exact, and along the path from ``v`` the one tip is the first one passed,
    so only the vertices from the first tip to the second are looked at."""
    n = k.shape[0]
    nt = tip_k.shape[0]
    far = np.empty((n, n), dtype=np.bool_)
    for i in range(n):
        for j in range(n):
            far[i, j] = (k[i] != k[j]) | (exc[i, j] > away)
    if nt == 0:
        return far
    if nt >= 256:
        _cusp_branches_mod256(far, k, s, vx, vy, exc, meet, tip_k, tip_s, tip_x, tip_y)
        return far
    before, upto = _tips_passed(k, s, tip_k, tip_s)
    j0 = 0
    j1 = -1
    for i in range(n):
        if i > j1:  # the vertices j0 .. j1 of this stroke
            j0 = i
            j1 = i
            while j1 + 1 < n and k[j1 + 1] == k[i]:
                j1 += 1
        _cusp_branches_row(far[i], exc[i], i, j0, j1, k, s, vx, vy, meet, tip_k, tip_s, tip_x, tip_y, before, upto)
    return far


@njit(cache=True)
def _tips_passed(k, s, tip_k, tip_s):
    """Per vertex (of strokes ``k`` at arc positions ``s``): the tips of its stroke before its arc
    position, and up to it, ``(before, upto)``."""
    n = k.shape[0]
    before = np.zeros(n, dtype=np.int64)
    upto = np.zeros(n, dtype=np.int64)
    for i in range(n):
        for c in range(tip_k.shape[0]):
            if tip_k[c] == k[i]:
                if tip_s[c] < s[i]:
                    before[i] += 1
                if tip_s[c] <= s[i]:
                    upto[i] += 1
    return before, upto


@njit(cache=True, inline="always")
def _branch_reach(vx, vy, i, tip_x, tip_y, c, meet):
    """How far the path from vertex ``i`` may go and still be on a branch of the cusp whose tip
    is ``c`` (:func:`reach_far`'s exception): 1.25 times the vertex's distance from the tip plus
    2 ``meet``, input units."""
    return 1.25 * math.hypot(vx[i] - tip_x[c], vy[i] - tip_y[c]) + 2 * meet


@njit(cache=True)
def _cusp_branches_row(far_row, exc_row, i, j0, j1, k, s, vx, vy, meet, tip_k, tip_s, tip_x, tip_y, before, upto):
    """The cusp exception of :func:`reach_far` (fewer than 256 tips) in row ``i`` (a vertex of
    the stroke whose vertices are ``j0 .. j1``): clears ``far_row`` over the branch beyond the
    first tip passed each way (``exc_row``: the excursions from ``i``; ``before``, ``upto``:
    :func:`_tips_passed`)."""
    nt = tip_k.shape[0]
    # the first tip passed going on (the nearest at or after s[i]) and going back
    cf = -1
    cb = -1
    for c in range(nt):
        if tip_k[c] != k[i]:
            continue
        if tip_s[c] >= s[i] and (cf < 0 or tip_s[c] < tip_s[cf]):
            cf = c
        if tip_s[c] <= s[i] and (cb < 0 or tip_s[c] > tip_s[cb]):
            cb = c
    if cf >= 0:
        lim = _branch_reach(vx, vy, i, tip_x, tip_y, cf, meet)
        # no tip lies between v and the vertices before the first one at or past the tip
        lo, hi = i + 1, j1 + 1
        while lo < hi:
            mid = (lo + hi) // 2
            if s[mid] < tip_s[cf]:
                lo = mid + 1
            else:
                hi = mid
        # past the tip every vertex has exactly that one tip between it and v until the first
        # one past a second tip or beyond the limit (both only grow along the path): the
        # branch is the run up to there
        a, b = lo, j1 + 1
        while a < b:
            mid = (a + b) // 2
            if upto[mid] - before[i] > 1 or exc_row[mid] > lim:
                b = mid
            else:
                a = mid + 1
        far_row[lo:a] = False
    if cb >= 0:
        lim = _branch_reach(vx, vy, i, tip_x, tip_y, cb, meet)
        lo, hi = j0, i  # the first vertex before v past the tip (going back) is lo - 1
        while lo < hi:
            mid = (lo + hi) // 2
            if s[mid] <= tip_s[cb]:
                lo = mid + 1
            else:
                hi = mid
        # the same going back from lo - 1: a is the last vertex at or beyond the first break
        a, b = j0 - 1, lo - 1
        while a < b:
            mid = (a + b + 1) // 2
            if upto[i] - before[mid] > 1 or exc_row[mid] > lim:
                a = mid
            else:
                b = mid - 1
        far_row[a + 1 : lo] = False


@njit(cache=True)
def _cusp_branches_mod256(far, k, s, vx, vy, exc, meet, tip_k, tip_s, tip_x, tip_y):
    """The cusp exception of :func:`reach_far` by every tip for every pair of vertices (the
    count of tips between kept in 8 bits), clearing ``far`` in place."""
    n = k.shape[0]
    n_between = np.zeros((n, n), dtype=np.int8)
    branch = np.zeros((n, n), dtype=np.bool_)
    side = np.empty(n)
    for c in range(tip_k.shape[0]):
        kc = tip_k[c]
        for i in range(n):
            ds = s[i] - tip_s[c]
            side[i] = 1.0 if ds > 0 else (-1.0 if ds < 0 else 0.0)
        for i in range(n):
            if k[i] != kc:
                continue
            lim = _branch_reach(vx, vy, i, tip_x, tip_y, c, meet)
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
def any_close(far, d, reach):
    """Whether any ``far[v, w]`` has ``d[v, w] <= reach`` (row by row, each row whole: the test
    of a row vectorises)."""
    n, m = far.shape
    for i in range(n):
        hit = False
        for j in range(m):
            hit |= far[i, j] & (d[i, j] <= reach)
        if hit:
            return True
    return False


@njit(cache=True)
def reach_close(k, s, vx, vy, exc, d, away, meet, seg_len, tip_k, tip_s, tip_x, tip_y):
    """:func:`reach_far` and whether any pair it lets meet is within ``1.01 max(meet, seg_len)``
    (:func:`any_close` of the distances ``d``): ``(far, close_any)``."""
    far = reach_far(k, s, vx, vy, exc, away, meet, tip_k, tip_s, tip_x, tip_y)
    reach = (meet if meet >= seg_len else seg_len) * 1.01
    return far, any_close(far, d, reach)


@njit(cache=True, inline="always")
def _vertex_distance(vx, vy, i, j):
    """``d[i, j]`` of :func:`coarse_matrices`, computed as it computes it."""
    dx = vx[i] - vx[j]
    dy = vy[i] - vy[j]
    return math.sqrt(dx * dx + dy * dy)


@njit(cache=True)
def _excursion_row(exc_row, vx, vy, i, a0, a1):
    """Row ``i`` of :func:`coarse_matrices`' excursions (a vertex of the stroke whose vertices are
    ``a0 .. a1 - 1``): the running maximum of the distances from ``i`` going on and going back."""
    run = 0.0
    for j in range(i, a1):
        v = _vertex_distance(vx, vy, i, j)
        run = v if v > run else run
        exc_row[j] = run
    run = 0.0
    for j in range(i, a0 - 1, -1):
        v = _vertex_distance(vx, vy, i, j)
        run = v if v > run else run
        exc_row[j] = run


@njit(cache=True)
def _far_pair(i, j, exc_ij, k, s, vx, vy, away, meet, tip_k, tip_s, tip_x, tip_y):
    """``far[i, j]`` of :func:`reach_far` for two vertices of one stroke (fewer than 256 tips),
    by its definition: the path between them went beyond ``away`` (``exc_ij``: its excursion
    from ``i``) and they are not the two branches of one cusp."""
    if not exc_ij > away:
        return False
    lo = s[i] if s[i] < s[j] else s[j]
    hi = s[j] if s[i] < s[j] else s[i]
    c1 = -1
    between = 0
    for c in range(tip_s.shape[0]):
        if tip_k[c] == k[i] and lo <= tip_s[c] <= hi:
            between += 1
            c1 = c
    if between != 1:
        return True
    return not exc_ij <= _branch_reach(vx, vy, i, tip_x, tip_y, c1, meet)


@njit(cache=True)
def _stored_excursion_row(store, slot, used, v, vx, vy):
    """:func:`_excursion_row` of vertex ``v`` of a drawing of one stroke, into the next free row
    of ``store`` (grown as needed; ``slot[v]`` set to it): ``(store, used)``, the rows in use."""
    if used == store.shape[0]:
        grown = np.empty((2 * used, store.shape[1]))
        grown[:used] = store
        store = grown
    _excursion_row(store[used], vx, vy, v, 0, vx.shape[0])
    slot[v] = used
    return store, used + 1


@njit(cache=True)
def quiet_reach_rows(k, s, vx, vy, away, meet, seg_len, tip_k, tip_s, tip_x, tip_y, want_exc=True):
    """:func:`reach_close` of a drawing of one stroke, without its (V, V) matrices where it can
    tell that no two parts come close (``close_any`` false).

    A pair of vertices within ``1.01 max(meet, seg_len)`` can meet only if the path between them
    went beyond ``away`` and they are not the two branches of one cusp (:func:`reach_far`); it
    cannot where the polyline between them is shorter than that (with a margin of 1e-6 far beyond
    any rounding), and elsewhere their excursions and the tips between them tell
    (:func:`_far_pair`). Where one could, or for 256 tips or more, or lengths whose squares
    could underflow or overflow, it hands the question back (``quiet`` false, nothing else
    computed).

    Returns ``(quiet, exc, far)``: ``exc`` (:func:`coarse_matrices`) and ``far``
    (:func:`reach_far`) in the rows the meeting steps of such a drawing read, the stroke's ends
    and the vertex nearest each tip's arc position (the first of equals), and zero (nothing can
    meet) in every other row; without ``want_exc``, ``exc`` is empty (the rows are kept only while
    they are needed)."""
    n = k.shape[0]
    nt = tip_k.shape[0]
    reach = (meet if meet >= seg_len else seg_len) * 1.01
    empty_f = np.zeros((0, 0))
    empty_b = np.zeros((0, 0), dtype=np.bool_)
    if nt >= 256 or not (1e-100 < reach < 1e100) or not (1e-100 < away < 1e100):
        return False, empty_f, empty_b
    r2 = reach * reach * (1.0 + 1e-6)
    short = away * (1.0 - 1e-6)
    arc = np.empty(n)
    arc[0] = 0.0
    for i in range(1, n):
        arc[i] = arc[i - 1] + _vertex_distance(vx, vy, i, i - 1)
    # the excursion rows computed, slot[v] the one of vertex v (-1: none yet)
    store = np.empty((8, n))
    slot = np.full(n, -1, dtype=np.int64)
    used = 0
    j0 = 0
    for i in range(n):
        # the arc only grows along the path: the vertices farther along it than short form a suffix
        j0 = max(j0, i + 1)
        while j0 < n and arc[j0] - arc[i] <= short:
            j0 += 1
        xi = vx[i]
        yi = vy[i]
        # over slices from 0: the loop vectorises
        xs = vx[j0:]
        ys = vy[j0:]
        near = 0
        for j in range(xs.shape[0]):
            dx = xi - xs[j]
            dy = yi - ys[j]
            near += dx * dx + dy * dy <= r2
        if near == 0:
            continue
        for j in range(j0, n):
            dx = xi - vx[j]
            dy = yi - vy[j]
            if dx * dx + dy * dy > r2 or _vertex_distance(vx, vy, i, j) > reach:
                continue
            for v in (i, j):
                if slot[v] < 0:
                    store, used = _stored_excursion_row(store, slot, used, v, vx, vy)
            if _far_pair(i, j, store[slot[i], j], k, s, vx, vy, away, meet, tip_k, tip_s, tip_x, tip_y) or _far_pair(
                    j, i, store[slot[j], i], k, s, vx, vy, away, meet, tip_k, tip_s, tip_x, tip_y):
                return False, empty_f, empty_b
    rows = np.empty(2 + nt, dtype=np.int64)
    rows[0] = 0
    rows[1] = n - 1
    for c in range(nt):
        v = 0
        best = math.inf
        for w in range(n):
            dd = abs(s[w] - tip_s[c])
            if dd < best:
                best = dd
                v = w
        rows[2 + c] = v
    far = np.zeros((n, n), dtype=np.bool_)
    before, upto = _tips_passed(k, s, tip_k, tip_s)
    for r in range(rows.shape[0]):
        i = rows[r]
        if slot[i] < 0:
            store, used = _stored_excursion_row(store, slot, used, i, vx, vy)
        row = store[slot[i]]
        for j in range(n):
            far[i, j] = row[j] > away
        if nt:
            _cusp_branches_row(far[i], row, i, 0, n - 1, k, s, vx, vy, meet, tip_k, tip_s, tip_x, tip_y, before, upto)
    if not want_exc:
        return True, empty_f, far
    # the rows of vertices whose excursions were only needed to decide: as every other row
    exc = np.zeros((n, n))
    for r in range(rows.shape[0]):
        exc[rows[r]] = store[slot[rows[r]]]
    return True, exc, far


@njit(cache=True)
def nearest_arc_vertex(s, v0, v1, s_val):
    """Of the coarse vertices ``v0 .. v1`` (arc positions ``s``), the one whose arc position is
    nearest to ``s_val`` (the first of equals)."""
    v = v0
    best = math.inf
    for w in range(v0, v1 + 1):
        dd = abs(s[w] - s_val)
        if dd < best:
            best = dd
            v = w
    return v


@njit(cache=True, inline="always")
def _point_segment(px, py, ax, ay, bx, by, j):
    """Distance from ``(px, py)`` to segment ``j`` (``a -> b``) and the parameter of its nearest
    point, as :func:`~shapeshaper.ct.coarse.point_segment_distance` computes them."""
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
    return d, t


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
        d, t = _point_segment(px, py, ax, ay, bx, by, j)
        if d < best:
            best = d
            jb = j
            tb = t
    return jb, best, tb


@njit(cache=True)
def nearest_segment_below(px, py, ax, ay, bx, by, ok, lim):
    """:func:`nearest_segment` over the segments where ``ok`` whose distance is below their
    ``lim``: index (-1 if none), distance and segment parameter."""
    best = math.inf
    jb = -1
    tb = 0.0
    for j in range(ax.shape[0]):
        if not ok[j]:
            continue
        d, t = _point_segment(px, py, ax, ay, bx, by, j)
        if d < lim[j] and d < best:
            best = d
            jb = j
            tb = t
    return jb, best, tb


@njit(cache=True)
def nearest_segments_below(px, py, vs, far, seg_v, ax, ay, bx, by, lim):
    """:func:`nearest_segment_below` for every point ``(px[r], py[r])`` at coarse vertex ``vs[r]``
    over the segments (first vertices ``seg_v``) that ``far`` lets that vertex meet: the indices
    (-1 if none), and the distances and segment parameters as the rows of one (2, n) array."""
    n = px.shape[0]
    jb = np.empty(n, dtype=np.int64)
    dt = np.empty((2, n))
    ok = np.empty(seg_v.shape[0], dtype=np.bool_)
    for r in range(n):
        for j in range(seg_v.shape[0]):
            ok[j] = far[vs[r], seg_v[j]]
        jb[r], dt[0, r], dt[1, r] = nearest_segment_below(px[r], py[r], ax, ay, bx, by, ok, lim)
    return jb, dt


@njit(cache=True)
def nearest_nonlocal_segments(s, v0s, v1s, s_at, px, py, far, seg_v, ax, ay, bx, by):
    """For each point ``(px[r], py[r])`` of a stroke whose vertices are ``v0s[r] .. v1s[r]``, seen
    from the vertex of that stroke nearest to arc position ``s_at[r]`` (``s``: the vertices' arc
    positions; the first of equals), :func:`nearest_segment` over the segments (first vertices
    ``seg_v``) that ``far`` lets that vertex meet: the indices (-1 if none), and the distances and
    segment parameters as the rows of one (2, n) array."""
    n = s_at.shape[0]
    jb = np.empty(n, dtype=np.int64)
    dt = np.empty((2, n))
    ok = np.empty(seg_v.shape[0], dtype=np.bool_)
    for r in range(n):
        v = v0s[r]
        best = math.inf
        for w in range(v0s[r], v1s[r] + 1):
            dd = abs(s[w] - s_at[r])
            if dd < best:
                best = dd
                v = w
        for j in range(seg_v.shape[0]):
            ok[j] = far[v, seg_v[j]]
        jb[r], dt[0, r], dt[1, r] = nearest_segment(px[r], py[r], ax, ay, bx, by, ok)
    return jb, dt


@njit(cache=True)
def nearest_segments(px, py, vi, far, seg_v, inner, ax, ay, bx, by, cut):
    """:func:`nearest_segment` for every point ``(px[r], py[r])`` at coarse vertex ``vi[r]`` over
    the segments ``j`` that ``far`` lets that vertex meet (``far[vi[r], seg_v[j]]``, first
    vertices ``seg_v``) where ``inner[j]``, for the points within ``cut`` of one: arrays of the
    index, distance and segment parameter, exactly as :func:`nearest_segment` gives them wherever
    the distance is below ``cut``; elsewhere a distance of at least ``cut`` (inf and index -1 if no
    segment is looked at). A segment whose bounding box is farther than ``cut`` (with a margin for
    rounding) from a point is skipped for it."""
    n = px.shape[0]
    m = ax.shape[0]
    abx = np.empty(m)
    aby = np.empty(m)
    inv = np.empty(m)
    x_lo = np.empty(m)
    x_hi = np.empty(m)
    y_lo = np.empty(m)
    y_hi = np.empty(m)
    width = 0.0
    for j in range(m):
        abx[j] = bx[j] - ax[j]
        aby[j] = by[j] - ay[j]
        ll = abx[j] * abx[j] + aby[j] * aby[j]
        inv[j] = 1.0 / (ll if ll > 0 else 1.0)
        x_lo[j] = min(ax[j], bx[j])
        x_hi[j] = max(ax[j], bx[j])
        y_lo[j] = min(ay[j], by[j])
        y_hi[j] = max(ay[j], by[j])
        width = max(width, x_hi[j] - x_lo[j])
    # the segments by the left of their boxes: those whose box can reach a point lie in a window
    # of that order, a little wider than the test below (which decides)
    order = np.argsort(x_lo, kind="mergesort")
    lo_sorted = x_lo[order]
    jb = np.empty(n, dtype=np.int64)
    db = np.empty(n)
    tb = np.empty(n)
    for r in range(n):
        x = px[r]
        y = py[r]
        reach = cut * (1.0 + 1e-6) + 1e-12 * (abs(x) + abs(y))
        slack = 1e-9 * (abs(x) + reach + width)
        w0 = np.searchsorted(lo_sorted, x - reach - width - slack)
        w1 = np.searchsorted(lo_sorted, x + reach + slack, side="right")
        best = math.inf
        jr = -1
        tr = 0.0
        row = far[vi[r]]
        for w in range(w0, w1):
            j = order[w]
            if x < x_lo[j] - reach or x > x_hi[j] + reach or y < y_lo[j] - reach or y > y_hi[j] + reach:
                continue
            if not (row[seg_v[j]] and inner[j]):
                continue
            apx = x - ax[j]
            apy = y - ay[j]
            t = (apx * abx[j] + apy * aby[j]) * inv[j]
            t = min(max(t, 0.0), 1.0)
            dx = apx - t * abx[j]
            dy = apy - t * aby[j]
            d = math.sqrt(dx * dx + dy * dy)
            # the first of equals in the segments' order, as a scan in that order keeps
            if d < best or (d == best and j < jr):
                best = d
                jr = j
                tr = t
        jb[r] = jr
        db[r] = best
        tb[r] = tr
    return jb, db, tb


@njit(cache=True)
def touch_candidates(vx, vy, k, exc, ez, far, seg_v, ax, ay, bx, by, meet):
    """The vertices of :func:`~shapeshaper.ct.crossings.touches` within ``meet`` of a segment they
    can meet: vertices ``(vx, vy)`` of strokes ``k`` (each stroke's consecutive) whose path from
    either end of their stroke went beyond ``ez`` (``exc``: the excursions), and their nearest
    segment (:func:`nearest_segments`) of those ``far`` lets them meet (first vertices ``seg_v``,
    ends ``a -> b``) that are not next to an end of their stroke at both ends. Arrays of the
    vertex, the segment, the distance and the segment parameter."""
    n = k.shape[0]
    near_any = np.empty(n, dtype=np.bool_)
    i = 0
    while i < n:
        j1 = i
        while j1 + 1 < n and k[j1 + 1] == k[i]:
            j1 += 1
        for w in range(i, j1 + 1):
            near_any[w] = exc[i, w] <= ez or exc[j1, w] <= ez
        i = j1 + 1
    cnt = 0
    for w in range(n):
        if not near_any[w]:
            cnt += 1
    vi = np.empty(cnt, dtype=np.int64)
    r = 0
    for w in range(n):
        if not near_any[w]:
            vi[r] = w
            r += 1
    m = seg_v.shape[0]
    inner = np.empty(m, dtype=np.bool_)
    for j in range(m):
        inner[j] = not (near_any[seg_v[j]] and near_any[seg_v[j] + 1])
    px = np.empty(cnt)
    py = np.empty(cnt)
    for r in range(cnt):
        px[r] = vx[vi[r]]
        py[r] = vy[vi[r]]
    jb, db, tb = nearest_segments(px, py, vi, far, seg_v, inner, ax, ay, bx, by, meet)
    nh = 0
    for r in range(cnt):
        if db[r] < meet:
            nh += 1
    hv = np.empty(nh, dtype=np.int64)
    hj = np.empty(nh, dtype=np.int64)
    hd = np.empty(nh)
    ht = np.empty(nh)
    h = 0
    for r in range(cnt):
        if db[r] < meet:
            hv[h] = vi[r]
            hj[h] = jb[r]
            hd[h] = db[r]
            ht[h] = tb[r]
            h += 1
    return hv, hj, hd, ht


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
    x_lo = np.empty(n)
    x_hi = np.empty(n)
    y_lo = np.empty(n)
    y_hi = np.empty(n)
    for i in range(n):
        x_lo[i] = min(ax[i], bx[i])
        x_hi[i] = max(ax[i], bx[i])
        y_lo[i] = min(ay[i], by[i])
        y_hi[i] = max(ay[i], by[i])
    for i in range(n):
        x_lo_i = x_lo[i]
        x_hi_i = x_hi[i]
        y_lo_i = y_lo[i]
        y_hi_i = y_hi[i]
        row = far[seg_v[i]]
        for j in range(i + 1, n):
            # the boxes first (most pairs are apart), then whether the two may meet
            if not (x_lo_i <= x_hi[j] and x_lo[j] <= x_hi_i and y_lo_i <= y_hi[j] and y_lo[j] <= y_hi_i):
                continue
            if not row[seg_v[j]]:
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


@njit(cache=True)
def lone_stroke_kernel(q, s, stride, stroke, lo, hi, end_meet_frac, away, meet, tip_s, tip_x, tip_y):
    """Whether the meeting steps find nothing but its two end points (E) in a drawing of the one
    stroke ``stroke`` (smoothed points ``q`` (n, 2) at arc positions ``s``, bounding box ``lo``,
    ``hi``; cusp tips at arc positions ``tip_s``, at ``(tip_x, tip_y)``): its coarse polyline
    (every ``stride``-th point, :func:`coarse_polyline_kernel`) is quiet
    (:func:`quiet_reach_rows`), neither end is within ``end_meet_frac`` of the stroke's size
    (:func:`~shapeshaper.ct.kernels.pair_sizes_kernel`) of a segment it can meet
    (:func:`nearest_segments_below`) and no tip is within ``meet`` of one
    (:func:`nearest_nonlocal_segments`), all as the meeting steps compute them.

    Returns 2 if nothing meets, 1 if the polyline is quiet but an end or a tip is near a part, 0
    if it is not quiet (two parts may come close)."""
    n = q.shape[0]
    starts = np.array([0, n], dtype=np.int64)
    fv, fs, ints, seg_len = coarse_polyline_kernel(q, s, starts, np.array([stride], dtype=np.int64),
                                                   np.array([stroke], dtype=np.int64))
    nv = fv.shape[1]
    ns = fs.shape[1]
    if ns == 0:
        return 2
    vx = fv[0].copy()
    vy = fv[1].copy()
    vs = fv[2].copy()
    vk = ints[:nv].copy()
    seg_v = ints[nv : nv + ns].copy()
    ax = fs[0].copy()
    ay = fs[1].copy()
    bx = fs[2].copy()
    by = fs[3].copy()
    nt = tip_s.shape[0]
    tip_k = np.full(nt, stroke, dtype=np.int64)
    quiet, _, far = quiet_reach_rows(vk, vs, vx, vy, away, meet, seg_len, tip_k, tip_s, tip_x, tip_y, False)
    if not quiet:
        return 0
    # the stroke's size against itself (pair_sizes_kernel of one stroke: its box's diagonal)
    lim = np.full(ns, end_meet_frac * math.hypot(hi[0] - lo[0], hi[1] - lo[1]))
    px = np.array([q[0, 0], q[n - 1, 0]])
    py = np.array([q[0, 1], q[n - 1, 1]])
    jb, _ = nearest_segments_below(px, py, np.array([0, nv - 1], dtype=np.int64), far, seg_v, ax, ay, bx, by, lim)
    if jb[0] >= 0 or jb[1] >= 0:
        return 1
    if nt:
        v0s = np.zeros(nt, dtype=np.int64)
        v1s = np.full(nt, nv - 1, dtype=np.int64)
        _, dt = nearest_nonlocal_segments(vs, v0s, v1s, tip_s, tip_x, tip_y, far, seg_v, ax, ay, bx, by)
        for c in range(nt):
            if dt[0, c] < meet:
                return 1
    return 2
