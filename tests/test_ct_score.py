"""Eq. 7 behaves as the paper's Fig. 11, with the printed formula's flaw fixed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapeshaper.config import D0_MM, REGION_MM
from shapeshaper.ct import CriticalPoint, ShapeGraph, analyze, score, score_detail
from shapeshaper.errors import ShapeAnalysisError

C_SHAPE = [("E", (0.0, 0.0)), ("B", (-20.0, -25.0)), ("E", (0.0, -50.0))]


def graph(cps, units="mm") -> ShapeGraph:
    return ShapeGraph(tuple(CriticalPoint(t, p, 0, i) for i, (t, p) in enumerate(cps)), units=units)


def test_identical_shapes_score_one():
    assert score(graph(C_SHAPE), graph(C_SHAPE)) == pytest.approx(1.0)


def test_translation_is_removed_by_overlapping_initial_points():
    moved = [(t, (x + 37.0, y - 12.0)) for t, (x, y) in C_SHAPE]
    assert score(graph(C_SHAPE), graph(moved)) == pytest.approx(1.0)


@pytest.mark.parametrize("d", [0.0, 1.0, 2.5, 5.0, 8.0, 20.0])
def test_moved_cp_lowers_score_as_gaussian(d):
    cand = list(C_SHAPE)
    cand[1] = ("B", (cand[1][1][0] + d, cand[1][1][1]))
    want = (2 + math.exp(-(d * d) / (D0_MM**2))) / 3
    assert score(graph(C_SHAPE), graph(cand)) == pytest.approx(want)


def test_extra_unmatched_cp_lowers_score_by_one_over_p():
    cand = C_SHAPE + [("B", (200.0, 200.0))]  # far outside every region of influence
    d = score_detail(graph(C_SHAPE), graph(cand))
    assert (d.n, d.m, d.p, d.q, d.r) == (3, 4, 3, 1, 0)
    assert d.score == pytest.approx(1.0 - 1.0 / 3.0)


def test_wrong_type_at_right_place_gives_no_credit():
    cand = [C_SHAPE[0], ("C", C_SHAPE[1][1]), C_SHAPE[2]]
    d = score_detail(graph(C_SHAPE), graph(cand))
    assert d.p == 3 and d.score == pytest.approx(2.0 / 3.0)


def test_missing_template_cps_do_not_score_one():
    # the printed formula would give 1 here: both candidate CPs match exactly
    half = C_SHAPE[:2]
    d = score_detail(graph(C_SHAPE), graph(half))
    assert (d.p, d.q, d.r) == (2, 0, 1)
    printed = 1.0  # (1/p) sum(Phi Psi) - q/p
    assert d.score < printed
    assert d.score == pytest.approx((2.0 - 1.0) / 2.0)


def test_region_of_influence_is_30_mm():
    just_in = [C_SHAPE[0], ("B", (C_SHAPE[1][1][0] + REGION_MM - 0.01, C_SHAPE[1][1][1])), C_SHAPE[2]]
    just_out = [C_SHAPE[0], ("B", (C_SHAPE[1][1][0] + REGION_MM + 0.01, C_SHAPE[1][1][1])), C_SHAPE[2]]
    assert score_detail(graph(C_SHAPE), graph(just_in)).p == 3
    assert score_detail(graph(C_SHAPE), graph(just_out)).p == 2


def test_same_type_preferred_over_nearer_other_type():
    tmpl = [("E", (0.0, 0.0)), ("B", (50.0, 0.0))]
    cand = [("E", (0.0, 0.0)), ("C", (50.0, 1.0)), ("B", (50.0, 10.0))]
    d = score_detail(graph(tmpl), graph(cand))
    assert (1, 2, pytest.approx(10.0), True) in [(i, j, pytest.approx(dd), s) for i, j, dd, s in d.pairs]


def test_pixel_graphs_are_refused():
    with pytest.raises(ShapeAnalysisError, match="mm"):
        score(graph(C_SHAPE, units="px"), graph(C_SHAPE))


def test_fig11_like_candidates_rank_sensibly():
    """Analysed C shapes: the same drawing scores 1, a wider one less but still positive."""
    t = np.linspace(0.6, 2 * np.pi - 0.6, 120)
    tmpl = analyze([np.c_[25 * np.cos(t + np.pi / 2 + 0.6), 25 * np.sin(t + np.pi / 2 + 0.6)]])
    same = analyze([np.c_[25 * np.cos(t + np.pi / 2 + 0.6), 25 * np.sin(t + np.pi / 2 + 0.6)]])
    wide = analyze([np.c_[31 * np.cos(t + np.pi / 2 + 0.6), 25 * np.sin(t + np.pi / 2 + 0.6)]])
    assert score(tmpl, same) == pytest.approx(1.0)
    s_wide = score(tmpl, wide)
    assert 0.0 < s_wide < 1.0
