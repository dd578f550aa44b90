"""The SVG reader (shapeshaper.shapes.svg): what is drawn (visibly stroked elements), where
(units, viewBox, nested transforms, <use>), and what is refused; positions are compared against
coordinates computed by hand from the documents."""

import numpy as np
import pytest

from shapeshaper.errors import InvalidTraceError
from shapeshaper.shapes.svg import load_svg, svg_trace

# 1 user unit = 1 mm, stroked on the root as icon sets and line drawings do
MM = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100" stroke="black">'
      '{}</svg>')
PX_MM = 25.4 / 96.0


def _near(stroke: np.ndarray, point, tol: float = 1e-6) -> bool:
    return bool(np.min(np.linalg.norm(stroke - np.asarray(point, float), axis=1)) < tol)


def _ends(stroke: np.ndarray):
    return stroke[0], stroke[-1]


def test_lines_in_mm_with_y_flipped():
    tr = svg_trace(MM.format('<path d="M 10 20 L 40 60"/>'))
    s = tr.strokes[0]
    assert np.allclose(s[0], [10, -20]) and np.allclose(s[-1], [40, -60])
    assert np.max(np.linalg.norm(np.diff(s, axis=0), axis=1)) <= 0.5 + 1e-9


def test_relative_commands_h_v_z_and_subpaths():
    tr = svg_trace(MM.format('<path d="m10 10 h20 v20 h-20 z M50 50 l10 0 10 10"/>'))
    a, b = tr.strokes
    assert np.allclose(a[0], [10, -10]) and np.allclose(a[-1], [10, -10])
    for c in [[30, -10], [30, -30], [10, -30]]:
        assert _near(a, c)
    assert np.allclose(b[-1], [70, -60])  # implicit line-to after the move


def test_cubic_quadratic_and_compact_arc_flags():
    s = svg_trace(MM.format('<path d="M0 0 C 0 30 30 30 30 0"/>')).strokes[0]
    # the cubic's midpoint is (c0 + 3c1 + 3c2 + c3)/8 = (15, 22.5) (y flipped)
    assert _near(s, [15, -22.5], 0.3)
    q = svg_trace(MM.format('<path d="M0 0 Q 10 20 20 0 T 40 0"/>')).strokes[0]
    assert _near(q, [10, -10], 0.3)  # first quad's midpoint
    assert _near(q, [30, 10], 0.3)  # reflected control: below the axis in SVG
    # flags written without separators (minified files): "0 01" is large-arc 0, sweep 0, then x 1
    a = svg_trace(MM.format('<path d="M 10 50 a20 20 0 0120 0"/>')).strokes[0]
    b = svg_trace(MM.format('<path d="M 10 50 a20 20 0 0 1 20 0"/>')).strokes[0]
    assert np.allclose(a, b)


def test_arc_is_a_half_circle():
    s = svg_trace(MM.format('<path d="M 10 50 A 20 20 0 0 1 50 50"/>')).strokes[0]
    r = np.linalg.norm(s - [30, -50], axis=1)
    assert np.allclose(r, 20.0, atol=0.05)
    # sweep-flag 1 turns clockwise on screen (SVG y down): over the top, SVG y = 30 -> -30 here
    assert np.isclose(s[:, 1].max(), -30.0, atol=0.05) and np.isclose(s[:, 1].min(), -50.0, atol=1e-9)
    assert np.max(np.linalg.norm(np.diff(s, axis=0), axis=1)) <= 0.5 + 1e-9


def test_nested_transforms_compose_down_the_tree():
    tr = svg_trace(MM.format('<g transform="translate(10 10)"><line x1="0" y1="0" x2="10" y2="0" '
                             'transform="scale(2)"/></g>'))
    assert np.allclose(_ends(tr.strokes[0]), [[10, -10], [30, -10]])
    # translate(10,5) rotate(90) maps (1, 0) to (10, 6); a group's scale(2) around it doubles that
    tr = svg_trace(MM.format('<g transform="scale(2)"><g transform="translate(10,5) rotate(90)">'
                             '<line x1="0" y1="0" x2="1" y2="0"/></g></g>'))
    assert np.allclose(_ends(tr.strokes[0]), [[20, -10], [20, -12]])


def test_shape_elements_and_inch_units():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" width="2in" height="2in" viewBox="0 0 200 200" stroke="red">'
           '<circle cx="100" cy="100" r="50"/><rect x="10" y="10" width="20" height="30"/>'
           '<polyline points="0,0 10,10 20,0"/><defs><path d="M0 0 L 1 1"/></defs>'
           '<ellipse cx="50" cy="50" rx="20" ry="10"/><polygon points="0 0 10 0 10 10"/></svg>')
    tr = svg_trace(doc)
    assert len(tr.strokes) == 5  # nothing drawn from <defs>
    k = 50.8 / 200  # mm per user unit
    r = np.linalg.norm(tr.strokes[0] - np.array([100, -100]) * k, axis=1)
    assert np.allclose(r, 50 * k, atol=1e-6)
    for c in [[10, -10], [30, -10], [30, -40], [10, -40]]:
        assert _near(tr.strokes[1], np.array(c) * k)
    e = tr.strokes[3] / k - [50, -50]
    assert np.allclose((e[:, 0] / 20) ** 2 + (e[:, 1] / 10) ** 2, 1.0, atol=1e-6)
    assert np.allclose(tr.strokes[4][0], tr.strokes[4][-1])  # a polygon closes


def test_rounded_rect_corners_are_arcs():
    s = svg_trace(MM.format('<rect x="0" y="0" width="20" height="10" rx="2"/>')).strokes[0]
    assert not _near(s, [0, 0], 0.5)  # the corner is cut
    corner = s[(s[:, 0] < 2) & (s[:, 1] > -2)]
    assert len(corner) and np.allclose(np.linalg.norm(corner - [2, -2], axis=1), 2.0, atol=1e-6)


def test_px_default_unit_and_icon_size():
    tr = svg_trace('<svg xmlns="http://www.w3.org/2000/svg"><line stroke="black" x1="0" y1="0" x2="96" y2="0"/></svg>')
    assert np.isclose(tr.strokes[0][-1][0], 25.4)
    # a 24 px icon at width="24" is 24 / 96 in = 6.35 mm
    icon = ('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24" stroke="black">'
            '<path d="M0 0 L24 0"/></svg>')
    assert np.isclose(svg_trace(icon).strokes[0][-1][0], 6.35)


def test_width_in_mm_with_a_viewbox_scales_and_height_follows_the_aspect_ratio():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" width="50mm" viewBox="0 0 24 24" stroke="black">'
           '<path d="M12 0 L12 24 M0 12 L24 12"/></svg>')
    a, b = svg_trace(doc).strokes
    assert np.allclose(_ends(a), [[25, 0], [25, -50]]) and np.allclose(_ends(b), [[0, -25], [50, -25]])
    cm = svg_trace(doc.replace('width="50mm"', 'width="5cm"')).strokes[0]
    assert np.allclose(_ends(cm), [[25, 0], [25, -50]])
    # a viewBox with an origin: user point (x0, y0) is the corner
    off = svg_trace(doc.replace('viewBox="0 0 24 24"', 'viewBox="12 0 24 24"')).strokes[0]
    assert np.allclose(_ends(off), [[0, 0], [0, -50]])


def test_units_on_the_root_pt_pc():
    for width, mm in (("72pt", 25.4), ("6pc", 25.4), ("1in", 25.4), ("96px", 25.4), ("96", 25.4)):
        doc = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" viewBox="0 0 10 10" stroke="black">'
               '<line x2="10"/></svg>')
        assert np.isclose(svg_trace(doc).strokes[0][-1][0], mm), width


def test_icon_set_bounding_box_path_is_not_drawn():
    """A 24x24 stroke icon as icon sets ship it: the invisible bounding-box path first, the
    stroke set once on the root with currentColor, fill none; exactly its visible strokes."""
    icon = ('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24" fill="none" '
            'stroke="currentColor" stroke-width="2" stroke-linecap="round" stroke-linejoin="round">'
            '<path stroke="none" d="M0 0h24v24H0z" fill="none"/><path d="M12 5l0 14"/><path d="M5 12l14 0"/></svg>')
    tr = svg_trace(icon)
    assert len(tr.strokes) == 2
    assert np.allclose(_ends(tr.strokes[0]), np.array([[12, -5], [12, -19]]) * PX_MM)
    assert np.allclose(_ends(tr.strokes[1]), np.array([[5, -12], [19, -12]]) * PX_MM)


def test_display_none_visibility_and_opacity_hide():
    doc = MM.format('<g display="none"><line x2="10"/></g>'
                    '<line x2="10" visibility="hidden"/>'
                    '<g visibility="hidden"><line x2="10"/><line y1="5" x2="10" y2="5" visibility="visible"/></g>'
                    '<g opacity="0"><line x2="10" opacity="1"/></g>'
                    '<line x2="10" stroke-opacity="0"/><line x2="10" stroke-width="0"/>'
                    '<line x2="10" stroke="transparent"/><line x2="10" style="display:none"/>'
                    '<line y1="7" x2="10" y2="7"/>')
    tr = svg_trace(doc)
    assert len(tr.strokes) == 2  # the visible="visible" child of a hidden group, and the last line
    assert np.allclose(_ends(tr.strokes[0]), [[0, -5], [10, -5]])
    assert np.allclose(_ends(tr.strokes[1]), [[0, -7], [10, -7]])


def test_stroke_is_inherited_and_overridden():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" viewBox="0 0 100 100">'
           '<line x2="10"/>'  # no stroke anywhere: a renderer draws nothing
           '<g stroke="black"><line y1="1" x2="10" y2="1"/><line y1="2" x2="10" y2="2" stroke="none"/>'
           '<g stroke="none"><line y1="3" x2="10" y2="3" stroke="blue"/></g></g></svg>')
    tr = svg_trace(doc)
    assert len(tr.strokes) == 2 and np.allclose([s[0][1] for s in tr.strokes], [-1.0, -3.0])


def test_css_style_attribute_and_style_rules():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" viewBox="0 0 100 100">'
           '<style>.ink { stroke: #000 } line { stroke-width: 2 } #ghost { visibility: hidden }</style>'
           '<line class="ink" y1="1" x2="10" y2="1"/>'
           '<line y1="2" x2="10" y2="2"/>'  # the element rule gives width, not a stroke
           '<line style="stroke: red" y1="3" x2="10" y2="3"/>'
           '<line class="ink" style="stroke:none" y1="4" x2="10" y2="4"/>'  # style attribute wins
           '<line class="ink" id="ghost" y1="5" x2="10" y2="5"/>'
           '<g style="stroke:green"><path d="M0 6 L10 6"/></g></svg>')
    tr = svg_trace(doc)
    assert len(tr.strokes) == 3 and np.allclose([s[0][1] for s in tr.strokes], [-1.0, -3.0, -6.0])


def test_use_of_a_symbol_and_a_group_in_defs():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="100mm" '
           'viewBox="0 0 100 100" stroke="black">'
           '<defs><symbol id="dash"><line x1="0" y1="0" x2="10" y2="0"/></symbol>'
           '<g id="tick"><line x1="0" y1="0" x2="0" y2="5"/></g></defs>'
           '<use href="#dash" x="20" y="30"/>'
           '<use xlink:href="#tick" transform="translate(50 60) scale(2)"/>'
           '<symbol id="never"><line x2="99"/></symbol></svg>')  # a symbol outside <defs> is not drawn either
    a, b = svg_trace(doc).strokes
    assert np.allclose(_ends(a), [[20, -30], [30, -30]])
    assert np.allclose(_ends(b), [[50, -60], [50, -70]])


def test_use_inherits_from_the_use_not_from_the_definition():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" viewBox="0 0 100 100">'
           '<defs><line id="l" x2="10"/></defs><use href="#l" stroke="black"/><use href="#l" y="3"/></svg>')
    (s,) = svg_trace(doc).strokes
    assert np.allclose(_ends(s), [[0, 0], [10, 0]])


def test_text_beside_lines_is_skipped_and_text_alone_refused():
    tr = svg_trace(MM.format('<line x2="10"/><text x="5" y="5">1</text>'))
    assert len(tr.strokes) == 1
    with pytest.raises(InvalidTraceError, match="convert it to paths"):
        svg_trace(MM.format('<text x="5" y="5">S</text>'))


def test_fill_only_drawings_say_so():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 24 24">'
           '<path d="M2 2h20v20H2z"/><circle cx="12" cy="12" r="4"/><rect width="3" height="3"/></svg>')
    with pytest.raises(InvalidTraceError, match=r"3 elements are filled only \(stroke none\).*stroke=\"black\""):
        svg_trace(doc)


@pytest.mark.parametrize("doc,match", [
    ("not xml", "not a readable SVG"),
    ("<html/>", "not <svg>"),
    (MM.format('<path d="M 0 0 L 10"/>'), "needs 2 numbers"),
    (MM.format('<path d="M 0 0 L"/>'), "without its numbers"),
    (MM.format('<path d="10 10"/>'), "start with a command"),
    (MM.format('<path d="M 0 0 X 3"/>'), "bad character"),
    (MM.format('<path d="M10 10 L50 50 Z 0 3"/>'), "takes no numbers"),
    (MM.format('<path d="M0 0 A 5 5 0 2 1 9 0"/>'), "flags are 0 or 1"),
    (MM.format('<g transform="wobble(3)"/>'), "transform"),
    (MM.format('<g transform="rotate(1, 2)"><line x2="1"/></g>'), "rotate with 2 numbers"),
    (MM.format('<use href="#nowhere"/>'), "not in the file"),
    (MM.format('<g id="a"><use href="#a"/></g>'), "never end"),
    (MM.format(''), "no drawable paths"),
])
def test_refusals(doc, match):
    with pytest.raises(InvalidTraceError, match=match):
        svg_trace(doc)


def test_load_svg_file(tmp_path):
    p = tmp_path / "s.svg"
    p.write_text(MM.format('<path d="M0 0 L 30 30"/>'))
    tr = load_svg(p)
    assert tr.name == "s" and tr.units == "mm"
    with pytest.raises(InvalidTraceError, match="no such file"):
        load_svg(tmp_path / "missing.svg")




@pytest.mark.parametrize("code,n_strokes", [("05c0f", 3), ("05c71", 3)])
def test_kanjivg_characters_draw_their_strokes(code, n_strokes):
    """KanjiVG sets the stroke on a parent group's style and labels the strokes with <text>."""
    import importlib.metadata

    try:
        files = importlib.metadata.files("kanjivg") or []
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("kanjivg is not installed")
    path = next((f for f in files if str(f).endswith(f"kanji/{code}.svg")), None)
    if path is None:
        pytest.skip(f"kanjivg has no {code}.svg")
    tr = load_svg(path.locate())
    assert len(tr.strokes) == n_strokes
    if code == "05c0f":  # 小: its first stroke starts at (54.71, 18.37) px of a 109 px square
        assert np.allclose(tr.strokes[0][0], np.array([54.71, -18.37]) * PX_MM)
