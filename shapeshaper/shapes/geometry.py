"""Small polyline helpers shared by the shape sources (mm, y up unless said otherwise).

A stroke is an ``(N, 2)`` float array. A *dot* is a stroke whose points all coincide (the trace
format needs at least two points per stroke, so a dot is stored as two equal points).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "segment_lengths",
    "arc_length",
    "path_length",
    "densify",
    "dedupe",
    "is_dot",
    "dot_stroke",
    "smooth_corners",
    "turning_angles",
    "natural_cubic_spline",
    "spline_through",
    "rotate",
]

_EPS_MM = 1e-9


def _polyline(points: np.ndarray) -> np.ndarray:
    """``points`` as an (N, d) float array (a flat array is read as 2-D points)."""
    p = np.asarray(points, dtype=float)
    return p if p.ndim == 2 else p.reshape(-1, 2)


def segment_lengths(points: np.ndarray) -> np.ndarray:
    """(N - 1,) lengths of the segments of the polyline ``points`` (N, d), in its units."""
    p = _polyline(points)
    return np.linalg.norm(np.diff(p, axis=0), axis=1)


def arc_length(stroke: np.ndarray) -> np.ndarray:
    """(N,) cumulative arc length at each point of the polyline ``stroke`` (N, d), from 0, in its units."""
    p = _polyline(stroke)
    if len(p) < 2:
        return np.zeros(len(p))
    return np.concatenate([[0.0], np.cumsum(segment_lengths(p))])


def path_length(points: np.ndarray) -> float:
    """Total length of the polyline ``points`` (N, d), in its units (0 for fewer than 2 points)."""
    return float(np.sum(segment_lengths(points)))


def dedupe(stroke: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Drop consecutive points closer than ``tol``; a stroke that collapses keeps one point."""
    p = np.asarray(stroke, dtype=float).reshape(-1, 2)
    if len(p) < 2:
        return p.copy()
    keep = np.concatenate([[True], segment_lengths(p) > tol])
    return p[keep]


def is_dot(stroke: np.ndarray, tol_mm: float = 1e-6) -> bool:
    """True when the stroke has zero length (all points within ``tol_mm`` of the first)."""
    p = np.asarray(stroke, dtype=float).reshape(-1, 2)
    return bool(len(p) == 0 or np.max(np.linalg.norm(p - p[0], axis=1)) <= tol_mm)


def dot_stroke(x: float, y: float) -> np.ndarray:
    """A dot at (x, y): two equal points (the trace format's smallest stroke)."""
    return np.array([[x, y], [x, y]], dtype=float)


def densify(stroke: np.ndarray, max_step: float = 0.5) -> np.ndarray:
    """Subdivide segments longer than ``max_step``, keeping every original vertex exactly."""
    p = dedupe(stroke)
    if len(p) < 2:
        return p
    out = [p[:1]]
    for a, b in zip(p[:-1], p[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / max_step)))
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.concatenate(out)


def turning_angles(stroke: np.ndarray, window: float) -> np.ndarray:
    """Turning angle (rad, 0..pi) at each vertex, between the chords to the points ``window``
    of arc length before and after it (0 at the ends, where one chord is missing)."""
    p = np.asarray(stroke, dtype=float).reshape(-1, 2)
    n = len(p)
    out = np.zeros(n)
    if n < 3:
        return out
    s = arc_length(p)
    inner = (s - window >= -_EPS_MM) & (s + window <= s[-1] + _EPS_MM)
    idx = np.nonzero(inner)[0]
    idx = idx[(idx > 0) & (idx < n - 1)]
    if len(idx) == 0:
        return out
    sb = np.clip(s[idx] - window, 0.0, s[-1])
    sa = np.clip(s[idx] + window, 0.0, s[-1])
    before = np.column_stack([np.interp(sb, s, p[:, 0]), np.interp(sb, s, p[:, 1])])
    after = np.column_stack([np.interp(sa, s, p[:, 0]), np.interp(sa, s, p[:, 1])])
    d1 = p[idx] - before
    d2 = after - p[idx]
    n1 = np.linalg.norm(d1, axis=1)
    n2 = np.linalg.norm(d2, axis=1)
    ok = (n1 > _EPS_MM) & (n2 > _EPS_MM)
    cos = np.ones(len(idx))
    cos[ok] = np.einsum("ij,ij->i", d1[ok], d2[ok]) / (n1[ok] * n2[ok])
    out[idx] = np.arccos(np.clip(cos, -1.0, 1.0))
    return out


def smooth_corners(stroke: np.ndarray, iterations: int = 3, keep_deg: float = 75.0) -> np.ndarray:
    """Chaikin corner cutting that keeps the end points and every vertex turning more than
    ``keep_deg`` (a sharp corner stays sharp: a cusp stays a cusp).

    Each free interior vertex is replaced by the two points a quarter of the way along its two
    segments; repeated ``iterations`` times this converges to a quadratic B-spline."""
    p = dedupe(stroke)
    if len(p) < 3:
        return p
    d = np.diff(p, axis=0)
    ang = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs((np.diff(ang) + np.pi) % (2 * np.pi) - np.pi)
    fixed = np.concatenate([[True], turn > np.radians(keep_deg), [True]])
    for _ in range(iterations):
        pts, fx = [p[0]], [True]
        for i in range(1, len(p) - 1):
            if fixed[i]:
                pts.append(p[i])
                fx.append(True)
            else:
                pts.append(0.25 * p[i - 1] + 0.75 * p[i])
                pts.append(0.75 * p[i] + 0.25 * p[i + 1])
                fx.extend([False, False])
        pts.append(p[-1])
        fx.append(True)
        pts_a, fx_a = np.array(pts), np.array(fx)
        keep = np.concatenate([[True], segment_lengths(pts_a) > 1e-9])
        p, fixed = pts_a[keep], fx_a[keep]
    return p


def natural_cubic_spline(s: np.ndarray, y: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The natural cubic spline through ``(s_i, y_i)`` (``s`` increasing (n,), ``y`` (n, d)),
    evaluated at ``t`` (m,): (m, d). Second derivatives zero at both ends; the interior ones solve
    the tridiagonal system ``h_(i-1) M_(i-1) + 2 (h_(i-1) + h_i) M_i + h_i M_(i+1) = 6 (d_i - d_(i-1))``
    (``h`` the knot gaps, ``d`` the chords' slopes). Two knots give the straight line."""
    s = np.asarray(s, dtype=float)
    y = np.asarray(y, dtype=float).reshape(len(s), -1)
    t = np.asarray(t, dtype=float)
    h = np.diff(s)
    slope = np.diff(y, axis=0) / h[:, None]
    n = len(s)
    m = np.zeros_like(y)
    if n > 2:
        a = np.zeros((n - 2, n - 2))
        i = np.arange(n - 2)
        a[i, i] = 2.0 * (h[:-1] + h[1:])
        a[i[1:], i[:-1]] = h[1:-1]
        a[i[:-1], i[1:]] = h[1:-1]
        m[1:-1] = np.linalg.solve(a, 6.0 * np.diff(slope, axis=0))
    k = np.clip(np.searchsorted(s, t, side="right") - 1, 0, n - 2)
    hk = h[k][:, None]
    u = (t - s[k])[:, None]
    w = (s[k + 1] - t)[:, None]
    return ((m[k] * w**3 + m[k + 1] * u**3) / (6.0 * hk)
            + (y[k] / hk - m[k] * hk / 6.0) * w + (y[k + 1] / hk - m[k + 1] * hk / 6.0) * u)


def spline_through(points: np.ndarray, step: float = 0.5) -> np.ndarray:
    """A smooth curve through ``points`` (natural cubic spline in chord length,
    :func:`natural_cubic_spline`), sampled every ``step`` of chord parameter or finer; passes
    through every given point exactly."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    s = arc_length(p)
    n = max(2, int(np.ceil(s[-1] / step)) + 1)
    t = np.union1d(np.linspace(0.0, s[-1], n), s)
    return densify(natural_cubic_spline(s, p, t), step)


def rotate(points: np.ndarray, deg: float, about: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Rotate points counter-clockwise by ``deg`` degrees about ``about``."""
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    R = np.array([[c, -s], [s, c]])
    a = np.asarray(about, dtype=float)
    return (np.asarray(points, dtype=float) - a) @ R.T + a
