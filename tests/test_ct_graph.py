"""The AVP/AMP graph: temporal order, edges from the pen's visits, JSON round trip, conversions."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.ct import CriticalPoint, ShapeGraph, analyze
from shapeshaper.errors import ShapeAnalysisError


def cross_graph() -> ShapeGraph:
    return analyze([np.array([[0.0, 0.0], [50.0, 50.0]]), np.array([[0.0, 50.0], [50.0, 0.0]])])


def test_points_are_in_temporal_order_and_x_has_valence_four():
    g = cross_graph()
    assert g.types == ("E", "X", "E", "E", "E")
    assert [(cp.stroke, cp.index) for cp in g.points] == sorted((cp.stroke, cp.index) for cp in g.points)
    x = g.types.index("X")
    assert g.degree(x) == 4  # two strokes through it
    assert [g.degree(i) for i, t in enumerate(g.types) if t == "E"] == [1, 1, 1, 1]
    kinds = sorted(e.kind for e in g.edges)
    assert kinds == ["pen", "stroke", "stroke", "stroke", "stroke"]
    np.testing.assert_allclose(g.points[x].pos, [25.0, 25.0], atol=0.5)
    assert len(g.points[x].visits) == 2 and g.points[x].visits[1][0] == 1


def test_json_round_trip():
    g = cross_graph()
    back = ShapeGraph.from_json(g.to_json())
    assert back.types == g.types and back.edges == g.edges
    assert back.points == g.points
    assert back.units == "mm" and back.y_up is True


def test_scaled_flips_orientations_with_the_axis():
    t = np.linspace(0.2, np.pi - 0.2, 80)
    arch = np.c_[20 * np.cos(t), 20 * np.sin(t)]  # a top bump in y-up mm
    g = analyze([arch])
    assert [cp.orientation for cp in g.points if cp.type == "B"] == ["Vmax"]
    flipped = g.scaled(2.0, "px", flip_y=True)
    assert [cp.orientation for cp in flipped.points if cp.type == "B"] == ["Vmin"]
    assert flipped.y_up is False and flipped.units == "px"
    np.testing.assert_allclose(flipped.positions, g.positions * [2.0, -2.0])


def test_points_mm_refuses_pixels():
    g = cross_graph().scaled(1.0, "px")
    with pytest.raises(ShapeAnalysisError, match="mm"):
        _ = g.points_mm


def test_with_positions_keeps_structure():
    g = cross_graph()
    g2 = g.with_positions(g.positions + 5.0, "mm")
    assert g2.types == g.types and g2.edges == g.edges
    np.testing.assert_allclose(g2.points_mm, g.positions + 5.0)


def test_invalid_type_and_orientation():
    with pytest.raises(ShapeAnalysisError, match="unknown critical point type"):
        CriticalPoint("Q", (0, 0), 0, 0)
    with pytest.raises(ShapeAnalysisError, match="orientation"):
        CriticalPoint("B", (0, 0), 0, 0, "up")
