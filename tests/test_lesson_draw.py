"""Seeing one's own drawing (:mod:`shapeshaper.lesson.seen_vs_plan`, :mod:`shapeshaper.lesson.draw`):
the strokes the eyes find on the paper are put in the order of the robot's plan, with no point
added; a drawing that fell short is diagnosed from what the eyes see against the plan, corrected,
and the drawing kept is the one the sheet, the scores and the files describe."""

from types import SimpleNamespace

import numpy as np

import shapeshaper.lesson.draw as draw_mod
from shapeshaper import config
from shapeshaper.lesson.seen_vs_plan import diagnose, order_like_plan, split_by_plan

Y = 0.32


def _world(x_mm, z_mm):
    x, z = np.asarray(x_mm, float), np.asarray(z_mm, float)
    return np.column_stack([x / 1000.0, np.full(len(x), Y), z / 1000.0])


def _program(*strokes_world):
    """A motor program drawing the given strokes (pen down) with pen-up moves between them."""
    p, down = [], []
    for s in strokes_world:
        p.append(s[0] + [0.0, -0.03, 0.0])  # approach above the start, pen up
        down.append(False)
        p.extend(s)
        down.extend([True] * len(s))
    return SimpleNamespace(p_tip_world=np.array(p), pen_down=np.array(down))


X = np.linspace(0.0, 40.0, 161)
LINE = _world(X, np.zeros_like(X))
ARC_X = np.linspace(5.0, 30.0, 101)
ARC = _world(ARC_X, -0.8 + 0.08 * (ARC_X - 17.5) ** 2 * (np.abs(ARC_X - 17.5) > 7.5))  # runs along the line 10-25


def _length_mm(s):
    return float(np.sum(np.linalg.norm(np.diff(s[:, [0, 2]], axis=0), axis=1))) * 1000.0


def _points_seen(out, seen) -> bool:
    """Whether every point of the ordered strokes is one of the seen points."""
    pts = np.concatenate(seen)
    return all(np.min(np.linalg.norm(pts[None] - s[:, None], axis=2), axis=1).max() < 1e-12 for s in out)


def test_pieces_of_a_stroke_inside_another_line_stay_apart_with_no_point_added():
    prog = _program(LINE, ARC)
    # the eyes see the line's two ends apart; the fused stretch went to the arc's skeleton
    seen = [ARC, LINE[X <= 10.0][::-1], LINE[X >= 25.0]]
    out = order_like_plan(seen, prog)
    assert len(out) == 3
    assert np.allclose(out[0], LINE[X <= 10.0]) and np.allclose(out[1], LINE[X >= 25.0])  # the plan's order,
    assert np.allclose(out[2], ARC)  # and its direction
    assert _points_seen(out, seen)
    assert sum(len(s) for s in out) == sum(len(s) for s in seen)


def test_pieces_of_a_stroke_that_meet_end_to_start_are_one_stroke_of_the_seen_points():
    # a crossing's blur cut the line's skeleton 1 mm apart: one stroke, the seen points only
    seen = [LINE[X >= 21.0], LINE[X <= 20.0]]
    out = order_like_plan(seen, _program(LINE))
    assert len(out) == 1 and np.allclose(out[0], np.vstack([LINE[X <= 20.0], LINE[X >= 21.0]]))
    assert _points_seen(out, seen)


def test_pieces_with_no_ink_between_them_stay_apart():
    prog = _program(LINE, ARC)
    far_arc = ARC + [0.0, 0.0, 0.010]  # 10 mm away: nothing seen between the line's pieces
    seen = [LINE[X <= 10.0], LINE[X >= 25.0], far_arc]
    out = order_like_plan(seen, _program(LINE, far_arc))
    assert len(out) == 3 and np.allclose(out[0], LINE[X <= 10.0]) and np.allclose(out[1], LINE[X >= 25.0])
    assert len(order_like_plan(seen, prog)) == 3


def _slow_dwell_program(stroke_world, n_dwell=400):
    """The plan of one stroke that dwells at its end (many samples there, as a slow ending has)."""
    return _program(np.vstack([stroke_world, np.repeat(stroke_world[-1:], n_dwell, axis=0)]))


def test_a_break_in_the_seen_ink_asks_for_a_deeper_press():
    program = _program(LINE)
    seen = [LINE[X <= 15.0], LINE[X >= 22.0]]  # 7 mm of 40 with no ink
    assert diagnose(program, seen) == "press"
    assert diagnose(program, []) == "press"


def test_ink_beside_the_plan_and_short_ends_ask_for_slower_drawing():
    # the skeleton stops ~2 mm short of both ends and runs 2.5 mm beside the plan; the plan
    # dwells at its end (hundreds of samples): no ink is missing, the ink strayed
    inner = (X >= 2.0) & (X <= 38.0)
    beside = _world(X[inner], np.full(inner.sum(), 2.5))
    assert diagnose(_slow_dwell_program(LINE), [beside]) == "slow"


def test_a_missed_stroke_end_longer_than_the_skeleton_shortening_asks_for_a_deeper_press():
    program = _program(LINE)
    # 4 mm short of one end: 1.5 mm beyond the skeleton's shortening, under 5 % of 40 mm
    assert diagnose(program, [LINE[X <= 36.0]]) == "slow"
    assert diagnose(program, [LINE[X >= 6.0]]) == "press"  # 6 mm missed at the start: 3.5 mm beyond


def test_a_seen_angle_of_two_planned_strokes_is_cut_at_its_corner():
    # two strokes meeting at (20, 15): in the picture one connected line, one skeleton through it
    t = np.linspace(0.0, 1.0, 81)
    up = _world(20.0 * t, 15.0 * t)
    down = _world(20.0 + 20.0 * t, 15.0 - 15.0 * t)
    seen = np.vstack([up, down[1:]])
    pieces = split_by_plan(seen, [p[:, [0, 2]] for p in (up, down)])
    assert len(pieces) == 2
    for piece, ref in zip(pieces, (up, down)):
        assert np.allclose(piece[[0, -1]][:, [0, 2]], ref[[0, -1]][:, [0, 2]], atol=0.0006)
    ordered = order_like_plan([seen], _program(up, down))
    assert [len(s) for s in ordered] == [len(p) for p in pieces]


def test_a_seen_stroke_is_not_cut_where_it_crosses_or_runs_along_another():
    vertical = _world(np.full(81, 20.0), np.linspace(-20.0, 20.0, 81))
    planned = [LINE[:, [0, 2]], vertical[:, [0, 2]]]
    assert len(split_by_plan(LINE, planned)) == 1  # through the crossing at (20, 0)
    # the arc runs within a line's width of the line over 10-25 mm: it stays the arc's
    assert len(split_by_plan(ARC, [LINE[:, [0, 2]], ARC[:, [0, 2]]])) == 1


INK_RECORD = LINE + [0.0, 0.0, 0.0005]
FAKE_CMG = SimpleNamespace(plane=None, strokes_world=())
"""What draw() reads of a CMG when its scoring is faked."""  # the contact record, 0.5 mm off the line the eyes see


def _fake_drawings(monkeypatch, seen_scores, seen_judgements=None):
    """draw() with the room replaced: each drawing is seen (on the plan) at the next of
    ``seen_scores`` (Eq. 7) and judged at the next of ``seen_judgements`` (default: -1, so that
    Eq. 7 decides); the ink record always scores 0.95."""
    scores = iter(seen_scores)
    judged = iter(seen_judgements or [-1.0] * len(seen_scores))
    calls = []

    def judgement(meant_mm, strokes, plane):
        return -1.0 if np.allclose(strokes[0], INK_RECORD) else next(judged)

    def draw_once(room, program, *, speed_factor=1.0, press_extra_m=0.0, on_step=None, paper=None):
        calls.append((speed_factor, press_extra_m))
        return SimpleNamespace(), SimpleNamespace(strokes_world=[INK_RECORD])

    def score(cmg, strokes):
        is_record = np.allclose(strokes[0], INK_RECORD)
        return (0.95 if is_record else next(scores)), ("E", "E")

    monkeypatch.setattr(draw_mod, "draw_once", draw_once)
    monkeypatch.setattr(draw_mod, "_look", lambda room, ink, calib, cmg, *a: (SimpleNamespace(strokes_world=[LINE]),
                                                                               None, None, None))
    monkeypatch.setattr(draw_mod, "_evaluate", lambda *a, **k: {})
    monkeypatch.setattr(draw_mod, "_score", score)
    monkeypatch.setattr(draw_mod, "ink_judgement", judgement)
    monkeypatch.setattr(draw_mod, "_meant_mm", lambda cmg, offsets_mm=(): [])
    return calls


def test_corrections_stop_when_one_did_not_help(monkeypatch):
    program = _program(LINE)
    calls = _fake_drawings(monkeypatch, [0.60, 0.605, 0.9])
    r = draw_mod.draw(None, program, FAKE_CMG, None, None, None, mental_score=0.99)
    assert len(calls) == 2 and r.kept_attempt == 2 and r.drawings_made == 2 and len(r.corrections) == 1
    assert r.visual_score == 0.605  # the best drawing the eyes saw
    assert [(a.attempt, a.kept, a.visual_score) for a in r.every_attempt] == [(1, False, 0.60), (2, True, 0.605)]
    assert r.every_attempt[0].correction is None and r.every_attempt[1].correction == r.corrections[0]


def test_corrections_go_on_while_they_help_and_stop_at_s_tg(monkeypatch):
    program = _program(LINE)
    calls = _fake_drawings(monkeypatch, [0.60, 0.70, 0.80])
    r = draw_mod.draw(None, program, FAKE_CMG, None, None, None, mental_score=0.99)
    assert len(calls) == 3 and r.visual_score == 0.80
    assert [c[0] for c in calls] == [1.0, draw_mod.SLOW_FACTOR, draw_mod.SLOW_FACTOR**2]  # ink on the plan: slower
    calls = _fake_drawings(monkeypatch, [0.60, config.S_TG + 0.01, 0.99])
    r = draw_mod.draw(None, program, FAKE_CMG, None, None, None, mental_score=0.99)
    assert len(calls) == 2 and r.visual_score == config.S_TG + 0.01


def test_corrections_stop_when_the_judgement_of_the_seen_drawing_reaches_s_tg(monkeypatch):
    """The robot's self-evaluation is the better of Eq. 7 and its judgement of what its eyes see:
    a drawing judged right is not redrawn although Eq. 7 calls it short (a CP at a type boundary)."""
    program = _program(LINE)
    calls = _fake_drawings(monkeypatch, [0.60, 0.60, 0.60], [config.S_TG + 0.05, 0.99, 0.99])
    r = draw_mod.draw(None, program, FAKE_CMG, None, None, None, mental_score=0.99)
    assert len(calls) == 1 and r.kept_attempt == 1 and r.drawings_made == 1
    assert r.visual_judgement == config.S_TG + 0.05
    calls = _fake_drawings(monkeypatch, [0.60, 0.70, 0.80], [0.5, 0.5, 0.5])  # both short: corrected
    r = draw_mod.draw(None, program, FAKE_CMG, None, None, None, mental_score=0.99)
    assert len(calls) == 3


def test_the_drawing_kept_is_the_sheet_the_files_and_the_eyes_show(monkeypatch, room, tmp_path):
    """draw() corrects once, the second attempt is seen worse, the first is kept: ``ink.png``'s dark
    texels lie along ``ink.json``'s strokes (the first attempt's line, 20 mm above the sheet's
    centre) and none where the second attempt's line was (20 mm below); the scores and corrections
    are the first attempt's; each look saw its own attempt's sheet, and the kept one is on the board
    at the end."""
    import cv2

    from shapeshaper.goal import PaperPlane
    from shapeshaper.lesson.teach import write_outputs
    from shapeshaper.shapes.placement import Placement
    from shapeshaper.shapes.trace_io import load_trace
    from shapeshaper.vision import ink_view
    from shapeshaper.world import layout
    from shapeshaper.world.ink import Ink

    centre = layout.DRAWING_AREA_CENTER_WORLD  # the sheet's centre at rest
    x = np.linspace(-30.0, 30.0, 121)
    lines_mm = [np.column_stack([x, np.full_like(x, 20.0)]), np.column_stack([x, np.full_like(x, -20.0)])]
    inks, looked = [], []

    def draw_once(room_, program, *, speed_factor=1.0, press_extra_m=0.0, on_step=None, paper=None):
        room_.reset()
        ink = Ink(room_.model)
        xy = lines_mm[len(inks)]
        ink.add_stroke(xy)
        ink.strokes_world[-1] = ink.paper_mm_to_world(room_.data, xy)  # as a brush would have left it
        inks.append(ink)
        return SimpleNamespace(), ink

    def see_ink(left, right, *a, **k):  # the eyes see this attempt's line, every other point
        looked.append(left)
        return SimpleNamespace(strokes_world=[inks[-1].strokes_world[-1][::2]])

    def score(cmg, strokes):
        first = float(np.mean(strokes[0][:, 2])) > centre[2]
        seen = len(strokes[0]) < len(x)
        return ((0.60 if first else 0.50) if seen else (0.95 if first else 0.90)), ("E", "E")

    def judgement(meant_mm, strokes, plane):
        seen = len(strokes[0]) < len(x)
        return -1.0 if seen else (0.91 if float(np.mean(strokes[0][:, 2])) > centre[2] else 0.81)

    monkeypatch.setattr(draw_mod, "draw_once", draw_once)
    monkeypatch.setattr(ink_view, "see_ink", see_ink)
    monkeypatch.setattr(draw_mod, "_evaluate", lambda *a, **k: {"ink_strokes": 1})
    monkeypatch.setattr(draw_mod, "_score", score)
    monkeypatch.setattr(draw_mod, "ink_judgement", judgement)
    monkeypatch.setattr(draw_mod, "_meant_mm", lambda cmg, offsets_mm=(): [])
    plane = PaperPlane(np.array(centre, float), np.array([0.0, 1.0, 0.0]))
    cmg = SimpleNamespace(plane=plane, strokes_world=())
    calib = SimpleNamespace(left=None, right=None, meta={})  # no touch calibration
    program = _program(*[_world(1000 * centre[0] + s[:, 0], 1000 * centre[2] + s[:, 1]) for s in lines_mm[:1]])
    from shapeshaper.lesson.look import LookConfig

    # the single home view (the see_ink above stands in for it)
    r = draw_mod.draw(room, program, cmg, None, None, calib, mental_score=0.99, look_config=LookConfig(closer=False))

    assert len(inks) == 2 and r.ink is inks[0]
    assert r.kept_attempt == 1 and r.corrections == () and r.drawings_made == 2
    assert (r.ink_score, r.visual_score, r.ink_judgement) == (0.95, 0.60, 0.91)
    assert [(a.kept, a.visual_score, a.ink_score) for a in r.every_attempt] == [(True, 0.60, 0.95), (False, 0.50, 0.90)]
    assert r.every_attempt[1].correction is not None
    # each look saw its own sheet; at the end the kept one is on the board, in the eyes' view too
    assert len(looked) == 2 and not np.array_equal(looked[0], looked[1])
    assert r.left is looked[0]
    assert np.array_equal(room.render_pair()[0], looked[0])

    demo = SimpleNamespace(frames_left=np.zeros((1, 240, 320, 3), np.uint8),
                           frames_right=np.zeros((1, 240, 320, 3), np.uint8), rate_hz=10.0,
                           placement=Placement(center_m=(float(centre[0]), float(centre[2])), scale=1.0))
    summary = SimpleNamespace(demonstration=demo, real=r, hands=None, shape="two lines", to_json=lambda: {})
    paths = write_outputs(summary, tmp_path)
    img = cv2.imread(paths["ink_png"])
    dark_r, dark_c = np.nonzero(img.astype(int).sum(axis=2) < 3 * 128)
    assert len(dark_r) > 0
    # ink.json (the shape's mm) -> paper mm -> texels, as the texture is laid out: 800 x 600
    # texels over 400 x 300 mm, row 0 at the top edge
    trace = load_trace(paths["ink_json"])
    p_world = np.concatenate([demo.placement.to_world(s) for s in trace.strokes])
    paper = 1000.0 * (p_world[:, [0, 2]] - centre[[0, 2]])
    col, row = (paper[:, 0] + 200.0) / 0.5 - 0.5, (150.0 - paper[:, 1]) / 0.5 - 0.5
    assert np.allclose(paper, lines_mm[0], atol=1e-6)  # ink.json: the kept line
    d_mm = 0.5 * np.min(np.hypot(dark_c[:, None] - col[None], dark_r[:, None] - row[None]), axis=1)
    assert d_mm.max() < r.ink.cfg.brush_width_mm / 2 + 0.5  # every dark texel on ink.json's line
    under = img[np.round(row).astype(int), np.round(col).astype(int)].astype(int).sum(axis=1)
    assert np.all(under < 3 * 128)  # and ink under every point of it
    row_discarded = (150.0 - lines_mm[1][0, 1]) / 0.5 - 0.5
    assert np.abs(dark_r - row_discarded).min() * 0.5 > 30.0  # nothing where the discarded line was
