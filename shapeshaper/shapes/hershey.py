"""Text as single-stroke handwriting: the Hershey vector fonts (the ``Hershey-Fonts`` package).

The glyphs come in font units with y down; :func:`text_trace` turns them into a trace in mm with
y up, the first line's base line at y = 0, capitals ``height_mm`` tall (cap line to base line).
Polyline corners are rounded (Chaikin) except sharp ones (> ``keep_deg``), so that curves look
drawn and corners stay corners; a glyph's tiny closed loop (the dot of an 'i', a full stop) becomes
a dot (a stroke of zero length), as a hand would draw it.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from shapeshaper.errors import UnknownNameError, UserError
from shapeshaper.shapes.geometry import arc_length, densify, dot_stroke, smooth_corners
from shapeshaper.shapes.trace import Trace

__all__ = ["text_trace", "FONT_NAMES", "DEFAULT_FONT", "MAX_TEXT_CHARS"]

DEFAULT_FONT = "futural"
"""Hershey 'Futura light' (roman simplex): one stroke per pen movement, like handwriting."""

_LINE_SPACING = 1.6  # line pitch, in cap heights
MAX_TEXT_CHARS = 200
"""The longest text the teacher writes, characters: a page of the drawing area holds a few
words, and the teacher's demonstration is limited in time anyway; a longer text is refused before
any glyph is drawn."""
_DOT_FRACTION = 0.2  # a closed loop smaller than this fraction of the cap height is a dot


@cache
def _fonts():
    from HersheyFonts import HersheyFonts

    return HersheyFonts


def _font_names() -> tuple[str, ...]:
    return tuple(_fonts()().default_font_names)


FONT_NAMES: tuple[str, ...] = ()  # filled lazily by text_trace's error message


@cache
def _load(font: str):
    f = _fonts()()
    names = tuple(f.default_font_names)
    if font not in names:
        raise UnknownNameError("font", font, names)
    f.load_default_font(font)
    return f


def text_trace(text: str, *, font: str = DEFAULT_FONT, height_mm: float = 25.0, smooth: bool = True,
               name: str | None = None, max_step_mm: float = 0.5) -> Trace:
    """Strokes of ``text`` in a Hershey font, mm, y up.

    Args:
        text: the text; ``\\n`` starts a new line. Characters the font lacks are refused.
        font: a Hershey font name (``HersheyFonts().default_font_names``).
        height_mm: capital height (cap line to base line), mm.
        smooth: round polyline corners that turn less than 75 degrees.
        name: the trace's name (default: the text).
        max_step_mm: the strokes are densified to at most this spacing.

    Raises:
        UserError: empty text, longer than :data:`MAX_TEXT_CHARS`, an unknown font, a character the
            font cannot draw, a bad height.
    """
    if not isinstance(text, str) or not text.strip():
        raise UserError("--text needs at least one visible character")
    if len(text) > MAX_TEXT_CHARS:
        raise UserError(f"--text has {len(text)} characters (at most {MAX_TEXT_CHARS})")
    if not np.isfinite(height_mm) or height_mm <= 0:
        raise UserError(f"text height must be a positive number of mm, got {height_mm}")
    f = _load(font)
    glyphs = f.all_glyphs
    bad = sorted({c for c in text if c != "\n" and c not in glyphs})
    if bad:
        raise UserError(f"font {font!r} cannot draw {', '.join(repr(c) for c in bad)}; "
                        f"use printable ASCII")
    opts = f.render_options
    cap, base = float(opts["cap_line"]), float(opts["base_line"])
    unit_mm = height_mm / (base - cap)
    strokes: list[np.ndarray] = []
    for row, line in enumerate(text.split("\n")):
        y_line = -row * _LINE_SPACING * height_mm
        for raw in f.strokes_for_text(line):
            p = np.asarray(raw, dtype=float).reshape(-1, 2)
            p = np.column_stack([p[:, 0] * unit_mm, (base - p[:, 1]) * unit_mm + y_line])
            strokes.append(_clean(p, height_mm, smooth, max_step_mm))
    strokes = [s for s in strokes if len(s)]
    if not strokes:
        raise UserError(f"--text {text!r} draws nothing (only spaces?)")
    return Trace(tuple(strokes), units="mm", name=text if name is None else name)


def _clean(p: np.ndarray, height_mm: float, smooth: bool, max_step_mm: float) -> np.ndarray:
    extent = float(np.max(np.ptp(p, axis=0))) if len(p) else 0.0
    closed = len(p) > 2 and np.allclose(p[0], p[-1])
    if extent <= _DOT_FRACTION * height_mm and (closed or extent == 0.0):
        c = p[:-1].mean(axis=0) if closed else p[0]
        return dot_stroke(float(c[0]), float(c[1]))
    if smooth and len(p) > 2:
        p = smooth_corners(p, iterations=3, keep_deg=75.0)
    if arc_length(p)[-1] <= 0.0:
        return dot_stroke(float(p[0, 0]), float(p[0, 1]))
    return densify(p, max_step_mm)
