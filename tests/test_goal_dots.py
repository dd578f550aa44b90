"""A stroke is a dot when its extent on the paper is below DOT_MM (the diagonal of its bounding
box), whatever the order or the number of its points."""

from __future__ import annotations

import numpy as np

from shapeshaper.goal import DOT_MM, dot_if_tiny


def _box_path(w: float, h: float, n: int = 400) -> np.ndarray:
    """Points that fill a w x h box (mm) in a shuffled order, offset from the origin."""
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(0.0, w, n), rng.uniform(0.0, h, n)])
    pts[:2] = [[0.0, 0.0], [w, h]]  # its corners are reached
    return 40.0 + pts[rng.permutation(n)]


def test_a_stroke_smaller_than_a_dot_collapses_to_its_mean():
    side = 0.99 * DOT_MM / np.sqrt(2.0)  # the box's diagonal just under DOT_MM
    s = _box_path(side, side)
    d = dot_if_tiny(s)
    assert d.shape == s.shape
    assert np.allclose(d, s.mean(axis=0))


def test_a_stroke_just_larger_than_a_dot_is_kept_as_drawn():
    side = 1.01 * DOT_MM / np.sqrt(2.0)
    s = _box_path(side, side)
    assert dot_if_tiny(s) is s
    # a long thin stroke: its extent is its length, not its width
    line = _box_path(1.01 * DOT_MM, 0.0)
    assert dot_if_tiny(line) is line
