"""SVG drawings as strokes: every subpath of every drawable element becomes one stroke.

Read: ``<path>`` (all commands: M L H V C S Q T A Z, absolute and relative), ``<line>``,
``<polyline>``, ``<polygon>``, ``<rect>`` (without rounded corners), ``<circle>``, ``<ellipse>``;
``transform`` attributes (matrix, translate, scale, rotate, skewX, skewY) on elements and groups,
composed down the tree; elements inside ``<defs>``, ``<clipPath>``, ``<mask>``, ``<symbol>``,
``<pattern>``, ``<marker>`` and ``<metadata>`` are not drawn. Units: the root's ``width`` /
``height`` with ``viewBox`` give the size of a user unit (mm, cm, in, pt, pc, px = 1/96 in);
without them a user unit is a CSS pixel (0.2646 mm). The y axis is flipped (SVG y is down, trace
y is up). Curves are sampled at <= 0.5 mm.

Refused with :class:`~shapeshaper.errors.InvalidTraceError` (one line): unreadable or non-XML
files, a root that is not ``<svg>``, malformed path data or transforms (numbers after ``Z``
included: the SVG grammar gives close-path no arguments), ``<use>`` references and ``<text>``
(not strokes), and drawings with no stroke at all.

Bounded: the reader terminates on any input in time proportional to its size. A file larger than
:data:`~shapeshaper.atomic.MAX_INPUT_BYTES`, more than :data:`MAX_ELEMENTS` elements, nesting
deeper than :data:`MAX_DEPTH`, or more than :data:`MAX_SEGMENTS` path segments is refused, with a
line naming the limit; the tree is walked without recursion.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import cast

import numpy as np

from shapeshaper.atomic import MAX_INPUT_BYTES, read_text
from shapeshaper.errors import InvalidTraceError
from shapeshaper.shapes.geometry import dedupe, densify
from shapeshaper.shapes.trace import Trace
from shapeshaper.shapes.trace_io import MAX_COORD

__all__ = ["load_svg", "svg_trace", "parse_path", "parse_transform", "MAX_LENGTH_MM", "MAX_ELEMENTS", "MAX_DEPTH",
           "MAX_SEGMENTS"]

_MM_PER = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "pc": 25.4 / 6.0, "px": 25.4 / 96.0, "": 25.4 / 96.0}
_SKIP = {"defs", "clipPath", "mask", "symbol", "pattern", "marker", "metadata", "title", "desc", "style",
         "linearGradient", "radialGradient", "filter"}
_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_TOKEN = re.compile(r"([MmLlHhVvCcSsQqTtAaZz])|([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|([\s,]+)|(.)")
_STEP_MM = 0.5
MAX_LENGTH_MM = 1.0e5
"""A drawing (all its strokes together, or any one curve) longer than this is refused: sampled at
0.5 mm it would need millions of points, and no teacher draws 100 m, mm."""
MAX_ELEMENTS = 50_000
"""The most elements an SVG document may have."""
MAX_DEPTH = 200
"""The deepest nesting of elements an SVG document may have."""
MAX_SEGMENTS = 20_000
"""The most path segments (lines, curves, arcs, polyline edges; every implicit repeat counts) a
drawing may have: a character has tens, an icon hundreds, a detailed line drawing thousands."""


class _SegmentBudget:
    """Counts the segments a document has used, refusing the one past :data:`MAX_SEGMENTS`."""

    def __init__(self, limit: int = MAX_SEGMENTS):
        self.limit = limit
        self.used = 0

    def take(self, n: int = 1) -> None:
        self.used += n
        if self.used > self.limit:
            raise InvalidTraceError(f"more than {self.limit} path segments (the most a drawing may have)")


def _n_steps(length_mm: float, minimum: int) -> int:
    """Samples for a curve ``length_mm`` long (at <= 0.5 mm); refuses non-finite or huge curves."""
    if not math.isfinite(length_mm):
        raise InvalidTraceError("a curve has non-finite coordinates")
    if length_mm > MAX_LENGTH_MM:
        raise InvalidTraceError(f"a curve is {length_mm:.3g} mm long (more than {MAX_LENGTH_MM:g} mm): too large")
    return max(minimum, int(math.ceil(length_mm / _STEP_MM)))


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def parse_transform(text: str | None) -> np.ndarray:
    """The 3x3 affine matrix of an SVG ``transform`` attribute (identity for None/empty)."""
    M = np.eye(3)
    if not text or not text.strip():
        return M
    pos = 0
    pattern = re.compile(r"\s*,?\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^)]*)\)\s*")
    while pos < len(text):
        m = pattern.match(text, pos)
        if not m:
            raise InvalidTraceError(f"cannot read transform {text.strip()[:60]!r}")
        name, args = m.group(1), [float(a) for a in _NUM.findall(m.group(2))]
        if not all(math.isfinite(a) for a in args):
            raise InvalidTraceError(f"cannot read transform {text.strip()[:60]!r} (a number out of range)")
        M = M @ _transform_matrix(name, args, text)
        pos = m.end()
    return M


def _transform_matrix(name: str, a: list[float], text: str) -> np.ndarray:
    bad = InvalidTraceError(f"cannot read transform {text.strip()[:60]!r} ({name} with {len(a)} numbers)")
    T = np.eye(3)
    if name == "matrix":
        if len(a) != 6:
            raise bad
        T[:2, :] = [[a[0], a[2], a[4]], [a[1], a[3], a[5]]]
    elif name == "translate":
        if len(a) not in (1, 2):
            raise bad
        T[0, 2], T[1, 2] = a[0], a[1] if len(a) == 2 else 0.0
    elif name == "scale":
        if len(a) not in (1, 2):
            raise bad
        T[0, 0], T[1, 1] = a[0], a[1] if len(a) == 2 else a[0]
    elif name == "rotate":
        if len(a) not in (1, 3):
            raise bad
        c, s = math.cos(math.radians(a[0])), math.sin(math.radians(a[0]))
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        if len(a) == 3:
            Tp, Tm = np.eye(3), np.eye(3)
            Tp[:2, 2], Tm[:2, 2] = (a[1], a[2]), (-a[1], -a[2])
            R = Tp @ R @ Tm
        T = R
    elif name in ("skewX", "skewY"):
        if len(a) != 1:
            raise bad
        t = math.tan(math.radians(a[0]))
        if name == "skewX":
            T[0, 1] = t
        else:
            T[1, 0] = t
    return T


def _apply(M: np.ndarray, p: np.ndarray) -> np.ndarray:
    p = np.asarray(p, dtype=float).reshape(-1, 2)
    return p @ M[:2, :2].T + M[:2, 2]


def _bezier(ctrl: np.ndarray, M: np.ndarray, mm_per_unit: float) -> np.ndarray:
    """Sample a Bezier given by control points (user units) after transform ``M``; affine maps
    commute with Bezier evaluation, so the control points are transformed first."""
    c = _apply(M, ctrl)
    length_mm = float(np.sum(np.linalg.norm(np.diff(c, axis=0), axis=1))) * mm_per_unit
    n = _n_steps(length_mm, 8)
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    if len(c) == 3:
        return (1 - t) ** 2 * c[0] + 2 * (1 - t) * t * c[1] + t**2 * c[2]
    return (1 - t) ** 3 * c[0] + 3 * (1 - t) ** 2 * t * c[1] + 3 * (1 - t) * t**2 * c[2] + t**3 * c[3]


def _arc(p0, rx, ry, phi_deg, large, sweep, p1, M, mm_per_unit) -> np.ndarray:
    """An elliptical arc (SVG endpoint parametrisation, implementation notes F.6.5-F.6.6)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    rx, ry = abs(rx), abs(ry)
    if rx == 0 or ry == 0 or np.allclose(p0, p1):
        return _apply(M, np.array([p0, p1]))
    phi = math.radians(phi_deg % 360.0)
    c, s = math.cos(phi), math.sin(phi)
    dx, dy = (p0 - p1) / 2.0
    x1p, y1p = c * dx + s * dy, -s * dx + c * dy
    lam = (x1p / rx) ** 2 + (y1p / ry) ** 2
    if lam > 1.0:
        rx, ry = rx * math.sqrt(lam), ry * math.sqrt(lam)
    num = rx**2 * ry**2 - rx**2 * y1p**2 - ry**2 * x1p**2
    den = rx**2 * y1p**2 + ry**2 * x1p**2
    coef = math.sqrt(max(0.0, num / den)) if den > 0 else 0.0
    if bool(large) == bool(sweep):
        coef = -coef
    cxp, cyp = coef * rx * y1p / ry, -coef * ry * x1p / rx
    mid = (p0 + p1) / 2.0
    cx, cy = c * cxp - s * cyp + mid[0], s * cxp + c * cyp + mid[1]

    def ang(u, v):
        a = math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1])
        return a

    u = ((x1p - cxp) / rx, (y1p - cyp) / ry)
    v = ((-x1p - cxp) / rx, (-y1p - cyp) / ry)
    th1 = ang((1.0, 0.0), u)
    dth = ang(u, v)
    if not sweep and dth > 0:
        dth -= 2 * math.pi
    elif sweep and dth < 0:
        dth += 2 * math.pi
    scale = math.sqrt(abs(np.linalg.det(M[:2, :2]))) * mm_per_unit
    n = _n_steps(abs(dth) * max(rx, ry) * scale, 8)
    th = th1 + dth * np.linspace(0.0, 1.0, n + 1)
    x = cx + rx * np.cos(th) * c - ry * np.sin(th) * s
    y = cy + rx * np.cos(th) * s + ry * np.sin(th) * c
    pts = np.column_stack([x, y])
    pts[0], pts[-1] = p0, p1
    return _apply(M, pts)


def _tokens(d: str, where: str, max_tokens: int) -> list[str | float]:
    """The commands and numbers of path data; refuses a bad character, or more than
    ``max_tokens`` tokens (before reading them all)."""
    out: list[str | float] = []
    for m in _TOKEN.finditer(d):
        cmd, num, _ws, bad = m.groups()
        if bad is not None:
            raise InvalidTraceError(f"{where}: bad character {bad!r} in path data")
        if cmd:
            out.append(cmd)
        elif num:
            out.append(float(num))
        else:
            continue
        if len(out) > max_tokens:
            raise InvalidTraceError(f"{where}: more than {MAX_SEGMENTS} path segments (the most a drawing may have)")
    return out


_NARGS = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}


def parse_path(d: str, M: np.ndarray | None = None, mm_per_unit: float = 1.0, where: str = "path",
               budget: _SegmentBudget | None = None) -> list[np.ndarray]:
    """The subpaths of SVG path data ``d`` as polylines, after the affine ``M`` (user units).

    Every loop step consumes at least one token, so parsing ends on any input.

    Args:
        budget: the document's segment count (a fresh one of :data:`MAX_SEGMENTS` if None).

    Raises:
        InvalidTraceError: malformed path data (naming ``where``), or more than the budget's segments.
    """
    M = np.eye(3) if M is None else M
    budget = _SegmentBudget() if budget is None else budget
    # each segment is at least 2 tokens (a command's first, implicit repeats have no letter)
    toks = _tokens(d, where, max_tokens=8 * (budget.limit - budget.used) + 8)
    subpaths: list[np.ndarray] = []
    cur: list[np.ndarray] = []
    pos = np.zeros(2)
    start = np.zeros(2)
    last_ctrl = None
    last_cmd = ""
    i = 0

    def flush():
        if cur:
            subpaths.append(np.concatenate(cur))
        cur.clear()

    def seg(points):
        cur.append(points if not cur else points[1:])

    if toks and not isinstance(toks[0], str):
        raise InvalidTraceError(f"{where}: path data must start with a command, got a number")
    cmd = ""
    while i < len(toks):
        if isinstance(toks[i], str):
            cmd = cast(str, toks[i])
            i += 1
            if cmd.upper() == "Z":
                if i < len(toks) and not isinstance(toks[i], str):
                    raise InvalidTraceError(f"{where}: command {cmd!r} takes no numbers, got {toks[i]:g}")
                if cur:
                    budget.take()
                    seg(_apply(M, np.array([pos, start])))
                flush()
                pos = start.copy()
                last_ctrl, last_cmd = None, "Z"
                continue
            if i >= len(toks) or isinstance(toks[i], str):
                raise InvalidTraceError(f"{where}: command {cmd!r} without its numbers")
        if cmd == "":
            raise InvalidTraceError(f"{where}: path data must start with a command")
        up, rel = cmd.upper(), cmd.islower()
        k = _NARGS[up]
        args = cast("list[float]", toks[i : i + k])  # numbers: checked on the next line
        if len(args) < k or any(isinstance(a, str) for a in args):
            raise InvalidTraceError(f"{where}: command {cmd!r} needs {k} numbers")
        i += k
        budget.take()
        base = pos if rel else np.zeros(2)
        if up == "M":
            flush()
            pos = base + args
            start = pos.copy()
            cur.append(_apply(M, pos))
            cmd = "l" if rel else "L"  # further pairs are implicit line-tos
            last_ctrl, last_cmd = None, "M"
            continue
        if not cur:
            cur.append(_apply(M, pos))
        if up in ("L", "H", "V"):
            if up == "L":
                new = base + args
            elif up == "H":
                new = np.array([args[0] + (pos[0] if rel else 0.0), pos[1]])
            else:
                new = np.array([pos[0], args[0] + (pos[1] if rel else 0.0)])
            seg(_apply(M, np.array([pos, new])))
            pos, last_ctrl = new, None
        elif up in ("C", "S"):
            if up == "C":
                c1, c2, new = base + args[0:2], base + args[2:4], base + args[4:6]
            else:
                c1 = 2 * pos - last_ctrl if last_cmd in ("C", "S") and last_ctrl is not None else pos.copy()
                c2, new = base + args[0:2], base + args[2:4]
            seg(_bezier(np.array([pos, c1, c2, new]), M, mm_per_unit))
            pos, last_ctrl = new, c2
        elif up in ("Q", "T"):
            if up == "Q":
                c1, new = base + args[0:2], base + args[2:4]
            else:
                c1 = 2 * pos - last_ctrl if last_cmd in ("Q", "T") and last_ctrl is not None else pos.copy()
                new = base + args[0:2]
            seg(_bezier(np.array([pos, c1, new]), M, mm_per_unit))
            pos, last_ctrl = new, c1
        elif up == "A":
            rx, ry, rot, large, sweep = args[:5]
            new = base + args[5:7]
            seg(_arc(pos, rx, ry, rot, large != 0, sweep != 0, new, M, mm_per_unit))
            pos, last_ctrl = new, None
        last_cmd = up
    flush()
    return subpaths


def _length_mm(value: str | None) -> tuple[float, str] | None:
    if value is None:
        return None
    m = re.fullmatch(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(mm|cm|in|pt|pc|px|%)?\s*", value)
    if not m:
        return None
    unit = m.group(2) or ""
    if unit == "%":
        return None
    return float(m.group(1)), unit


def _mm_per_user_unit(root) -> float:
    vb = root.get("viewBox")
    w = _length_mm(root.get("width"))
    if vb:
        nums = [float(x) for x in _NUM.findall(vb)]
        if len(nums) != 4 or nums[2] <= 0 or nums[3] <= 0:
            raise InvalidTraceError(f"cannot read viewBox {vb!r}")
        if w is not None and w[0] > 0:
            return w[0] * _MM_PER[w[1]] / nums[2]
        return _MM_PER["px"]
    if w is not None:
        return _MM_PER[w[1]]
    return _MM_PER["px"]


def _floats(el, *names, where: str) -> list[float]:
    out = []
    for n in names:
        v = el.get(n, "0")
        lm = _length_mm(v)
        if lm is None or not math.isfinite(lm[0]):
            raise InvalidTraceError(f"{where}: cannot read {n}={v!r}")
        out.append(lm[0])
    return out


def _element_strokes(el, M: np.ndarray, mmu: float, where: str, budget: _SegmentBudget) -> list[np.ndarray]:
    tag = _local(el.tag)
    if tag == "path":
        return parse_path(el.get("d", ""), M, mmu, where, budget)
    if tag in ("line", "rect", "circle", "ellipse"):
        budget.take()
    if tag == "line":
        x1, y1, x2, y2 = _floats(el, "x1", "y1", "x2", "y2", where=where)
        return [_apply(M, np.array([[x1, y1], [x2, y2]]))]
    if tag in ("polyline", "polygon"):
        points = el.get("points", "")
        if points.count(",") + points.count(" ") > 4 * (budget.limit - budget.used) + 8:
            budget.take(budget.limit + 1)  # far more numbers than segments left: refuse before reading them
        nums = [float(v) for v in _NUM.findall(points)]
        if len(nums) < 4 or len(nums) % 2:
            raise InvalidTraceError(f"{where}: 'points' needs an even number (>= 4) of numbers")
        p = np.array(nums).reshape(-1, 2)
        if tag == "polygon":
            p = np.vstack([p, p[:1]])
        budget.take(len(p) - 1)
        return [_apply(M, p)]
    if tag == "rect":
        x, y, w, h = _floats(el, "x", "y", "width", "height", where=where)
        if w <= 0 or h <= 0:
            return []
        p = np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h], [x, y]])
        return [_apply(M, p)]
    if tag in ("circle", "ellipse"):
        if tag == "circle":
            cx, cy, r = _floats(el, "cx", "cy", "r", where=where)
            rx = ry = r
        else:
            cx, cy, rx, ry = _floats(el, "cx", "cy", "rx", "ry", where=where)
        if rx <= 0 or ry <= 0:
            return []
        scale = math.sqrt(abs(np.linalg.det(M[:2, :2]))) * mmu
        n = _n_steps(2 * math.pi * max(rx, ry) * scale, 16)
        th = np.linspace(0.0, 2 * math.pi, n + 1)
        p = np.column_stack([cx + rx * np.cos(th), cy + ry * np.sin(th)])
        p[-1] = p[0]
        return [_apply(M, p)]
    if tag in ("use", "text", "image", "foreignObject"):
        raise InvalidTraceError(f"{where}: <{tag}> is not supported (convert it to paths first)")
    return []


def svg_trace(text: str, *, where: str = "svg", name: str = "") -> Trace:
    """Parse SVG text into a trace (mm, y up). Raises :class:`InvalidTraceError`."""
    if len(text) > MAX_INPUT_BYTES:
        raise InvalidTraceError(f"{where}: more than {MAX_INPUT_BYTES / 2**20:g} MiB of SVG, "
                                "the most a shape file may be")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise InvalidTraceError(f"{where}: not a readable SVG file ({exc})") from None
    if _local(root.tag) != "svg":
        raise InvalidTraceError(f"{where}: the root element is <{_local(root.tag)}>, not <svg>")
    try:
        mmu = _mm_per_user_unit(root)
    except InvalidTraceError as exc:
        raise InvalidTraceError(f"{where}: {exc}") from None
    if not (math.isfinite(mmu) and mmu > 0):
        raise InvalidTraceError(f"{where}: cannot read the size of a user unit (width {root.get('width')!r})")
    vb = root.get("viewBox")
    M0 = np.eye(3)
    if vb:
        x0, y0 = [float(x) for x in _NUM.findall(vb)][:2]
        M0[:2, 2] = (-x0, -y0)
    strokes: list[np.ndarray] = []
    budget = _SegmentBudget()

    def walk(root_el, M_root) -> None:
        """Pre-order (document order) walk with an explicit stack: no recursion, bounded depth."""
        n = 0
        stack = [(root_el, M_root, 1)]
        while stack:
            el, M, depth = stack.pop()
            tag = _local(el.tag)
            if tag in _SKIP:
                continue
            n += 1
            if n > MAX_ELEMENTS:
                raise InvalidTraceError(f"more than {MAX_ELEMENTS} elements (the most a drawing may have)")
            if depth > MAX_DEPTH:
                raise InvalidTraceError(f"elements nested more than {MAX_DEPTH} deep (the most a drawing may have)")
            here = f"{where}: <{tag}> #{n}" + (f" id={el.get('id')!r}" if el.get("id") else "")
            Mi = M @ parse_transform(el.get("transform"))
            if not np.all(np.isfinite(Mi)):
                raise InvalidTraceError(f"{here}: the transform has non-finite numbers")
            with np.errstate(over="ignore", under="ignore", invalid="ignore"):
                det = Mi[0, 0] * Mi[1, 1] - Mi[0, 1] * Mi[1, 0]
            if det == 0.0:
                continue  # a singular transform (e.g. scale(0)) draws nothing, as SVG renders nothing
            strokes.extend(_element_strokes(el, Mi, mmu, here, budget))
            stack.extend((child, Mi, depth + 1) for child in reversed(list(el)))

    try:
        with np.errstate(all="ignore"):  # huge numbers: refused below by explicit checks, not warned about
            walk(root, M0)
    except InvalidTraceError as exc:
        msg = str(exc)
        raise InvalidTraceError(msg if msg.startswith(where) else f"{where}: {msg}") from None
    except (OverflowError, ZeroDivisionError) as exc:
        raise InvalidTraceError(f"{where}: numbers out of range ({exc})") from None
    with np.errstate(all="ignore"):
        return _finish(strokes, mmu, where, name)


def _finish(strokes: list[np.ndarray], mmu: float, where: str, name: str) -> Trace:
    """The parsed strokes in mm, y up, checked finite and not too long, sampled at <= 0.5 mm."""
    out = []
    total_mm = 0.0
    for s in strokes:
        p = s * mmu * np.array([1.0, -1.0])
        if not np.all(np.isfinite(p)):
            raise InvalidTraceError(f"{where}: a path has non-finite coordinates")
        if len(p) and np.abs(p).max() > MAX_COORD:
            raise InvalidTraceError(f"{where}: a path lies {np.abs(p).max():.3g} mm away (|coordinates| <= "
                                    f"{MAX_COORD:g} mm)")
        p = dedupe(p, 1e-9)
        total_mm += float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        if not total_mm <= MAX_LENGTH_MM:
            raise InvalidTraceError(f"{where}: the drawing is more than {MAX_LENGTH_MM:g} mm of line: too large")
        out.append(np.vstack([p, p]) if len(p) == 1 else densify(p, _STEP_MM))  # one point: a dot
    if not out:
        raise InvalidTraceError(f"{where}: no drawable paths (path, line, polyline, polygon, rect, circle, ellipse)")
    return Trace(tuple(out), units="mm", name=name)


def load_svg(path: str | os.PathLike) -> Trace:
    """Read an SVG file as a trace (mm, y up; its paths become strokes).

    Raises:
        InvalidTraceError: missing/unreadable file or anything :func:`svg_trace` refuses.
    """
    p = Path(path)
    text = read_text(p, "an SVG file", InvalidTraceError)
    return svg_trace(text, where=str(p), name=p.stem)
