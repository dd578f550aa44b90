"""Drawing metrics: how well the ink reproduces the demonstration (pure numpy + numba kernels).

All lengths are in the units of the input (mm for paper coordinates). Curves are polylines:
(N, d) arrays of points (d = 2 or 3); a drawing is a list of them (strokes).

* :func:`frechet_distance` - the discrete Fréchet distance between two polylines (Eiter and
  Mannila's coupling recursion, O(N M) time, O(M) memory, numba), optionally after resampling
  both uniformly in arc length (the discrete distance depends on the sampling; at spacing ``s``
  it exceeds the continuous one by at most ``s / 2``).
* :func:`coverage` - the fraction of a reference drawing's arc length lying within a tolerance
  of a candidate drawing (exact point-to-segment distances).
* :func:`ink_gaps` - stretches of each reference stroke farther than a tolerance from the ink:
  interior gaps (the brush lifted or skipped mid-stroke) and the missed start and end.
* :func:`planarity` - the brush tip's signed distance from the paper plane while drawing.
* :func:`backtracks` - where a path runs back along a reference line (hooks), run by run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.shapes.geometry import arc_length, segment_lengths

__all__ = [
    "resample_polyline",
    "centreline",
    "frechet_distance",
    "distances_to_polylines",
    "coverage",
    "GapReport",
    "ink_gaps",
    "ink_breaks",
    "PlanarityReport",
    "planarity",
    "two_way_mm",
    "backtracks",
]


def _as_curve(p, name: str) -> np.ndarray:
    a = np.asarray(p, dtype=float)
    if a.ndim != 2 or a.shape[1] not in (2, 3) or len(a) == 0:
        raise InvalidArgumentError(f"{name} must be a non-empty (N, 2) or (N, 3) array, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidArgumentError(f"{name} contains NaN or infinite values")
    return np.ascontiguousarray(a)


def _as_drawing(strokes, name: str) -> list[np.ndarray]:
    if isinstance(strokes, np.ndarray):
        strokes = [strokes]
    out = [_as_curve(s, f"{name} stroke {i}") for i, s in enumerate(strokes)]
    if not out:
        raise InvalidArgumentError(f"{name} has no strokes")
    if len({s.shape[1] for s in out}) != 1:
        raise InvalidArgumentError(f"{name} mixes 2-D and 3-D strokes")
    return out


def resample_polyline(p: np.ndarray, step: float) -> np.ndarray:
    """Points every ``step`` of arc length along the polyline ``p`` (both ends kept)."""
    p = _as_curve(p, "polyline")
    if not step > 0:
        raise InvalidArgumentError(f"resampling step must be > 0, got {step}")
    seg = segment_lengths(p)
    s = arc_length(p)
    if s[-1] == 0.0:
        return p[:1].copy()
    n = max(2, int(np.ceil(s[-1] / step)) + 1)
    si = np.linspace(0.0, s[-1], n)
    keep = np.concatenate([[True], seg > 0])  # drop repeated points (np.interp needs increasing s)
    return np.column_stack([np.interp(si, s[keep], p[keep, j]) for j in range(p.shape[1])])


def centreline(p: np.ndarray, scale: float, *, step: float | None = None) -> np.ndarray:
    """The centre line of a drawn line traced by the points ``p`` (n, d), at the detail a line of
    width ``3 * scale`` shows: resampled along its arc length, averaged over a moving window
    ``scale`` long, resampled every ``step`` (default ``scale / 2``). A brush's contact point
    jitters by a fraction of a millimetre while the brush slows (tiny back-steps that no 3.5 mm
    wide line shows, yet each one is a cusp to a derivative-based analysis); the ends stay put."""
    p = _as_curve(p, "polyline")
    if not scale > 0:
        raise InvalidArgumentError(f"centreline scale must be > 0, got {scale}")
    fine = resample_polyline(p, scale / 8.0)
    if len(fine) >= 9:  # a window of 9 samples spans one scale (a shorter line is left as it is)
        pad = np.concatenate([np.repeat(fine[:1], 4, 0), fine, np.repeat(fine[-1:], 4, 0)])
        smooth = np.column_stack([np.convolve(pad[:, j], np.ones(9) / 9, mode="valid") for j in range(p.shape[1])])
        smooth[0], smooth[-1] = fine[0], fine[-1]
        fine = smooth
    return resample_polyline(fine, step if step is not None else scale / 2.0)


@numba.njit(cache=True, inline="always")
def _sq(P, i, Q, j):
    acc = 0.0
    for k in range(P.shape[1]):
        t = P[i, k] - Q[j, k]
        acc += t * t
    return acc


@numba.njit(cache=True)
def _greedy_coupling_sq(P, Q):
    """The largest squared distance along one coupling of ``P`` and ``Q`` (each step to the
    nearest of the three next pairs): an upper bound of the discrete Fréchet distance, squared."""
    n, m = P.shape[0], Q.shape[0]
    i, j = 0, 0
    worst = _sq(P, 0, Q, 0)
    while i < n - 1 or j < m - 1:
        if i == n - 1:
            j += 1
        elif j == m - 1:
            i += 1
        else:
            a = _sq(P, i + 1, Q, j + 1)
            b = _sq(P, i + 1, Q, j)
            c = _sq(P, i, Q, j + 1)
            if a <= b and a <= c:
                i, j = i + 1, j + 1
            elif b <= c:
                i += 1
            else:
                j += 1
        d = _sq(P, i, Q, j)
        if d > worst:
            worst = d
    return worst


@numba.njit(cache=True)
def _frechet(P, Q):
    """Eiter and Mannila's recursion on squared distances, restricted to the pairs no farther
    apart than one known coupling's largest distance ``u``: a coupling through a farther pair
    cannot be the best, so leaving those pairs out changes nothing (min and max are exact, and
    the square root is monotone), while each row visits only the columns reachable from the
    previous row's reachable run."""
    n, m = P.shape[0], Q.shape[0]
    u = _greedy_coupling_sq(P, Q)
    inf = np.inf
    prev = np.full(m, inf)
    cur = np.full(m, inf)
    # row 0: reachable along the row from (0, 0)
    lo, hi = 0, -1
    for j in range(m):
        d = _sq(P, 0, Q, j)
        if d > u:
            break
        best = 0.0 if j == 0 else prev[j - 1]
        prev[j] = d if d > best else best
        hi = j
    for i in range(1, n):
        nlo, nhi = -1, -1
        j = lo
        while j < m:
            reach = inf
            if j <= hi:
                reach = prev[j]
            if lo <= j - 1 <= hi and prev[j - 1] < reach:
                reach = prev[j - 1]
            if nhi == j - 1 and nhi >= 0 and cur[j - 1] < reach:
                reach = cur[j - 1]
            if reach == inf:
                if j > hi:
                    break
                cur[j] = inf
                j += 1
                continue
            d = _sq(P, i, Q, j)
            if d > u:
                cur[j] = inf
                if j > hi:
                    break
                j += 1
                continue
            cur[j] = d if d > reach else reach
            if nlo < 0:
                nlo = j
            nhi = j
            j += 1
        for jj in range(lo, hi + 1):
            prev[jj] = inf
        prev, cur = cur, prev
        lo, hi = nlo, nhi
        if lo < 0:  # cannot happen: the greedy coupling itself stays within u
            return np.sqrt(u)
    return np.sqrt(prev[m - 1])


def frechet_distance(P: np.ndarray, Q: np.ndarray, *, resample: float | None = None) -> float:
    """Discrete Fréchet distance between polylines ``P`` (N, d) and ``Q`` (M, d).

    Args:
        resample: if given, resample both uniformly at this arc-length step first (so that the
            result measures the curves, not their sampling).
    """
    P, Q = _as_curve(P, "first curve"), _as_curve(Q, "second curve")
    if P.shape[1] != Q.shape[1]:
        raise InvalidArgumentError(f"curves of different dimension: {P.shape[1]} vs {Q.shape[1]}")
    if resample is not None:
        P, Q = resample_polyline(P, resample), resample_polyline(Q, resample)
    return float(_frechet(P, Q))


_BLOCK = 8
"""Segments per bounding box in :func:`_dist_to_segments`."""


@numba.njit(cache=True, inline="always")
def _seg_sq(X, i, A, B, j):
    d = X.shape[1]
    ab2 = 0.0
    axab = 0.0
    for k in range(d):
        ab = B[j, k] - A[j, k]
        ab2 += ab * ab
        axab += (X[i, k] - A[j, k]) * ab
    t = 0.0
    if ab2 > 0.0:
        t = min(1.0, max(0.0, axab / ab2))
    acc = 0.0
    for k in range(d):
        e = X[i, k] - (A[j, k] + t * (B[j, k] - A[j, k]))
        acc += e * e
    return acc


@numba.njit(cache=True)
def _dist_to_segments(X, A, B):
    """Exact distance from each point to the nearest segment: the segments go in blocks of
    ``_BLOCK`` with their bounding boxes, each point starts from the block nearest the previous
    point, and a block whose box lies farther than the best so far (with a relative margin of
    1e-9 against rounding) is skipped, which cannot change the minimum."""
    n, m, d = X.shape[0], A.shape[0], X.shape[1]
    nb = (m + _BLOCK - 1) // _BLOCK
    bmin = np.empty((nb, d))
    bmax = np.empty((nb, d))
    for b in range(nb):
        for k in range(d):
            lo = np.inf
            hi = -np.inf
            for j in range(b * _BLOCK, min(m, (b + 1) * _BLOCK)):
                lo = min(lo, A[j, k], B[j, k])
                hi = max(hi, A[j, k], B[j, k])
            bmin[b, k] = lo
            bmax[b, k] = hi
    out = np.full(n, np.inf)
    start = 0
    for i in range(n):
        best = np.inf
        for j in range(start * _BLOCK, min(m, (start + 1) * _BLOCK)):
            acc = _seg_sq(X, i, A, B, j)
            if acc < best:
                best = acc
        best_block = start
        for b in range(nb):
            if b == start:
                continue
            lb = 0.0
            for k in range(d):
                x = X[i, k]
                if x < bmin[b, k]:
                    lb += (bmin[b, k] - x) ** 2
                elif x > bmax[b, k]:
                    lb += (x - bmax[b, k]) ** 2
            if lb > best * (1.0 + 1e-9):
                continue
            for j in range(b * _BLOCK, min(m, (b + 1) * _BLOCK)):
                acc = _seg_sq(X, i, A, B, j)
                if acc < best:
                    best = acc
                    best_block = b
        start = best_block
        out[i] = np.sqrt(best)
    return out


@numba.njit(cache=True)
def _near_seg(mx, my, Q, j):
    """(squared distance from (mx, my) to segment ``j`` of ``Q``, its squared length)."""
    ux = Q[j + 1, 0] - Q[j, 0]
    uy = Q[j + 1, 1] - Q[j, 1]
    u2 = ux * ux + uy * uy
    if u2 <= 0.0:
        return np.inf, u2
    t = min(1.0, max(0.0, ((mx - Q[j, 0]) * ux + (my - Q[j, 1]) * uy) / u2))
    ex = mx - (Q[j, 0] + t * ux)
    ey = my - (Q[j, 1] + t * uy)
    return ex * ex + ey * ey, u2


@numba.njit(cache=True)
def _backtracks(P, Q, window):
    """Backward travel of the path ``P`` along the line ``Q``, run by run (see :func:`backtracks`).

    The segments of ``Q`` within a step's window are searched in blocks of ``_BLOCK`` with their
    bounding boxes: a block whose box lies farther than the segment at the step's own arc
    fraction (with a relative margin of 1e-9 against rounding) cannot hold the nearest segment and
    is skipped; the others are searched in order, so the nearest (the first of equals) is the
    one a search of every segment finds."""
    n, m = P.shape[0], Q.shape[0]
    sp = np.zeros(n)
    for i in range(1, n):
        sp[i] = sp[i - 1] + math.hypot(P[i, 0] - P[i - 1, 0], P[i, 1] - P[i - 1, 1])
    sq = np.zeros(m)
    for j in range(1, m):
        sq[j] = sq[j - 1] + math.hypot(Q[j, 0] - Q[j - 1, 0], Q[j, 1] - Q[j - 1, 1])
    runs = np.zeros(n)
    starts = np.zeros(n, np.int64)
    n_runs = 0
    if sp[n - 1] <= 0.0 or sq[m - 1] <= 0.0:
        return runs[:0], starts[:0]
    nb = (m - 1 + _BLOCK - 1) // _BLOCK
    bmin = np.empty((nb, 2))
    bmax = np.empty((nb, 2))
    for b in range(nb):
        for k in range(2):
            lo_v = np.inf
            hi_v = -np.inf
            for j in range(b * _BLOCK, min(m - 1, (b + 1) * _BLOCK)):
                lo_v = min(lo_v, Q[j, k], Q[j + 1, k])
                hi_v = max(hi_v, Q[j, k], Q[j + 1, k])
            bmin[b, k] = lo_v
            bmax[b, k] = hi_v
    run = 0.0
    lo = 0
    hi = 0  # the segments in the window are lo .. hi - 1
    at = 0  # the first segment ending beyond the step's own arc fraction
    for i in range(n - 1):
        dx = P[i + 1, 0] - P[i, 0]
        dy = P[i + 1, 1] - P[i, 1]
        f = 0.5 * (sp[i] + sp[i + 1]) / sp[n - 1]
        mx = 0.5 * (P[i, 0] + P[i + 1, 0])
        my = 0.5 * (P[i, 1] + P[i + 1, 1])
        while lo < m - 2 and sq[lo + 1] / sq[m - 1] < f - window:
            lo += 1
        if hi < lo:
            hi = lo
        while hi < m - 1 and sq[hi] / sq[m - 1] <= f + window:
            hi += 1
        while at < m - 2 and sq[at + 1] / sq[m - 1] < f:
            at += 1
        best = np.inf
        along = 0.0
        if hi > lo:
            bound, _ = _near_seg(mx, my, Q, min(max(at, lo), hi - 1))
            for b in range(lo // _BLOCK, (hi - 1) // _BLOCK + 1):
                ex = max(bmin[b, 0] - mx, 0.0, mx - bmax[b, 0])
                ey = max(bmin[b, 1] - my, 0.0, my - bmax[b, 1])
                if ex * ex + ey * ey > bound * (1.0 + 1e-9):
                    continue
                for j in range(max(lo, b * _BLOCK), min(hi, (b + 1) * _BLOCK)):
                    d2, u2 = _near_seg(mx, my, Q, j)
                    if d2 < best:
                        best = d2
                        along = (dx * (Q[j + 1, 0] - Q[j, 0]) + dy * (Q[j + 1, 1] - Q[j, 1])) / math.sqrt(u2)
        if along < 0.0:
            if run == 0.0:
                starts[n_runs] = i
            run -= along
        elif run > 0.0:
            runs[n_runs] = run
            n_runs += 1
            run = 0.0
    if run > 0.0:
        runs[n_runs] = run
        n_runs += 1
    return runs[:n_runs], starts[:n_runs]


def backtracks(path: np.ndarray, line: np.ndarray, *, window: float = 0.25, starts: bool = False):
    """How far a path runs back along a line, run by run: (k,) lengths, in drawing order (with
    ``starts``, also (k,) the index of the path's point where each run turns back).

    Each step of ``path`` (N, 2) is projected on the direction of the segment of ``line`` (M, 2)
    nearest its midpoint, among the segments within ``window`` of the step's own fraction of arc
    length (the fraction of ``line``'s arc length at the segment, against the step's fraction of
    ``path``'s: where the line passes the same place twice, the part the path has reached is the
    one that counts). A run is a maximal sequence of steps going backward; its length is their
    backward travel, in the units of the input. A path that follows the line forward has none; a
    *hook*, the path overshooting a point and coming back to it, is one run about as long as its
    overshoot.

    Near a cusp's tip both branches lie within the window: a path step nearer the other branch
    than its own (where the branches are closer together than the path is to its line) counts
    against the other branch's direction, as a run back of about that stretch.
    """
    P = np.ascontiguousarray(_as_curve(path, "path")[:, :2])
    Q = np.ascontiguousarray(_as_curve(line, "line")[:, :2])
    if len(P) < 2 or len(Q) < 2:
        runs, at = np.zeros(0), np.zeros(0, np.int64)
    else:
        runs, at = _backtracks(P, Q, float(window))
    return (runs, at) if starts else runs


def _segments(strokes: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    A, B = [], []
    for s in strokes:
        if len(s) == 1:
            A.append(s)
            B.append(s)
        else:
            A.append(s[:-1])
            B.append(s[1:])
    return np.ascontiguousarray(np.concatenate(A)), np.ascontiguousarray(np.concatenate(B))


def distances_to_polylines(points: np.ndarray, strokes: Sequence[np.ndarray] | np.ndarray) -> np.ndarray:
    """Distance (N,) from each point to the nearest segment of any stroke (exact)."""
    X = _as_curve(points, "points")
    S = _as_drawing(strokes, "drawing")
    if S[0].shape[1] != X.shape[1]:
        raise InvalidArgumentError("points and drawing differ in dimension")
    A, B = _segments(S)
    return _dist_to_segments(X, A, B)


def coverage(reference, candidate, tol: float, *, step: float | None = None) -> float:
    """Fraction of the reference drawing's arc length within ``tol`` of the candidate drawing.

    Args:
        reference: the demonstration (strokes).
        candidate: the ink (strokes); an empty list covers nothing.
        tol: tolerance (e.g. half the brush width plus the accepted error), input units.
        step: arc-length sampling of the reference (default ``tol / 4``).
    """
    ref = _as_drawing(reference, "reference")
    if not tol > 0:
        raise InvalidArgumentError(f"coverage tolerance must be > 0, got {tol}")
    if isinstance(candidate, np.ndarray):
        candidate = [candidate]
    if len(candidate) == 0:
        return 0.0
    step = tol / 4.0 if step is None else step
    pts = np.concatenate([resample_polyline(s, step) for s in ref])
    return float(np.mean(distances_to_polylines(pts, candidate) <= tol))


@dataclass(frozen=True)
class GapReport:
    """Where a reference drawing has no ink (input units).

    Attributes:
        longest: longest interior gap (a stretch of a stroke, not touching its ends, farther than
            ``tol`` from the ink), 0 if none.
        total: summed length of the interior gaps.
        n_gaps: number of interior gaps.
        start_miss, end_miss: summed over strokes, the uninked length at the strokes' starts / ends.
        per_stroke: longest interior gap of each stroke.
    """

    longest: float
    total: float
    n_gaps: int
    start_miss: float
    end_miss: float
    per_stroke: tuple[float, ...]


def _gap_report(ref: list[np.ndarray], step: float, covered_of) -> GapReport:
    """The gaps of each reference stroke, resampled every ``step``, given ``covered_of(points)``:
    which of its points have ink. A run of uncovered points spans from the last covered point
    before it to the first covered point after it (arc length); runs touching a stroke's start or
    end are missed ends."""
    longest, total, n, start_miss, end_miss, per = 0.0, 0.0, 0, 0.0, 0.0, []
    for s in ref:
        pts = resample_polyline(s, step)
        if len(pts) < 2:
            per.append(0.0)
            continue
        arc = arc_length(pts)
        covered = covered_of(pts)
        best = 0.0
        i = 0
        while i < len(pts):
            if covered[i]:
                i += 1
                continue
            j = i
            while j + 1 < len(pts) and not covered[j + 1]:
                j += 1
            a = arc[i - 1] if i > 0 else 0.0
            b = arc[j + 1] if j + 1 < len(pts) else arc[-1]
            if i == 0 and j == len(pts) - 1:
                start_miss += arc[-1]
            elif i == 0:
                start_miss += b - a
            elif j == len(pts) - 1:
                end_miss += b - a
            else:
                n += 1
                total += b - a
                best = max(best, b - a)
            i = j + 1
        per.append(best)
        longest = max(longest, best)
    return GapReport(float(longest), float(total), int(n), float(start_miss), float(end_miss), tuple(per))


def ink_gaps(reference, ink, tol: float, *, step: float | None = None) -> GapReport:
    """Gaps in the ink along each reference stroke (e.g. the planned path or the demonstration).

    A reference point is inked when it lies within ``tol`` of the ink; runs of uninked points
    are gaps, measured in arc length. Runs touching a stroke's start or end are reported as
    missed ends, not gaps.
    """
    ref = _as_drawing(reference, "reference")
    if not tol > 0:
        raise InvalidArgumentError(f"gap tolerance must be > 0, got {tol}")
    ink_list = [ink] if isinstance(ink, np.ndarray) else list(ink)
    step = tol / 4.0 if step is None else step
    return _gap_report(ref, step, lambda pts: (distances_to_polylines(pts, ink_list) <= tol) if ink_list
                       else np.zeros(len(pts), bool))


def ink_breaks(reference, ink, *, max_offset: float, step: float | None = None) -> GapReport:
    """Breaks in the ink along each reference stroke (the path the pen was meant to draw): where
    the line of ink is interrupted, whatever its distance from the reference.

    Each ink stroke (a continuous line of ink) is laid onto the reference sample by sample: each
    ink sample at the nearest reference point within ``4 * max_offset`` (along the reference) of
    where the previous sample lay - so a line of ink passing a crossing of the reference with itself
    stays on its own branch - or anywhere on the reference when it had lost it. Consecutive ink
    samples lying within ``max_offset`` cover the reference between their two positions.
    Uncovered stretches of a reference stroke are breaks, measured in its arc length; those
    touching its start or end are missed ends. Unlike :func:`ink_gaps` a line of ink that runs
    beside the reference (within ``max_offset``) has no gap: this measures the ink's continuity,
    :func:`ink_gaps` / Fréchet its accuracy.
    """
    ref = _as_drawing(reference, "reference")
    if not max_offset > 0:
        raise InvalidArgumentError(f"max_offset must be > 0, got {max_offset}")
    ink_list = [np.asarray(s, dtype=float) for s in ([ink] if isinstance(ink, np.ndarray) else list(ink))]
    step = max_offset / 8.0 if step is None else step
    jump = int(np.ceil(4.0 * max_offset / step))

    def covered_of(pts: np.ndarray) -> np.ndarray:
        covered = np.zeros(len(pts), bool)
        for ink_s in ink_list:
            if len(ink_s) == 0:
                continue
            d = np.linalg.norm(ink_s[:, None, : pts.shape[1]] - pts[None], axis=2)
            k = np.empty(len(ink_s), int)
            near = np.empty(len(ink_s), bool)
            prev = None
            for i in range(len(ink_s)):
                if prev is None:  # (re)acquire the reference anywhere
                    k[i] = int(np.argmin(d[i]))
                else:
                    lo, hi = max(prev - jump, 0), min(prev + jump + 1, len(pts))
                    k[i] = lo + int(np.argmin(d[i, lo:hi]))
                near[i] = d[i, k[i]] <= max_offset
                prev = int(k[i]) if near[i] else None
            covered[k[near]] = True
            both = near[:-1] & near[1:]
            for a, b in zip(k[:-1][both], k[1:][both]):
                covered[min(a, b): max(a, b) + 1] = True
        return covered

    return _gap_report(ref, step, covered_of)


@dataclass(frozen=True)
class PlanarityReport:
    """Signed distance of the tip from the paper plane (positive = beyond the surface, into the
    paper), input units (m in, mm out: see :func:`planarity`).

    Attributes:
        mean_mm, rms_mm, max_abs_mm: statistics of the signed distance, mm.
        peak_to_peak_mm: range of the signed distance, mm (the paper's Fig. 10: ~5 mm).
        n: samples used.
    """

    mean_mm: float
    rms_mm: float
    max_abs_mm: float
    peak_to_peak_mm: float
    n: int


def planarity(p_tip_world: np.ndarray, plane_point: np.ndarray, plane_normal: np.ndarray,
              mask: np.ndarray | None = None) -> PlanarityReport:
    """How far the tip (N, 3), m, strays from the paper plane while drawing (``mask``: the samples
    that count, e.g. those in contact), in mm. ``plane_normal`` points into the paper."""
    p = _as_curve(p_tip_world, "tip path")
    if p.shape[1] != 3:
        raise InvalidArgumentError("the tip path must be (N, 3)")
    n = np.asarray(plane_normal, float).reshape(3)
    if not np.linalg.norm(n) > 0:
        raise InvalidArgumentError("the plane normal must be non-zero")
    n = n / np.linalg.norm(n)
    d = 1000.0 * (p - np.asarray(plane_point, float).reshape(3)) @ n
    if mask is not None:
        m = np.asarray(mask, bool).reshape(-1)
        if m.shape != (len(p),):
            raise InvalidArgumentError(f"mask must have {len(p)} entries, got {m.shape}")
        d = d[m]
    if d.size == 0:
        raise InvalidArgumentError("no tip samples to measure planarity on")
    return PlanarityReport(float(d.mean()), float(np.sqrt(np.mean(d * d))), float(np.abs(d).max()),
                           float(np.ptp(d)), int(d.size))


def two_way_mm(demo_strokes_mm, ink_strokes_mm, step: float = 0.5) -> tuple[float, float]:
    """The two-way distance between a demonstration and a drawing, in their (common) units, mm.

    Both drawings are resampled every ``step`` of arc length
    (:func:`shapeshaper.metrics.resample_polyline`); each point's distance to the nearest segment of
    the other drawing is exact (:func:`shapeshaper.metrics.distances_to_polylines`). The means are
    over the resampled points (uniform in arc length, whatever the drawings' own sampling); the
    worst is over those and the drawings' own vertices too (a corner between two resampled points
    counts).

    Args:
        demo_strokes_mm: the demonstration, a list of (N, 2) strokes (or one array).
        ink_strokes_mm: the drawing, the same.
        step: resampling step, mm.

    Returns:
        ``(mean, worst)``: the symmetric mean (the average of the two one-sided mean distances:
        demonstration -> drawing, drawing -> demonstration) and the largest distance either way.
        ``(inf, inf)`` when the drawing is empty.

    Raises:
        InvalidArgumentError: an empty demonstration, a stroke that is not a finite (N, 2) / (N, 3)
            array, a step not > 0.
    """
    def strokes(s) -> list[np.ndarray]:
        return [np.asarray(s, float)] if isinstance(s, np.ndarray) else [np.asarray(x, float) for x in s]

    demo, ink = strokes(demo_strokes_mm), strokes(ink_strokes_mm)
    if not ink:
        if not demo:
            distances_to_polylines(np.zeros((1, 2)), demo)  # the same error an empty demonstration raises
        return math.inf, math.inf
    means, worst = [], 0.0
    for a, b in ((demo, ink), (ink, demo)):
        d = distances_to_polylines(np.concatenate([resample_polyline(s, step) for s in a]), b)
        means.append(float(d.mean()))
        worst = max(worst, float(d.max()), float(distances_to_polylines(np.concatenate(a), b).max()))
    return 0.5 * (means[0] + means[1]), worst
