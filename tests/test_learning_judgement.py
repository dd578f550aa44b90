"""The robot's judgement of a drawing (shapeshaper.learning.judgement) on hand-made pairs: the right
line within the stated bounds is judged right; CPs right (Eq. 7 >= S_TG) but the line 5 mm or more
away is judged wrong; types at a catastrophe's boundary do not flip it; the ``compare`` command."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.cli import main
from shapeshaper.ct import analyze, score
from shapeshaper.learning.judgement import JudgementConfig, judge, judge_drawings, stroke_events

S_TG = config.S_TG
X = np.linspace(0.0, 90.0, 451)


def sine(amplitude=20.0, x=X):
    return np.column_stack([x, amplitude * np.sin(x / 90.0 * 2 * np.pi)])


def arc(height=25.0, n=301, width=80.0):
    x = np.linspace(0.0, width, n)
    return np.column_stack([x, height * np.sin(np.pi * x / width)])


def eq7(a, b):
    return score(analyze(a, units="mm"), analyze(b, units="mm"))


def test_a_drawing_on_the_demonstration_is_judged_perfect():
    j = judge_drawings([sine()], [sine()])
    assert j.value == pytest.approx(1.0) and j.cp_agreement == 1.0 and j.worst_mm == pytest.approx(0.0)


@pytest.mark.parametrize("make", [
    lambda: [sine() + [0.0, 1.0]],  # 1 mm off everywhere
    lambda: [sine(20.0 - 3.0)],  # bows 3 mm shallower (worst 3 mm, mean 1.4 mm)
    lambda: [sine() + np.column_stack([np.zeros(len(X)), 1.2 * np.sin(X / 3.0)])],  # a 1.2 mm tremor
    lambda: [sine() + np.column_stack([np.zeros(len(X)), 5.0 * np.exp(-((X - 60.0) / 4.0) ** 2)])],  # a kink 3.9 mm off
], ids=["offset-1mm", "bow-3mm", "tremor-1.2mm", "kink-3.9mm"])
def test_the_right_line_within_the_bounds_is_judged_right(make):
    """Within 1.5 mm mean and 4 mm worst of the demonstration: judgement >= S_TG."""
    cand = make()
    j = judge_drawings([sine()], cand)
    assert j.mean_mm <= 1.5 and j.worst_mm <= 4.0
    assert j.value >= S_TG, j


def bowed_s():
    """An S whose middle, between its two bumps, bows 8 mm sideways (x only: no new extremum)."""
    u = np.linspace(0.0, 1.0, 451)
    y = 20.0 * np.sin(2 * np.pi * u)
    x = 90.0 * u
    i1, i2 = int(np.argmax(y)), int(np.argmin(y))
    mid = slice(i1, i2 + 1)
    x[mid] += 8.0 * np.sin(np.pi * (u[mid] - u[i1]) / (u[i2] - u[i1]))
    return np.column_stack([x, y])


def _chord_between_extrema(p):
    """The S's middle curve, between its two bumps, replaced by its chord."""
    q = p.copy()
    i1, i2 = int(np.argmax(q[:, 1])), int(np.argmin(q[:, 1]))
    q[i1: i2 + 1] = np.linspace(q[i1], q[i2], i2 - i1 + 1)
    return q


def _flattened_arc(p, height=25.0, width=80.0):
    """The same apex and ends, a flatter bow: y = h (1 - |2x/w - 1|^4)."""
    x = p[:, 0]
    return np.column_stack([x, height * (1.0 - np.abs(2 * x / width - 1.0) ** 4)])


def _skewed_arc(p, height=25.0, width=80.0, shift=0.15):
    """Ends and apex kept, the bow leaning to one side (a time warp of x inside the sine)."""
    u = p[:, 0] / width
    warped = u + shift * np.sin(2 * np.pi * u)
    return np.column_stack([p[:, 0], height * np.sin(np.pi * warped)])


@pytest.mark.parametrize("template, make", [
    (bowed_s, _chord_between_extrema),
    (lambda: arc(), lambda t: _flattened_arc(t)),
    (lambda: arc(), lambda t: _skewed_arc(t)),
], ids=["chord-between-extrema", "flattened-bow", "skewed-bow"])
def test_right_cps_on_a_stray_line_are_judged_wrong(template, make):
    """The CPs where the demonstration has them (Eq. 7 >= S_TG) and the line 5 mm or more away:
    Eq. 7 calls it right, the judgement does not."""
    t = template()
    c = make(t)
    assert eq7([t], [c]) >= S_TG
    j = judge_drawings([t], [c])
    assert j.worst_mm >= 5.0
    assert j.value < S_TG, j


def test_corners_rounded_off_are_judged_wrong():
    """A sharp V (E C E: the pen stops at its tip) drawn with the tip rounded 6 mm off."""
    n = 200
    v = np.vstack([np.column_stack([np.linspace(0, 30, n), np.linspace(50, 0, n)]),
                   np.column_stack([np.linspace(30, 60, n), np.linspace(0, 50, n)])[1:]])
    x = v[:, 0]
    rounded = np.column_stack([x, np.sqrt((50 * np.abs(x - 30) / 30) ** 2 + 8.0**2) - 8.0 + 0.0])
    j = judge_drawings([v], [rounded])
    assert j.worst_mm >= 5.0 and j.value < S_TG


def test_the_line_agreement_is_s_tg_exactly_at_the_tolerances():
    cfg = JudgementConfig()
    x = np.linspace(0, 100, 1001)
    t = np.column_stack([x, np.zeros_like(x)])
    bump = np.column_stack([x, cfg.worst_mm * np.clip(1 - np.abs(x - 50) / 2.0, 0, 1)])  # a 4 mm wide tent
    j = judge_drawings([t], [bump], cfg)
    assert j.worst_mm == pytest.approx(cfg.worst_mm, abs=1e-6) and j.mean_mm < cfg.mean_mm
    assert j.line_agreement == pytest.approx(S_TG, abs=1e-6)
    shifted = judge_drawings([t], [t + [0.0, cfg.mean_mm]], cfg)  # mean at its tolerance, worst below its
    assert shifted.line_agreement == pytest.approx(S_TG, abs=1e-6)


# -- types at a boundary -----------------------------------------------------------------------

def test_a_short_stroke_and_a_dot_are_the_same_structure():
    """Beside a 60 mm line, an 8 mm stroke is read as a dot (D), a 12 mm one as a stroke (E E):
    across that boundary the structure is the same and the line within the bounds."""
    line = np.column_stack([np.linspace(0, 60, 300), np.zeros(300)])
    dab = np.column_stack([np.linspace(31, 39, 40), np.full(40, 20.0)])
    short = np.column_stack([np.linspace(29, 41, 40), np.full(40, 20.0)])
    gt, gc = analyze([line, dab], units="mm"), analyze([line, short], units="mm")
    assert "D" in gt.types and "D" not in gc.types  # the boundary is crossed
    j = judge(gt, [line, dab], gc, [line, short])
    assert j.cp_agreement == 1.0 and j.value >= S_TG


@pytest.mark.parametrize("end_y", [3.0, -3.0], ids=["stops-short", "overshoots"])
def test_a_stroke_ending_on_a_line_or_just_beside_it_is_the_same_structure(end_y):
    """A T (a stroke ending on a 30 mm line) against the stroke stopping 3 mm short (E) or
    crossing 3 mm over (X): same structure, line within the bounds."""
    bar = np.column_stack([np.linspace(0, 30, 300), np.zeros(300)])
    stem = np.column_stack([np.full(150, 15.0), np.linspace(20, 0, 150)])
    stem2 = np.column_stack([np.full(150, 15.0), np.linspace(20, end_y, 150)])
    gt, gc = analyze([bar, stem], units="mm"), analyze([bar, stem2], units="mm")
    assert "T" in gt.types and "T" not in gc.types
    j = judge(gt, [bar, stem], gc, [bar, stem2])
    assert j.cp_agreement == 1.0 and j.value >= S_TG


def test_a_shallow_bump_or_none_is_the_same_structure():
    """A 3.5 mm bump on an 80 mm line is a B; a 3 mm one is not, nor is a straight line 3.5 mm
    below its top: across that boundary the structure is the same."""
    x = np.linspace(0, 80, 400)
    bumpy = np.column_stack([x, 3.5 * np.exp(-((x - 40) / 8) ** 2)])
    flat = np.column_stack([x, 3.0 * np.exp(-((x - 40) / 8) ** 2)])
    gt, gc = analyze([bumpy], units="mm"), analyze([flat], units="mm")
    assert gt.types != gc.types  # the bump is there for the analysis, not in the candidate
    j = judge(gt, [bumpy], gc, [flat])
    assert j.cp_agreement == 1.0 and j.value >= S_TG


def test_a_crossing_that_is_not_there_costs_structure():
    """Two strokes apart vs crossing in their middles: a stable difference (X), not an unfolding."""
    a = np.column_stack([np.linspace(0, 60, 300), np.zeros(300)])
    b = np.column_stack([np.full(300, 30.0), np.linspace(-20, 20, 300)])
    b_apart = np.column_stack([np.full(300, 80.0), np.linspace(-20, 20, 300)])
    j = judge_drawings([a, b_apart], [a, b])
    assert j.cp_agreement < 1.0


# -- order, direction, strokes ----------------------------------------------------------------

def test_a_stroke_drawn_backwards_is_judged_wrong():
    j = judge_drawings([sine()], [sine()[::-1]])
    assert j.value < S_TG


def test_a_missing_stroke_is_judged_wrong():
    a = np.column_stack([np.linspace(0, 60, 300), np.zeros(300)])
    b = np.column_stack([np.full(300, 30.0), np.linspace(40, 5, 300)])
    j = judge_drawings([a, b], [a])
    assert j.value < S_TG and j.line_agreement == 0.0


def test_strokes_in_the_wrong_order_are_judged_wrong():
    a = np.column_stack([np.linspace(0, 60, 300), np.zeros(300)])
    b = np.column_stack([np.full(300, 30.0), np.linspace(40, 5, 300)])
    assert judge_drawings([a, b], [b, a]).value < S_TG


def test_every_visit_of_a_meeting_is_an_event_on_its_stroke():
    a = np.column_stack([np.linspace(0, 60, 301), np.zeros(301)])
    b = np.column_stack([np.full(301, 30.0), np.linspace(-20, 20, 301)])
    g = analyze([a, b], units="mm")
    ev = stroke_events(g, [301, 301])
    assert [e.role for e in ev[0]] == ["end", "meet", "end"]
    assert [e.role for e in ev[1]] == ["end", "meet", "end"]


def test_bad_tolerances_are_refused():
    from shapeshaper.errors import InvalidArgumentError

    with pytest.raises(InvalidArgumentError, match="worst_mm"):
        JudgementConfig(worst_mm=0.0)


# -- shapeshaper compare ------------------------------------------------------------------------

def _write(path, strokes):
    path.write_text(json.dumps({"units": "mm", "strokes": [np.asarray(s).tolist() for s in strokes]}))
    return str(path)


def test_compare_prints_eq7_the_judgement_and_the_matches(tmp_path, capsys):
    demo = _write(tmp_path / "demo.json", [arc()])
    drawing = _write(tmp_path / "drawing.json", [_flattened_arc(arc())])
    assert main(["compare", demo, drawing, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"eq7", "judgement", "matches"}
    j = judge_drawings([arc()], [_flattened_arc(arc())])
    assert out["eq7"] == pytest.approx(j.eq7) and out["judgement"] == pytest.approx(j.value)
    assert out["eq7"] >= S_TG > out["judgement"]
    assert [m["template"]["type"] for m in out["matches"] if m["template"]] == list(analyze([arc()]).types)
    assert main(["compare", demo, drawing]) == 0
    text = capsys.readouterr().out
    assert text.startswith("eq7 ") and "judgement" in text


@pytest.mark.parametrize("bad", ["missing", "nan", "px"])
def test_compare_refuses_bad_input_with_one_line(tmp_path, capsys, bad):
    demo = _write(tmp_path / "demo.json", [arc()])
    other = tmp_path / "other.json"
    if bad == "nan":
        other.write_text('{"strokes": [[[0, 0], [NaN, 1]]]}')
    elif bad == "px":
        other.write_text('{"units": "px", "strokes": [[[0, 0], [10, 1]]]}')
    assert main(["compare", demo, str(other)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("shapeshaper: error: ")
