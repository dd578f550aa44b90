"""AVP pictures: the trace, its labelled CPs and the graph, written atomically as PNG."""

from __future__ import annotations

import numpy as np

from shapeshaper.ct import analyze
from shapeshaper.inspect.avp_plot import render_avp, save_avp_png


def _shape():
    t = np.linspace(0.4, 2 * np.pi - 0.4, 100)
    return [np.c_[30 * np.cos(t), 30 * np.sin(t)], np.linspace([-40.0, -40.0], [40.0, 40.0], 30)]


def test_render_marks_every_cp_in_both_panels():
    strokes = _shape()
    g = analyze(strokes)
    img = render_avp(strokes, g, panel_px=300)
    assert img.shape == (300, 600, 3) and img.dtype == np.uint8
    # B markers are drawn in their colour (BGR (200, 90, 20) -> RGB (20, 90, 200)) in both panels
    blue = np.all(np.abs(img.astype(int) - [20, 90, 200]) < 40, axis=2)
    assert blue[:, :300].sum() > 20 and blue[:, 300:].sum() > 20
    # the trace itself is drawn (grey) in the left panel only
    grey = np.all(np.abs(img.astype(int) - 150) < 12, axis=2)
    assert grey[:, :300].sum() > 200 and grey[:, 300:].sum() < grey[:, :300].sum() / 4


def test_save_png(tmp_path):
    import cv2

    strokes = _shape()
    p = save_avp_png(tmp_path / "a.png", strokes, analyze(strokes))
    img = cv2.imread(str(p))
    assert img is not None and img.shape[1] == 2 * img.shape[0]
    assert [x.name for x in tmp_path.iterdir()] == ["a.png"]
