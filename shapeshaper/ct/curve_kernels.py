"""Numba kernels of one stroke's own critical points (:mod:`shapeshaper.ct.curve`): the steps of
:mod:`~shapeshaper.ct.extrema`, :mod:`~shapeshaper.ct.cusps` and :mod:`~shapeshaper.ct.wiggles`
in two calls, one before numpy's transcendental functions (:func:`curve_scan_kernel`: the end
distances, the chords whose turns need ``arccos``, the plateaus, the gradient whose angle needs
``arctan2``) and one after them and the turns (:func:`curve_cps_kernel`).

Both string together the same kernels of :mod:`shapeshaper.ct.kernels` those steps call, in the
same order, and the bookkeeping between them (which extrema and tips lie inside the stroke, which
cusps merge, which bumps are part of a cusp), so the critical points are the same bit for bit.
The Gaussian smoothing and the pen speed (kernels of their own, with numpy's ways for their edge
cases) stay between them, called from Python: a kernel compiled into another is compiled again
with it. Where a tip is too close to call without numpy, :func:`curve_cps_kernel` says so and the
caller runs the steps one by one. Compiled with ``cache=True``; indices are of the resampled
curve, lengths in the input's units.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from shapeshaper.ct.kernels import (
    cusp_chords_kernel,
    end_distance_kernel,
    gradient_kernel,
    merge_cusps_kernel,
    near_cusps_kernel,
    normalise_kernel,
    plateaus_kernel,
    run_tips_kernel,
    smooth_columns_kernel,
    unwrap_kernel,
    wiggles_kernel,
)

__all__ = ["plateaus_both_kernel", "curve_scan_kernel", "smooth_scan_kernel", "curve_cps_kernel"]


@njit(cache=True)
def plateaus_both_kernel(q, eps, tol):
    """:func:`~shapeshaper.ct.kernels.plateaus_kernel` of both coordinates of the curve ``q``
    (n, 2): rows ``(axis, kind, lo, hi)`` of an ``(4, n_extrema)`` array, U's extrema first."""
    _, k0, lo0, hi0 = plateaus_kernel(np.ascontiguousarray(q[:, 0]), eps, tol)
    _, k1, lo1, hi1 = plateaus_kernel(np.ascontiguousarray(q[:, 1]), eps, tol)
    n0 = k0.shape[0]
    out = np.empty((4, n0 + k1.shape[0]), dtype=np.int64)
    for e in range(n0):
        out[0, e] = 0
        out[1, e] = k0[e]
        out[2, e] = lo0[e]
        out[3, e] = hi0[e]
    for e in range(k1.shape[0]):
        out[0, n0 + e] = 1
        out[1, n0 + e] = k1[e]
        out[2, n0 + e] = lo1[e]
        out[3, n0 + e] = hi1[e]
    return out


@njit(cache=True)
def curve_scan_kernel(q, q0, q_light, qw, ends, ez, ew, k, cos_pre, l1, l2, kk, eps, tol):
    """The steps of :func:`~shapeshaper.ct.curve.stroke_cps` before numpy's ``arccos`` and
    ``arctan2``, for the smoothed curve ``q``, the unsmoothed ``q0``, the lightly smoothed
    ``q_light`` and ``qw``, ``q`` smoothed to the wiggles' scale (n, 2).

    ``far``, ``far_w``: the points of ``q0`` farther than ``ez`` and ``ew`` from both stroke ends
    ``ends`` (rows: start, end; :func:`~shapeshaper.ct.kernels.end_distance_kernel`); the cusp
    chords of ``q_light`` (:func:`~shapeshaper.ct.kernels.cusp_chords_kernel` with
    ``k, cos_pre, l1, l2, kk``; none if it has no more than ``2 k + 1`` points);
    :func:`plateaus_both_kernel` of ``q`` (``eps``, ``tol``); and the gradient of ``qw``.

    Returns ``(far, far_w, cand, ib, jf, cosv, good, tip, plateaus, g)``."""
    far, far_w = end_distance_kernel(q0, ends[0], ends[1], ez, ew)
    if q_light.shape[0] > 2 * k + 1:
        cand, ib, jf, cosv, good, tip = cusp_chords_kernel(q_light, k, cos_pre, l1, l2, kk)
    else:
        cand = np.empty(0, dtype=np.int64)
        ib = np.empty(0, dtype=np.int64)
        jf = np.empty(0, dtype=np.int64)
        cosv = np.empty((2, 0))
        good = np.empty((2, 0), dtype=np.bool_)
        tip = np.empty((0, 2))
    return far, far_w, cand, ib, jf, cosv, good, tip, plateaus_both_kernel(q, eps, tol), gradient_kernel(qw)


@njit(cache=True)
def smooth_scan_kernel(q, q0, e, r_light, stroke_q0, ez, ew, k, cos_pre, l1, l2, kk, eps, tol):
    """:func:`curve_scan_kernel` with its two smoothings done here: ``q_light`` is ``q0`` and
    ``qw`` is ``q`` smoothed (:func:`~shapeshaper.ct.kernels.smooth_columns_kernel`, each
    Gaussian's radius below the curve's length) by the weights ``e[:2 r_light + 1]`` and
    ``e[2 r_light + 1:]`` normalised (``e``: numpy's ``exp`` of
    :func:`~shapeshaper.ct.kernels.gauss_exponents_pair_kernel`); the ends are the first and last
    rows of ``stroke_q0``, the stroke's own unsmoothed points.

    Returns ``(q_light, cosv, g, tip, bools, ints)``: the arrays Python reads, and the rest of
    :func:`curve_scan_kernel`'s packed (a boxed array costs more than views of one): ``bools``
    is ``far``, ``far_w`` and ``good`` (flattened) one after the other, ``ints`` is ``cand``,
    ``ib``, ``jf`` and ``plateaus`` (flattened)."""
    n_light = 2 * r_light + 1
    q_light = smooth_columns_kernel(q0, normalise_kernel(e[:n_light].copy()))
    qw = smooth_columns_kernel(q, normalise_kernel(e[n_light:].copy()))
    ends = np.empty((2, 2))
    last = stroke_q0.shape[0] - 1
    ends[0, 0] = stroke_q0[0, 0]
    ends[0, 1] = stroke_q0[0, 1]
    ends[1, 0] = stroke_q0[last, 0]
    ends[1, 1] = stroke_q0[last, 1]
    far, far_w, cand, ib, jf, cosv, good, tip, plateaus, g = curve_scan_kernel(q, q0, q_light, qw, ends, ez, ew, k,
                                                                               cos_pre, l1, l2, kk, eps, tol)
    n = far.shape[0]
    nc = cand.shape[0]
    bools = np.empty(2 * n + 2 * nc, dtype=np.bool_)
    bools[:n] = far
    bools[n : 2 * n] = far_w
    bools[2 * n :] = good.ravel()
    ints = np.empty(3 * nc + plateaus.size, dtype=np.int64)
    ints[:nc] = cand
    ints[nc : 2 * nc] = ib
    ints[2 * nc : 3 * nc] = jf
    ints[3 * nc :] = plateaus.ravel()
    return q_light, cosv, g, tip, bools, ints


@njit(cache=True, inline="always")
def _inside(i, off, m, ez, far):
    """Whether point ``i`` lies inside the stroke: more than ``ez`` points from both ends of its
    own points ``off .. off + m - 1`` and away from its end points in space (``far``)."""
    return ez < i - off < m - 1 - ez and far[i]


@njit(cache=True)
def _sorted_distinct(a):
    """The distinct values of the short integer array ``a``, sorted (``np.unique``)."""
    s = a.copy()
    for i in range(1, s.shape[0]):  # insertion sort: a stroke has a handful of cusps
        v = s[i]
        j = i - 1
        while j >= 0 and s[j] > v:
            s[j + 1] = s[j]
            j -= 1
        s[j + 1] = v
    m = 0
    for i in range(s.shape[0]):
        if m == 0 or s[i] != s[m - 1]:
            s[m] = s[i]
            m += 1
    return s[:m].copy()


@njit(cache=True)
def curve_cps_kernel(q, q_light, far, far_w, off, m, ez, plateaus, ok, turn, tipdir, merge, merge_dist, thw_raw, wturn,
                     kr, reach, axis_tol, move, wmerge, cusp_pts):
    """The B, C and W of :func:`~shapeshaper.ct.curve.curve_cps` from the turns at every point.

    Args:
        q, q_light, far, far_w, off, m: as in :func:`~shapeshaper.ct.curve.curve_cps`;
            ``ez``: the end zone in points.
        plateaus: :func:`plateaus_both_kernel` of ``q`` (the bumps' extrema and plateaus).
        ok, turn, tipdir: the turning points of ``q_light`` (by the turn, or by a smaller turn
            where the pen slows), the turn and the tip direction at each
            (:func:`~shapeshaper.ct.kernels.cusp_turns_kernel`,
            :func:`~shapeshaper.ct.kernels.slow_cusps_kernel`).
        merge, merge_dist: the cusp merge distances, points and input units.
        thw_raw: the tangent angle at the wiggles' scale, before unwrapping (numpy's arctan2).
        wturn, kr, reach, axis_tol, move, wmerge, cusp_pts: the tolerances of
            :func:`~shapeshaper.ct.kernels.wiggles_kernel` (:func:`~shapeshaper.ct.wiggles.wiggle_args`).

    Returns:
        ``(done, ints, dirs)``: not ``done`` where a tip is too close to call without numpy
        (nothing else is set then); ``ints``: the numbers of cusps, bumps kept and wiggles, then
        the cusps' indices in ``q_light`` (merged, sorted), whether each has a tip direction (1,
        it is a tip of a turn, or 0), the bumps kept (indices, axes, kinds +1 maximum / -1
        minimum, in their order) and the wiggles' indices, one after the other; ``dirs``: the
        direction each cusp's tip points to. Indices are of ``q`` (subtract ``off`` for the
        stroke's own).
    """
    fail = (False, np.zeros(3, dtype=np.int64), np.empty((0, 2)))
    # B: extrema whose whole plateau lies inside, at the plateau's middle
    nb_all = plateaus.shape[1]
    bi = np.empty(nb_all, dtype=np.int64)
    ba = np.empty(nb_all, dtype=np.int64)
    bk = np.empty(nb_all, dtype=np.int64)
    nb = 0
    for e in range(nb_all):
        lo = plateaus[2, e]
        hi = plateaus[3, e]
        if _inside(lo, off, m, ez, far) and _inside(hi, off, m, ez, far):
            bi[nb] = (lo + hi) // 2
            ba[nb] = plateaus[0, e]
            bk[nb] = plateaus[1, e]
            nb += 1
    # C by turns: every run of turning points, its tip the point farthest along the cusp
    r0, _, at, tips = run_tips_kernel(q_light, ok, turn, tipdir)
    tc = np.empty(r0.shape[0], dtype=np.int64)
    td = np.empty((r0.shape[0], 2))
    n_tc = 0
    for r in range(r0.shape[0]):
        i = tips[r]
        if i < 0:
            return fail
        if _inside(i, off, m, ez, far):
            tc[n_tc] = i
            td[n_tc, 0] = tipdir[at[r], 0]
            td[n_tc, 1] = tipdir[at[r], 1]
            n_tc += 1
    tc = tc[:n_tc]
    td = td[:n_tc]
    # C by a U and a V extremum together (each V extremum used once), then merged
    used = np.zeros(nb, dtype=np.bool_)
    both = np.empty(nb, dtype=np.int64)
    n_both = 0
    for u in range(nb):
        if ba[u] != 0:
            continue
        for v in range(nb):
            if ba[v] != 1 or used[v]:
                continue
            if abs(bi[u] - bi[v]) <= merge:
                both[n_both] = (bi[u] + bi[v]) // 2
                n_both += 1
                used[u] = True
                used[v] = True
                break
    all_c = np.empty(tc.shape[0] + n_both, dtype=np.int64)
    all_c[: tc.shape[0]] = tc
    all_c[tc.shape[0] :] = both[:n_both]
    cusps = np.empty(0, dtype=np.int64)
    if all_c.shape[0]:
        cusps = merge_cusps_kernel(_sorted_distinct(all_c), q_light, merge, merge_dist)
    dirs = np.zeros((cusps.shape[0], 2))
    has_dir = np.zeros(cusps.shape[0], dtype=np.bool_)
    for c in range(cusps.shape[0]):
        for t in range(tc.shape[0]):
            if tc[t] == cusps[c]:
                dirs[c, 0] = td[t, 0]
                dirs[c, 1] = td[t, 1]
                has_dir[c] = True
                break
    # B that are not part of a cusp
    keep = np.empty(nb, dtype=np.int64)
    n_keep = 0
    if nb:
        near = near_cusps_kernel(q, q_light, bi[:nb].copy(), cusps, merge, merge_dist)
        for b in range(nb):
            if not (used[b] or near[b]):
                keep[n_keep] = b
                n_keep += 1
    keep = keep[:n_keep]
    # W, beside neither a bump of their coordinate nor a cusp
    thw = unwrap_kernel(thw_raw)
    found = wiggles_kernel(q, thw, wturn, kr, reach, axis_tol, move, wmerge, cusp_pts, far_w, ba[:nb].copy(),
                           bi[:nb].copy(), cusps)
    wig = np.empty(found.shape[0], dtype=np.int64)
    n_w = 0
    for i in found:
        if _inside(i, off, m, ez, far):
            wig[n_w] = i
            n_w += 1
    nc = cusps.shape[0]
    nk = keep.shape[0]
    out = np.empty(3 + 2 * nc + 3 * nk + n_w, dtype=np.int64)
    out[0] = nc
    out[1] = nk
    out[2] = n_w
    out[3 : 3 + nc] = cusps
    for c in range(nc):
        out[3 + nc + c] = 1 if has_dir[c] else 0
    at = 3 + 2 * nc
    for r in range(nk):
        out[at + r] = bi[keep[r]]
        out[at + nk + r] = ba[keep[r]]
        out[at + 2 * nk + r] = bk[keep[r]]
    out[at + 3 * nk :] = wig[:n_w]
    return True, out, dirs
