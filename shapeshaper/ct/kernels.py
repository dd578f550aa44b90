"""Numba kernels of the shape analysis: the passes over a stroke's samples, compiled.

Each kernel computes exactly what the numpy expression it replaces computed, in the same
floating-point order, so the analysis gives bit-for-bit the same critical points (checked against
frozen results by ``tests/test_ct_golden.py``). Two orders matter:

* ``np.convolve`` sums a kernel of up to :data:`SMALL_CORRELATE` taps sequentially and a longer
  one with the BLAS dot product (OpenBLAS ``ddot``; on this machine class, AVX-512, its SkylakeX
  kernel: fused multiply-adds in blocks of 32 and 16, then a sequential tail); :func:`convolve_valid`
  does the same in the same order (:func:`_ddot`), without a BLAS call per output sample.
* ``np.cumsum`` and running maxima are sequential in both; ``ndarray.sum`` of up to 128
  contiguous values is numpy's pairwise sum (:func:`_pairwise_sum`).

Transcendental functions other than ``hypot`` (``arccos``, ``arctan2``, ``exp``) stay with numpy,
whose rounding is the reference, between kernels. Where a kernel only compares a value computed
another way (a ``math.hypot`` with a threshold, a BLAS dot product with its neighbours), it
decides from a cheaper or differently rounded value only when that is farther from the threshold
than any rounding could move it, and otherwise computes the value as numpy does or hands the case
back to numpy.

Everything is compiled with ``cache=True``. Lengths are in the input's units.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.extending import intrinsic

__all__ = [
    "SMALL_CORRELATE",
    "gauss_exponent_kernel",
    "gauss_exponents_pair_kernel",
    "normalise_kernel",
    "convolve_valid",
    "smooth_odd_reflect_kernel",
    "resample_kernel",
    "persistent_extrema_kernel",
    "smooth_columns_kernel",
    "gauss_columns_kernel",
    "median_kernel",
    "gradient_kernel",
    "unwrap_kernel",
    "chord_cos_kernel",
    "chord_end_kernel",
    "bbox_kernel",
    "finite_bbox_kernel",
    "pair_sizes_kernel",
    "cusp_chords_kernel",
    "cusp_turns_kernel",
    "true_runs_kernel",
    "slow_cusps_kernel",
    "slow_turns_kernel",
    "run_tips_kernel",
    "window_speed_mins_kernel",
    "middle_of_least_kernel",
    "nearest_point_kernel",
    "plateaus_kernel",
    "merge_cusps_kernel",
    "cusp_sample_kernel",
    "nearest_samples_kernel",
    "chord_cos_pair_kernel",
    "near_end_kernel",
    "near_cusps_kernel",
    "end_distance_kernel",
    "interp_kernel",
    "linspace_kernel",
    "arc_kernel",
    "wiggles_kernel",
]

SMALL_CORRELATE = 11
"""Longest kernel numpy's correlation sums term by term (longer ones go to the BLAS dot)."""


@intrinsic
def _fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (the fused multiply-add the BLAS kernels use)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return sig, codegen


@njit(cache=True, inline="always")
def _fma_lanes(rows, pad, wr, i, lanes, n):
    """``rows[lane, k] = pad[k + i + lane] * wr[i + lane] + rows[lane, k]`` (fused) for ``lanes``
    lanes from tap ``i``: one block of the BLAS dot product's accumulators, every output at once."""
    for lane in range(lanes):
        c = wr[i + lane]
        row = rows[lane]
        off = i + lane
        for k in range(n):
            row[k] = _fma(pad[k + off], c, row[k])


@njit(cache=True)
def _ddot(x, x0, y, n):
    """``x[x0 : x0 + n] @ y[:n]`` summed as OpenBLAS' ``ddot`` sums it (SkylakeX kernel): blocks
    of 32 in four 8-wide FMA accumulators folded to 4-wide, then blocks of 16 in four 4-wide ones,
    the accumulators added, the halves and pairs added, then the tail by sequential FMAs (scalar
    accumulators ``a<vector><lane>``: no allocation)."""
    n1 = n & -16
    dot = 0.0
    if n1:
        a00 = a01 = a02 = a03 = 0.0
        a10 = a11 = a12 = a13 = 0.0
        a20 = a21 = a22 = a23 = 0.0
        a30 = a31 = a32 = a33 = 0.0
        i = 0
        n32 = n1 & ~31
        if n32:
            w00 = w01 = w02 = w03 = w04 = w05 = w06 = w07 = 0.0
            w10 = w11 = w12 = w13 = w14 = w15 = w16 = w17 = 0.0
            w20 = w21 = w22 = w23 = w24 = w25 = w26 = w27 = 0.0
            w30 = w31 = w32 = w33 = w34 = w35 = w36 = w37 = 0.0
            while i < n32:
                p = x0 + i
                w00 = _fma(x[p + 0], y[i + 0], w00)
                w01 = _fma(x[p + 1], y[i + 1], w01)
                w02 = _fma(x[p + 2], y[i + 2], w02)
                w03 = _fma(x[p + 3], y[i + 3], w03)
                w04 = _fma(x[p + 4], y[i + 4], w04)
                w05 = _fma(x[p + 5], y[i + 5], w05)
                w06 = _fma(x[p + 6], y[i + 6], w06)
                w07 = _fma(x[p + 7], y[i + 7], w07)
                w10 = _fma(x[p + 8], y[i + 8], w10)
                w11 = _fma(x[p + 9], y[i + 9], w11)
                w12 = _fma(x[p + 10], y[i + 10], w12)
                w13 = _fma(x[p + 11], y[i + 11], w13)
                w14 = _fma(x[p + 12], y[i + 12], w14)
                w15 = _fma(x[p + 13], y[i + 13], w15)
                w16 = _fma(x[p + 14], y[i + 14], w16)
                w17 = _fma(x[p + 15], y[i + 15], w17)
                w20 = _fma(x[p + 16], y[i + 16], w20)
                w21 = _fma(x[p + 17], y[i + 17], w21)
                w22 = _fma(x[p + 18], y[i + 18], w22)
                w23 = _fma(x[p + 19], y[i + 19], w23)
                w24 = _fma(x[p + 20], y[i + 20], w24)
                w25 = _fma(x[p + 21], y[i + 21], w25)
                w26 = _fma(x[p + 22], y[i + 22], w26)
                w27 = _fma(x[p + 23], y[i + 23], w27)
                w30 = _fma(x[p + 24], y[i + 24], w30)
                w31 = _fma(x[p + 25], y[i + 25], w31)
                w32 = _fma(x[p + 26], y[i + 26], w32)
                w33 = _fma(x[p + 27], y[i + 27], w33)
                w34 = _fma(x[p + 28], y[i + 28], w34)
                w35 = _fma(x[p + 29], y[i + 29], w35)
                w36 = _fma(x[p + 30], y[i + 30], w36)
                w37 = _fma(x[p + 31], y[i + 31], w37)
                i += 32
            a00 = w00 + w04
            a01 = w01 + w05
            a02 = w02 + w06
            a03 = w03 + w07
            a10 = w10 + w14
            a11 = w11 + w15
            a12 = w12 + w16
            a13 = w13 + w17
            a20 = w20 + w24
            a21 = w21 + w25
            a22 = w22 + w26
            a23 = w23 + w27
            a30 = w30 + w34
            a31 = w31 + w35
            a32 = w32 + w36
            a33 = w33 + w37
        while i < n1:
            p = x0 + i
            a00 = _fma(x[p + 0], y[i + 0], a00)
            a01 = _fma(x[p + 1], y[i + 1], a01)
            a02 = _fma(x[p + 2], y[i + 2], a02)
            a03 = _fma(x[p + 3], y[i + 3], a03)
            a10 = _fma(x[p + 4], y[i + 4], a10)
            a11 = _fma(x[p + 5], y[i + 5], a11)
            a12 = _fma(x[p + 6], y[i + 6], a12)
            a13 = _fma(x[p + 7], y[i + 7], a13)
            a20 = _fma(x[p + 8], y[i + 8], a20)
            a21 = _fma(x[p + 9], y[i + 9], a21)
            a22 = _fma(x[p + 10], y[i + 10], a22)
            a23 = _fma(x[p + 11], y[i + 11], a23)
            a30 = _fma(x[p + 12], y[i + 12], a30)
            a31 = _fma(x[p + 13], y[i + 13], a31)
            a32 = _fma(x[p + 14], y[i + 14], a32)
            a33 = _fma(x[p + 15], y[i + 15], a33)
            i += 16
        s0 = ((a00 + a10) + a20) + a30
        s1 = ((a01 + a11) + a21) + a31
        s2 = ((a02 + a12) + a22) + a32
        s3 = ((a03 + a13) + a23) + a33
        dot = (s0 + s2) + (s1 + s3)
    for t in range(n1, n):
        dot = _fma(y[t], x[x0 + t], dot)
    return dot

@njit(cache=True)
def _pairwise_sum(a, n):
    """numpy's pairwise sum of ``a[:n]`` for ``n <= 128``: sequential below 8 values, else 8
    running sums (folded in pairs), then the rest sequentially."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return res
    r0 = a[0]
    r1 = a[1]
    r2 = a[2]
    r3 = a[3]
    r4 = a[4]
    r5 = a[5]
    r6 = a[6]
    r7 = a[7]
    i = 8
    while i < n - (n % 8):
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[i]
        i += 1
    return res


@njit(cache=True)
def gauss_exponent_kernel(r, sigma):
    """``-0.5 * (x / sigma) ** 2`` at ``x = -r .. r``: the exponents of
    :func:`~shapeshaper.ct.stroke.gauss_kernel`."""
    out = np.empty(2 * r + 1)
    for i in range(2 * r + 1):
        v = (i - r) / sigma
        out[i] = -0.5 * (v * v)
    return out


@njit(cache=True)
def gauss_exponents_pair_kernel(r1, sigma1, r2, sigma2):
    """:func:`gauss_exponent_kernel` of ``(r1, sigma1)`` followed by that of ``(r2, sigma2)``, in
    one array (``exp`` of it, element by element, gives both kernels' unnormalised weights)."""
    a = gauss_exponent_kernel(r1, sigma1)
    b = gauss_exponent_kernel(r2, sigma2)
    out = np.empty(a.shape[0] + b.shape[0])
    out[: a.shape[0]] = a
    out[a.shape[0] :] = b
    return out


@njit(cache=True)
def normalise_kernel(w):
    """``w / w.sum()`` of a contiguous 1-D array of up to 128 values (the sum numpy's)."""
    total = 0.0 + _pairwise_sum(w, w.shape[0])
    out = np.empty(w.shape[0])
    for i in range(w.shape[0]):
        out[i] = w[i] / total
    return out


@njit(cache=True)
def convolve_valid(pad, w):
    """``np.convolve(pad, w, mode="valid")`` for ``len(pad) >= len(w)``, bit for bit.

    Every output sample is summed in numpy's order (sequentially, or for a long kernel in
    :func:`_ddot`'s), all of them at once: each accumulator of that order is a row over the output
    samples (so the passes over them vectorise)."""
    r = w.shape[0]
    n = pad.shape[0] - r + 1
    out = np.zeros(n)
    wr = w[::-1].copy()
    if r <= SMALL_CORRELATE:
        for j in range(r):
            c = wr[j]
            for k in range(n):
                out[k] += pad[k + j] * c
        return out
    n1 = r & -16
    if n1:
        # acc[4 v + l]: _ddot's a<v><l>; wacc[8 v + l]: its w<v><l>
        acc = np.zeros((16, n))
        i = 0
        n32 = n1 & ~31
        if n32:
            wacc = np.zeros((32, n))
            while i < n32:
                _fma_lanes(wacc, pad, wr, i, 32, n)
                i += 32
            for v in range(4):
                for lane in range(4):
                    lo = wacc[8 * v + lane]
                    hi = wacc[8 * v + lane + 4]
                    row = acc[4 * v + lane]
                    for k in range(n):
                        row[k] = lo[k] + hi[k]
        while i < n1:
            _fma_lanes(acc, pad, wr, i, 16, n)
            i += 16
        for k in range(n):
            s0 = ((acc[0, k] + acc[4, k]) + acc[8, k]) + acc[12, k]
            s1 = ((acc[1, k] + acc[5, k]) + acc[9, k]) + acc[13, k]
            s2 = ((acc[2, k] + acc[6, k]) + acc[10, k]) + acc[14, k]
            s3 = ((acc[3, k] + acc[7, k]) + acc[11, k]) + acc[15, k]
            out[k] = (s0 + s2) + (s1 + s3)
    for t in range(n1, r):
        c = wr[t]
        for k in range(n):
            out[k] = _fma(c, pad[k + t], out[k])
    return out


@njit(cache=True)
def smooth_odd_reflect_kernel(f, w):
    """:func:`~shapeshaper.ct.stroke.smooth_odd_reflect` for ``len(w) // 2 < len(f)`` (the
    caller handles shorter inputs): pad by an odd reflection about both ends, convolve."""
    r = w.shape[0] // 2
    n = f.shape[0]
    pad = np.empty(n + 2 * r)
    for i in range(r):
        pad[i] = 2 * f[0] - f[r - i]
        pad[n + r + i] = 2 * f[n - 1] - f[n - 2 - i]
    pad[r : r + n] = f
    return convolve_valid(pad, w)


@njit(cache=True)
def resample_kernel(x, y, size_eps):
    """The arc-length bookkeeping of :func:`~shapeshaper.ct.stroke.resample_stroke`.

    Returns ``(d, nz, xs, ys, mid, s_u)``: the step lengths ``d``; the indices ``nz`` of the steps
    longer than ``size_eps``; the positions where the pen was at each of those arc positions
    (``xs``, ``ys``: the first sample of each resting run), the middle sample ``mid`` of each run
    and the cumulative arc ``s_u`` (starting at 0).
    """
    n = x.shape[0]
    d = np.empty(n - 1)
    cnt = 0
    for i in range(n - 1):
        d[i] = math.hypot(x[i + 1] - x[i], y[i + 1] - y[i])
        if d[i] > size_eps:
            cnt += 1
    nz = np.empty(cnt, dtype=np.int64)
    j = 0
    for i in range(n - 1):
        if d[i] > size_eps:
            nz[j] = i
            j += 1
    m = cnt + 1
    xs = np.empty(m)
    ys = np.empty(m)
    mid = np.empty(m)
    s_u = np.empty(m)
    s_u[0] = 0.0
    acc = 0.0
    for r in range(m):
        start = 0 if r == 0 else nz[r - 1] + 1
        end = nz[r] if r < cnt else n - 1
        xs[r] = x[start]
        ys[r] = y[start]
        mid[r] = 0.5 * (start + end)
        if r > 0:
            acc += d[nz[r - 1]]
            s_u[r] = acc
    return d, nz, xs, ys, mid, s_u


@njit(cache=True)
def persistent_extrema_kernel(f, eps):
    """:func:`~shapeshaper.ct.extrema.persistent_extrema`: ``(index, kind)`` arrays of the interior
    extrema of ``f`` persisting above ``eps`` (kind +1 maximum, -1 minimum)."""
    n = f.shape[0]
    empty = np.empty(0, dtype=np.int64)
    if n < 3:
        return empty, empty
    sg = np.empty(n - 1, dtype=np.int64)
    first = -1
    for i in range(n - 1):
        df = f[i + 1] - f[i]
        s = 1 if df > 0 else (-1 if df < 0 else 0)
        sg[i] = s
        if s != 0 and first < 0:
            first = i
    if first < 0:
        return empty, empty
    # forward-fill flat runs with the previous slope (the leading run with the first slope)
    prev = sg[first]
    for i in range(n - 1):
        if sg[i] == 0:
            sg[i] = prev
        else:
            prev = sg[i]
    seq_i = np.empty(n + 1, dtype=np.int64)
    seq_k = np.empty(n + 1, dtype=np.int64)
    m = 0
    seq_i[m] = 0
    seq_k[m] = 0
    m += 1
    for i in range(1, n - 1):
        if sg[i] != sg[i - 1]:
            seq_i[m] = i
            seq_k[m] = sg[i - 1]
            m += 1
    seq_i[m] = n - 1
    seq_k[m] = 0  # the ends, and every slope change (slope + then - is a maximum, +1)
    m += 1
    vals = np.empty(m)
    for i in range(m):
        vals[i] = f[seq_i[i]]
    # cancel the least prominent neighbouring pair of extrema until every step is >= eps
    while m > 2:
        j = 0
        best = abs(vals[1] - vals[0])
        for t in range(1, m - 1):
            dv = abs(vals[t + 1] - vals[t])
            if dv < best:
                best = dv
                j = t
        if best >= eps:
            break
        if j == 0:  # an interior extremum next to the start: not significant
            lo, k = 1, 1
        elif j == m - 2:
            lo, k = m - 2, 1
        else:
            lo, k = j, 2
        for t in range(lo, m - k):
            seq_i[t] = seq_i[t + k]
            seq_k[t] = seq_k[t + k]
            vals[t] = vals[t + k]
        m -= k
    return seq_i[1 : m - 1].copy(), seq_k[1 : m - 1].copy()


@njit(cache=True)
def smooth_columns_kernel(q, w):
    """Both columns of ``q`` (n, 2) smoothed by :func:`smooth_odd_reflect_kernel` (``len(w) // 2
    < n``), as a new (n, 2) array."""
    n = q.shape[0]
    out = np.empty((n, 2))
    out[:, 0] = smooth_odd_reflect_kernel(np.ascontiguousarray(q[:, 0]), w)
    out[:, 1] = smooth_odd_reflect_kernel(np.ascontiguousarray(q[:, 1]), w)
    return out


@njit(cache=True)
def gauss_columns_kernel(q, e):
    """:func:`smooth_columns_kernel` of ``q`` by the weights ``e`` normalised
    (:func:`normalise_kernel`; ``e``: numpy's ``exp`` of :func:`gauss_exponent_kernel`)."""
    return smooth_columns_kernel(q, normalise_kernel(e))


@njit(cache=True)
def median_kernel(a):
    """``np.median`` of a 1-D array: the middle value, or the mean of the two middle ones."""
    n = a.shape[0]
    s = a.copy()
    kth = n // 2
    # select the kth smallest in place (every value before it no larger, every one after it no
    # smaller): partition about the middle of the window holding it until the window is one value
    lo = 0
    hi = n - 1
    while lo < hi:
        pivot = s[(lo + hi) // 2]
        i = lo
        j = hi
        while i <= j:
            while s[i] < pivot:
                i += 1
            while s[j] > pivot:
                j -= 1
            if i <= j:
                s[i], s[j] = s[j], s[i]
                i += 1
                j -= 1
        if kth <= j:
            hi = j
        elif kth >= i:
            lo = i
        else:
            break
    if n % 2:
        return s[kth]
    lower = s[0]  # the largest value before the middle one
    for i in range(1, kth):
        if s[i] > lower:
            lower = s[i]
    return (lower + s[kth]) / 2.0


@njit(cache=True)
def gradient_kernel(q):
    """``np.gradient(q, axis=0)`` of (n >= 2, 2) points at unit spacing."""
    n = q.shape[0]
    g = np.empty((n, 2))
    for c in range(2):
        g[0, c] = q[1, c] - q[0, c]
        g[n - 1, c] = q[n - 1, c] - q[n - 2, c]
        for i in range(1, n - 1):
            g[i, c] = (q[i + 1, c] - q[i - 1, c]) / 2.0
    return g


@njit(cache=True)
def unwrap_kernel(p):
    """``np.unwrap(p)`` (period 2 pi) of a 1-D array of angles, rad."""
    n = p.shape[0]
    out = p.copy()
    period = 2.0 * math.pi
    hi = period / 2.0
    lo = -hi
    acc = 0.0
    for i in range(1, n):
        dd = p[i] - p[i - 1]
        x = dd - lo
        ddmod = x % period + lo  # Python's float modulo is np.mod's: the sign of the divisor
        if ddmod == lo and dd > 0:
            ddmod = hi
        corr = ddmod - dd
        if abs(dd) < hi:
            corr = 0.0
        acc += corr
        out[i] = p[i] + acc
    return out


@njit(cache=True)
def _square_band(length):
    """Bounds ``(lo2, hi2)`` on the squared length of a vector beyond which its ``math.hypot`` is
    surely below / above ``length``: ``length**2`` widened by 1e-9 either way, far more than the
    rounding of the squares and of ``hypot`` (within an ulp); an empty band's ``(-1, inf)``
    (always ask ``hypot``) for lengths where the squares could underflow or overflow."""
    if 1e-100 < length < 1e100:
        l2 = length * length
        return l2 * (1.0 - 1e-9), l2 * (1.0 + 1e-9)
    return -1.0, math.inf


@njit(cache=True)
def _hypot_vs(dx, dy, length, lo2, hi2):
    """``math.hypot(dx, dy)`` compared with ``length`` (-1 below, 0 equal, 1 above), from the
    squares where they tell (``lo2``, ``hi2``: :func:`_square_band`), else from ``hypot``."""
    s2 = dx * dx + dy * dy
    if s2 < lo2:
        return -1
    if s2 > hi2:
        return 1
    h = math.hypot(dx, dy)
    return -1 if h < length else (1 if h > length else 0)


@njit(cache=True)
def chord_cos_kernel(q, k):
    """Cosine of the turn between the chords ``q[i] - q[i - k]`` and ``q[i + k] - q[i]`` at every
    point (1 where either chord is empty or within ``k`` of an end)."""
    mx = q.shape[0]
    out = np.ones(mx)
    for i in range(k, mx - k):
        ax = q[i, 0] - q[i - k, 0]
        ay = q[i, 1] - q[i - k, 1]
        bx = q[i + k, 0] - q[i, 0]
        by = q[i + k, 1] - q[i, 1]
        den = math.hypot(ax, ay) * math.hypot(bx, by)
        if den > 0:
            out[i] = (ax * bx + ay * by) / den
    return out


@njit(cache=True)
def chord_end_kernel(q, cand, sign, length, kk):
    """For each candidate point, the first point within ``kk`` samples along ``sign`` (clipped to
    the curve) at least ``length`` away from it (the last one looked at if none is; distances by
    ``math.hypot``, read from the squares where they tell)."""
    mx = q.shape[0]
    lo2, hi2 = _square_band(length)
    out = np.empty(cand.shape[0], dtype=np.int64)
    for c in range(cand.shape[0]):
        i = cand[c]
        x0 = q[i, 0]
        y0 = q[i, 1]
        found = -1
        j = i
        for o in range(1, kk + 1):
            j = min(max(i + sign * o, 0), mx - 1)
            if _hypot_vs(q[j, 0] - x0, q[j, 1] - y0, length, lo2, hi2) >= 0:
                found = j
                break
        out[c] = found if found >= 0 else j
    return out


@njit(cache=True)
def bbox_kernel(a):
    """``(a.min(axis=0), a.max(axis=0))`` of (n >= 1, 2) points."""
    _, lo, hi = finite_bbox_kernel(a)
    return lo, hi


@njit(cache=True)
def finite_bbox_kernel(a):
    """Whether every coordinate of the (n >= 1, 2) points ``a`` is finite, and their
    :func:`bbox_kernel` (in one pass)."""
    x0 = x1 = a[0, 0]
    y0 = y1 = a[0, 1]
    finite = math.isfinite(x0) and math.isfinite(y0)
    for i in range(1, a.shape[0]):
        x = a[i, 0]
        y = a[i, 1]
        finite = finite and math.isfinite(x) and math.isfinite(y)
        if x < x0:
            x0 = x
        if x > x1:
            x1 = x
        if y < y0:
            y0 = y
        if y > y1:
            y1 = y
    return finite, np.array([x0, y0]), np.array([x1, y1])


@njit(cache=True)
def pair_sizes_kernel(lo, hi, ks, n):
    """:func:`~shapeshaper.ct.sizes.pair_sizes` of strokes numbered ``ks`` with bounding boxes
    ``lo``, ``hi`` (rows): ``size[a, ks[b]]``, the diagonal of the box of strokes ``a`` and ``b``
    together, ``(len(ks), n)`` (0 in the columns of no stroke)."""
    m = ks.shape[0]
    out = np.zeros((m, n))
    for a in range(m):
        for b in range(m):
            ex = max(hi[a, 0], hi[b, 0]) - min(lo[a, 0], lo[b, 0])
            ey = max(hi[a, 1], hi[b, 1]) - min(lo[a, 1], lo[b, 1])
            out[a, ks[b]] = math.hypot(ex, ey)
    return out


@njit(cache=True)
def cusp_chords_kernel(q, k, cos_pre, l1, l2, kk):
    """The chords of :func:`~shapeshaper.ct.cusps.turn_cusps` at its candidate points.

    Candidates are the points where the turn between the chords of ``k`` samples has a cosine
    below ``cos_pre`` (:func:`chord_cos_kernel`; decided from the squared chord lengths where
    that cosine is not within 1e-9 of ``cos_pre``). At each, for the chord lengths ``l1`` and ``l2``
    (input units): the chord ends ``ib`` (back) and ``jf`` (forward) found by
    :func:`chord_end_kernel` within ``kk`` samples, whether both chords are at least half that
    long (``good``), and the cosine of the turn between them clipped to [-1, 1] (1 where not
    good). Returns ``(cand, ib, jf, cosv, good, tip)``: ``ib``, ``jf`` of ``l1``; ``cosv`` and
    ``good`` ``(2, n)``, row 0 for ``l1``, row 1 for ``l2``; ``tip`` ``(n, 2)`` the direction the
    path points to at each candidate on the ``l1`` chords (in along the back chord, back out along
    the forward one, each over its length where good).
    """
    mx = q.shape[0]
    below = np.zeros(mx, dtype=np.bool_)
    nc = 0
    for i in range(k, mx - k):
        ax = q[i, 0] - q[i - k, 0]
        ay = q[i, 1] - q[i - k, 1]
        bx = q[i + k, 0] - q[i, 0]
        by = q[i + k, 1] - q[i, 1]
        sa = ax * ax + ay * ay
        sb = bx * bx + by * by
        dot = ax * bx + ay * by
        if 1e-200 < sa < 1e150 and 1e-200 < sb < 1e150:
            # chord_cos_kernel's cosine within a few ulp: the side of cos_pre is plain unless close
            approx = dot / math.sqrt(sa * sb)
            if approx < cos_pre - 1e-9:
                below[i] = True
                nc += 1
                continue
            if approx > cos_pre + 1e-9:
                continue
        den = math.hypot(ax, ay) * math.hypot(bx, by)
        if (dot / den if den > 0 else 1.0) < cos_pre:
            below[i] = True
            nc += 1
    cand = np.empty(nc, dtype=np.int64)
    j = 0
    for i in range(mx):
        if below[i]:
            cand[j] = i
            j += 1
    cosv = np.empty((2, nc))
    good = np.empty((2, nc), dtype=np.bool_)
    tip = np.empty((nc, 2))
    ib1 = np.empty(0, dtype=np.int64)
    jf1 = np.empty(0, dtype=np.int64)
    for r in range(2):
        length = l1 if r == 0 else l2
        ib = chord_end_kernel(q, cand, -1, length, kk)
        jf = chord_end_kernel(q, cand, 1, length, kk)
        half = 0.5 * length
        for c in range(nc):
            i = cand[c]
            ux = q[i, 0] - q[ib[c], 0]
            uy = q[i, 1] - q[ib[c], 1]
            vx = q[jf[c], 0] - q[i, 0]
            vy = q[jf[c], 1] - q[i, 1]
            nu = math.hypot(ux, uy)
            nv = math.hypot(vx, vy)
            g = nu >= half and nv >= half
            good[r, c] = g
            cv = (ux * vx + uy * vy) / (nu * nv) if g else 1.0
            cosv[r, c] = min(max(cv, -1.0), 1.0)
            if r == 0:
                du = nu if g else 1.0
                dv = nv if g else 1.0
                tip[c, 0] = ux / du - vx / dv
                tip[c, 1] = uy / du - vy / dv
        if r == 0:
            ib1 = ib
            jf1 = jf
    return cand, ib1, jf1, cosv, good, tip


@njit(cache=True)
def cusp_turns_kernel(mx, cand, ang, good, tip, ib, jf, idx, turn_deg, slow_deg):
    """The turns of :func:`~shapeshaper.ct.cusps.turn_cusps` over all ``mx`` points, from the
    candidates of :func:`cusp_chords_kernel` and their turn angles ``ang`` ``(2, n)`` (degrees).

    Returns ``(turn, ok, tipdir, slow_ang, ask, a0s, a1s)``: the turn on the long chords at every
    point (0 off the candidates); whether it is a cusp by its turn alone (good and at least
    ``turn_deg``); the tip direction at every point (0 off the candidates); per candidate the
    larger turn of the two chord lengths (the short one where it is good); the candidates that
    turn at least ``slow_deg`` but less than ``turn_deg`` (their pen speed decides), and for each
    the input samples ``a0 .. a1 - 1`` between its chord ends (``idx``: input sample of each
    point)."""
    nc = cand.shape[0]
    turn = np.zeros(mx)
    ok = np.zeros(mx, dtype=np.bool_)
    tipdir = np.zeros((mx, 2))
    slow_ang = np.empty(nc)
    n_ask = 0
    for c in range(nc):
        a = ang[0, c]
        s = max(a, ang[1, c]) if good[1, c] else a
        slow_ang[c] = s
        i = cand[c]
        turn[i] = a
        ok[i] = good[0, c] and a >= turn_deg
        tipdir[i, 0] = tip[c, 0]
        tipdir[i, 1] = tip[c, 1]
        if good[0, c] and s >= slow_deg and a < turn_deg:
            n_ask += 1
    ask = np.empty(n_ask, dtype=np.int64)
    a0s = np.empty(n_ask, dtype=np.int64)
    a1s = np.empty(n_ask, dtype=np.int64)
    j = 0
    for c in range(nc):
        if good[0, c] and slow_ang[c] >= slow_deg and ang[0, c] < turn_deg:
            ask[j] = c
            a0s[j] = int(math.floor(idx[ib[c]]))
            a1s[j] = int(math.ceil(idx[jf[c]])) + 1
            j += 1
    return turn, ok, tipdir, slow_ang, ask, a0s, a1s


@njit(cache=True)
def slow_cusps_kernel(ok, cand, ask, slow_ang, vmin, tiers):
    """Marks ``ok[cand[ask[r]]]`` (in place) where candidate ``ask[r]`` turns at least ``t`` (its
    ``slow_ang``, degrees) while the pen's slowest relative speed there, ``vmin[r]``, is at most
    ``v``, for some row ``(t, v)`` of ``tiers``; clears it otherwise."""
    for r in range(ask.shape[0]):
        c = ask[r]
        hit = False
        for t in range(tiers.shape[0]):
            if slow_ang[c] >= tiers[t, 0] and vmin[r] <= tiers[t, 1]:
                hit = True
                break
        ok[cand[c]] = hit


@njit(cache=True)
def run_tips_kernel(q, ok, turn, tipdir):
    """The runs of true ``ok`` (:func:`true_runs_kernel`: starts ``r0``, ends ``r1``, and ``at``,
    the first largest ``turn`` of each), and in each the point of ``q`` farthest along
    ``tipdir[at]``: the index of the largest ``q[j] @ tipdir[at]``, where that largest exceeds the
    others by more than any rounding of those 2-term dot products could move them (so numpy's
    ``argmax`` of them, however it sums, is the same); -1 where it does not (left to numpy)."""
    r0, r1, at = true_runs_kernel(ok, turn)
    tips = np.empty(r0.shape[0], dtype=np.int64)
    # either way of summing two products (with or without a fused multiply-add) is within 2 unit
    # roundoffs (of their magnitudes) of the exact sum, numpy's and this one alike: two values
    # are surely in the same order when they differ by more than 4 roundoffs of each; u is twice
    # that, for the rounding of these bounds and of the difference
    u = 2.0 ** -50
    for r in range(r0.shape[0]):
        c = at[r]
        t0 = tipdir[c, 0]
        t1 = tipdir[c, 1]
        best = r0[r]
        bv = q[best, 0] * t0 + q[best, 1] * t1
        for j in range(r0[r] + 1, r1[r]):
            v = q[j, 0] * t0 + q[j, 1] * t1
            if v > bv:
                best = j
                bv = v
        be = u * (abs(q[best, 0] * t0) + abs(q[best, 1] * t1)) + 1e-300
        sure = True
        for j in range(r0[r], r1[r]):
            if j == best:
                continue
            v = q[j, 0] * t0 + q[j, 1] * t1
            e = u * (abs(q[j, 0] * t0) + abs(q[j, 1] * t1)) + 1e-300
            if not (bv - v > be + e):
                sure = False
                break
        tips[r] = best if sure else -1
    return r0, r1, at, tips


@njit(cache=True)
def true_runs_kernel(ok, f):
    """The runs ``r0 .. r1 - 1`` of true values of ``ok``, and in each the (first) index of the
    largest ``f``: arrays ``(r0, r1, at)``."""
    n = ok.shape[0]
    cnt = 0
    for i in range(n):
        if ok[i] and (i == 0 or not ok[i - 1]):
            cnt += 1
    r0 = np.empty(cnt, dtype=np.int64)
    r1 = np.empty(cnt, dtype=np.int64)
    at = np.empty(cnt, dtype=np.int64)
    j = 0
    i = 0
    while i < n:
        if not ok[i]:
            i += 1
            continue
        s = i
        best = i
        while i < n and ok[i]:
            if f[i] > f[best]:
                best = i
            i += 1
        r0[j] = s
        r1[j] = i
        at[j] = best
        j += 1
    return r0, r1, at


@njit(cache=True)
def window_speed_mins_kernel(raw, w, med, a0s, a1s):
    """:meth:`~shapeshaper.ct.stroke.PenSpeed.window_mins` for windows ``a0 .. a1 - 1`` of the
    input samples ``raw`` (n >= 3, 2) with ``med > 0``: the relative speed
    (:func:`~shapeshaper.ct.stroke.relative_speed` with the smoothing weights ``w``) computed once
    over all the windows plus 4 samples either side, and its minimum over each window (inf where
    empty). Returns ``(ok, mins)``; not ``ok`` (nothing computed) if a window is empty or wraps
    (``a0 >= a1``), or the span is no longer than ``len(w) // 2``."""
    n = raw.shape[0]
    out = np.empty(a0s.shape[0])
    if a0s.shape[0] == 0:
        return True, out
    for c in range(a0s.shape[0]):
        if a0s[c] >= a1s[c]:
            return False, out
    b0 = a0s.min() - 4
    b0 = b0 if b0 > 0 else 0
    b1 = a1s.max() + 4
    b1 = b1 if b1 < n else n
    if b1 - b0 <= w.shape[0] // 2:
        return False, out
    x = smooth_odd_reflect_kernel(np.ascontiguousarray(raw[b0:b1, 0]), w)
    y = smooth_odd_reflect_kernel(np.ascontiguousarray(raw[b0:b1, 1]), w)
    nb = b1 - b0
    step = np.empty(nb - 1)
    for i in range(nb - 1):
        step[i] = math.hypot(x[i + 1] - x[i], y[i + 1] - y[i])
    v = np.empty(nb)
    for i in range(1, nb - 1):
        v[i] = 0.5 * (step[i] + step[i - 1])
    v[0] = step[0]
    v[nb - 1] = step[nb - 2]
    for i in range(nb):
        v[i] = v[i] / med
    for c in range(a0s.shape[0]):
        lo = a0s[c] - b0
        hi = min(a1s[c] - b0, nb)
        m = math.inf
        for i in range(lo, hi):
            if v[i] < m:
                m = v[i]
        out[c] = m
    return True, out


@njit(cache=True)
def slow_turns_kernel(mx, cand, ang, good, tip, ib, jf, idx, turn_deg, slow_deg, raw, speed_w, med, tiers):
    """:func:`cusp_turns_kernel`, then for the candidates whose pen speed decides the slowest
    relative speed between their chord ends (:func:`window_speed_mins_kernel` of the input
    samples ``raw`` with the weights ``speed_w`` and the median step ``med``) and
    :func:`slow_cusps_kernel` with ``tiers``.

    Returns ``(speed_done, floats, ok, ints)``, :func:`cusp_turns_kernel`'s arrays packed (a
    boxed array costs more than views of one): ``floats`` is ``turn`` (mx), ``slow_ang`` (one
    per candidate) and ``tipdir`` (mx, 2, flattened), ``ints`` is ``ask``, ``a0s`` and ``a1s``,
    one after the other. Not ``speed_done`` where the speed is for numpy to read (``med <= 0``,
    fewer than 3 samples, or a window the kernel leaves): ``ok`` is then
    :func:`cusp_turns_kernel`'s, for :func:`slow_cusps_kernel` to finish."""
    turn, ok, tipdir, slow_ang, ask, a0s, a1s = cusp_turns_kernel(mx, cand, ang, good, tip, ib, jf, idx, turn_deg,
                                                                  slow_deg)
    done = True
    if ask.shape[0]:
        if not (med > 0 and raw.shape[0] >= 3):
            done = False
        else:
            done, vmin = window_speed_mins_kernel(raw, speed_w, med, a0s, a1s)
            if done:
                slow_cusps_kernel(ok, cand, ask, slow_ang, vmin, tiers)
    nc = slow_ang.shape[0]
    floats = np.empty(mx + nc + 2 * mx)
    floats[:mx] = turn
    floats[mx : mx + nc] = slow_ang
    floats[mx + nc :] = tipdir.ravel()
    na = ask.shape[0]
    ints = np.empty(3 * na, dtype=np.int64)
    ints[:na] = ask
    ints[na : 2 * na] = a0s
    ints[2 * na :] = a1s
    return done, floats, ok, ints


@njit(cache=True)
def middle_of_least_kernel(d):
    """Index of the middle one of the values of ``d`` (non-empty) within ``1e-9 (1 + |min|)`` of
    its minimum."""
    lo = d[0]
    for v in d:
        if v < lo:
            lo = v
    thr = lo + 1e-9 * (1.0 + abs(lo))
    cnt = 0
    for v in d:
        if v <= thr:
            cnt += 1
    want = cnt // 2
    for j in range(d.shape[0]):
        if d[j] <= thr:
            if want == 0:
                return j
            want -= 1
    return -1


@njit(cache=True)
def nearest_point_kernel(pts, px, py):
    """:func:`middle_of_least_kernel` of the distances from the points ``pts`` (n >= 1, 2) to
    ``(px, py)``: the middle one of the nearest (a pen resting there)."""
    n = pts.shape[0]
    d = np.empty(n)
    for j in range(n):
        d[j] = math.hypot(pts[j, 0] - px, pts[j, 1] - py)
    return middle_of_least_kernel(d)


@njit(cache=True)
def plateaus_kernel(f, eps, tol):
    """The persistent extrema of ``f`` (:func:`persistent_extrema_kernel`, above ``eps``) and
    their plateaus (:func:`~shapeshaper.ct.extrema.plateau`, within ``tol``): arrays
    ``(index, kind, lo, hi)``."""
    ii, kk = persistent_extrema_kernel(f, eps)
    n = f.shape[0]
    lo = np.empty(ii.shape[0], dtype=np.int64)
    hi = np.empty(ii.shape[0], dtype=np.int64)
    for e in range(ii.shape[0]):
        i = ii[e]
        kind = kk[e]
        fi = f[i]
        j = i - 1
        while j >= 0 and kind * (f[j] - fi) >= -tol:
            j -= 1
        lo[e] = j + 1
        j = i + 1
        while j < n and kind * (f[j] - fi) >= -tol:
            j += 1
        hi[e] = j - 1
    return ii, kk, lo, hi


@njit(cache=True)
def merge_cusps_kernel(cusps, q_light, merge_pts, merge_dist):
    """:func:`~shapeshaper.ct.cusps.merge_cusps` of the sorted distinct cusp indices ``cusps``:
    each kept unless within ``merge_pts`` points of the last kept one, or within ``merge_dist``
    of it at ``q_light``."""
    out = np.empty(cusps.shape[0], dtype=np.int64)
    m = 0
    for c in cusps:
        if m:
            b = out[m - 1]
            if c - b <= merge_pts:
                continue
            if math.hypot(q_light[c, 0] - q_light[b, 0], q_light[c, 1] - q_light[b, 1]) <= merge_dist:
                continue
        out[m] = c
        m += 1
    return out[:m].copy()


@njit(cache=True)
def near_cusps_kernel(q, q_light, at, cusps, merge_pts, merge_dist):
    """For each index of ``at``: whether a cusp (indices ``cusps``) is within ``merge_pts``
    points of it, or within ``merge_dist`` (input units) of ``q[at]`` at the cusp's ``q_light``."""
    out = np.zeros(at.shape[0], dtype=np.bool_)
    for b in range(at.shape[0]):
        i = at[b]
        for c in cusps:
            if abs(i - c) <= merge_pts or math.hypot(q[i, 0] - q_light[c, 0], q[i, 1] - q_light[c, 1]) <= merge_dist:
                out[b] = True
                break
    return out


@njit(cache=True)
def end_distance_kernel(q0, p0, p1, ez, ew):
    """Whether each point of ``q0`` is farther than ``ez``, and than ``ew``, from both ``p0`` and
    ``p1`` (the stroke's end points; by ``math.hypot``, read from the squares where they tell):
    two boolean arrays."""
    n = q0.shape[0]
    far = np.empty(n, dtype=np.bool_)
    far_w = np.empty(n, dtype=np.bool_)
    ez_lo, ez_hi = _square_band(ez)
    ew_lo, ew_hi = _square_band(ew)
    for i in range(n):
        dx0 = q0[i, 0] - p0[0]
        dy0 = q0[i, 1] - p0[1]
        dx1 = q0[i, 0] - p1[0]
        dy1 = q0[i, 1] - p1[1]
        far[i] = _hypot_vs(dx0, dy0, ez, ez_lo, ez_hi) > 0 and _hypot_vs(dx1, dy1, ez, ez_lo, ez_hi) > 0
        far_w[i] = _hypot_vs(dx0, dy0, ew, ew_lo, ew_hi) > 0 and _hypot_vs(dx1, dy1, ew, ew_lo, ew_hi) > 0
    return far, far_w


@njit(cache=True, inline="always")
def _interp_in(xv, xp, fp, j):
    """``np.interp``'s value at ``xv`` in its interval ``xp[j] <= xv < xp[j + 1]``: its slope, its
    exact knot value, and its fallbacks where the product is NaN."""
    if xp[j] == xv:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (xv - xp[j]) + fp[j]
    if np.isnan(r):
        r = slope * (xv - xp[j + 1]) + fp[j + 1]
        if np.isnan(r) and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


@njit(cache=True)
def interp_kernel(x, xp, fp):
    """``np.interp(x, xp, fp)`` for increasing ``xp`` (at least 2 points) and finite ``x``: the same
    interval (the last ``j`` with ``xp[j] <= x``), the same slope and the same end values."""
    n = xp.shape[0]
    out = np.empty(x.shape[0])
    j = 0
    for i in range(x.shape[0]):
        xv = x[i]
        if xv < xp[0]:
            out[i] = fp[0]
            continue
        if xv >= xp[n - 1]:
            out[i] = fp[n - 1]
            continue
        if not (xp[j] <= xv):
            j = 0
        while xp[j + 1] <= xv:
            j += 1
        out[i] = _interp_in(xv, xp, fp, j)
    return out


@njit(cache=True)
def linspace_kernel(stop, num):
    """``np.linspace(0.0, stop, num)`` (num >= 2)."""
    div = num - 1
    step = stop / div
    out = np.empty(num)
    for i in range(num):
        out[i] = (i * step if step != 0 else (i / div) * stop) + 0.0
    out[num - 1] = stop
    return out


@njit(cache=True)
def arc_kernel(x, y, size_eps, h):
    """The arc-length resampling of :func:`~shapeshaper.ct.stroke.resample_stroke`: the input
    samples ``(x, y)`` (:func:`resample_kernel`, runs within ``size_eps`` of one position
    collapsed) at ``m = max(ceil(total / h) + 1, 9)`` uniformly spaced arc positions.

    Returns ``(s_idx, q0, total, spacing)``: the arc positions and their points' input sample
    index (the middle of a resting run) as the rows of one (2, m) array, the points ``(m, 2)``,
    the arc length and the median step (of every ``len // 256``-th step longer than
    ``size_eps``; 0 if none)."""
    d, nz, xs, ys, mid, s_u = resample_kernel(x, y, size_eps)
    total = s_u[s_u.shape[0] - 1]
    dm = d[nz]
    sub = dm[:: max(1, dm.shape[0] // 256)]
    spacing = median_kernel(sub) if sub.shape[0] else 0.0
    m = max(int(math.ceil(total / h)) + 1, 9)
    s_idx = np.empty((2, m))
    s_idx[0] = linspace_kernel(total, m)
    s = s_idx[0]
    q0 = np.empty((m, 2))
    idx = s_idx[1]
    # interp_kernel of xs, ys and mid at once: the same interval of s_u for all three
    n = s_u.shape[0]
    j = 0
    for i in range(m):
        xv = s[i]
        if xv < s_u[0]:
            q0[i, 0], q0[i, 1], idx[i] = xs[0], ys[0], mid[0]
            continue
        if xv >= s_u[n - 1]:
            q0[i, 0], q0[i, 1], idx[i] = xs[n - 1], ys[n - 1], mid[n - 1]
            continue
        if not (s_u[j] <= xv):
            j = 0
        while s_u[j + 1] <= xv:
            j += 1
        q0[i, 0] = _interp_in(xv, s_u, xs, j)
        q0[i, 1] = _interp_in(xv, s_u, ys, j)
        idx[i] = _interp_in(xv, s_u, mid, j)
    return s_idx, q0, total, spacing


@njit(cache=True)
def wiggles_kernel(q, thw, turn, kr, reach, axis_tol, move, wmerge, cusp_pts, far_w, b_axis, b_index, cusps):
    """The wiggles of :func:`~shapeshaper.ct.wiggles.find_wiggles` but for its test against the
    stroke's ends: the persistent extrema (above ``turn``) of the tangent angle ``thw`` of the
    curve ``q`` (n, 2) whose tangent, or the chord of ``kr`` points either side, is within
    ``axis_tol`` of an axis, where ``far_w``, the stationary coordinate goes on the same way by
    ``move`` within ``reach`` points either side, the angle turns back by ``turn`` on both sides,
    no bump (``b_axis``, ``b_index``) of that coordinate is within ``wmerge`` points and no cusp
    within ``cusp_pts`` points. Angles in radians; returns their indices."""
    ii, kk = persistent_extrema_kernel(thw, turn)
    mx = q.shape[0]
    found = np.empty(ii.shape[0], dtype=np.int64)
    nf = 0
    two_pi = 2 * math.pi
    for e in range(ii.shape[0]):
        iw = ii[e]
        kind = kk[e]
        c0 = max(iw - kr, 0)
        c1 = min(iw + kr, mx - 1)
        th0 = math.atan2(q[c1, 1] - q[c0, 1], q[c1, 0] - q[c0, 0])
        th0 += two_pi * int(np.rint((thw[iw] - th0) / two_pi))
        r = int(np.rint(thw[iw] / (math.pi / 2)))
        axis_ang = r * math.pi / 2
        if min(abs(thw[iw] - axis_ang), abs(th0 - axis_ang)) > axis_tol:
            continue
        i = iw
        if not far_w[i]:
            continue
        ax = 1 if r % 2 == 0 else 0  # tangent along x: V stationary
        near_bump = False
        for b in range(b_axis.shape[0]):
            if b_axis[b] == ax and abs(b_index[b] - i) <= wmerge:
                near_bump = True
                break
        if near_bump:
            continue
        d1 = q[max(i - reach, 0), ax] - q[i, ax]
        d2 = q[min(i + reach, mx - 1), ax] - q[i, ax]
        if not (d1 * d2 < 0 and min(abs(d1), abs(d2)) >= move):
            continue
        j0 = max(iw - reach, 0)
        j1 = min(iw + reach, mx - 1)
        back = -math.inf
        for j in range(j0, iw + 1):
            back = max(back, kind * (thw[iw] - thw[j]))
        on = -math.inf
        for j in range(iw, j1 + 1):
            on = max(on, kind * (thw[iw] - thw[j]))
        if min(back, on) < turn:
            continue
        near_cusp = False
        for c in cusps:
            if abs(c - i) <= cusp_pts:
                near_cusp = True
                break
        if near_cusp:
            continue
        found[nf] = i
        nf += 1
    return found[:nf].copy()


@njit(cache=True)
def nearest_sample_kernel(raw, idx, i, px, py):
    """:func:`~shapeshaper.ct.stroke.nearest_sample` without a tip direction: of the input samples
    ``raw`` between those of resampled points ``i - 2`` and ``i + 2`` (``idx``: input sample of
    each), the middle one of those nearest to ``(px, py)`` (:func:`nearest_point_kernel`); the
    sample ``idx[i]`` rounded if there are none."""
    m = idx.shape[0]
    a0 = int(math.floor(idx[max(i - 2, 0)]))
    a1 = min(int(math.ceil(idx[min(i + 2, m - 1)])) + 1, raw.shape[0])
    if a1 <= a0:
        return int(np.rint(idx[i]))
    return a0 + nearest_point_kernel(raw[a0:a1], px, py)


@njit(cache=True)
def interp_one(xv, xp, fp):
    """``np.interp(xv, xp, fp)`` of one point ``xv`` for increasing ``xp``, as
    :func:`interp_kernel`."""
    n = xp.shape[0]
    if n == 1 or xv < xp[0]:
        return fp[0]
    if xv >= xp[n - 1]:
        return fp[n - 1]
    lo = 0
    hi = n - 1
    while hi - lo > 1:  # xp[lo] <= xv < xp[hi]
        mid = (lo + hi) // 2
        if xp[mid] <= xv:
            lo = mid
        else:
            hi = mid
    return _interp_in(xv, xp, fp, lo)


@njit(cache=True)
def chord_kernel(s, q, s0, s1):
    """The chord of the curve ``q`` (n, 2) at arc positions ``s`` from arc position ``s0`` to
    ``s1`` (each point interpolated as ``np.interp`` does): a 2-vector."""
    out = np.empty(2)
    for c in range(2):
        col = q[:, c]
        out[c] = interp_one(s1, s, col) - interp_one(s0, s, col)
    return out


@njit(cache=True)
def cusp_sample_kernel(raw, idx, i, tx, ty):
    """:func:`~shapeshaper.ct.stroke.nearest_sample` of a cusp whose tip points to ``(tx, ty)``:
    of the input samples ``raw`` between those of resampled points ``i - 2`` and ``i + 2``
    (``idx``: input sample of each), the middle one of those farthest along the tip
    (:func:`middle_of_least_kernel` of ``-(seg @ tip)``). -2 if there are no samples; -1 if a
    sample is within rounding of the cut of the farthest (its 2-term dot product summed otherwise
    could fall on the other side): left to numpy."""
    m = idx.shape[0]
    a0 = int(math.floor(idx[max(i - 2, 0)]))
    a1 = min(int(math.ceil(idx[min(i + 2, m - 1)])) + 1, raw.shape[0])
    if a1 <= a0:
        return -2
    n = a1 - a0
    d = np.empty(n)
    e = np.empty(n)
    u = 2.0 ** -50  # as in run_tips_kernel: twice what any way of summing two products needs
    lo = math.inf
    hi = math.inf
    for j in range(n):
        px = raw[a0 + j, 0] * tx
        py = raw[a0 + j, 1] * ty
        d[j] = -(px + py)
        e[j] = u * (abs(px) + abs(py)) + 1e-300
        lo = min(lo, d[j] - e[j])
        hi = min(hi, d[j] + e[j])
    # the cut numpy takes, d.min() + 1e-9 (1 + |d.min()|), grows with its minimum
    cut_lo = lo + 1e-9 * (1.0 + abs(lo))
    cut_hi = hi + 1e-9 * (1.0 + abs(hi))
    cut_lo -= u * abs(cut_lo) + 1e-300
    cut_hi += u * abs(cut_hi) + 1e-300
    cnt = 0
    for j in range(n):
        if d[j] + e[j] < cut_lo:
            cnt += 1
        elif not (d[j] - e[j] > cut_hi):
            return -1
    want = cnt // 2
    for j in range(n):
        if d[j] + e[j] < cut_lo:
            if want == 0:
                return a0 + j
            want -= 1
    return -1


@njit(cache=True)
def nearest_samples_kernel(raw, idx, ii, pos, tips):
    """:func:`~shapeshaper.ct.stroke.nearest_sample` of many points of one stroke: of point ``r``
    at ``pos[r]`` (n, 2) around resampled point ``ii[r]``, :func:`cusp_sample_kernel` where its
    tip direction ``tips[r]`` (n, 2) is not zero (its -1 and -2 handed back: left to numpy), else
    :func:`nearest_sample_kernel`. An array of input sample indices."""
    n = ii.shape[0]
    out = np.empty(n, dtype=np.int64)
    for r in range(n):
        tx = tips[r, 0]
        ty = tips[r, 1]
        if tx != 0 or ty != 0:
            out[r] = cusp_sample_kernel(raw, idx, ii[r], tx, ty)
        else:
            out[r] = nearest_sample_kernel(raw, idx, ii[r], pos[r, 0], pos[r, 1])
    return out


@njit(cache=True)
def chord_cos_pair_kernel(s1, q1, a1, b1, s2, q2, a2, b2):
    """The cosine's magnitude of the angle between the chords of two curves (:func:`chord_kernel`
    of ``q1`` at arc positions ``s1`` from ``a1`` to ``b1``, of ``q2`` likewise): the chords' dot
    product over the product of their lengths (at least 1e-300), unitless."""
    t1 = chord_kernel(s1, q1, a1, b1)
    t2 = chord_kernel(s2, q2, a2, b2)
    dot = t1[0] * t2[0] + t1[1] * t2[1]
    lengths = math.hypot(t1[0], t1[1]) * math.hypot(t2[0], t2[1])
    return abs(dot) / max(lengths, 1e-300)


@njit(cache=True)
def near_end_kernel(s_val, s, exc, v0, v1, zone):
    """:meth:`~shapeshaper.ct.meeting_scene.MeetingScene.near_end` of arc position ``s_val`` on the
    stroke whose coarse vertices are ``v0 .. v1`` (arc positions ``s``, excursions ``exc``): 0 if
    the excursion from its first vertex there (:func:`interp_one`) is within ``zone``, 1 if the
    one from its last vertex is, else -1."""
    ss = s[v0 : v1 + 1]
    if interp_one(s_val, ss, exc[v0, v0 : v1 + 1]) <= zone:
        return 0
    if interp_one(s_val, ss, exc[v1, v0 : v1 + 1]) <= zone:
        return 1
    return -1
