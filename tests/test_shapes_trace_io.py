"""Trace files: round trip, and one clear line for every kind of bad file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapeshaper.errors import InvalidTraceError, UserError
from shapeshaper.shapes.trace import Trace
from shapeshaper.shapes.trace_io import load_trace, save_trace, trace_from_json, trace_to_json


def test_round_trip_preserves_strokes_units_rate(tmp_path):
    rng = np.random.default_rng(0)
    tr = Trace(strokes=(rng.normal(size=(17, 2)), rng.normal(size=(2, 2))), units="px", rate_hz=30.0, name="x")
    p = save_trace(tr, tmp_path / "t.json")
    back = load_trace(p)
    assert back.units == "px" and back.rate_hz == 30.0 and back.name == "x"
    assert len(back.strokes) == 2
    for a, b in zip(tr.strokes, back.strokes):
        np.testing.assert_array_equal(a, b)  # repr of floats in JSON is exact


def test_defaults_and_name_from_file(tmp_path):
    p = tmp_path / "hook.json"
    p.write_text(json.dumps({"strokes": [[[0, 0], [1, 2]]]}))
    tr = load_trace(p)
    assert tr.units == "mm" and tr.rate_hz is None and tr.name == "hook"
    assert tr.strokes[0].dtype == float and tr.strokes[0].shape == (2, 2)


def test_save_is_atomic_and_leaves_no_temp(tmp_path):
    tr = Trace(strokes=(np.zeros((3, 2)) + [[0, 0], [1, 1], [2, 0]],))
    save_trace(tr, tmp_path / "a.json")
    save_trace(tr, tmp_path / "a.json")  # overwrite
    assert sorted(x.name for x in tmp_path.iterdir()) == ["a.json"]


@pytest.mark.parametrize(
    "text, needle",
    [
        ("not json at all", "not JSON"),
        ("[1, 2]", "expected a JSON object"),
        ('{"units": "mm"}', "no 'strokes'"),
        ('{"strokes": []}', "'strokes' is empty"),
        ('{"strokes": 3}', "must be a list of strokes"),
        ('{"strokes": [[[0, 0]]]}', "stroke 0 has 1 point"),
        ('{"strokes": [[[0, 0], [1, 1]], [[0, 0]]]}', "stroke 1 has 1 point"),
        ('{"strokes": [[[0, 0], [NaN, 1]]]}', "NaN"),
        ('{"strokes": [[[0, 0], [Infinity, 1]]]}', "Infinity"),
        ('{"strokes": [[[0, 0], [1e999, 1]]]}', "not finite"),
        ('{"strokes": [[[0, 0], ["a", 1]]]}', "non-number"),
        ('{"strokes": [[[0, 0], [true, 1]]]}', "non-number"),
        ('{"strokes": [[[0, 0], [1, 2, 3]]]}', "pair"),
        ('{"strokes": [[0, 1]]}', "point 0 must be a pair"),
        ('{"strokes": [5]}', "must be a list of [x, y] points"),
        ('{"units": "cm", "strokes": [[[0, 0], [1, 1]]]}', "unknown units 'cm'"),
        ('{"rate_hz": -3, "strokes": [[[0, 0], [1, 1]]]}', "rate_hz"),
        ('{"rate_hz": "fast", "strokes": [[[0, 0], [1, 1]]]}', "rate_hz"),
    ],
)
def test_bad_files_raise_one_line(tmp_path, text, needle):
    p = tmp_path / "bad.json"
    p.write_text(text)
    with pytest.raises(InvalidTraceError) as info:
        load_trace(p)
    msg = str(info.value)
    assert needle in msg
    assert "\n" not in msg
    assert str(p) in msg
    assert isinstance(info.value, UserError)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(InvalidTraceError, match="no such file"):
        load_trace(tmp_path / "nope.json")
    with pytest.raises(InvalidTraceError, match="directory"):
        load_trace(tmp_path)


def test_binary_file(tmp_path):
    p = tmp_path / "b.json"
    p.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(InvalidTraceError, match="not JSON"):
        load_trace(p)


def test_refuses_to_save_invalid():
    with pytest.raises(InvalidTraceError, match="finite"):
        trace_to_json(Trace(strokes=(np.array([[0.0, 0.0], [np.nan, 1.0]]),)))
    with pytest.raises(InvalidTraceError, match="units"):
        trace_to_json(Trace(strokes=(np.zeros((2, 2)),), units="inch"))


def test_from_json_text():
    tr = trace_from_json('{"units": "px", "strokes": [[[1, 2], [3, 4]]]}')
    np.testing.assert_array_equal(tr.strokes[0], [[1, 2], [3, 4]])
