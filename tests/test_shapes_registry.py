import json

import pytest

from shapeshaper.errors import InvalidTraceError, UnknownNameError
from shapeshaper.shapes import BUILTIN_NAMES, get_shape, list_shapes, shape_from_file, shape_from_text


def test_get_and_list():
    assert [s.name for s in list_shapes()] == list(BUILTIN_NAMES)
    assert get_shape("S").name == "S"
    with pytest.raises(UnknownNameError, match="bump-up"):
        get_shape("bump_up")


def test_text_and_files(tmp_path):
    sh = shape_from_text("iCub")
    assert sh.source == "text" and sh.n_strokes == 7
    tj = tmp_path / "t.json"
    tj.write_text(json.dumps({"units": "mm", "rate_hz": 50, "strokes": [[[0, 0], [10, 5], [20, 0]]]}))
    f = shape_from_file(tj)
    assert f.source == "file" and f.trace.rate_hz == 50 and f.name == "t"
    sv = tmp_path / "d.svg"
    sv.write_text('<svg xmlns="http://www.w3.org/2000/svg"><line stroke="black" x1="0" y1="0" x2="96" y2="0"/></svg>')
    assert shape_from_file(sv).n_strokes == 1
    px = tmp_path / "p.json"
    px.write_text(json.dumps({"units": "px", "strokes": [[[0, 0], [1, 1]]]}))
    with pytest.raises(InvalidTraceError, match="mm"):
        shape_from_file(px)
    with pytest.raises(InvalidTraceError):
        shape_from_file(tmp_path / "nope.json")
