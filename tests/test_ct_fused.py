"""The compiled steps of a stroke's own critical points give what the steps one by one give (they
run when a compiled step hands a case back)."""

from __future__ import annotations

import numpy as np
import pytest

import shapeshaper.ct.curve as curve
from shapeshaper.ct import analyze
from shapeshaper.ct.corpus import generate_corpus


def _summary(g) -> list:
    return [(cp.type, cp.stroke, cp.index, cp.orientation, cp.others, cp.pos.tolist()) for cp in g.points]


@pytest.fixture(scope="module")
def drawings():
    return list(generate_corpus(n_per=1, seed=0))


def test_curve_steps_match_the_fused_kernel(drawings, monkeypatch):
    fused = [_summary(analyze(it.strokes, y_up=it.y_up, units=it.units)) for it in drawings]
    monkeypatch.setattr(curve, "curve_cps_kernel", lambda *args: (False,) + (None,) * 7)
    steps = [_summary(analyze(it.strokes, y_up=it.y_up, units=it.units)) for it in drawings]
    assert len(fused) > 200
    assert fused == steps


def test_a_stroke_too_short_for_chords_has_no_turn_cusps():
    t = np.linspace(0.0, 1.0, 40)
    g = analyze([np.c_[t, 0.1 * np.sin(6 * t)]])
    assert "C" not in g.types
