"""Writing words: where the next character starts (Sect. 5, the 'iCub' signature).

The paper adds an ad-hoc module that, once the brush is withdrawn after a character, outputs the
position from which the next one starts, so that the spacing is even and successive characters
never overlap. Here, from what the robot perceived (the CMG's strokes on the paper, mm), never
from the shape's name:

* a drawing is a word when its strokes fall into two or more characters with a gap of at least
  ``MIN_GAP_MM`` between every two neighbours (:func:`is_word`): text, a signature, or any shape
  drawn as separate marks side by side;
* the demonstrated strokes are grouped into characters: a stroke joins the current character
  when its extent along the writing direction (paper x, mm) overlaps the character's (an 'i''s dot
  and stem, a 'b''s stem and bowl), else it starts a new one;
* the even gap is the mean gap the teacher left between the characters' boxes (at least
  ``min_gap_mm``);
* each next character is shifted along x so that its left edge sits one gap to the right of the
  previous character *as the robot predicts to draw it* (its forward-model tip paths), not as the
  teacher drew it: a wider robot letter pushes the next one on, a narrower one pulls it in.
"""

from __future__ import annotations

import numpy as np

__all__ = ["MIN_GAP_MM", "group_characters", "even_gap_mm", "next_offset_mm", "gaps_mm", "is_word"]

MIN_GAP_MM = 2.0
"""Smallest gap kept between two characters, mm."""
OVERLAP_TOL_MM = 0.5
"""Extents closer than this (mm) along x count as overlapping (same character)."""


def _xrange(stroke_mm: np.ndarray) -> tuple[float, float]:
    p = np.asarray(stroke_mm, dtype=float).reshape(-1, 2)
    return float(p[:, 0].min()), float(p[:, 0].max())


def group_characters(strokes_mm) -> list[list[int]]:
    """Stroke indices grouped into characters, in writing order (paper mm, x to the right)."""
    groups: list[list[int]] = []
    lo = hi = 0.0  # x extent of the current character, mm: set by its first stroke, read only after it
    for k, s in enumerate(strokes_mm):
        a, b = _xrange(s)
        if groups and a <= hi + OVERLAP_TOL_MM and b >= lo - OVERLAP_TOL_MM:
            groups[-1].append(k)
            lo, hi = min(lo, a), max(hi, b)
        else:
            groups.append([k])
            lo, hi = a, b
    return groups


def _extent(strokes_mm, idx) -> tuple[float, float]:
    r = [_xrange(strokes_mm[i]) for i in idx]
    return min(a for a, _ in r), max(b for _, b in r)


def gaps_mm(strokes_mm, groups) -> list[float]:
    """Gaps between consecutive characters' boxes along x, mm (negative: overlap)."""
    ext = [_extent(strokes_mm, g) for g in groups]
    return [ext[i + 1][0] - ext[i][1] for i in range(len(ext) - 1)]


def even_gap_mm(strokes_mm, groups, min_gap_mm: float = MIN_GAP_MM) -> float:
    """The even gap between characters: the teacher's mean gap, at least ``min_gap_mm``."""
    g = gaps_mm(strokes_mm, groups)
    return max(float(np.mean(g)) if g else min_gap_mm, min_gap_mm)


def next_offset_mm(prev_drawn_right_mm: float, char_strokes_mm, gap_mm: float) -> float:
    """Shift along x (mm) that puts a character's left edge ``gap_mm`` right of the previous
    character's drawn right edge."""
    left = min(_xrange(s)[0] for s in char_strokes_mm)
    return float(prev_drawn_right_mm + gap_mm - left)


def is_word(strokes_mm, min_gap_mm: float = MIN_GAP_MM) -> bool:
    """The perceived strokes (paper mm, x to the right, in the order drawn) are a word: they group
    into two or more characters (:func:`group_characters`) and every two neighbouring characters
    are at least ``min_gap_mm`` apart along x (separate marks side by side, as letters are)."""
    strokes = [np.asarray(s, dtype=float).reshape(-1, 2) for s in strokes_mm]
    strokes = [s for s in strokes if len(s)]
    if len(strokes) < 2:
        return False
    groups = group_characters(strokes)
    return len(groups) >= 2 and min(gaps_mm(strokes, groups)) >= min_gap_mm
