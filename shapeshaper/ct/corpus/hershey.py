"""Hershey single-stroke glyphs (``futural``) with AVPs derived by hand.

The AVPs below were written by reading each glyph's stroke coordinates (Hershey units, y down)
and applying the definitions of Sect. 3 with these conventions, not by running the detector:

* A bump is an interior extremum of x or y along a stroke (a corner where one coordinate reverses
  is a bump); its place is the middle of its flat stretch. An extremum whose flat stretch reaches a
  stroke end (or the join of a closed stroke) belongs to that end, so it is not listed.
* Straight axis-parallel segments have no bumps; one between two bends that keep its coordinate
  moving the same way (the middle bar of the 3) is a wiggle, the coordinate being stationary with
  a zero second derivative there. A corner where the path turns by less than
  150 degrees is not a cusp.
* An end point on another stroke's interior is a T, on another end point an A (one CP for the pair);
  a stroke whose extent is small next to the glyph (the dot of i and j) is a D.

Orientations are written as the side of the glyph the bump points to (``top``, ``bottom``,
``left``, ``right``) and turned into the U/V orientation of whichever frame the item is drawn in.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.corpus.drawing import CONDITIONS, CorpusItem, make_item

__all__ = ["GLYPH_AVPS", "HERSHEY_FONT", "glyph_strokes", "hershey_items"]

HERSHEY_FONT = "futural"

_SIDE = {"top": "Vmax", "bottom": "Vmin", "left": "Umin", "right": "Umax"}  # in y-up coordinates

# char -> list of (type, stroke, (x, y) in Hershey units (y down), side or None)
GLYPH_AVPS: dict[str, list[tuple[str, int, tuple[float, float], str | None]]] = {
    "T": [("T", 0, (8, -12), None), ("E", 0, (8, 9), None), ("E", 1, (1, -12), None), ("E", 1, (15, -12), None)],
    "L": [("E", 0, (4, -12), None), ("A", 0, (4, 9), None), ("E", 1, (16, 9), None)],
    "E": [
        ("A", 0, (4, -12), None), ("A", 0, (4, 9), None), ("E", 1, (17, -12), None),
        ("T", 2, (4, -2), None), ("E", 2, (12, -2), None), ("E", 3, (17, 9), None),
    ],
    "F": [
        ("A", 0, (4, -12), None), ("E", 0, (4, 9), None), ("E", 1, (17, -12), None), ("T", 2, (4, -2), None),
        ("E", 2, (12, -2), None),
    ],
    "H": [
        ("E", 0, (4, -12), None), ("E", 0, (4, 9), None), ("E", 1, (18, -12), None), ("E", 1, (18, 9), None),
        ("T", 2, (4, -2), None), ("T", 2, (18, -2), None),
    ],
    "X": [
        ("E", 0, (3, -12), None), ("X", 0, (10, -1.5), None), ("E", 0, (17, 9), None), ("E", 1, (17, -12), None),
        ("E", 1, (3, 9), None),
    ],
    "V": [("E", 0, (1, -12), None), ("A", 0, (9, 9), None), ("E", 1, (17, -12), None)],
    "N": [("A", 0, (4, -12), None), ("E", 0, (4, 9), None), ("A", 1, (18, 9), None), ("E", 2, (18, -12), None)],
    "Z": [("A", 0, (17, -12), None), ("A", 0, (3, 9), None), ("E", 1, (3, -12), None), ("E", 2, (17, 9), None)],
    "A": [
        ("A", 0, (9, -12), None), ("E", 0, (1, 9), None), ("E", 1, (17, 9), None), ("T", 2, (4, 2), None),
        ("T", 2, (14, 2), None),
    ],
    "K": [
        ("E", 0, (4, -12), None), ("E", 0, (4, 9), None), ("E", 1, (18, -12), None), ("T", 1, (4, 2), None),
        ("T", 2, (9, -3), None), ("E", 2, (18, 9), None),
    ],
    "P": [("A", 0, (4, -12), None), ("E", 0, (4, 9), None), ("B", 1, (18, -6.5), "right"), ("T", 1, (4, -1), None)],
    "D": [("A", 0, (4, -12), None), ("A", 0, (4, 9), None), ("B", 1, (18, -1.5), "right")],
    "O": [
        ("A", 0, (9, -12), None), ("B", 0, (3, -1.5), "left"), ("B", 0, (11, 9), "bottom"),
        ("B", 0, (19, -1.5), "right"),
    ],
    "C": [
        ("E", 0, (18, -7), None), ("B", 0, (11, -12), "top"), ("B", 0, (3, -1.5), "left"), ("B", 0, (11, 9), "bottom"),
        ("E", 0, (18, 4), None),
    ],
    "U": [("E", 0, (4, -12), None), ("B", 0, (11, 9), "bottom"), ("E", 0, (18, -12), None)],
    "S": [
        ("E", 0, (17, -9), None), ("B", 0, (10, -12), "top"), ("B", 0, (3, -8), "left"),
        ("B", 0, (17, 4.5), "right"), ("B", 0, (10, 9), "bottom"), ("E", 0, (3, 6), None),
    ],
    "J": [("E", 0, (12, -12), None), ("B", 0, (7, 9), "bottom"), ("E", 0, (2, 2), None)],
    "2": [
        ("E", 0, (4, -7), None), ("B", 0, (10, -12), "top"), ("B", 0, (16, -7), "right"), ("B", 0, (3, 9), "left"),
        ("E", 0, (17, 9), None),
    ],
    "3": [
        ("E", 0, (5, -12), None), ("B", 0, (16, -12), "right"), ("B", 0, (10, -4), "left"),
        ("W", 0, (11.5, -4), None), ("B", 0, (17, 2), "right"), ("B", 0, (9.5, 9), "bottom"), ("E", 0, (3, 5), None),
    ],
    "7": [("A", 0, (17, -12), None), ("E", 0, (7, 9), None), ("E", 1, (3, -12), None)],
    "Y": [("E", 0, (1, -12), None), ("E", 0, (9, 9), None), ("E", 1, (17, -12), None), ("T", 1, (9, -2), None)],
    "M": [
        ("A", 0, (4, -12), None), ("E", 0, (4, 9), None), ("A", 1, (12, 9), None), ("A", 2, (20, -12), None),
        ("E", 3, (20, 9), None),
    ],
    "B": [
        ("A", 0, (4, -12), None), ("A", 0, (4, 9), None), ("B", 1, (18, -7), "right"), ("T", 1, (13, -2), None),
        ("T", 2, (4, -2), None), ("B", 2, (18, 3.5), "right"),
    ],
    "R": [
        ("A", 0, (4, -12), None), ("E", 0, (4, 9), None), ("B", 1, (18, -7), "right"), ("T", 1, (4, -2), None),
        ("T", 2, (11, -2), None), ("E", 2, (18, 9), None),
    ],
    "G": [
        ("E", 0, (18, -7), None), ("B", 0, (11, -12), "top"), ("B", 0, (3, -1.5), "left"), ("B", 0, (11, 9), "bottom"),
        ("A", 0, (18, 1), None), ("E", 1, (13, 1), None),
    ],
    "0": [
        ("A", 0, (9, -12), None), ("B", 0, (3, -1.5), "left"), ("B", 0, (10, 9), "bottom"),
        ("B", 0, (17, -1.5), "right"),
    ],
    "i": [("D", 0, (4, -12), None), ("E", 1, (4, -5), None), ("E", 1, (4, 9), None)],
    "j": [("D", 0, (6, -12), None), ("E", 1, (6, -5), None), ("E", 1, (1, 16), None)],
    "x": [
        ("E", 0, (3, -5), None), ("X", 0, (8.5, 2), None), ("E", 0, (14, 9), None), ("E", 1, (14, -5), None),
        ("E", 1, (3, 9), None),
    ],
}


def glyph_strokes(char: str, font: str = HERSHEY_FONT) -> list[np.ndarray]:
    """The strokes of one glyph in Hershey units (y down), as polylines."""
    from HersheyFonts import HersheyFonts

    f = HersheyFonts()
    f.load_default_font(font)
    return [np.asarray(s, dtype=float) for s in f.strokes_for_text(char)]


def _polyline_fn(poly: np.ndarray):
    """u in [0, 1] -> points along the polyline at constant speed (y flipped to up)."""
    p = poly * [1.0, -1.0]
    d = np.hypot(*np.diff(p, axis=0).T)
    s = np.concatenate(([0.0], np.cumsum(d))) / d.sum()

    def f(u):
        u = np.asarray(u, dtype=float)
        return np.column_stack((np.interp(u, s, p[:, 0]), np.interp(u, s, p[:, 1])))

    return f


def hershey_items(rng: np.random.Generator, conditions: tuple[str, ...] = CONDITIONS) -> list[CorpusItem]:
    """Every glyph of :data:`GLYPH_AVPS` under every condition (40-110 mm tall, no symmetry)."""
    items = []
    for ch, avp in GLYPH_AVPS.items():
        fns = [_polyline_fn(s) for s in glyph_strokes(ch)]
        truth = [(t, k, (x, -y), _SIDE[o] if o else None) for t, k, (x, y), o in avp]
        for cond in conditions:
            items.append(make_item(f"hershey-{ch}-{cond}", f"hershey:{HERSHEY_FONT}:{ch}", fns, truth, cond, rng,
                                   symmetry=False))
    return items
