"""The teacher's built-in repertoire: the paper's primitives (Sect. 3, Figs. 3-4), its 'S',
an '8', the word 'iCub' and the five-stroke Gandhi sketch (Sect. 5, Fig. 17).

Every shape is a trace in mm with y up (as written on the paper, x to the right), about 40-80 mm
across, densely sampled (<= 0.5 mm between points) and carrying no timing (the teacher's timing
is :mod:`shapeshaper.shapes.timing`). Each built-in also carries its *intended AVP*: the critical
points it was designed to show, as ``(type, (x_mm, y_mm))`` in the order the pen meets them (a
point shared by several strokes, such as a cross, is listed once, at its first visit). Tests use
it to check the shape analysis against a hand-derived answer.

Design rules that keep the intended critical points unambiguous: no straight segment is
parallel to an axis (a horizontal line has V' = V'' = 0 everywhere); bumps are extrema of one
coordinate along a smooth arc; cusps, pecks and the corners of the 'angle' are sharp turns where
the pen stops.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import numpy as np

from shapeshaper.shapes.geometry import densify, dot_stroke, rotate, spline_through
from shapeshaper.shapes.trace import Trace

__all__ = ["Shape", "BUILTIN_NAMES", "builtin", "builtin_shapes", "CP_TYPES"]

CP_TYPES = ("I", "E", "B", "W", "D", "X", "C", "T", "S", "Co", "P", "A")
"""The twelve critical-point types of the paper (Sect. 3)."""

_STEP_MM = 0.5


@dataclass(frozen=True)
class Shape:
    """A demonstration the teacher can draw.

    Attributes:
        name: the name (``shapeshaper shapes`` lists the built-ins).
        description: one line.
        trace: the strokes, mm, y up (``units == "mm"``); ``rate_hz`` set only for recorded traces.
        avp: the intended critical points ``((type, (x_mm, y_mm)), ...)``; empty when unknown
            (text and files).
        source: ``"builtin"``, ``"text"`` or ``"file"``.
    """

    name: str
    description: str
    trace: Trace
    avp: tuple[tuple[str, tuple[float, float]], ...] = field(default=(), compare=False)
    source: str = "builtin"

    @property
    def n_strokes(self) -> int:
        return len(self.trace.strokes)


def _line(a, b) -> np.ndarray:
    return densify(np.array([a, b], dtype=float), _STEP_MM)


def _param(fx, fy, t0: float, t1: float, n: int = 600, extra=()) -> np.ndarray:
    t = np.union1d(np.linspace(t0, t1, n), np.asarray(extra, dtype=float))
    return densify(np.column_stack([fx(t), fy(t)]), _STEP_MM)


def _avp(*items) -> tuple:
    return tuple((t, (float(x), float(y))) for t, (x, y) in items)


# --- primitives (Figs. 3-4) ---------------------------------------------------------------


def _line_shape() -> Shape:
    a, b = (-30.0, -15.0), (30.0, 15.0)
    return Shape("line", "E-E: a straight oblique line", Trace((_line(a, b),), name="line"), _avp(("E", a), ("E", b)))


def _bump(direction: str) -> Shape:
    # a parabolic arc whose apex is an extremum of one coordinate: E-B-E
    u = lambda t: 30.0 * t  # noqa: E731
    h = lambda t: 20.0 - 30.0 * t**2  # noqa: E731  (apex +20, ends -10)
    pts = _param(u, h, -1.0, 1.0, extra=[0.0])
    rot = {"up": 0.0, "down": 180.0, "left": 90.0, "right": -90.0}[direction]
    pts = rotate(pts, rot)
    apex = rotate(np.array([[0.0, 20.0]]), rot)[0]
    desc = {
        "up": "E-B-E: an arc whose bump is a maximum of y",
        "down": "E-B-E: an arc whose bump is a minimum of y",
        "left": "E-B-E: a C-like arc whose bump is a minimum of x",
        "right": "E-B-E: an arc whose bump is a maximum of x",
    }[direction]
    name = f"bump-{direction}"
    return Shape(name, desc, Trace((pts,), name=name), _avp(("E", pts[0]), ("B", apex), ("E", pts[-1])))


def _cusp() -> Shape:
    # semicubical cusp (x, y) = (30 t^3, 25 - 40 t^2): both velocities vanish at t = 0
    pts = _param(lambda t: 30.0 * t**3, lambda t: 25.0 - 40.0 * t**2, -1.0, 1.0, extra=[0.0])
    return Shape("cusp", "E-C-E: a spike pointing up, both arms leaving it vertically",
                 Trace((pts,), name="cusp"), _avp(("E", pts[0]), ("C", (0.0, 25.0)), ("E", pts[-1])))


def _wiggle() -> Shape:
    # y = 25 (x/30)^3: dy/dx = d2y/dx2 = 0 at the origin (V' = V'' = 0 with U' != 0)
    pts = _param(lambda t: 30.0 * t, lambda t: 25.0 * t**3, -1.0, 1.0, extra=[0.0])
    return Shape("wiggle", "E-W-E: a cubic whose flat inflection is a wiggle",
                 Trace((pts,), name="wiggle"), _avp(("E", pts[0]), ("W", (0.0, 0.0)), ("E", pts[-1])))


def _dot() -> Shape:
    return Shape("dot", "D: a stroke of zero length (the pen dabs the paper)",
                 Trace((dot_stroke(0.0, 0.0),), name="dot"), _avp(("D", (0.0, 0.0))))


def _cross() -> Shape:
    s1 = _line((-25.0, -25.0), (25.0, 25.0))
    s2 = _line((-25.0, 25.0), (25.0, -25.0))
    return Shape("cross", "X: two oblique strokes crossing", Trace((s1, s2), name="cross"),
                 _avp(("E", (-25, -25)), ("X", (0, 0)), ("E", (25, 25)), ("E", (-25, 25)), ("E", (25, -25))))


def _tee() -> Shape:
    # a T tilted by 15 degrees: the stem starts on the bar's interior (an E on an I)
    rot = 15.0
    bar = rotate(np.array([[-30.0, 20.0], [30.0, 20.0]]), rot)
    stem = rotate(np.array([[0.0, 20.0], [0.0, -30.0]]), rot)
    s1, s2 = _line(*bar), _line(*stem)
    return Shape("tee", "T: a stroke ending on another's interior (a T tilted 15 degrees)",
                 Trace((s1, s2), name="tee"),
                 _avp(("E", bar[0]), ("T", stem[0]), ("E", bar[1]), ("E", stem[1])))


def _star() -> Shape:
    strokes: list[np.ndarray] = []
    avp: list[tuple[str, np.ndarray | tuple[float, float]]] = []
    for k, ang in enumerate((15.0, 75.0, 135.0)):
        d = 30.0 * np.array([np.cos(np.radians(ang)), np.sin(np.radians(ang))])
        strokes.append(_line(-d, d))
        avp.append(("E", -d))
        if k == 0:
            avp.append(("S", (0.0, 0.0)))
        avp.append(("E", d))
    return Shape("star", "S: three strokes through one point", Trace(tuple(strokes), name="star"), _avp(*avp))


def _contact() -> Shape:
    # an oblique line and a parabola tangent to it at the origin (same slope there)
    line = _line((-20.0, -20.0), (20.0, 20.0))
    e1 = np.array([1.0, 1.0]) / np.sqrt(2.0)
    e2 = np.array([-1.0, 1.0]) / np.sqrt(2.0)
    u = np.union1d(np.linspace(-26.0, 26.0, 400), [0.0])
    arc = densify(u[:, None] * e1 + (u**2 / 60.0)[:, None] * e2, _STEP_MM)
    return Shape("contact", "Co: a curve touching a line tangentially", Trace((line, arc), name="contact"),
                 _avp(("E", line[0]), ("E", line[-1]), ("E", arc[0]), ("Co", (0.0, 0.0)), ("E", arc[-1])))


def _peck() -> Shape:
    # an oblique line (the bark, 75 degrees) and a cusp (-30 t^2, 20 t^3) whose spike lands on
    # its interior from the left; the cusp's axes are the image axes, so no coordinate has an
    # extremum on its arms besides the spike itself
    ang = np.radians(75.0)
    e1 = np.array([np.cos(ang), np.sin(ang)])
    bark = _line(-32.0 * e1, 32.0 * e1)
    beak = _param(lambda t: -30.0 * t**2, lambda t: 20.0 * t**3, -1.0, 1.0, extra=[0.0])
    return Shape("peck", "P: a cusp whose spike lands on another stroke's interior",
                 Trace((bark, beak), name="peck"),
                 _avp(("E", bark[0]), ("E", bark[-1]), ("E", beak[0]), ("P", (0.0, 0.0)), ("E", beak[-1])))


def _angle() -> Shape:
    a, b, c = (-30.0, -20.0), (0.0, 25.0), (30.0, -20.0)
    return Shape("angle", "A: a stroke starting where the previous one ended",
                 Trace((_line(a, b), _line(b, c)), name="angle"), _avp(("E", a), ("A", b), ("E", c)))


# --- single-stroke compositions (Sect. 5) ------------------------------------------------

_S_POINTS = [(18, 22), (8, 29), (-6, 29), (-17, 22), (-19, 13), (-12, 5), (0, 1), (12, -4), (19, -13),
             (16, -23), (4, -29), (-10, -28), (-19, -21)]


def _s_shape() -> Shape:
    pts = spline_through(np.array(_S_POINTS, dtype=float), _STEP_MM)
    return Shape("S", "the paper's handwritten S: one stroke, 2 E + 4 B (top, left, right, bottom)",
                 Trace((pts,), name="S"),
                 _avp(("E", pts[0]), ("B", (1.4, 30.1)), ("B", (-19.2, 15.0)), ("B", (19.2, -14.8)),
                      ("B", (-1.6, -29.6)), ("E", pts[-1])))


def _eight() -> Shape:
    # x = 18 sin 2t, y = 35 cos t: a vertical figure eight crossing itself at the origin
    a, b = 18.0, 35.0
    t0, t1 = -0.35, 2.0 * np.pi - 0.6
    q = np.pi / 4.0
    extra = [0.0, q, 2 * q, 3 * q, 4 * q, 5 * q, 6 * q, 7 * q]
    pts = _param(lambda t: a * np.sin(2 * t), lambda t: b * np.cos(t), t0, t1, n=2000, extra=extra)
    f = lambda t: (a * np.sin(2 * t), b * np.cos(t))  # noqa: E731
    return Shape("eight", "the numeral 8 in one stroke: 6 B, a crossing met twice, 2 E",
                 Trace((pts,), name="eight"),
                 _avp(("E", pts[0]), ("B", f(0.0)), ("B", f(q)), ("X", (0.0, 0.0)), ("B", f(3 * q)),
                      ("B", f(4 * q)), ("B", f(5 * q)), ("B", f(7 * q)), ("E", pts[-1])))


# --- multi-stroke compositions (Sect. 5, Fig. 17) ---------------------------------------

_GANDHI_PROFILE_A = [(-32, -38), (-28, -14), (-30, 4), (-25, 20), (-12, 31), (2, 33), (14, 29), (21, 20),
                     (23, 11), (29, 4)]
_GANDHI_PROFILE_B = [(29, 4), (22, 0), (23, -5), (20, -10), (14, -14), (11, -20), (22, -28), (36, -37)]
_GANDHI_LENS = [(6, 15), (5.5, 10), (8, 5.5), (12, 4.5), (16, 5.5), (18.5, 10), (18, 15)]
_GANDHI_STICK = ((44.0, 22.0), (36.0, -42.0))


def _gandhi() -> Shape:
    # 1: head-neck-shoulder profile (facing right): back of the neck, round bald head,
    #    forehead, a pointed nose (the pen stops: a cusp), lips, chin, neck, mantle.
    head = spline_through(np.array(_GANDHI_PROFILE_A, dtype=float), _STEP_MM)
    body = spline_through(np.array(_GANDHI_PROFILE_B, dtype=float), _STEP_MM)
    profile = np.concatenate([head, body[1:]])
    # 2: the lens, a U under the eye; 3: the temple arm from the lens's leftmost point to the ear
    lens = spline_through(np.array(_GANDHI_LENS, dtype=float), _STEP_MM)
    k = int(np.argmin(lens[:, 0]))
    hinge = lens[k]
    temple = spline_through(np.array([hinge, (-2.0, 13.0), (-9.0, 14.0), (-12.0, 10.0)]), _STEP_MM)
    # 4: the stick (a long oblique line); 5: the hand, curled fingers from the stick and back
    (x0, y0), (x1, y1) = _GANDHI_STICK
    stick = _line((x0, y0), (x1, y1))
    on_stick = lambda y: (x0 + (x1 - x0) * (y - y0) / (y1 - y0), y)  # noqa: E731
    h0, h1 = on_stick(5.0), on_stick(-8.0)
    hand = spline_through(np.array([h0, (36.0, 3.0), (32.5, -1.5), (35.0, -6.0), h1]), _STEP_MM)
    hand_left = hand[int(np.argmin(hand[:, 0]))]
    avp = _avp(
        ("E", profile[0]), ("B", (-27.9, -15.8)), ("B", (-30.0, 3.5)), ("B", (-1.0, 33.1)), ("C", (29.0, 4.0)),
        ("B", (22.0, -0.3)), ("B", (23.0, -5.0)), ("B", (11.0, -19.9)), ("E", profile[-1]),
        ("E", lens[0]), ("T", hinge), ("B", lens[int(np.argmin(lens[:, 1]))]), ("B", lens[int(np.argmax(lens[:, 0]))]),
        ("E", lens[-1]),
        ("B", temple[int(np.argmax(temple[:, 1]))]), ("E", temple[-1]),
        ("E", stick[0]), ("T", h0), ("T", h1), ("E", stick[-1]),
        ("B", hand_left),
    )
    return Shape("gandhi", "the paper's Gandhi sketch: head-neck-shoulder profile, 2 strokes of eyeglasses, "
                 "stick and hand (5 strokes)", Trace((profile, lens, temple, stick, hand), name="gandhi"), avp)


def _icub() -> Shape:
    from shapeshaper.shapes.hershey import text_trace

    tr = text_trace("iCub", height_mm=30.0, name="iCub")
    return Shape("iCub", "the word iCub in a Hershey single-stroke font (one or more strokes per letter)",
                 tr, _icub_avp(tr))


def _icub_avp(tr: Trace) -> tuple:
    # hand-derived from the glyphs (futural): i = dot + stem; C = E-B(top)-B(left)-B(bottom)-E;
    # u = E-B(bottom)-T on the right stem, then the right stem E-E; b = stem E-E, bowl T-B-B-B-T.
    s = tr.strokes
    dot, i_stem, c, u_bowl, u_stem, b_stem, b_bowl = s

    def ext(p, ax, fn):
        # the middle of the extreme run (a glyph's flat top or straight side)
        target = p[int(fn(p[:, ax])), ax]
        idx = np.nonzero(np.abs(p[:, ax] - target) <= 0.05)[0]
        return p[int(idx[len(idx) // 2])]

    return _avp(
        ("D", dot[0]), ("E", i_stem[0]), ("E", i_stem[-1]),
        ("E", c[0]), ("B", ext(c, 1, np.argmax)), ("B", ext(c, 0, np.argmin)), ("B", ext(c, 1, np.argmin)),
        ("E", c[-1]),
        ("E", u_bowl[0]), ("B", ext(u_bowl, 1, np.argmin)), ("T", u_bowl[-1]), ("E", u_stem[0]), ("E", u_stem[-1]),
        ("E", b_stem[0]), ("T", b_bowl[0]), ("B", ext(b_bowl, 1, np.argmax)), ("B", ext(b_bowl, 0, np.argmax)),
        ("B", ext(b_bowl, 1, np.argmin)), ("T", b_bowl[-1]), ("E", b_stem[-1]),
    )


_BUILDERS = {
    "line": _line_shape,
    "bump-up": lambda: _bump("up"),
    "bump-down": lambda: _bump("down"),
    "bump-left": lambda: _bump("left"),
    "bump-right": lambda: _bump("right"),
    "cusp": _cusp,
    "wiggle": _wiggle,
    "dot": _dot,
    "cross": _cross,
    "tee": _tee,
    "star": _star,
    "contact": _contact,
    "peck": _peck,
    "angle": _angle,
    "S": _s_shape,
    "eight": _eight,
    "iCub": _icub,
    "gandhi": _gandhi,
}

BUILTIN_NAMES: tuple[str, ...] = tuple(_BUILDERS)
"""Names of the built-in shapes, in listing order (primitives first)."""


@cache
def builtin(name: str) -> Shape:
    """The built-in shape ``name`` (exact spelling). Raises ``KeyError`` for an unknown name;
    :func:`shapeshaper.shapes.get_shape` is the user-facing look-up."""
    return _BUILDERS[name]()


def builtin_shapes() -> tuple[Shape, ...]:
    """All built-in shapes, in listing order."""
    return tuple(builtin(n) for n in BUILTIN_NAMES)
