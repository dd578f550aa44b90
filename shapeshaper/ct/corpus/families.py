"""The canonical shape families of the corpus, with critical points known from their construction.

Every shape is a curve with a closed-form parametrisation whose critical points follow from the
formulas (where a derivative vanishes, where two pieces were placed to meet), never from the
detector. A family is a function ``rng -> (strokes, truth)``: a list of
:data:`~shapeshaper.ct.corpus.drawing.Curve` and a list of truth tuples
``(type, stroke, (x, y), orientation)`` in the same coordinates.

The shapes are chosen so that their critical points are unambiguous at the analysis' tolerances:
a bump rises at least several percent of the size; a cusp really reverses; a wiggle's tangent is
exactly axis-parallel while other inflections are at least 20 degrees off the axes; parts that
meet touch within about 1 % of the size and parts that do not meet stay at least 10 % apart.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from shapeshaper.ct.corpus.drawing import Curve

__all__ = [
    "FAMILIES", "fam_line", "fam_arc", "fam_circle", "fam_wave", "fam_wiggle", "fam_cycloid", "fam_astroid",
    "fam_loop", "fam_cross", "fam_tee", "fam_angle", "fam_star", "fam_contact", "fam_peck", "fam_dot",
]

_AX = {0.0: "Umax", 90.0: "Vmax", 180.0: "Umin", 270.0: "Vmin"}


def _ellipse_arc(a: float, b: float, phi0: float, span: float, c=(0.0, 0.0)) -> Curve:
    def f(u: np.ndarray) -> np.ndarray:
        ph = phi0 + span * u
        return np.column_stack((c[0] + a * np.cos(ph), c[1] + b * np.sin(ph)))

    return f


def _segment(p0, p1) -> Curve:
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    return lambda u: p0[None] + np.asarray(u)[:, None] * (p1 - p0)[None]


def _arc_bumps(a, b, phi0, span, stroke, c=(0.0, 0.0), margin=0.0):
    """Bumps of an ellipse arc: where the position angle is a multiple of 90 degrees."""
    out = []
    lo, hi = min(phi0, phi0 + span), max(phi0, phi0 + span)
    k0 = math.ceil(lo / (math.pi / 2) - 1e-9)
    for k in range(k0, int(math.floor(hi / (math.pi / 2))) + 1):
        ph = k * math.pi / 2
        if ph - lo < margin or hi - ph < margin:
            continue
        deg = round(math.degrees(ph)) % 360
        out.append(("B", stroke, (c[0] + a * math.cos(ph), c[1] + b * math.sin(ph)), _AX[float(deg)]))
    return out


def _axis_offset(rng, lo_deg=40.0, hi_deg=50.0) -> float:
    return math.radians(90.0 * rng.integers(4) + rng.uniform(lo_deg, hi_deg))


def fam_line(rng):
    ang = rng.uniform(0, 2 * math.pi)
    p0, p1 = np.array([0.0, 0.0]), np.array([math.cos(ang), math.sin(ang)])
    return [_segment(p0, p1)], [("E", 0, tuple(p0), None), ("E", 0, tuple(p1), None)]


def _arc_span(rng, jmin: int, jmax: int) -> tuple[float, float]:
    """Start angle and signed span of an arc whose ends lie 35-55 degrees from the axes, so that
    every bump on it stands well clear of the ends."""
    sgn = float(rng.choice([-1, 1]))
    axis0 = 90.0 * rng.integers(4)
    o0, o1 = rng.uniform(35, 55, size=2)
    j = int(rng.integers(jmin, jmax + 1))
    phi0 = axis0 + sgn * o0 if sgn > 0 else axis0 + 90 - o0
    span = sgn * (90.0 * j + (o1 - o0))
    return math.radians(phi0), math.radians(span)


def fam_arc(rng):
    a, b = 1.0, rng.uniform(0.5, 1.0)
    phi0, span = _arc_span(rng, 1, 3)
    f = _ellipse_arc(a, b, phi0, span)
    ends = f(np.array([0.0, 1.0]))
    truth = [("E", 0, tuple(ends[0]), None), ("E", 0, tuple(ends[1]), None)]
    return [f], truth + _arc_bumps(a, b, phi0, span, 0)


def fam_circle(rng):
    a, b = 1.0, rng.uniform(0.6, 1.0)
    phi0 = _axis_offset(rng, 35, 55)
    sgn = rng.choice([-1, 1])
    over = rng.uniform(-0.01, 0.01)  # fraction of a turn: small gap or overlap at the join
    span = sgn * 2 * math.pi * (1 + over)
    f = _ellipse_arc(a, b, phi0, span)
    join = f(np.array([0.0, 1.0])).mean(axis=0)
    bumps = []
    for k in range(4):
        ph = k * math.pi / 2
        bumps.append(("B", 0, (a * math.cos(ph), b * math.sin(ph)), _AX[float(k * 90.0)]))
    return [f], [("A", 0, tuple(join), None)] + bumps


def fam_wave(rng):
    n = int(rng.integers(2, 5))  # half periods
    th0 = rng.uniform(-0.12, 0.12) * math.pi
    c = rng.uniform(0.4, 0.8)  # inflections at least 22 degrees from the vertical: not wiggles
    th1 = th0 + n * math.pi + rng.uniform(-0.12, 0.12) * math.pi

    def f(u):
        th = th0 + (th1 - th0) * u
        return np.column_stack((c * th, np.sin(th)))

    truth = [("E", 0, (c * th0, math.sin(th0)), None), ("E", 0, (c * th1, math.sin(th1)), None)]
    for k in range(n + 1):
        th = math.pi / 2 + k * math.pi
        if th0 < th < th1:  # peaks lie at least 0.26 pi from the ends by construction
            truth.append(("B", 0, (c * th, math.sin(th)), "Vmax" if k % 2 == 0 else "Vmin"))
    return [f], truth


def fam_wiggle(rng):
    if rng.random() < 0.5:  # y = a x^3
        a = rng.uniform(0.6, 1.4)
        x0, x1 = -rng.uniform(0.8, 1.0), rng.uniform(0.8, 1.0)

        def f(u):
            x = x0 + (x1 - x0) * u
            return np.column_stack((x, a * x**3))

        pts = f(np.array([0.0, 1.0]))
    else:  # x = t - sin t, y = k t: U stationary with zero U'' at t = 0
        kk = rng.uniform(0.35, 0.6)
        t0, t1 = -rng.uniform(2.4, 2.9), rng.uniform(2.4, 2.9)

        def f(u):
            t = t0 + (t1 - t0) * u
            return np.column_stack((t - np.sin(t), kk * t))

        pts = f(np.array([0.0, 1.0]))
    return [f], [("E", 0, tuple(pts[0]), None), ("W", 0, (0.0, 0.0), None), ("E", 0, tuple(pts[1]), None)]


def fam_cycloid(rng):
    sx = rng.uniform(0.6, 1.4)
    t0 = rng.uniform(0.45, 0.6) * math.pi
    two = rng.random() < 0.5
    t1 = (rng.uniform(3.4, 3.55) if two else rng.uniform(2.45, 2.6)) * math.pi

    def c(t):
        return (sx * (t - math.sin(t)), 1 - math.cos(t))

    def f(u):
        t = t0 + (t1 - t0) * u
        return np.column_stack((sx * (t - np.sin(t)), 1 - np.cos(t)))

    truth = [("E", 0, c(t0), None), ("B", 0, c(math.pi), "Vmax"), ("C", 0, c(2 * math.pi), None), ("E", 0, c(t1), None)]
    if two:
        truth.append(("B", 0, c(3 * math.pi), "Vmax"))
    return [f], truth


def fam_astroid(rng):
    closed = rng.random() < 0.5
    sgn = float(rng.choice([-1, 1]))
    o0 = rng.uniform(35, 55)
    axis0 = 90.0 * rng.integers(4)
    t0 = math.radians(axis0 + o0)
    if closed:
        span = sgn * 2 * math.pi * (1 + rng.uniform(-0.005, 0.005))
        n_c = 4
    else:
        n_c = int(rng.integers(2, 4))
        first = (90 - o0) if sgn > 0 else o0
        span = sgn * math.radians(first + 90 * (n_c - 1) + rng.uniform(35, 55))

    def f(u):
        t = t0 + span * u
        return np.column_stack((np.cos(t) ** 3, np.sin(t) ** 3))

    ends = f(np.array([0.0, 1.0]))
    truth = ([("A", 0, tuple(ends.mean(axis=0)), None)] if closed
             else [("E", 0, tuple(ends[0]), None), ("E", 0, tuple(ends[1]), None)])
    lo, hi = min(t0, t0 + span), max(t0, t0 + span)
    for k in range(-8, 16):
        t = k * math.pi / 2
        if lo < t < hi:
            truth.append(("C", 0, (math.cos(t) ** 3, math.sin(t) ** 3), None))
    assert sum(tt[0] == "C" for tt in truth) == n_c
    return [f], truth


def fam_loop(rng):
    a = rng.uniform(1.8, 2.4)
    te = rng.uniform(2.35, 2.7)
    sx = rng.uniform(0.7, 1.3)
    # self-crossing: t - a sin t = 0 with t > 0 (bisection)
    lo, hi = 0.5, math.pi
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if mid - a * math.sin(mid) < 0:
            lo = mid
        else:
            hi = mid
    ts = 0.5 * (lo + hi)

    def c(t):
        return (sx * (t - a * math.sin(t)), -a * math.cos(t))

    def f(u):
        t = -te + 2 * te * u
        return np.column_stack((sx * (t - a * np.sin(t)), -a * np.cos(t)))

    tb = math.acos(1 / a)
    truth = [
        ("E", 0, c(-te), None),
        ("X", 0, (0.0, -a * math.cos(ts)), None),
        ("B", 0, c(-tb), "Umax"),
        ("B", 0, c(0.0), "Vmin"),
        ("B", 0, c(tb), "Umin"),
        ("E", 0, c(te), None),
    ]
    return [f], truth


def _unit(ang):
    return np.array([math.cos(ang), math.sin(ang)])


def fam_cross(rng):
    a1 = rng.uniform(0, math.pi)
    a2 = a1 + rng.choice([-1, 1]) * math.radians(rng.uniform(35, 90))
    f1, f2 = rng.uniform(0.25, 0.75, size=2)
    l1, l2 = 1.0, rng.uniform(0.6, 1.2)
    d1, d2 = _unit(a1), _unit(a2)
    p0 = -f1 * l1 * d1
    q0 = -f2 * l2 * d2
    strokes = [_segment(p0, p0 + l1 * d1), _segment(q0, q0 + l2 * d2)]
    if rng.random() < 0.5:
        strokes.reverse()
    e = [s(np.array([0.0, 1.0])) for s in strokes]
    truth = [("X", 0, (0.0, 0.0), None)] + [("E", k, tuple(e[k][j]), None) for k in (0, 1) for j in (0, 1)]
    return strokes, truth


def fam_tee(rng):
    a1 = rng.uniform(0, math.pi)
    a2 = a1 + rng.choice([-1, 1]) * math.radians(rng.uniform(40, 90))
    f1 = rng.uniform(0.25, 0.75)
    d1, d2 = _unit(a1), _unit(a2)
    bar0 = -f1 * d1
    bar = _segment(bar0, bar0 + d1)
    stem_len = rng.uniform(0.5, 1.0)
    gap = rng.uniform(-0.008, 0.008) * 1.4  # of the size (~1.4 here): tiny gap or overshoot
    touch = gap * d2
    far = touch + stem_len * d2
    stem = _segment(touch, far) if rng.random() < 0.5 else _segment(far, touch)
    strokes = [bar, stem]
    order = [0, 1] if rng.random() < 0.5 else [1, 0]
    strokes = [strokes[i] for i in order]
    ks = {name: order.index(i) for i, name in enumerate(("bar", "stem"))}
    be = bar(np.array([0.0, 1.0]))
    truth = [
        ("E", ks["bar"], tuple(be[0]), None),
        ("E", ks["bar"], tuple(be[1]), None),
        ("T", ks["stem"], tuple(touch), None),
        ("E", ks["stem"], tuple(far), None),
    ]
    return strokes, truth


def fam_angle(rng):
    n = int(rng.integers(2, 4))
    pts = [np.zeros(2)]
    ang = rng.uniform(0, 2 * math.pi)
    sgn = float(rng.choice([-1, 1]))
    for _ in range(n):
        pts.append(pts[-1] + rng.uniform(0.6, 1.0) * _unit(ang))
        ang += sgn * math.radians(rng.uniform(60, 140))
        sgn = -sgn  # zig-zag: the chain never meets itself
    strokes, truth = [], []
    for k in range(n):
        gap = rng.uniform(0, 0.01) * _unit(rng.uniform(0, 2 * math.pi))
        strokes.append(_segment(pts[k] + (gap if k else 0), pts[k + 1]))
    truth.append(("E", 0, tuple(pts[0]), None))
    for k in range(1, n):
        truth.append(("A", k - 1, tuple(pts[k]), None))
    truth.append(("E", n - 1, tuple(pts[n]), None))
    return strokes, truth


def fam_star(rng):
    base = rng.uniform(0, math.pi)
    strokes, truth = [], [("S", 0, (0.0, 0.0), None)]
    for k in range(3):
        ang = base + k * math.pi / 3 + math.radians(rng.uniform(-8, 8))
        d = _unit(ang) * (1 if rng.random() < 0.5 else -1)
        ln = rng.uniform(0.7, 1.0)
        fr = rng.uniform(0.3, 0.7)
        off = rng.uniform(-0.004, 0.004, size=2)  # not exactly through one point
        p0 = -fr * ln * d + off
        strokes.append(_segment(p0, p0 + ln * d))
        truth += [("E", k, tuple(p0), None), ("E", k, tuple(p0 + ln * d), None)]
    return strokes, truth


def fam_contact(rng):
    """An arc and a straight line touching it tangentially at one interior point."""
    phi0, span = _arc_span(rng, 2, 3)
    n_quarters = int(round(abs(math.degrees(span)) / 90))
    i = int(rng.integers(1, n_quarters))
    phc = phi0 + math.copysign(math.radians(90 * i + rng.uniform(-8, 8)), span)
    arc = _ellipse_arc(1.0, 1.0, phi0, span)
    gap = rng.uniform(-0.0015, 0.006)
    pc = (1.0 + gap) * _unit(phc)
    tg = _unit(phc + math.pi / 2)
    l0, l1 = rng.uniform(0.8, 1.2), rng.uniform(0.8, 1.2)  # its ends stay >= 0.28 R off the circle
    line = _segment(pc - l0 * tg, pc + l1 * tg)
    strokes = [arc, line] if rng.random() < 0.5 else [line, arc]
    ka, kl = strokes.index(arc), strokes.index(line)
    ae = arc(np.array([0.0, 1.0]))
    le = line(np.array([0.0, 1.0]))
    truth = [
        ("E", ka, tuple(ae[0]), None),
        ("E", ka, tuple(ae[1]), None),
        ("E", kl, tuple(le[0]), None),
        ("E", kl, tuple(le[1]), None),
        ("Co", min(ka, kl), tuple(_unit(phc)), None),
    ] + _arc_bumps(1.0, 1.0, phi0, span, ka)
    return strokes, truth


def fam_peck(rng):
    """A cusp whose tip rests on a straight stroke."""
    sx = rng.uniform(0.7, 1.3)
    t0 = rng.uniform(1.4, 1.55) * math.pi
    t1 = rng.uniform(2.45, 2.6) * math.pi

    def cyc(u):
        t = t0 + (t1 - t0) * u
        return np.column_stack((sx * (t - np.sin(t)), 1 - np.cos(t)))

    tip = np.array([sx * 2 * math.pi, 0.0])
    gap = rng.uniform(-0.006, 0.006)
    w0, w1 = rng.uniform(0.6, 1.2), rng.uniform(0.6, 1.2)
    base = _segment(tip + [-w0, gap], tip + [w1, gap])
    if rng.random() < 0.5:
        base = _segment(tip + [w1, gap], tip + [-w0, gap])
    strokes = [cyc, base] if rng.random() < 0.5 else [base, cyc]
    kc, kb = strokes.index(cyc), strokes.index(base)
    ce, be = cyc(np.array([0.0, 1.0])), base(np.array([0.0, 1.0]))
    truth = [
        ("E", kc, tuple(ce[0]), None),
        ("E", kc, tuple(ce[1]), None),
        ("E", kb, tuple(be[0]), None),
        ("E", kb, tuple(be[1]), None),
        ("P", min(kc, kb), tuple(tip), None),
    ]
    return strokes, truth


def fam_dot(rng):
    """A line or an arc with a dot beside it (like an 'i')."""
    if rng.random() < 0.5:
        main = _segment((0.0, 0.0), (0.0, -1.0))
        truth = [("E", 0, (0.0, 0.0), None), ("E", 0, (0.0, -1.0), None)]
    else:
        phi0 = math.radians(200)
        main = _ellipse_arc(0.5, 0.5, phi0, math.radians(140), c=(0.0, -0.5))
        e = main(np.array([0.0, 1.0]))
        truth = [("E", 0, tuple(e[0]), None), ("E", 0, tuple(e[1]), None)]
        truth += _arc_bumps(0.5, 0.5, phi0, math.radians(140), 0, c=(0.0, -0.5))
    centre = np.array([rng.uniform(-0.3, 0.3), rng.uniform(0.2, 0.4)])
    ext = rng.uniform(0.0, 0.02)
    ang = rng.uniform(0, 2 * math.pi)
    dot = _segment(centre - 0.5 * ext * _unit(ang), centre + 0.5 * ext * _unit(ang))
    strokes = [main, dot] if rng.random() < 0.6 else [dot, main]
    kd = strokes.index(dot)
    truth = [(t, strokes.index(main), p, o) for t, _s, p, o in truth]
    truth.append(("D", kd, tuple(centre), None))
    return strokes, truth


FAMILIES: dict[str, Callable] = {
    "line": fam_line,
    "arc": fam_arc,
    "circle": fam_circle,
    "wave": fam_wave,
    "wiggle": fam_wiggle,
    "cycloid": fam_cycloid,
    "astroid": fam_astroid,
    "loop": fam_loop,
    "cross": fam_cross,
    "tee": fam_tee,
    "angle": fam_angle,
    "star": fam_star,
    "contact": fam_contact,
    "peck": fam_peck,
    "dot": fam_dot,
}
