import numpy as np
import pytest
from HersheyFonts import HersheyFonts

from shapeshaper.errors import UnknownNameError, UserError
from shapeshaper.shapes.geometry import is_dot
from shapeshaper.shapes.hershey import text_trace


def test_capital_height_baseline_and_y_up():
    tr = text_trace("H", height_mm=30.0, smooth=False)
    lo, hi = tr.bbox()
    assert np.isclose(lo[1], 0.0) and np.isclose(hi[1], 30.0)  # base line at 0, cap line at 30, y up
    # the glyph's raw strokes, flipped and scaled, are what we get (independent re-derivation)
    f = HersheyFonts()
    f.load_default_font("futural")
    raw = list(f.strokes_for_text("H"))
    unit = 30.0 / (f.render_options["base_line"] - f.render_options["cap_line"])
    assert len(tr.strokes) == len(raw)
    for s, r in zip(tr.strokes, raw):
        r = np.array(r, float)
        exp = np.column_stack([r[:, 0] * unit, (f.render_options["base_line"] - r[:, 1]) * unit])
        assert np.allclose(s[0], exp[0]) and np.allclose(s[-1], exp[-1])


def test_i_dot_becomes_a_dot_and_smoothing_keeps_ends():
    tr = text_trace("i", height_mm=25.0)
    assert is_dot(tr.strokes[0]) and not is_dot(tr.strokes[1])
    c = text_trace("C", height_mm=25.0)
    raw = text_trace("C", height_mm=25.0, smooth=False)
    assert np.allclose(c.strokes[0][0], raw.strokes[0][0]) and np.allclose(c.strokes[0][-1], raw.strokes[0][-1])
    assert np.max(np.linalg.norm(np.diff(c.strokes[0], axis=0), axis=1)) <= 0.5 + 1e-9


def test_sharp_corners_survive_smoothing():
    v = text_trace("V", height_mm=25.0)
    # V: two strokes meeting at the bottom vertex, which stays exactly at the base line
    assert min(s[:, 1].min() for s in v.strokes) == pytest.approx(0.0, abs=1e-9)


def test_newline_starts_a_lower_line():
    tr = text_trace("a\nb", height_mm=20.0)
    ys = [s[:, 1].mean() for s in tr.strokes]
    assert min(ys) < -20.0 < max(ys)


@pytest.mark.parametrize("bad", ["", "   ", "\n"])
def test_empty_text_refused(bad):
    with pytest.raises(UserError):
        text_trace(bad)


def test_unknown_character_and_font_refused():
    with pytest.raises(UserError, match="cannot draw"):
        text_trace("caf\u00e9")
    with pytest.raises(UnknownNameError, match="futural"):
        text_trace("a", font="futurall")
    with pytest.raises(UserError):
        text_trace("a", height_mm=0.0)
