"""SVG drawings as strokes: every subpath of every visibly stroked element becomes one stroke.

The document is read by `svgelements <https://github.com/meerk40t/svgelements>`_ (the SVG reader
vpype uses), which applies what the SVG spec says about what is drawn and where: presentation
attributes, ``style`` attributes and ``<style>`` rules (element, ``.class``, ``#id``,
``element.class`` selectors and ``*``), inheritance down the tree, ``currentColor``, ``<use>``
(``href`` and ``xlink:href``) of a ``<g>``, ``<symbol>`` or shape, nested ``transform``\\ s, nested
``<svg>`` viewports, units (mm, cm, in, pt, pc, px = 1/96 in) and the root's ``width`` /
``height`` / ``viewBox`` / ``preserveAspectRatio``. Shapes read: ``<path>`` (all commands),
``<line>``, ``<polyline>``, ``<polygon>``, ``<rect>`` (rounded corners too), ``<circle>``,
``<ellipse>``. Nothing inside ``<defs>``, ``<symbol>``, ``<clipPath>``, ``<mask>``, ``<pattern>``,
``<marker>`` or ``<metadata>`` is drawn except through a ``<use>``.

What is a line: a drawing robot draws strokes, so an element is drawn where it has a visible
stroke -- ``stroke`` is not ``none`` (after CSS and inheritance: SVG's default is none, and icon
sets and line drawings set it once on the root or a group), the element and its ancestors are not
``display="none"``, it is not ``visibility="hidden"`` or ``"collapse"``, ``stroke-width``,
``stroke-opacity`` and the product of the ``opacity`` of it and its ancestors are above 0, and its
transform is not singular. A fill-only element (stroke none: outlines of shapes, the invisible
``<path stroke="none" d="M0 0h24v24H0z" fill="none"/>`` every icon of common icon sets begins
with) is not a line and is skipped. ``<text>`` and ``<image>`` are not strokes: beside drawn
lines they are skipped (e.g. the stroke-number labels of KanjiVG), and a file with nothing else is
refused (convert the text to paths). A width/height missing on the root is taken from the
viewBox's aspect ratio (as a browser sizes a standalone SVG); without width and viewBox a user
unit is a CSS pixel (0.2646 mm). Limits of the library: CSS selectors other than those above
(descendant, attribute, pseudo-class) are not applied; ``<style>`` rules apply to elements after
the ``<style>`` element; a ``#id`` rule does not outrank a ``.class`` rule on the same element; a
``<symbol>``'s own viewBox is not scaled to the ``<use>``'s width/height.

Output: a :class:`~shapeshaper.shapes.trace.Trace` in mm, y up (SVG y is down), strokes in
document order, each subpath one stroke, sampled at <= 0.5 mm (curves at <= 0.5 mm of their
control polygon's length, then every chord densified).

Refused with :class:`~shapeshaper.errors.InvalidTraceError` (one line): unreadable or non-XML
files (entity declarations that expand, billion laughs, and external entities are refused by the
stdlib XML parser, before the library sees the text), a root that is not ``<svg>``, malformed path
data (numbers after ``Z`` included: the SVG grammar gives close-path no arguments), unreadable
transforms, viewBoxes and geometry attributes, a ``<use>`` that refers to nothing in the file or
to one of its own ancestors, non-finite or far-away coordinates, and drawings with no visibly
stroked line (the line says what the file has instead: filled-only or hidden elements, text).

Bounded: before the library parses (it is slow on huge inputs), the text is read by the stdlib
parser and walked without recursion; a file larger than :data:`~shapeshaper.atomic.MAX_INPUT_BYTES`,
more than :data:`MAX_ELEMENTS` elements, nesting deeper than :data:`MAX_DEPTH`, or more than
:data:`MAX_SEGMENTS` path segments (each counted with its ``<use>`` copies) is refused with a line
naming the limit; so is a drawing longer than :data:`MAX_LENGTH_MM`.
"""

from __future__ import annotations

import io
import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import svgelements as se

from shapeshaper.atomic import MAX_INPUT_BYTES, read_text
from shapeshaper.errors import InvalidTraceError
from shapeshaper.shapes.geometry import dedupe, densify, path_length, segment_lengths
from shapeshaper.shapes.trace import Trace
from shapeshaper.shapes.trace_io import MAX_COORD

__all__ = ["MAX_DEPTH", "MAX_ELEMENTS", "MAX_LENGTH_MM", "MAX_SEGMENTS", "load_svg", "svg_trace"]

MAX_LENGTH_MM = 1.0e5
"""A drawing (all its strokes together, or any one curve) longer than this is refused: sampled at
0.5 mm it would need millions of points, and no teacher draws 100 m, mm."""
MAX_ELEMENTS = 50_000
"""The most elements an SVG document may have (each ``<use>`` counts the elements it copies)."""
MAX_DEPTH = 200
"""The deepest nesting of elements an SVG document may have (through ``<use>`` copies too)."""
MAX_SEGMENTS = 20_000
"""The most path segments (lines, curves, arcs, polyline edges; every implicit repeat counts; each
``<use>`` copy counts again) a drawing may have: a character has tens, an icon hundreds, a detailed
line drawing thousands."""

_STEP_MM = 0.5
_MM_PER_PX = 25.4 / 96.0  # svgelements' coordinates are CSS pixels at its default 96 ppi
_MM_PER = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "pc": 25.4 / 6.0, "px": _MM_PER_PX, "": _MM_PER_PX}
_SVG_NS = "{http://www.w3.org/2000/svg}"
_XLINK_HREF = "{http://www.w3.org/1999/xlink}href"
# containers whose content is drawn only through a <use>; svgelements treats defs, clipPath and
# pattern so itself, and the others are moved into a <defs> before it reads the document
_NOT_RENDERED = {"symbol", "mask", "marker", "metadata", "linearGradient", "radialGradient", "filter"}
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_NUM = re.compile(_NUMBER)
_WSP = re.compile(r"[\s,]*")
_FLAG = re.compile(r"[01]")
_COMMANDS = "MmLlHhVvCcSsQqTtAaZz"
_NARGS = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7}
_LENGTH = re.compile(rf"\s*({_NUMBER})\s*(mm|cm|in|pt|pc|px|em|ex|%)?\s*")
_TRANSFORM = re.compile(r"\s*,?\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^)]*)\)\s*")
_TRANSFORM_NARGS = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3), "skewX": (1,),
                    "skewY": (1,)}
_GEOMETRY_ATTRS = {"line": ("x1", "y1", "x2", "y2"), "rect": ("x", "y", "width", "height", "rx", "ry"),
                   "circle": ("cx", "cy", "r"), "ellipse": ("cx", "cy", "rx", "ry")}


def _local(tag: object) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


# ---------------------------------------------------------------------------------------------
# the pre-scan: bounded checks on the stdlib tree before svgelements reads the document


def _path_segments(d: str, where: str, limit: int) -> tuple[int, float]:
    """The number of segments of SVG path data ``d``, checked against the SVG path grammar, and
    the largest smaller radius of its large-flag arcs (user units; 0 without them): such an arc is at
    least twice that long (it joins opposite points of its ellipse).

    Every step consumes at least one character, so the scan ends on any input; it stops once
    ``limit`` segments are passed.

    Raises:
        InvalidTraceError: a bad character, data not starting with a command, a command without
            (enough) numbers, numbers after a close-path, or more than ``limit`` segments.
    """
    n, pos, end = 0, 0, len(d)
    big_arc = 0.0

    def skip(p: int) -> int:
        m = _WSP.match(d, p)
        return m.end() if m else p

    def bad(p: int) -> InvalidTraceError:
        return InvalidTraceError(f"{where}: bad character {d[p]!r} in path data")

    pos = skip(pos)
    if pos < end and d[pos] not in _COMMANDS:
        if _NUM.match(d, pos):
            raise InvalidTraceError(f"{where}: path data must start with a command, got a number")
        raise bad(pos)
    while pos < end:
        cmd = d[pos]
        if cmd not in _COMMANDS:
            raise bad(pos)
        pos = skip(pos + 1)
        if cmd in "Zz":
            n += 1
            if pos < end and d[pos] not in _COMMANDS:
                m = _NUM.match(d, pos)
                if m:
                    raise InvalidTraceError(f"{where}: command {cmd!r} takes no numbers, got {float(m.group()):g}")
                raise bad(pos)
            continue
        k, groups = _NARGS[cmd.upper()], 0
        while True:  # one group of numbers, then implicit repeats while numbers follow
            args: list[str] = []
            for i in range(k):
                if i:
                    pos = skip(pos)
                flag = cmd in "Aa" and i in (3, 4)
                m = (_FLAG if flag else _NUM).match(d, pos)
                if not m:
                    if flag and _NUM.match(d, pos):
                        raise InvalidTraceError(f"{where}: an arc's flags are 0 or 1, got {d[pos:pos + 12]!r}")
                    if pos < end and d[pos] not in _COMMANDS:
                        raise bad(pos)
                    if groups == 0 and i == 0:
                        raise InvalidTraceError(f"{where}: command {cmd!r} without its numbers")
                    raise InvalidTraceError(f"{where}: command {cmd!r} needs {k} numbers")
                pos = m.end()
                args.append(m.group())
            if cmd in "Aa" and args[3] == "1":
                big_arc = max(big_arc, min(abs(float(args[0])), abs(float(args[1]))))
            groups += 1
            n += 1
            if n > limit:
                raise InvalidTraceError(f"{where}: more than {MAX_SEGMENTS} path segments (the most a drawing may "
                                        "have)")
            pos = skip(pos)
            if pos >= end or d[pos] in _COMMANDS or not _NUM.match(d, pos):
                break
    return n, big_arc


def _points_segments(points: str, where: str, limit: int) -> int:
    """The number of edges of a ``points`` attribute (polyline, polygon); stops past ``limit``."""
    count = 0
    for count, _ in enumerate(_NUM.finditer(points), start=1):
        if count > 2 * limit + 4:
            raise InvalidTraceError(f"{where}: more than {MAX_SEGMENTS} path segments (the most a drawing may have)")
    if count < 4 or count % 2:
        raise InvalidTraceError(f"{where}: 'points' needs an even number (>= 4) of numbers")
    return count // 2


def _check_transform(text: str, where: str) -> None:
    """Refuses a ``transform`` attribute that is not a list of SVG transform functions with the
    right number of finite numbers (svgelements would skip or misread it)."""
    pos = 0
    while pos < len(text):
        m = _TRANSFORM.match(text, pos)
        if not m:
            raise InvalidTraceError(f"{where}: cannot read transform {text.strip()[:60]!r}")
        name, args = m.group(1), [float(a) for a in _NUM.findall(m.group(2))]
        if len(args) not in _TRANSFORM_NARGS[name]:
            raise InvalidTraceError(f"{where}: cannot read transform {text.strip()[:60]!r} ({name} with {len(args)} "
                                    "numbers)")
        if not all(math.isfinite(a) for a in args):
            raise InvalidTraceError(f"{where}: cannot read transform {text.strip()[:60]!r} (a number out of range)")
        pos = m.end()


def _check_viewbox(text: str, where: str) -> tuple[float, float, float, float]:
    nums = [float(x) for x in _NUM.findall(text)]
    if len(nums) != 4 or not all(math.isfinite(v) for v in nums) or nums[2] <= 0 or nums[3] <= 0:
        raise InvalidTraceError(f"{where}: cannot read viewBox {text!r}")
    return nums[0], nums[1], nums[2], nums[3]


def _check_lengths(el: ET.Element, names: tuple[str, ...], where: str) -> None:
    for name in names:
        v = el.get(name)
        if v is None:
            continue
        m = _LENGTH.fullmatch(v)
        if not m or not math.isfinite(float(m.group(1))):
            raise InvalidTraceError(f"{where}: cannot read {name}={v!r}")


def _href(el: ET.Element) -> str | None:
    """The reference of a ``<use>`` as svgelements reads it (``href`` before ``xlink:href``)."""
    return el.get("href", el.get(_XLINK_HREF))


@dataclass
class _Scan:
    """What the pre-scan learnt: elements by id (the last one wins, as in svgelements), each
    element's own segments, and the ``<use>`` elements with their targets."""

    ids: dict[str, ET.Element] = field(default_factory=dict)
    segments: dict[int, int] = field(default_factory=dict)
    uses: dict[int, ET.Element] = field(default_factory=dict)


def _prescan(root: ET.Element, where: str) -> _Scan:
    """Checks the document element by element (pre-order, no recursion): elements, depth, path
    data, points, transforms, viewBoxes, geometry attributes; counts each element's segments."""
    scan = _Scan()
    n_elements, n_segments = 0, 0
    stack: list[tuple[ET.Element, int]] = [(root, 1)]
    use_elements: list[tuple[ET.Element, str]] = []
    while stack:
        el, depth = stack.pop()
        n_elements += 1
        if n_elements > MAX_ELEMENTS:
            raise InvalidTraceError(f"{where}: more than {MAX_ELEMENTS} elements (the most a drawing may have)")
        if depth > MAX_DEPTH:
            raise InvalidTraceError(f"{where}: elements nested more than {MAX_DEPTH} deep (the most a drawing may "
                                    "have)")
        tag = _local(el.tag)
        here = f"{where}: <{tag}> #{n_elements}" + (f" id={el.get('id')!r}" if el.get("id") else "")
        if el.get("id") is not None:
            scan.ids[el.get("id", "")] = el
        if el.get("transform") is not None:
            _check_transform(el.get("transform", ""), here)
        left = MAX_SEGMENTS - n_segments
        own = 0
        if tag == "path":
            own = _path_segments(el.get("d", ""), here, left)[0]
        elif tag in ("polyline", "polygon"):
            own = _points_segments(el.get("points", ""), here, left)
        elif tag in _GEOMETRY_ATTRS:
            _check_lengths(el, _GEOMETRY_ATTRS[tag], here)
            own = 1
        elif tag == "svg" and el.get("viewBox") is not None:
            _check_viewbox(el.get("viewBox", ""), here)
        elif tag == "use":
            href = _href(el)
            if href is not None:
                use_elements.append((el, here))
        n_segments += own
        if n_segments > MAX_SEGMENTS:
            raise InvalidTraceError(f"{here}: more than {MAX_SEGMENTS} path segments (the most a drawing may have)")
        if own:
            scan.segments[id(el)] = own
        stack.extend((child, depth + 1) for child in reversed(list(el)))
    for el, here in use_elements:
        href = _href(el) or ""
        if not href.startswith("#"):
            raise InvalidTraceError(f"{here}: refers to {href[:60]!r}, outside this file (only '#id' references are "
                                    "read)")
        if href[1:] not in scan.ids:
            raise InvalidTraceError(f"{here}: refers to {href[:60]!r}, which is not in the file")
        scan.uses[id(el)] = scan.ids[href[1:]]
    return scan


def _check_expanded(root: ET.Element, scan: _Scan, where: str) -> None:
    """Elements, depth and segments of the document with every ``<use>`` replaced by a copy of
    what it refers to (svgelements' reading of it), computed once per element (no recursion, no
    expansion); refuses a ``<use>`` that refers to itself or an ancestor (it would never end)."""
    cap = 10 * (MAX_ELEMENTS + MAX_SEGMENTS)  # totals saturate here: a few uses can multiply without bound
    size: dict[int, tuple[int, int, int]] = {}  # id(el) -> (elements, height, segments)
    on_path: set[int] = set()
    stack: list[tuple[ET.Element, bool]] = [(root, False)]
    while stack:
        el, done = stack.pop()
        key = id(el)
        kids = list(el)
        ref = scan.uses.get(key)
        if ref is not None:
            kids.append(ref)
        if not done:
            if key in size:
                continue
            if key in on_path:
                raise InvalidTraceError(f"{where}: a <use> refers to an element that contains it (id "
                                        f"{el.get('id')!r}): it would never end")
            on_path.add(key)
            stack.append((el, True))
            for kid in kids:
                if id(kid) in on_path:
                    raise InvalidTraceError(f"{where}: a <use> refers to an element that contains it (id "
                                            f"{kid.get('id')!r}): it would never end")
                if id(kid) not in size:
                    stack.append((kid, False))
            continue
        on_path.discard(key)
        elements, height, segments = 1, 0, scan.segments.get(key, 0)
        for kid in kids:
            e, h, s = size[id(kid)]
            elements, height, segments = min(cap, elements + e), max(height, h), min(cap, segments + s)
        size[key] = (elements, height + 1, segments)
    elements, height, segments = size[id(root)]
    if elements > MAX_ELEMENTS:
        raise InvalidTraceError(f"{where}: more than {MAX_ELEMENTS} elements with the copies <use> makes (the most a "
                                "drawing may have)")
    if height > MAX_DEPTH:
        raise InvalidTraceError(f"{where}: elements nested more than {MAX_DEPTH} deep with the copies <use> makes "
                                "(the most a drawing may have)")
    if segments > MAX_SEGMENTS:
        raise InvalidTraceError(f"{where}: more than {MAX_SEGMENTS} path segments with the copies <use> makes (the "
                                "most a drawing may have)")


def _root_length(value: str | None) -> tuple[float, str] | None:
    """An absolute length of the root's width/height (number, unit); None for missing,
    percentage, unknown-unit or non-positive values (read as absent)."""
    if value is None:
        return None
    m = _LENGTH.fullmatch(value)
    if not m or m.group(2) in ("%", "em", "ex"):
        return None
    v = float(m.group(1))
    if not v > 0:
        return None
    return v, m.group(2) or ""


def _normalise_root(root: ET.Element, where: str) -> None:
    """The root's size as a browser gives a standalone SVG, written back in CSS px (exact: the
    library's mm and in factors are rounded): a missing (or percentage) width or height follows
    the viewBox's aspect ratio; an unreadable one is absent."""
    size_px: dict[str, float | None] = {}
    for name in ("width", "height"):
        v = _root_length(root.get(name))
        px = None if v is None else v[0] * _MM_PER[v[1]] / _MM_PER_PX
        if px is not None and not math.isfinite(px):
            raise InvalidTraceError(f"{where}: cannot read the size of a user unit ({name} {root.get(name)!r})")
        size_px[name] = px
    vb = root.get("viewBox")
    w, h = size_px["width"], size_px["height"]
    if vb is not None and (w is None) != (h is None):
        _x, _y, vb_w, vb_h = _check_viewbox(vb, where)
        w, h = (w, w * vb_h / vb_w) if w is not None else (h * vb_w / vb_h, h)  # type: ignore[operator]
    for name, px in (("width", w), ("height", h)):
        if px is None:
            root.attrib.pop(name, None)
        else:
            root.set(name, repr(px))


def _number(value: str | None) -> float | None:
    """The number of a length attribute (any unit), None where absent or unreadable."""
    m = _LENGTH.fullmatch(value) if value is not None else None
    return float(m.group(1)) if m else None


def _prepare_for_library(root: ET.Element) -> None:
    """Rewrites what svgelements would read against the spec (no recursion):

    - ``<symbol>``, ``<mask>``, ``<marker>`` ... outside ``<defs>`` move into one ``<defs>`` (they
      are drawn only through a ``<use>``, which finds them by id anywhere; the library would draw
      their content in place);
    - a nested ``<svg>`` of zero or negative width/height is removed (it disables rendering of
      itself; the library would stop reading the whole document there);
    - a ``<path>`` without ``d`` gets an empty one (not rendered; the library fails on it);
    - a negative ``r``, ``rx``, ``ry`` (circle, ellipse) or ``width``/``height`` (rect) becomes 0
      (an error that disables rendering of the element; the library would draw its absolute value).
    """
    moves: list[tuple[ET.Element, ET.Element]] = []
    stack: list[tuple[ET.Element, bool]] = [(root, False)]
    while stack:
        el, in_defs = stack.pop()
        for child in list(el):
            tag = _local(child.tag)
            if tag in _NOT_RENDERED and not in_defs:
                moves.append((el, child))
            if tag == "svg" and any((v := _number(child.get(n))) is not None and v <= 0 for n in ("width", "height")):
                el.remove(child)
                continue
            if tag == "path" and child.get("d") is None:
                child.set("d", "")
            for name in {"circle": ("r",), "ellipse": ("rx", "ry"), "rect": ("width", "height")}.get(tag, ()):
                if (_number(child.get(name)) or 0.0) < 0:
                    child.set(name, "0")
            stack.append((child, in_defs or tag == "defs" or tag in _NOT_RENDERED))
    if not moves:
        return
    defs = ET.SubElement(root, f"{_SVG_NS}defs" if root.tag.startswith(_SVG_NS) else "defs")
    for parent, child in moves:
        parent.remove(child)
        defs.append(child)


# ---------------------------------------------------------------------------------------------
# what is drawn: walking svgelements' tree


def _fraction(value: object) -> float:
    """An opacity value (number or percentage) as a fraction; 1 where unreadable (the default)."""
    text = str(value).strip()
    try:
        return float(text[:-1]) / 100.0 if text.endswith("%") else float(text)
    except ValueError:
        return 1.0


def _paint_visible(values: dict, paint: str, opacity_name: str) -> bool:
    """Whether ``values`` (an element's computed properties) paint ``paint`` (stroke or fill)."""
    value = values.get(paint)
    if value is None or str(value).strip().lower() == "none":
        return False
    text = str(value).strip()
    if not text.lower().startswith("url("):  # a gradient or pattern paints; a colour may be transparent
        color = se.Color(text)
        if color.value is None or color.alpha == 0:
            return False
    return _fraction(values.get(opacity_name, 1.0)) > 0.0


@dataclass
class _Found:
    """Elements drawn (with their transformed segments) and the ones that were not, by kind."""

    drawn: list[list] = field(default_factory=list)
    filled_only: int = 0
    unstroked: int = 0
    hidden: int = 0
    text: int = 0
    images: int = 0


def _visible_elements(doc: se.SVG) -> _Found:
    """The shapes of ``doc`` with a visible stroke, in document order, as lists of svgelements
    segments (in CSS px, transformed); the others counted by why they are not drawn."""
    found = _Found()
    stack: list[tuple[object, float]] = [(doc, 1.0)]
    while stack:
        el, opacity = stack.pop()
        values = getattr(el, "values", {}) or {}
        own = values.get(se.SVG_STRUCT_ATTRIB, {}) or {}
        opacity *= _fraction(own.get("opacity", 1.0))
        if isinstance(el, (se.Group, se.Use)):
            stack.extend((child, opacity) for child in reversed(el))
            continue
        if isinstance(el, se.Text):
            found.text += int(values.get(se.SVG_ATTR_TAG) == "text")
            continue
        if isinstance(el, se.Image):
            found.images += 1
            continue
        if not isinstance(el, se.Shape):
            continue
        stroke_set = str(values.get("stroke", "none")).strip().lower() != "none"
        stroked = _paint_visible(values, "stroke", "stroke-opacity") and _fraction(
            1.0 if el.stroke_width is None else el.stroke_width) > 0.0
        hidden = (str(values.get("visibility", "visible")).strip().lower() in ("hidden", "collapse") or opacity <= 0
                  or (stroke_set and not stroked))
        if hidden:
            found.hidden += 1
            continue
        if not stroked:
            fillable = not isinstance(el, se.SimpleLine)
            if fillable and _paint_visible(values, "fill", "fill-opacity"):
                found.filled_only += 1
            else:
                found.unstroked += 1
            continue
        matrix = el.transform
        coeffs = (matrix.a, matrix.b, matrix.c, matrix.d, matrix.e, matrix.f)
        if not all(math.isfinite(v) for v in coeffs):
            raise InvalidTraceError("the transform has non-finite numbers")
        if matrix.a * matrix.d - matrix.b * matrix.c == 0.0:
            continue  # a singular transform (e.g. scale(0)) draws nothing, as an SVG renderer draws nothing
        if isinstance(el, se.Path):
            _check_large_arcs(str(values.get("d", "")), math.sqrt(abs(matrix.a * matrix.d - matrix.b * matrix.c)))
        found.drawn.append(list(el.segments(transformed=True)))
    return found


def _check_large_arcs(d: str, px_per_unit: float) -> None:
    """Refuses path data with a large-flag arc too long to draw: svgelements loses such an arc's
    sweep when the radius dwarfs the chord (``A 1e10 1e10 0 1 1 1 0`` would come out a short line)."""
    if "a" not in d.lower():
        return
    big_arc = _path_segments(d, "path", MAX_SEGMENTS)[1]
    length_mm = 2.0 * big_arc * px_per_unit * _MM_PER_PX
    if length_mm > MAX_LENGTH_MM:
        raise InvalidTraceError(f"an arc is at least {length_mm:.3g} mm long (more than {MAX_LENGTH_MM:g} mm): "
                                "too large")


def _n_steps(length_mm: float, minimum: int) -> int:
    """Samples for a curve at most ``length_mm`` long (at <= 0.5 mm); refuses non-finite or huge curves."""
    if not math.isfinite(length_mm):
        raise InvalidTraceError("a curve has non-finite coordinates")
    if length_mm > MAX_LENGTH_MM:
        raise InvalidTraceError(f"a curve is {length_mm:.3g} mm long (more than {MAX_LENGTH_MM:g} mm): too large")
    return max(minimum, math.ceil(length_mm / _STEP_MM))


def _xy(p: se.Point) -> tuple[float, float]:
    return float(p.x), float(p.y)


def _sample(seg: se.PathSegment) -> np.ndarray:
    """Points (CSS px) along one segment, its start included."""
    if isinstance(seg, se.Linear):
        return np.array([_xy(seg.start), _xy(seg.end)])
    if isinstance(seg, se.Arc):
        bound_px = abs(float(seg.sweep)) * max(float(seg.rx), float(seg.ry))
    else:
        ctrl = [seg.start, seg.control, seg.end] if isinstance(seg, se.QuadraticBezier) else \
            [seg.start, seg.control1, seg.control2, seg.end]
        c = np.array([_xy(p) for p in ctrl])
        bound_px = path_length(c)
    n = _n_steps(bound_px * _MM_PER_PX, 8)
    pts = np.asarray(seg.npoint(np.linspace(0.0, 1.0, n + 1)), dtype=float).reshape(-1, 2)
    pts[0], pts[-1] = _xy(seg.start), _xy(seg.end)
    return pts


def _subpaths(segments: list) -> list[np.ndarray]:
    """One polyline (CSS px) per subpath: a move or a close ends it; a lone move draws nothing."""
    out: list[np.ndarray] = []
    cur: list[np.ndarray] = []
    for seg in segments:
        if isinstance(seg, se.Move):
            if cur:
                out.append(np.concatenate(cur))
            cur = []
            continue
        if seg.start is None or seg.end is None:
            continue
        pts = _sample(seg)
        cur.append(pts if not cur else pts[1:])
        if isinstance(seg, se.Close):
            out.append(np.concatenate(cur))
            cur = []
    if cur:
        out.append(np.concatenate(cur))
    return out


def _nothing_drawn(found: _Found) -> str:
    """The one-line reason a document has no line to draw."""
    def some(n: int, one: str, many: str) -> str:
        return f"{n} {one if n == 1 else many}"

    if found.filled_only or found.unstroked or found.hidden:
        parts = []
        if found.filled_only:
            parts.append(some(found.filled_only, "element is", "elements are") + " filled only (stroke none)")
        if found.unstroked:
            parts.append(some(found.unstroked, "element has", "elements have") + " neither stroke nor fill")
        if found.hidden:
            parts.append(some(found.hidden, "element is", "elements are") + " hidden or transparent")
        hint = ("a drawing robot draws lines: give them a stroke (stroke=\"black\")" if found.filled_only or
                found.unstroked else "a drawing robot draws only what is visible")
        return "no stroked paths: " + ", ".join(parts) + " -- " + hint
    if found.text:
        return (f"no stroked paths, only {some(found.text, '<text> element', '<text> elements')}: text is not "
                "strokes (convert it to paths first)")
    if found.images:
        return (f"no stroked paths, only {some(found.images, '<image>', '<image>s')}: a picture is not strokes "
                "(trace it to paths first)")
    return "no drawable paths (path, line, polyline, polygon, rect, circle, ellipse)"


def svg_trace(text: str, *, where: str = "svg", name: str = "") -> Trace:
    """Parse SVG text into a trace (mm, y up): its visibly stroked lines, in document order.

    Raises:
        InvalidTraceError: one line naming ``where`` (see the module docstring for what is refused).
    """
    if len(text) > MAX_INPUT_BYTES:
        raise InvalidTraceError(f"{where}: more than {MAX_INPUT_BYTES / 2**20:g} MiB of SVG, the most a shape file "
                                "may be")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise InvalidTraceError(f"{where}: not a readable SVG file ({exc})") from None
    if _local(root.tag) != "svg":
        raise InvalidTraceError(f"{where}: the root element is <{_local(root.tag)}>, not <svg>")
    scan = _prescan(root, where)
    _check_expanded(root, scan, where)
    _normalise_root(root, where)
    _prepare_for_library(root)
    checked = ET.tostring(root, encoding="unicode")
    try:
        with np.errstate(all="ignore"):  # huge numbers: refused below by explicit checks, not warned about
            doc = se.SVG.parse(io.StringIO(checked), reify=False)
            found = _visible_elements(doc) if isinstance(doc, se.SVG) else _Found()
            strokes = [s for segments in found.drawn for s in _subpaths(segments)]
    except InvalidTraceError as exc:
        raise InvalidTraceError(f"{where}: {exc}") from None
    except (OverflowError, ZeroDivisionError) as exc:
        raise InvalidTraceError(f"{where}: numbers out of range ({exc})") from None
    except Exception as exc:  # noqa: BLE001 -- the third-party reader on a checked document: still one line
        raise InvalidTraceError(f"{where}: cannot read the SVG ({type(exc).__name__}: {str(exc)[:80]})") from None
    if not strokes:
        raise InvalidTraceError(f"{where}: {_nothing_drawn(found)}")
    with np.errstate(all="ignore"):
        return _finish(strokes, where, name)


def _finish(strokes: list[np.ndarray], where: str, name: str) -> Trace:
    """The parsed strokes (CSS px, y down) in mm, y up, checked finite and not too long, sampled at <= 0.5 mm."""
    out = []
    total_mm = 0.0
    for s in strokes:
        p = s * _MM_PER_PX * np.array([1.0, -1.0])
        if not np.all(np.isfinite(p)):
            raise InvalidTraceError(f"{where}: a path has non-finite coordinates")
        if len(p) and np.abs(p).max() > MAX_COORD:
            raise InvalidTraceError(f"{where}: a path lies {np.abs(p).max():.3g} mm away (|coordinates| <= "
                                    f"{MAX_COORD:g} mm)")
        p = dedupe(p, 1e-9)
        steps = segment_lengths(p)
        total_mm += float(np.sum(steps))
        if not total_mm <= MAX_LENGTH_MM:
            raise InvalidTraceError(f"{where}: the drawing is more than {MAX_LENGTH_MM:g} mm of line: too large")
        if len(p) == 1:
            out.append(np.vstack([p, p]))  # zero length: a dot
        else:
            out.append(p if steps.max() <= _STEP_MM else densify(p, _STEP_MM))  # sampled curves are dense already
    return Trace(tuple(out), units="mm", name=name)


def load_svg(path: str | os.PathLike) -> Trace:
    """Read an SVG file as a trace (mm, y up; its visibly stroked lines become strokes).

    Raises:
        InvalidTraceError: missing/unreadable file or anything :func:`svg_trace` refuses.
    """
    p = Path(path)
    text = read_text(p, "an SVG file", InvalidTraceError)
    return svg_trace(text, where=str(p), name=p.stem)
