import numpy as np
import pytest

from shapeshaper.errors import InvalidTraceError
from shapeshaper.shapes.svg import load_svg, parse_path, parse_transform, svg_trace

MM = '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100">{}</svg>'


def test_lines_in_mm_with_y_flipped():
    tr = svg_trace(MM.format('<path d="M 10 20 L 40 60"/>'))
    s = tr.strokes[0]
    assert np.allclose(s[0], [10, -20]) and np.allclose(s[-1], [40, -60])
    assert np.max(np.linalg.norm(np.diff(s, axis=0), axis=1)) <= 0.5 + 1e-9


def test_relative_commands_h_v_z_and_subpaths():
    tr = svg_trace(MM.format('<path d="m10 10 h20 v20 h-20 z M50 50 l10 0 10 10"/>'))
    a, b = tr.strokes
    assert np.allclose(a[0], [10, -10]) and np.allclose(a[-1], [10, -10])
    corners = [[30, -10], [30, -30], [10, -30]]
    for c in corners:
        assert np.min(np.linalg.norm(a - c, axis=1)) < 1e-9
    assert np.allclose(b[-1], [70, -60])  # implicit line-to after the move


def test_cubic_and_quadratic_bezier_points():
    tr = svg_trace(MM.format('<path d="M0 0 C 0 30 30 30 30 0"/>'))
    s = tr.strokes[0]
    # the cubic's midpoint is (c0 + 3c1 + 3c2 + c3)/8 = (15, 22.5) (y flipped)
    assert np.min(np.linalg.norm(s - [15, -22.5], axis=1)) < 0.3
    q = svg_trace(MM.format('<path d="M0 0 Q 10 20 20 0 T 40 0"/>')).strokes[0]
    assert np.min(np.linalg.norm(q - [10, -10], axis=1)) < 0.3  # first quad's midpoint
    assert np.min(np.linalg.norm(q - [30, 10], axis=1)) < 0.3  # reflected control: below the axis in SVG


def test_arc_is_a_half_circle():
    s = svg_trace(MM.format('<path d="M 10 50 A 20 20 0 0 1 50 50"/>')).strokes[0]
    r = np.linalg.norm(s - [30, -50], axis=1)
    assert np.allclose(r, 20.0, atol=0.05)
    # sweep-flag 1 turns clockwise on screen (SVG y down): over the top, SVG y = 30 -> -30 here
    assert np.isclose(s[:, 1].max(), -30.0, atol=0.05) and np.isclose(s[:, 1].min(), -50.0, atol=1e-9)


def test_transforms_compose_down_the_tree():
    M = parse_transform("translate(10,5) rotate(90)")
    assert np.allclose(M @ [1, 0, 1], [10, 6, 1])
    tr = svg_trace(MM.format('<g transform="translate(10 10)"><line x1="0" y1="0" x2="10" y2="0" '
                             'transform="scale(2)"/></g>'))
    s = tr.strokes[0]
    assert np.allclose(s[0], [10, -10]) and np.allclose(s[-1], [30, -10])


def test_shapes_elements_and_units():
    doc = ('<svg xmlns="http://www.w3.org/2000/svg" width="2in" height="2in" viewBox="0 0 200 200">'
           '<circle cx="100" cy="100" r="50"/><rect x="10" y="10" width="20" height="30"/>'
           '<polyline points="0,0 10,10 20,0"/><defs><path d="M0 0 L 1 1"/></defs></svg>')
    tr = svg_trace(doc)
    assert len(tr.strokes) == 3  # nothing drawn from <defs>
    mm_per_unit = 50.8 / 200
    r = np.linalg.norm(tr.strokes[0] - np.array([100, -100]) * mm_per_unit, axis=1)
    assert np.allclose(r, 50 * mm_per_unit, atol=1e-6)


def test_px_default_unit():
    tr = svg_trace('<svg xmlns="http://www.w3.org/2000/svg"><line x1="0" y1="0" x2="96" y2="0"/></svg>')
    assert np.isclose(tr.strokes[0][-1][0], 25.4)


@pytest.mark.parametrize("doc,match", [
    ("not xml", "not a readable SVG"),
    ("<html/>", "not <svg>"),
    (MM.format('<path d="M 0 0 L 10"/>'), "needs 2 numbers"),
    (MM.format('<path d="10 10"/>'), "start with a command"),
    (MM.format('<path d="M 0 0 X 3"/>'), "bad character"),
    (MM.format('<text>hi</text>'), "not supported"),
    (MM.format('<g transform="wobble(3)"/>'), "transform"),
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


def test_parse_path_plain():
    (s,) = parse_path("M0,0 L3,4")
    assert np.allclose(s, [[0, 0], [3, 4]])
