"""The critical points of one stroke's own curve: bumps (B), cusps (C) and wiggles (W).

A stroke whose ends meet is analysed periodically. All lengths are fractions of the shape size
(see :class:`~shapeshaper.ct.params.CTParams`); indices are of the resampled stroke.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.curve_kernels import curve_cps_kernel, curve_scan_kernel, smooth_scan_kernel
from shapeshaper.ct.cusps import chord_args, coincident_extrema_cusps, merge_cusps, speed_tiers, turn_cusps
from shapeshaper.ct.extrema import BUMP_NAMES, find_bumps
from shapeshaper.ct.kernels import gauss_exponents_pair_kernel, near_cusps_kernel, slow_cusps_kernel, slow_turns_kernel
from shapeshaper.ct.params import CTParams
from shapeshaper.ct.stroke import SPEED_WEIGHTS, PenSpeed, ResampledStroke, compiled_gauss_radius, gauss_smooth
from shapeshaper.ct.wiggles import find_wiggles, wiggle_args, wiggle_extra

__all__ = ["stroke_cps", "curve_cps"]


def stroke_cps(st: ResampledStroke, size: float, p: CTParams) -> list[tuple[str, int, str | None]]:
    """B, C, W of one stroke: list of (type, resampled index, orientation); ``size``: the shape
    size, input units. Records the cusps on ``st`` (``cusps``, ``cusp_tips``, ``cusp_dirs``).

    A closed stroke (its ends within ``meet_frac``) is analysed periodically: the path continues
    through the join, so extrema next to it are not cancelled against the end points.
    """
    m = len(st.q)
    if st.length <= 0 or m < 5:
        return []
    h = float(st.s[1] - st.s[0])
    closed = float(np.hypot(*(st.q0[0] - st.q0[-1]))) < p.meet_frac * size and st.length > 4 * p.meet_frac * size
    w = m // 3 if closed else 0
    if closed:
        q0 = np.concatenate((st.q0[-w - 1 : -1], st.q0, st.q0[1 : w + 1]))
        idx = np.concatenate((st.idx[-w - 1 : -1], st.idx, st.idx[1 : w + 1]))
        q = gauss_smooth(q0, st.sigma / h)
    else:
        q0, q, idx = st.q0, st.q, st.idx
    light = max(p.cusp_smooth_frac * size, 0.25 * st.spacing)
    found, dirs, q_light = _fused_cps(st, q, q0, idx, h, size, p, w, m, light)
    st.cusps = [c for t, c, _ in found if t == "C"]
    st.cusp_dirs = {c: dirs.get(c) for c in st.cusps}
    st.cusp_tips = {c: q_light[c + w].copy() for c in st.cusps}
    return found


def curve_cps(
    q: np.ndarray,
    q_light: np.ndarray,
    speed: PenSpeed,
    idx: np.ndarray,
    far: np.ndarray,
    h: float,
    size: float,
    p: CTParams,
    off: int,
    m: int,
    sigma: float,
    spacing: float,
    far_w: np.ndarray | None = None,
) -> tuple[list[tuple[str, int, str | None]], dict[int, np.ndarray]]:
    """B, C, W of the curve ``q``.

    Args:
        q: the smoothed curve, ``(n, 2)``, input units, resampled ``h`` apart (smoothing scale
            ``sigma``); ``q_light``: the same less smoothed, for cusps.
        speed: relative pen speed at the input samples; ``idx``: input sample of each point.
        far: points away from the stroke's ends in space; ``far_w``: far enough for a wiggle.
        size: the shape size; ``spacing``: median distance between input samples (input units).
        off, m: the stroke's own points are ``off .. off + m - 1`` of ``q`` (a closed stroke is
            padded on both sides).

    Returns:
        (type, index minus ``off``, orientation) of every C, then every B, then every W; and the
        direction each cusp's tip points to, by the same index.
    """
    ez = p.end_zone_frac * size / h

    def inside(i: float) -> bool:
        return ez < i - off < m - 1 - ez and bool(far[int(i)])

    bumps = find_bumps(q, size, p, inside)
    cusps, cusp_dir = turn_cusps(q_light, speed, idx, h, size, p, spacing, inside, off)
    merge = p.cusp_merge_frac * size / h
    both, used = coincident_extrema_cusps(bumps, merge)
    cusps = merge_cusps(cusps + both, q_light, merge, p.cusp_merge_frac * size)
    out: list[tuple[str, int, str | None]] = [("C", c, None) for c in cusps]
    if bumps:
        at_cusp = near_cusps_kernel(np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(q_light, dtype=float),
                                    np.array([b.index for b in bumps], dtype=np.int64),
                                    np.array(cusps, dtype=np.int64), float(merge),
                                    float(p.cusp_merge_frac * size)).tolist()
        for b, near in zip(bumps, at_cusp):
            if id(b) in used or near:
                continue
            out.append(("B", b.index, b.orientation))
    for i in find_wiggles(q, sigma, h, size, p, bumps, cusps, merge, inside, far_w):
        out.append(("W", i, None))
    return [(t, i - off, o) for t, i, o in out], cusp_dir


def _smoothed_scan(st: ResampledStroke, q: np.ndarray, q0: np.ndarray, h: float, size: float, p: CTParams,
                   light: float) -> tuple:
    """``q_light`` (``q0`` smoothed by ``light``, input units) and :func:`curve_scan_kernel` of
    ``q``, ``q0``: in one kernel call (:func:`smooth_scan_kernel`, both Gaussians' weights from one
    ``exp``) unless a smoothing is one of :func:`~shapeshaper.ct.stroke.gauss_smooth`'s edge cases
    (too narrow, too wide, longer than the curve)."""
    sl, sw = light / h, wiggle_extra(st.sigma, size, p) / h
    n = len(q)
    rl, rw = compiled_gauss_radius(sl, n), compiled_gauss_radius(sw, n)
    scan_args = (float(p.end_zone_frac * size), float(p.wiggle_end_frac * size), *chord_args(h, size, p, st.spacing),
                 float(p.prominence_frac * size), float(p.plateau_frac * size))
    if rl >= 0 and rw >= 0:
        e = np.exp(gauss_exponents_pair_kernel(rl, sl, rw, sw))
        q_light, cosv, g, tip, bools, ints = smooth_scan_kernel(q, q0, e, rl, st.q0, *scan_args)
        nc = len(tip)
        good = bools[2 * n :].reshape(2, nc)
        plateaus = ints[3 * nc :].reshape(4, -1)
        return (q_light, bools[:n], bools[n : 2 * n], ints[:nc], ints[nc : 2 * nc], ints[2 * nc : 3 * nc], cosv, good,
                tip, plateaus, g)
    q_light = np.ascontiguousarray(gauss_smooth(q0, sl), dtype=float)
    qw = np.ascontiguousarray(gauss_smooth(q, sw), dtype=float)
    return (q_light, *curve_scan_kernel(q, q0, q_light, qw, st.q0[[0, -1]], *scan_args))


def _fused_cps(st: ResampledStroke, q: np.ndarray, q0: np.ndarray, idx: np.ndarray, h: float, size: float,
               p: CTParams, off: int, m: int,
               light: float) -> tuple[list[tuple[str, int, str | None]], dict[int, np.ndarray], np.ndarray]:
    """:func:`stroke_cps`'s end distances and :func:`curve_cps` of the (padded) curve ``q``,
    ``q0`` (input samples ``idx``) by the kernels of :mod:`~shapeshaper.ct.curve_kernels`, the
    cusps' points smoothed by ``light`` (input units): the CPs, the tips' directions and
    ``q_light``; the steps one by one where a tip is too close to call without numpy."""
    q = np.ascontiguousarray(q, dtype=float)
    q0 = np.ascontiguousarray(q0, dtype=float)
    # far: also away from the end points in space (a pen resting at an end with tremor makes arc
    # length); far_w: a wiggle is a feature of the middle of a stroke
    q_light, far, far_w, cand, ib, jf, cosv, good, tip, plateaus, g = _smoothed_scan(st, q, q0, h, size, p, light)
    if len(cand):
        # where the turn is smaller, the pen's slowest speed between the chords' far ends decides
        tiers = speed_tiers(p)
        mx, nc = len(q_light), len(cand)
        speed_done, floats, ok, ints = slow_turns_kernel(
            mx, cand, np.degrees(np.arccos(cosv)), good, tip, ib, jf, np.ascontiguousarray(idx, dtype=float),
            float(p.cusp_turn_deg), float(p.cusp_turn_slow_deg), st.speed.raw, SPEED_WEIGHTS, float(st.speed.med),
            tiers)
        turn, tipdir = floats[:mx], floats[mx + nc :].reshape(mx, 2)
        if not speed_done:
            na = len(ints) // 3
            slow_cusps_kernel(ok, cand, ints[:na], floats[mx : mx + nc],
                              st.speed.window_mins_array(ints[na : 2 * na], ints[2 * na :]), tiers)
    else:
        turn, ok, tipdir = np.zeros(0), np.zeros(0, dtype=bool), np.zeros((0, 2))
    merge = p.cusp_merge_frac * size / h
    res = curve_cps_kernel(
        q, q_light, far, far_w, off, m, p.end_zone_frac * size / h, plateaus, ok, turn, tipdir, float(merge),
        float(p.cusp_merge_frac * size), np.arctan2(g[:, 1], g[:, 0]), *wiggle_args(h, size, p, merge))
    if not res[0]:
        found, cusp_dir = curve_cps(q, q_light, st.speed, idx, far, h, size, p, off, m, st.sigma, st.spacing, far_w)
        return found, cusp_dir, q_light
    ints_l, dirs = res[1].tolist(), res[2]
    n_c, n_b = ints_l[0], ints_l[1]
    cl, has_dir = ints_l[3 : 3 + n_c], ints_l[3 + n_c : 3 + 2 * n_c]
    b0 = 3 + 2 * n_c
    out: list[tuple[str, int, str | None]] = [("C", c - off, None) for c in cl]
    out += [("B", i - off, BUMP_NAMES[ax][kind > 0])
            for i, ax, kind in zip(ints_l[b0 : b0 + n_b], ints_l[b0 + n_b : b0 + 2 * n_b],
                                   ints_l[b0 + 2 * n_b : b0 + 3 * n_b])]
    out += [("W", i - off, None) for i in ints_l[b0 + 3 * n_b :]]
    return out, {c - off: dirs[r] for r, c in enumerate(cl) if has_dir[r]}, q_light
