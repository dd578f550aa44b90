"""Catastrophe-theory analysis of a drawn shape: its critical points (Sect. 3, Figs. 3-5).

Input: strokes of 2-D points sampled uniformly in time (a camera track, a trace file, or a predicted
brush path). Output: a :class:`~shapeshaper.ct.graph.ShapeGraph`.

How each type is found (all lengths are fractions of the shape size ``L``, the diagonal of the
bounding box of all strokes, see :class:`~shapeshaper.ct.params.CTParams`; nothing is in pixels):

* Every stroke is resampled uniformly in arc length (which removes the pen's uneven speed and
  makes a 7500-sample brush path a couple of hundred points) and smoothed along the arc with a
  Gaussian of ``smooth_frac`` (at least ``smooth_spacing`` input sample steps, for sparse camera
  tracks). Samples at which the pen rests collapse to one arc position, mapped back to the middle
  sample. A stroke whose ends meet is analysed periodically.
* **B** (Eq. 2): U̇ = 0 with V̇ ≠ 0 means U has an extremum along the path (likewise V).
  Extrema of each coordinate count only when they persist: the coordinate rises and falls by
  ``prominence_frac`` around them (hysteresis by cancelling the least prominent pairs first, which
  removes tremor and pixel steps). A B sits at the middle of its plateau (``plateau_frac``);
  extrema whose plateau reaches a stroke end belong to the end point.
* **C** (Eq. 4): U̇ = V̇ = 0 together: the path reverses. The turn between two chords of fixed
  *length* (``cusp_window_frac``, so tremor at a slow tip adds no false turns) is at least
  ``cusp_turn_deg``; or smaller turns where the pen (nearly) stops (``cusp_turn_slow_deg`` /
  ``cusp_speed_ratio``, path per sample over its median); or a U and a V extremum at one place.
  Bumps at a cusp are part of it; the tip's sample is the one farthest along the cusp.
* **W** (Eq. 3): U̇ = Ü = 0: an inflection (a persistent extremum of the tangent angle at the
  shape's scale ``wiggle_smooth_frac``) whose tangent (read also as the chord across it) is within
  ``wiggle_axis_deg`` of an axis, where the stationary coordinate goes on the same way on both
  sides (``wiggle_move_frac`` within ``wiggle_reach_frac``), the path bends back on both sides, no
  persistent extremum of that coordinate is beside it and no stroke end is near. A W perturbed one
  way becomes two B, the other way nothing: the tolerances set where the unstable W is still W.
* **E**: the ends of a stroke; **D**: a stroke whose extent is below ``dot_frac``.
* Meetings, on a coarse polyline (``coarse_resolution``), between parts that are non-local: other
  strokes, or parts of one stroke joined by a path that went at least 2.5 ``meet_frac`` away from
  them (arc length is no measure: a resting pen's tremor adds arc without moving), and never the
  two branches of one cusp. An end point within ``end_meet_frac`` of another part's interior is a
  **T**, of another end point an **A** (a stroke starting where another ends, or a closed stroke);
  these end margins (and the end zone that tells an A from a T) are fractions of the size of the two
  strokes that meet, not of the whole drawing: a meeting is local, and a letter's ends keep their
  types whatever else is drawn on the page. A cusp tip on another part is a **P**; interior
  crossings are **X**, or **Co** when the two parts meet at less than ``contact_angle_deg``
  (angles on chords of 8 % of ``L``) or touch within ``meet_frac`` without crossing; three or more
  branches through one place are an **S**.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from shapeshaper.ct.graph import CriticalPoint, ShapeGraph
from shapeshaper.ct.params import DEFAULT_PARAMS, CTParams

__all__ = ["analyze", "shape_size"]


def shape_size(strokes: Sequence[np.ndarray]) -> float:
    """Size of a drawing: the diagonal of the bounding box of all its points (its units)."""
    arrs = [np.asarray(s, dtype=float).reshape(-1, 2) for s in strokes]
    x0 = min(float(a[:, 0].min()) for a in arrs)
    x1 = max(float(a[:, 0].max()) for a in arrs)
    y0 = min(float(a[:, 1].min()) for a in arrs)
    y1 = max(float(a[:, 1].max()) for a in arrs)
    return float(math.hypot(x1 - x0, y1 - y0))


@dataclass
class _Stroke:
    """One stroke after resampling: arc positions ``s``, resampled points ``q0`` (raw) and ``q``
    (smoothed), original sample index ``idx`` of each resampled point, relative pen speed."""

    k: int
    raw: np.ndarray
    s: np.ndarray
    q0: np.ndarray
    q: np.ndarray
    idx: np.ndarray
    length: float
    sigma: float  # smoothing scale used for q, input units
    spacing: float  # median distance between input samples
    speed: "_LazySpeed"  # pen speed at the input samples / median speed
    cusps: list  # resampled indices of cusp tips
    cusp_tips: dict = None  # resampled index -> tip position (on the lightly smoothed path)
    cusp_dirs: dict = None  # resampled index -> direction the tip points to (or None)


def _gauss_kernel(sigma_pts: float) -> np.ndarray:
    r = int(math.ceil(3.0 * sigma_pts))
    x = np.arange(-r, r + 1, dtype=float)
    w = np.exp(-0.5 * (x / sigma_pts) ** 2)
    return w / w.sum()


def _smooth1(f: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Convolve with an odd reflection about both ends (keeps end points and end slopes)."""
    r = len(w) // 2
    n = len(f)
    if n < 2:
        return f.copy()
    if r >= n:  # reflect repeatedly for very short inputs
        pad = np.pad(f, r, mode="reflect", reflect_type="odd")
    else:
        left = 2 * f[0] - f[r:0:-1]
        right = 2 * f[-1] - f[-2 : -r - 2 : -1]
        pad = np.concatenate((left, f, right))
    return np.convolve(pad, w, mode="valid")


def _gauss_smooth(q: np.ndarray, sigma_pts: float) -> np.ndarray:
    if sigma_pts < 0.3 or len(q) < 3:
        return q
    w = _gauss_kernel(sigma_pts)
    return np.column_stack((_smooth1(q[:, 0], w), _smooth1(q[:, 1], w)))


def _relative_speed(raw: np.ndarray, median_step: float | None = None) -> np.ndarray:
    """Pen speed at every input sample: path per sample, lightly smoothed in time (a displacement
    would shrink at corners), over ``median_step`` (default: the median of these speeds)."""
    n = len(raw)
    if n < 3:
        return np.ones(n)
    w = _gauss_kernel(0.7)
    x, y = _smooth1(raw[:, 0], w), _smooth1(raw[:, 1], w)
    step = np.hypot(np.diff(x), np.diff(y))
    v = np.empty(n)
    v[1:-1] = 0.5 * (step[1:] + step[:-1])
    v[0], v[-1] = step[0], step[-1]
    med = float(np.median(v[:: max(1, n // 256)])) if median_step is None else median_step
    return v / med if med > 0 else np.ones(n)


def _resample(k: int, raw: np.ndarray, L: float, p: CTParams) -> _Stroke:
    """Uniform arc-length resampling and smoothing of one stroke."""
    x, y = raw[:, 0], raw[:, 1]
    d = np.hypot(np.diff(x), np.diff(y))
    moved = d > 1e-9 * L
    nz = np.flatnonzero(moved)
    # runs of samples at one position: map the collapsed arc point to the run's middle sample
    starts = np.concatenate(([0], nz + 1))
    ends = np.concatenate((starts[1:] - 1, [len(raw) - 1]))
    mid = 0.5 * (starts + ends)
    dm = d[nz]
    s_u = np.concatenate(([0.0], np.cumsum(dm)))
    total = float(s_u[-1])
    h = L / p.resolution
    m = max(int(math.ceil(total / h)) + 1, 9)
    s = np.linspace(0.0, total, m)
    q0 = np.column_stack((np.interp(s, s_u, x[starts]), np.interp(s, s_u, y[starts])))
    idx = np.interp(s, s_u, mid)
    sub = dm[:: max(1, len(dm) // 256)]  # the median of a subsample is plenty
    spacing = float(np.median(sub)) if len(sub) else 0.0
    sigma = max(p.smooth_frac * L, p.smooth_spacing * spacing)
    hh = s[1] - s[0] if total > 0 else 1.0
    q = _gauss_smooth(q0, sigma / hh if total > 0 else 0.0)
    return _Stroke(k, raw, s, q0, q, idx, total, sigma, spacing, _LazySpeed(raw, spacing), [])


class _LazySpeed:
    """Relative pen speed at the input samples, computed only where it is asked for: the path per
    sample (lightly smoothed in time) over the median step of the whole stroke."""

    def __init__(self, raw: np.ndarray, median_step: float):
        self.raw = raw
        self.med = median_step

    def window_mins(self, a0s, a1s) -> list[float]:
        """:meth:`window_min` for many windows, computing the speed once over all of them."""
        n = len(self.raw)
        if not len(a0s):
            return []
        if self.med <= 0 or n < 3 or any(a0 >= a1 for a0, a1 in zip(a0s, a1s)):
            return [self.window_min(a0, a1) for a0, a1 in zip(a0s, a1s)]
        b0, b1 = max(min(a0s) - 4, 0), min(max(a1s) + 4, n)
        v = _relative_speed(self.raw[b0:b1], self.med)
        out = []
        for a0, a1 in zip(a0s, a1s):
            win = v[a0 - b0 : a1 - b0]
            out.append(float(win.min()) if win.size else math.inf)
        return out

    def window_min(self, a0: int, a1: int) -> float:
        """Slowest relative speed over input samples ``a0 .. a1 - 1`` (wrapping if a0 >= a1)."""
        n = len(self.raw)
        if self.med <= 0 or n < 3:
            return math.inf
        if a0 >= a1:  # across the join of a closed stroke
            return min(self.window_min(a0, n), self.window_min(0, a1))
        b0, b1 = max(a0 - 4, 0), min(a1 + 4, n)
        v = _relative_speed(self.raw[b0:b1], self.med)
        win = v[a0 - b0 : a1 - b0]
        return float(win.min()) if win.size else math.inf


def _persistent_extrema(f: np.ndarray, eps: float) -> list[tuple[int, int]]:
    """Interior extrema of ``f`` that persist above ``eps``: list of (index, +1 max / -1 min)."""
    n = len(f)
    if n < 3:
        return []
    df = np.diff(f)
    sg = np.sign(df)
    nz = np.flatnonzero(sg)
    if len(nz) == 0:
        return []
    # forward-fill zero slopes (flat runs) with the previous non-zero slope
    fill = np.maximum.accumulate(np.where(sg != 0, np.arange(len(sg)), 0))
    sg = sg[fill]
    sg[: nz[0]] = sg[nz[0]]
    ch = np.flatnonzero(sg[1:] != sg[:-1]) + 1
    seq_i = [0] + ch.tolist() + [n - 1]
    seq_k = [0] + [int(sg[i - 1]) for i in ch] + [0]  # slope + then - -> max (+1)
    vals = [float(f[i]) for i in seq_i]
    while len(seq_i) > 2:
        v = np.asarray(vals)
        dv = np.abs(np.diff(v))
        j = int(np.argmin(dv))
        if dv[j] >= eps:
            break
        if j == 0:  # interior extremum next to the start: not significant
            del seq_i[1], seq_k[1], vals[1]
        elif j == len(dv) - 1:
            del seq_i[-2], seq_k[-2], vals[-2]
        else:
            del seq_i[j : j + 2], seq_k[j : j + 2], vals[j : j + 2]
    return list(zip(seq_i[1:-1], seq_k[1:-1]))


def _plateau(f: np.ndarray, i: int, kind: int, tol: float) -> tuple[int, int]:
    """Contiguous index range around ``i`` within ``tol`` of the extremal value ``f[i]``."""
    g = kind * (f - f[i]) >= -tol
    lo = i
    bad_left = np.flatnonzero(~g[:i])
    lo = int(bad_left[-1] + 1) if len(bad_left) else 0
    bad_right = np.flatnonzero(~g[i + 1 :])
    hi = int(i + bad_right[0]) if len(bad_right) else len(f) - 1
    return lo, hi


def _single_stroke_cps(st: _Stroke, L: float, p: CTParams) -> list[tuple[str, int, str | None]]:
    """B, C, W of one stroke: list of (type, resampled index, orientation).

    A closed stroke (its ends within ``meet_frac``) is analysed periodically: the path continues
    through the join, so extrema next to it are not cancelled against the end points.
    """
    m = len(st.q)
    if st.length <= 0 or m < 5:
        return []
    h = st.s[1] - st.s[0]
    closed = float(np.hypot(*(st.q0[0] - st.q0[-1]))) < p.meet_frac * L and st.length > 4 * p.meet_frac * L
    w = m // 3 if closed else 0
    if closed:
        q0 = np.concatenate((st.q0[-w - 1 : -1], st.q0, st.q0[1 : w + 1]))
        idx = np.concatenate((st.idx[-w - 1 : -1], st.idx, st.idx[1 : w + 1]))
        q = _gauss_smooth(q0, st.sigma / h)
    else:
        q0, q, idx = st.q0, st.q, st.idx
    light = max(p.cusp_smooth_frac * L, 0.25 * st.spacing)
    q_light = _gauss_smooth(q0, light / h)
    # also away from the end points in space: a pen resting at an end with tremor makes arc length
    ez = p.end_zone_frac * L
    d_end = np.minimum(np.hypot(*(q0 - st.q0[0]).T), np.hypot(*(q0 - st.q0[-1]).T))
    far = d_end > ez
    far_w = d_end > p.wiggle_end_frac * L  # a wiggle is a feature of the middle of a stroke
    dirs: dict = {}
    found = _curve_cps(q, q_light, st.speed, idx, far, h, L, p, w, m, st.sigma, st.spacing, far_w, dirs)
    st.cusps = [c for t, c, _ in found if t == "C"]
    st.cusp_dirs = {c: dirs.get(c) for c in st.cusps}
    st.cusp_tips = {c: q_light[c + w].copy() for c in st.cusps}
    return found


def _curve_cps(
    q: np.ndarray,
    q_light: np.ndarray,
    speed: "_LazySpeed",
    idx: np.ndarray,
    far: np.ndarray,
    h: float,
    L: float,
    p: CTParams,
    off: int,
    m: int,
    sigma: float,
    spacing: float,
    far_w: np.ndarray | None = None,
    cusp_dir: dict | None = None,
) -> list[tuple[str, int, str | None]]:
    """B, C, W of the curve ``q`` (``q_light``: less smoothed, for cusps; ``speed``: relative pen
    speed at each input sample, ``idx``: input sample of each point; ``far``: points away from the
    stroke's ends), reported for indices
    ``off .. off + m - 1`` (minus ``off``)."""
    mx = len(q)
    ez = p.end_zone_frac * L / h
    if cusp_dir is None:
        cusp_dir = {}

    def inside(i: float) -> bool:
        return ez < i - off < m - 1 - ez and bool(far[int(i)])

    eps = p.prominence_frac * L
    tol = p.plateau_frac * L
    names = (("Umin", "Umax"), ("Vmin", "Vmax"))
    bumps: list[list] = []  # [index, axis, orientation]
    for ax in (0, 1):
        f = q[:, ax]
        for i, kind in _persistent_extrema(f, eps):
            lo, hi = _plateau(f, i, kind, tol)
            if not (inside(lo) and inside(hi)):
                continue
            bumps.append([(lo + hi) // 2, ax, names[ax][kind > 0]])
    # cusps: a reversal of the path, or a sharp turn where the pen stops
    cusps: list[int] = []
    cusp_dir.clear()
    wlen = max(p.cusp_window_frac * L, 1.5 * spacing)
    k = max(2, int(round(wlen / h)))
    if mx > 2 * k + 1:
        # cheap pre-filter on chords of a fixed arc length...
        a = q_light[k:-k] - q_light[: -2 * k]
        b = q_light[2 * k :] - q_light[k:-k]
        den = np.hypot(a[:, 0], a[:, 1]) * np.hypot(b[:, 0], b[:, 1])
        cosang = np.ones(mx)
        cosang[k:-k] = np.where(den > 0, (a * b).sum(axis=1) / np.where(den > 0, den, 1.0), 1.0)
        cand = np.flatnonzero(cosang < math.cos(math.radians(p.cusp_prefilter_deg)))
        # ...then the turn between chords of a fixed *length* (tremor while the pen is slow adds arc
        # length without moving it), and the pen's slowest speed between their far ends
        turn = np.zeros(mx)
        ok = np.zeros(mx, dtype=bool)
        if len(cand):
            kk = 8 * k
            offs = np.arange(1, kk + 1)
            qx, qy = q_light[:, 0], q_light[:, 1]

            def chord_end(sign: int, length: float) -> np.ndarray:
                j = np.clip(cand[:, None] + sign * offs[None, :], 0, mx - 1)
                dist = np.hypot(qx[j] - qx[cand][:, None], qy[j] - qy[cand][:, None])
                hit = dist >= length
                first = np.argmax(hit, axis=1)
                return np.where(hit.any(axis=1), j[np.arange(len(cand)), first], j[:, -1])

            def turn_at(length: float):
                ib, jf = chord_end(-1, length), chord_end(1, length)
                ux, uy = qx[cand] - qx[ib], qy[cand] - qy[ib]
                vx, vy = qx[jf] - qx[cand], qy[jf] - qy[cand]
                nu, nv = np.hypot(ux, uy), np.hypot(vx, vy)
                good = (nu >= 0.5 * length) & (nv >= 0.5 * length)
                cosv = np.where(good, (ux * vx + uy * vy) / np.where(good, nu * nv, 1.0), 1.0)
                return np.degrees(np.arccos(np.clip(cosv, -1.0, 1.0))), good, ib, jf, (ux, uy, nu), (vx, vy, nv)

            ang, good, ib, jf, (ux, uy, nu), (vx, vy, nv) = turn_at(wlen)
            # a weak cusp (branches opening fast) shows its reversal on shorter chords; only
            # trusted where the pen stops
            ang2, good2, *_ = turn_at(max(0.7 * wlen, 0.5 * spacing))
            slow_ang = np.where(good2, np.maximum(ang, ang2), ang)
            turn[cand] = ang
            ok[cand] = good & (ang >= p.cusp_turn_deg)
            # direction in which the path points at the tip: in along u, back out along -v
            tipdir = np.zeros((mx, 2))
            tipdir[cand, 0] = ux / np.where(good, nu, 1.0) - vx / np.where(good, nv, 1.0)
            tipdir[cand, 1] = uy / np.where(good, nu, 1.0) - vy / np.where(good, nv, 1.0)
            tiers = ((p.cusp_turn_mid_deg, p.cusp_speed_mid_ratio), (p.cusp_turn_slow_deg, p.cusp_speed_ratio))
            ask = np.flatnonzero(good & (slow_ang >= p.cusp_turn_slow_deg) & (ang < p.cusp_turn_deg))
            a0s = np.floor(idx[ib[ask]]).astype(int).tolist()
            a1s = (np.ceil(idx[jf[ask]]).astype(int) + 1).tolist()
            for c, vmin in zip(ask, speed.window_mins(a0s, a1s)):
                ok[cand[c]] = any(slow_ang[c] >= t and vmin <= r for t, r in tiers)
        if ok.any():
            edges = np.diff(np.concatenate(([0], ok.view(np.int8), [0])))
            for r0, r1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
                c = int(r0 + np.argmax(turn[r0:r1]))
                # the tip: the point of the run farthest along the cusp's direction
                i = int(r0 + np.argmax(q_light[r0:r1] @ tipdir[c]))
                if inside(i):
                    cusps.append(i)
                    cusp_dir[i - off] = tipdir[c].copy()
    merge = p.cusp_merge_frac * L / h
    # a U and a V extremum at one place: both velocities vanish together
    used = set()
    ub = [b for b in bumps if b[1] == 0]
    vb = [b for b in bumps if b[1] == 1]
    for bu in ub:
        for bv in vb:
            if id(bv) in used:
                continue
            if abs(bu[0] - bv[0]) <= merge:
                cusps.append((bu[0] + bv[0]) // 2)
                used.add(id(bu))
                used.add(id(bv))
                break
    cusps = sorted(set(cusps))
    merged: list[int] = []
    for c in cusps:
        # one cusp: close along the path, or close in space (a pen resting at the tip with tremor)
        if merged and (c - merged[-1] <= merge or np.hypot(*(q_light[c] - q_light[merged[-1]])) <= p.cusp_merge_frac * L):
            continue
        merged.append(c)
    cusps = merged
    out: list[tuple[str, int, str | None]] = [("C", c, None) for c in cusps]
    for b in bumps:
        if id(b) in used or any(
            abs(b[0] - c) <= merge or np.hypot(*(q[b[0]] - q_light[c])) <= p.cusp_merge_frac * L for c in cusps
        ):
            continue
        out.append(("B", b[0], b[2]))
    # wiggles: inflections with an axis-parallel tangent
    extra = math.sqrt(max((p.wiggle_smooth_frac * L) ** 2 - sigma**2, 0.0))
    qw = _gauss_smooth(q, extra / h)
    g = np.gradient(qw, axis=0)
    thw = np.unwrap(np.arctan2(g[:, 1], g[:, 0]))
    axis_tol = math.radians(p.wiggle_axis_deg)
    wmerge = 2.0 * merge
    kr = max(1, int(round(p.wiggle_read_frac * L / h)))
    reach = max(1, int(round(p.wiggle_reach_frac * L / h)))
    for iw, kind in _persistent_extrema(thw, math.radians(p.wiggle_turn_deg)):
        # the inflection exists at the shape's scale (thw); its tangent is read at the detail scale
        # a sharp wiggle's peak is lowered by that smoothing: read the tangent also as the chord
        # across it (odd symmetry of a wiggle keeps the chord along its tangent; averages tremor)
        c0, c1 = max(iw - kr, 0), min(iw + kr, mx - 1)
        chv = q[c1] - q[c0]
        th0 = math.atan2(chv[1], chv[0])
        th0 += 2 * math.pi * round((thw[iw] - th0) / (2 * math.pi))
        r = round(thw[iw] / (math.pi / 2))
        axis_ang = r * math.pi / 2
        if min(abs(thw[iw] - axis_ang), abs(th0 - axis_ang)) > axis_tol:
            continue
        i = iw
        if not inside(i) or not (far_w[i] if far_w is not None else True):
            continue
        ax = 1 if r % 2 == 0 else 0  # tangent along x: V stationary
        if any(b[1] == ax and abs(b[0] - i) <= wmerge for b in bumps):
            continue
        # ...and that coordinate keeps going the same way through it, by wiggle_move_frac on
        # both sides (noise on a straight axis-parallel stretch has no such reach)
        f = q[:, ax]
        d1 = f[max(i - reach, 0)] - f[i]
        d2 = f[min(i + reach, mx - 1)] - f[i]
        if not (d1 * d2 < 0 and min(abs(d1), abs(d2)) >= p.wiggle_move_frac * L):
            continue
        # ...and the path really bends back on both sides (a straight stretch with noise does not)
        turn = math.radians(p.wiggle_turn_deg)
        j0, j1 = max(iw - reach, 0), min(iw + reach, mx - 1)
        if min((kind * (thw[iw] - thw[j0 : iw + 1])).max(), (kind * (thw[iw] - thw[iw : j1 + 1])).max()) < turn:
            continue
        if any(abs(c - i) <= 0.15 * L / h for c in cusps):
            continue
        out.append(("W", i, None))
    return [(t, i - off, o) for t, i, o in out]


# --- meetings between parts of the drawing ---------------------------------------------------


def _cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _point_segment(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distances (P, S) from points to segments and the segment parameter of the nearest point."""
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    ll = abx * abx + aby * aby
    inv = 1.0 / np.where(ll > 0, ll, 1.0)
    apx = pts[:, 0:1] - a[None, :, 0]
    apy = pts[:, 1:2] - a[None, :, 1]
    t = np.clip((apx * abx + apy * aby) * inv, 0.0, 1.0)
    dx = apx - t * abx
    dy = apy - t * aby
    return np.sqrt(dx * dx + dy * dy), t


class _Coarse:
    """Coarse polyline of all non-dot strokes, with the arc position of every vertex."""

    def __init__(self, strokes: list[_Stroke], L: float, p: CTParams):
        pts, ss, ks, ri = [], [], [], []
        self.first: dict[int, int] = {}
        self.last: dict[int, int] = {}
        n = 0
        for st in strokes:
            m = len(st.q)
            stride = max(1, int(round((L / p.coarse_resolution) / (st.s[1] - st.s[0])))) if m > 1 else 1
            sel = np.arange(0, m, stride)
            if sel[-1] != m - 1:
                sel = np.append(sel, m - 1)
            pts.append(st.q[sel])
            ss.append(st.s[sel])
            ks.append(np.full(len(sel), st.k))
            ri.append(sel)
            self.first[st.k], self.last[st.k] = n, n + len(sel) - 1
            n += len(sel)
        self.v = np.concatenate(pts) if len(pts) > 1 else pts[0]
        self.s = np.concatenate(ss) if len(ss) > 1 else ss[0]
        self.k = np.concatenate(ks) if len(ks) > 1 else ks[0]
        self.ri = np.concatenate(ri) if len(ri) > 1 else ri[0]
        seg = np.flatnonzero(self.k[1:] == self.k[:-1])
        self.seg_v = seg
        self.a = self.v[seg]
        self.b = self.v[seg + 1]
        self.sk = self.k[seg]
        self.s0 = self.s[seg]
        self.s1 = self.s[seg + 1]
        # d[v, w]: distance between vertices; excursion[v, w]: farthest the path between vertices
        # v and w of one stroke goes from v (block diagonal: zero between strokes, never used)
        vx, vy = self.v[:, 0], self.v[:, 1]
        dx = vx[:, None] - vx[None, :]
        dy = vy[:, None] - vy[None, :]
        self.d = np.sqrt(dx * dx + dy * dy)
        self.seg_len = float(np.hypot(self.b[:, 0] - self.a[:, 0], self.b[:, 1] - self.a[:, 1]).max()) if len(seg) else 0.0
        self.exc = np.zeros((n, n))
        for k in self.first:
            a0, a1 = self.first[k], self.last[k] + 1
            d = self.d[a0:a1, a0:a1]
            up = np.triu(d)
            np.maximum.accumulate(up, axis=1, out=up)
            lo = np.ascontiguousarray(np.tril(d)[:, ::-1])
            np.maximum.accumulate(lo, axis=1, out=lo)
            low = np.tril_indices(a1 - a0, -1)
            up[low] = lo[:, ::-1][low]
            self.exc[a0:a1, a0:a1] = up


def _nearest_sample(st: _Stroke, i: int, pos: np.ndarray, tipdir: np.ndarray | None = None) -> int:
    """Input sample nearest to ``pos`` around resampled point ``i`` (middle one of a resting run);
    for a cusp, the sample farthest along the direction its tip points to."""
    m = len(st.idx)
    a0 = int(math.floor(st.idx[max(i - 2, 0)]))
    a1 = int(math.ceil(st.idx[min(i + 2, m - 1)])) + 1
    seg = st.raw[a0:a1]
    if len(seg) == 0:
        return int(round(st.idx[i]))
    if tipdir is not None and np.any(tipdir):
        d = -(seg @ tipdir)
    else:
        d = np.hypot(seg[:, 0] - pos[0], seg[:, 1] - pos[1])
    best = np.flatnonzero(d <= d.min() + 1e-9 * (1.0 + abs(float(d.min()))))
    return int(a0 + best[len(best) // 2])


def analyze(
    strokes,
    *,
    y_up: bool = True,
    units: str = "mm",
    params: CTParams | None = None,
) -> ShapeGraph:
    """Critical points of a drawing, in temporal order.

    Args:
        strokes: a sequence of ``(N_i, 2)`` arrays of points sampled uniformly in time (or anything
            with a ``.strokes`` attribute, e.g. a :class:`~shapeshaper.shapes.trace.Trace`, whose
            ``units`` are then used: ``"px"`` means image rows growing downwards).
        y_up: whether the second coordinate grows upwards (recorded in the graph; bump
            orientations are always stated in the input's own coordinates U, V).
        units: units of the points, recorded in the graph (any: tolerances scale with the shape).
        params: tolerances (fractions of the shape size); :data:`DEFAULT_PARAMS` if omitted.

    Returns:
        The shape's :class:`ShapeGraph`, positions in the input's units.
    """
    if hasattr(strokes, "strokes"):
        units = getattr(strokes, "units", units)
        y_up = units != "px"
        strokes = strokes.strokes
    p = params or DEFAULT_PARAMS
    raws = [np.asarray(s, dtype=float).reshape(-1, 2) for s in strokes]
    if not raws or any(len(r) == 0 for r in raws):
        raise ValueError("analyze needs at least one stroke and at least one point per stroke")
    if not all(np.isfinite(r).all() for r in raws):
        raise ValueError("analyze: strokes contain non-finite points")
    L = shape_size(raws)
    cps: list[CriticalPoint] = []
    live: list[_Stroke] = []
    for k, raw in enumerate(raws):
        ext = float(np.hypot(np.ptp(raw[:, 0]), np.ptp(raw[:, 1])))
        if L == 0 or ext <= p.dot_frac * L or len(raw) < 2:
            cps.append(CriticalPoint("D", raw.mean(axis=0), k, (len(raw) - 1) // 2))
            continue
        live.append(_resample(k, raw, L, p))
    for st in live:
        for typ, i, orient in _single_stroke_cps(st, L, p):
            # places on the unsmoothed path (the smoothing only decides where the CPs are)
            pos = st.cusp_tips[i] if typ == "C" else st.q0[i]
            tipdir = st.cusp_dirs.get(i) if typ == "C" else None
            cps.append(CriticalPoint(typ, pos, st.k, _nearest_sample(st, i, pos, tipdir), orient))
    if live:
        cps.extend(_meetings(live, L, p, cps))
    return ShapeGraph(tuple(cps), units=units, y_up=y_up, size=L, n_strokes=len(raws))


def _pair_sizes(live: list[_Stroke]) -> dict[int, np.ndarray]:
    """``size[k][j]``: the size of strokes ``k`` and ``j`` together (the diagonal of the bounding
    box of both; of stroke ``k`` alone when ``j == k``), input units, indexed by stroke number
    (0 for dots, which have no parts to meet).

    The scale of an end meeting another part (T, A). Whether an end point and an interior point
    are unified (Sect. 3: a T, valence counted on an infinitesimal circle round the point) is a
    property of the two parts that meet, so its margins scale with them, not with the whole
    drawing: drawing a letter elsewhere on the page must not turn a stroke end from E into T or A.
    """
    lo = {st.k: st.raw.min(axis=0) for st in live}
    hi = {st.k: st.raw.max(axis=0) for st in live}
    n = max(lo) + 1
    size = {}
    for k in lo:
        row = np.zeros(n)
        for j in lo:
            ext = np.maximum(hi[k], hi[j]) - np.minimum(lo[k], lo[j])
            row[j] = float(np.hypot(ext[0], ext[1]))
        size[k] = row
    return size


def _meetings(live: list[_Stroke], L: float, p: CTParams, cps: list[CriticalPoint]) -> list[CriticalPoint]:
    """E, T, A, X, Co, S, P; converts cusps that lie on another part into P (edits ``cps``)."""
    by_k = {st.k: st for st in live}
    meet = p.meet_frac * L
    nonloc = p.nonlocal_frac * L
    ez = max(p.end_zone_frac * L, 2.0 * meet)
    co = _Coarse(live, L, p)
    cusp_tip = {st.k: [(st.s[c], st.cusp_tips[c]) for c in st.cusps] for st in live}

    away = 2.5 * meet  # one stroke meets itself only where the path in between went this far
    # far[v, w]: can vertex v meet the segment starting at vertex w? Yes across strokes; within a
    # stroke when the path between them went away, unless they are the two branches of one cusp
    # (the cusp lies between them and the path goes no farther than to its tip and back)
    ar = np.arange(len(co.v))
    same_k = co.k[:, None] == co.k[None, :]
    far = ~same_k | (co.exc > away)
    if any(cusp_tip.values()):
        branch = np.zeros_like(far)
        n_between = np.zeros(far.shape, dtype=np.int8)
        for k, tips in cusp_tip.items():
            on_k = co.k == k
            for s_c, tip in tips:
                side = np.sign(co.s - s_c)
                between = on_k[:, None] & on_k[None, :] & (side[:, None] * side[None, :] <= 0)
                dv = np.hypot(co.v[:, 0] - tip[0], co.v[:, 1] - tip[1])
                n_between += between
                branch |= between & (co.exc <= 1.25 * dv[:, None] + 2 * meet)
        far &= ~(branch & (n_between == 1))
    del ar

    def vertex_at(k: int, s_val: float) -> int:
        v0, v1 = co.first[k], co.last[k]
        return v0 + int(np.argmin(np.abs(co.s[v0 : v1 + 1] - s_val)))

    def nonlocal_mask(k: int, s_val: float, v: int | None = None) -> np.ndarray:
        """Segments that are non-local to the arc point (k, s_val) (coarse vertex ``v``)."""
        if v is None:
            v = vertex_at(k, s_val)
        return far[v, co.seg_v]

    def tangent(k: int, s_val: float) -> np.ndarray:
        """Direction of stroke k at arc s, over a chord of +-4 % of the size (noise-proof)."""
        st = by_k[k]
        d = 0.04 * L
        a = np.array([np.interp(s_val - d, st.s, st.q[:, 0]), np.interp(s_val - d, st.s, st.q[:, 1])])
        b = np.array([np.interp(s_val + d, st.s, st.q[:, 0]), np.interp(s_val + d, st.s, st.q[:, 1])])
        return b - a

    def meeting_angle(va: tuple[int, float], vb: tuple[int, float]) -> float:
        """Acute angle between two strokes where they meet, degrees."""
        t1, t2 = tangent(*va), tangent(*vb)
        cosang = abs(float(t1 @ t2)) / max(float(np.hypot(*t1) * np.hypot(*t2)), 1e-300)
        return math.degrees(math.acos(min(1.0, cosang)))

    def visit(k: int, s_val: float) -> tuple[int, int]:
        st = by_k[k]
        return (k, int(round(float(np.interp(s_val, st.s, st.idx)))))

    def near_end(k: int, s_val: float, zone: float = ez) -> int:
        """0 (start), 1 (end) or -1 (interior): near an end if the path from it stayed within ``zone``."""
        v0, v1 = co.first[k], co.last[k]
        ss = co.s[v0 : v1 + 1]
        if float(np.interp(s_val, ss, co.exc[v0, v0 : v1 + 1])) <= zone:
            return 0
        if float(np.interp(s_val, ss, co.exc[v1, v0 : v1 + 1])) <= zone:
            return 1
        return -1

    # an end meeting another part: margins on the scale of the two strokes (see _pair_sizes)
    pair = _pair_sizes(live)
    ez_frac = max(p.end_zone_frac, 2.0 * p.meet_frac)

    def end_zone(k: int, j: int) -> float:
        """The end zone of stroke ``k`` where it meets stroke ``j``: ``ez`` on their scale."""
        return ez_frac * float(pair[k][j])

    # can any two non-local parts come close at all? (a segment crossing another has a vertex
    # within a segment length of it) -- most single strokes never do: skip the pairwise work
    reach_d = max(meet, co.seg_len) * 1.01
    seg_far = far[:, co.seg_v] if len(co.seg_v) else np.zeros((len(co.v), 0), dtype=bool)
    close_any = bool(np.any(far & (co.d <= reach_d)))

    # 1) segment crossings
    n = len(co.a)
    events = []  # (kind_hint, point, (k1, s1), (k2, s2), angle_deg)
    if n >= 2 and close_any:
        I, J = np.triu_indices(n, 1)
        ok = far[co.seg_v[I], co.seg_v[J]]
        # quick bounding-box rejection
        ax_, ay_, bx_, by_ = co.a[:, 0], co.a[:, 1], co.b[:, 0], co.b[:, 1]
        x_lo, x_hi = np.minimum(ax_, bx_), np.maximum(ax_, bx_)
        y_lo, y_hi = np.minimum(ay_, by_), np.maximum(ay_, by_)
        ok &= (x_lo[I] <= x_hi[J]) & (x_lo[J] <= x_hi[I]) & (y_lo[I] <= y_hi[J]) & (y_lo[J] <= y_hi[I])
        I, J = I[ok], J[ok]
        if len(I):
            rx, ry = bx_[I] - ax_[I], by_[I] - ay_[I]
            sx, sy = bx_[J] - ax_[J], by_[J] - ay_[J]
            den = rx * sy - ry * sx
            qx, qy = ax_[J] - ax_[I], ay_[J] - ay_[I]
            safe = np.where(den != 0, den, 1.0)
            t = (qx * sy - qy * sx) / safe
            u = (qx * ry - qy * rx) / safe
            hit = (den != 0) & (t >= 0) & (t < 1) & (u >= 0) & (u < 1)
            for ii, jj, tt, uu in zip(I[hit], J[hit], t[hit], u[hit]):
                k1, k2 = int(co.sk[ii]), int(co.sk[jj])
                s1 = co.s0[ii] + tt * (co.s1[ii] - co.s0[ii])
                s2 = co.s0[jj] + uu * (co.s1[jj] - co.s0[jj])
                pt = co.a[ii] + tt * (co.b[ii] - co.a[ii])
                ang = meeting_angle((k1, float(s1)), (k2, float(s2)))
                events.append(("cross", pt, (k1, float(s1)), (k2, float(s2)), ang))

    # 2) end points near other parts (T, A)
    ends = []  # (k, which, point, s)
    for st in live:
        ends.append((st.k, 0, st.q[0], 0.0))
        ends.append((st.k, 1, st.q[-1], st.length))
    end_hit: dict[tuple[int, int], tuple[float, tuple[int, float], np.ndarray]] = {}
    if len(co.a):
        epts = np.array([e[2] for e in ends])
        dist, tpar = _point_segment(epts, co.a, co.b)
        for ei, (k, which, pt, s_e) in enumerate(ends):
            ok = nonlocal_mask(k, s_e, co.first[k] if which == 0 else co.last[k])
            ok &= dist[ei] < p.end_meet_frac * pair[k][co.sk]
            if not ok.any():
                continue
            dd = np.where(ok, dist[ei], np.inf)
            j = int(np.argmin(dd))
            s_b = co.s0[j] + tpar[ei, j] * (co.s1[j] - co.s0[j])
            end_hit[(k, which)] = (float(dd[j]), (int(co.sk[j]), float(s_b)), pt)
    # crossings near an end are the end meeting the other part
    keep_events = []
    for ev in events:
        _, pt, (k1, s1), (k2, s2), ang = ev
        e1, e2 = near_end(k1, s1, end_zone(k1, k2)), near_end(k2, s2, end_zone(k2, k1))
        if e1 < 0 and e2 < 0:
            keep_events.append(ev)
            continue
        for (kk, ss, ee, other) in ((k1, s1, e1, (k2, s2)), (k2, s2, e2, (k1, s1))):
            if ee >= 0 and (kk, ee) not in end_hit:
                end_hit[(kk, ee)] = (0.0, other, by_k[kk].q[0 if ee == 0 else -1])
    # classify end meetings
    out: list[CriticalPoint] = []
    anchors: list[np.ndarray] = []  # places of T, A, P: crossings nearby are part of them
    anchor_arcs: list[tuple[tuple[int, float], tuple[int, float]]] = []  # ... and their two branches
    done_ends: set[tuple[int, int]] = set()
    for key in sorted(end_hit):
        if key in done_ends:
            continue
        _, (kb, sb), pt = end_hit[key]
        k, which = key
        eb = near_end(kb, sb, end_zone(kb, k))
        st = by_k[k]
        v_end = (k, 0 if which == 0 else len(st.raw) - 1)
        if eb >= 0:
            other_key = (kb, eb)
            stb = by_k[kb]
            v_other = (kb, 0 if eb == 0 else len(stb.raw) - 1)
            if other_key == key:
                continue
            done_ends.update((key, other_key))
            first, second = sorted((v_end, v_other))
            pos = 0.5 * (st.raw[0 if which == 0 else -1] + stb.raw[0 if eb == 0 else -1])
            out.append(CriticalPoint("A", pos, first[0], first[1], None, (second,)))
            anchors.append(pos)
            anchor_arcs.append(((k, 0.0 if which == 0 else st.length), (kb, 0.0 if eb == 0 else stb.length)))
        else:
            done_ends.add(key)
            first, second = sorted((v_end, visit(kb, sb)))
            pos = st.raw[0 if which == 0 else -1]
            out.append(CriticalPoint("T", pos, first[0], first[1], None, (second,)))
            anchors.append(pos)
            anchor_arcs.append(((k, 0.0 if which == 0 else st.length), (kb, sb)))
    for st in live:
        for which in (0, 1):
            if (st.k, which) not in done_ends:
                i = 0 if which == 0 else len(st.raw) - 1
                out.append(CriticalPoint("E", st.raw[i], st.k, i))

    # 3) cusps on another part: P
    for ci, cp in enumerate(list(cps)):
        if cp.type != "C" or not len(co.a):
            continue
        st = by_k[cp.stroke]
        c_idx = min(st.cusps, key=lambda c: abs(st.idx[c] - cp.index))
        s_c = st.s[c_idx]
        ok = nonlocal_mask(st.k, s_c)
        if not ok.any():
            continue
        tip = st.cusp_tips.get(c_idx, cp.pos)
        dist, tpar = _point_segment(tip[None], co.a, co.b)
        dd = np.where(ok, dist[0], np.inf)
        j = int(np.argmin(dd))
        if dd[j] < meet:
            s_b = co.s0[j] + tpar[0, j] * (co.s1[j] - co.s0[j])
            first, second = sorted(((cp.stroke, cp.index), visit(int(co.sk[j]), float(s_b))))
            cps[ci] = CriticalPoint("P", cp.pos, first[0], first[1], None, (second,))
            anchors.append(cp.pos)
            anchor_arcs.append(((st.k, float(s_c)), (int(co.sk[j]), float(s_b))))

    # 4) tangential touches without a crossing: interior vertices close to a non-local part
    contacts = []
    if len(co.a) and close_any:
        # vertices whose path from an end of their stroke stayed within ez are near that end
        v_first = np.array([co.first[int(k)] for k in co.k])
        v_last = np.array([co.last[int(k)] for k in co.k])
        ar = np.arange(len(co.v))
        near_any = (co.exc[v_first, ar] <= ez) | (co.exc[v_last, ar] <= ez)
        vi = np.flatnonzero(~near_any)
        if len(vi):
            dist, tpar = _point_segment(co.v[vi], co.a, co.b)
            okm = seg_far[vi]
            # a segment next to an end of its stroke is the end's business (T, A)
            okm &= ~(near_any[co.seg_v] & near_any[co.seg_v + 1])[None, :]
            dd = np.where(okm, dist, np.inf)
            jbest = np.argmin(dd, axis=1)
            dbest = dd[np.arange(len(vi)), jbest]
            for row in np.flatnonzero(dbest < meet):
                v, j = int(vi[row]), int(jbest[row])
                s_b = co.s0[j] + tpar[row, j] * (co.s1[j] - co.s0[j])
                kb = int(co.sk[j])
                if near_end(kb, s_b) >= 0:
                    continue
                contacts.append((float(dbest[row]), v, (int(co.k[v]), float(co.s[v])), (kb, float(s_b)), j))
    # keep the closest vertex of each run of close vertices
    contact_events = []
    contacts.sort(key=lambda c: c[1])
    run: list = []
    for c in contacts + [None]:
        if c is not None and run and c[1] == run[-1][1] + 1 and co.k[c[1]] == co.k[run[-1][1]]:
            run.append(c)
            continue
        if run:
            best = min(run, key=lambda r: r[0])
            _, v, va, vb, j = best
            ang = meeting_angle(va, vb)
            pt = co.v[v]
            contact_events.append(("touch", pt, va, vb, ang))
        run = [c] if c is not None else []

    # 5) cluster interior meetings into X / Co / S
    reach = 0.2 * L  # two parts leaving a T, A or P at a small angle stay close for a while

    def same_pair(u1, u2, w1, w2, r):
        def near(x, y):
            return x[0] == y[0] and abs(x[1] - y[1]) <= r

        return (near(u1, w1) and near(u2, w2)) or (near(u1, w2) and near(u2, w1))

    cand = [
        ev
        for ev in keep_events + contact_events
        if all(np.hypot(*(ev[1] - a)) > 2 * meet for a in anchors)
        and not any(same_pair(ev[2], ev[3], w1, w2, reach) for w1, w2 in anchor_arcs)
    ]
    crossing_places = [ev[1] for ev in keep_events]
    cand = [
        ev for ev in cand if ev[0] == "cross" or all(np.hypot(*(ev[1] - c)) > 2 * meet for c in crossing_places)
    ] + []
    parent = list(range(len(cand)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    def shallow(ev) -> bool:
        return ev[0] == "touch" or ev[4] < 2 * p.contact_angle_deg

    for i in range(len(cand)):
        for j in range(i + 1, len(cand)):
            ei, ej = cand[i], cand[j]
            if np.hypot(*(ei[1] - ej[1])) <= 2 * meet or (
                shallow(ei) and shallow(ej) and same_pair(ei[2], ei[3], ej[2], ej[3], nonloc)
            ):
                parent[find(i)] = find(j)
    groups: dict[int, list] = {}
    for i, ev in enumerate(cand):
        groups.setdefault(find(i), []).append(ev)
    for evs in groups.values():
        branches: list[tuple[int, float]] = []
        for ev in evs:
            for kb, sb in (ev[2], ev[3]):
                # one branch: same stroke and the path between the two visits stayed close
                vb = vertex_at(kb, sb)
                if not any(
                    kb == k0 and (abs(sb - s0) <= nonloc or co.exc[vb, vertex_at(k0, s0)] <= away) for k0, s0 in branches
                ):
                    branches.append((kb, sb))
        pos = np.mean([ev[1] for ev in evs], axis=0)
        visits = sorted(visit(k, s) for k, s in branches)
        crosses = [ev for ev in evs if ev[0] == "cross"]
        if len(branches) >= 3:
            typ = "S"
        elif any(ev[4] >= p.contact_angle_deg for ev in crosses):
            typ = "X"
        elif len(crosses) == 1 and not any(ev[0] == "touch" for ev in evs):
            typ = "Co" if crosses[0][4] < p.contact_angle_deg else "X"
        else:
            typ = "Co"
        # two crossings of the same two branches close together: a touch seen through noise
        if typ == "X" and len(crosses) >= 2 and len(branches) == 2 and max(ev[4] for ev in crosses) < 1.5 * p.contact_angle_deg:
            typ = "Co"
        out.append(CriticalPoint(typ, pos, visits[0][0], visits[0][1], None, tuple(visits[1:])))
    return out
