"""``shapeshaper analyze``: text, --json and --png outputs; bad files exit 2 with one line."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from shapeshaper.cli import main


def _write(tmp_path, obj, name="t.json"):
    p = tmp_path / name
    p.write_text(json.dumps(obj) if not isinstance(obj, str) else obj)
    return p


def _arc(n=60, r=25.0):
    t = np.linspace(np.radians(20), np.radians(160), n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def test_json_positions_in_file_units_mm(tmp_path, capsys):
    p = _write(tmp_path, {"units": "mm", "rate_hz": 60, "strokes": [_arc().tolist()]})
    assert main(["analyze", str(p), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    cps = out["critical_points"]
    assert [c["type"] for c in cps] == ["E", "B", "E"]
    b = cps[1]
    assert b["orientation"] == "Vmax" and b["stroke"] == 0 and abs(b["index"] - 30) <= 1
    assert np.allclose(b["pos"], [0.0, 25.0], atol=0.5)
    assert set(cps[0]) >= {"type", "stroke", "index", "pos"}


def test_pixel_file_keeps_image_coordinates(tmp_path, capsys):
    uv = np.round(_arc() * [1, -1] + [160, 120])  # the same arch seen in an image: v down
    p = _write(tmp_path, {"units": "px", "strokes": [uv.tolist()]})
    assert main(["analyze", str(p), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    b = [c for c in out["critical_points"] if c["type"] == "B"][0]
    assert b["orientation"] == "Vmin"  # the top of the arch is the smallest v
    assert np.allclose(b["pos"], [160, 95], atol=1.0)
    assert out["units"] == "px" and out["y_up"] is False


def test_text_output_and_png(tmp_path, capsys):
    p = _write(tmp_path, {"units": "mm", "strokes": [_arc().tolist(), [[-30, 0], [30, 0]]]})
    png = tmp_path / "out.png"
    assert main(["analyze", str(p), "--png", str(png)]) == 0
    text = capsys.readouterr().out
    assert "critical points" in text and "B " in text
    assert png.stat().st_size > 1000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "content, needle",
    [
        ("{not json", "not JSON"),
        ({"units": "mm"}, "no 'strokes'"),
        ({"strokes": [[[0, 0]]]}, "1 point"),
        ('{"strokes": [[[0, 0], [NaN, 1]]]}', "NaN"),
        ({"units": "inch", "strokes": [[[0, 0], [1, 1]]]}, "unknown units"),
        ({"strokes": [[[0, 0], ["x", 1]]]}, "non-number"),
    ],
)
def test_bad_files_exit_2_with_one_line(tmp_path, capsys, content, needle):
    p = _write(tmp_path, content)
    assert main(["analyze", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and "\n" not in err and "Traceback" not in err


def test_missing_png_folder_is_a_user_error(tmp_path, capsys):
    p = _write(tmp_path, {"strokes": [_arc().tolist()]})
    assert main(["analyze", str(p), "--png", str(tmp_path / "no" / "x.png")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_console_entry_point_exit_code(tmp_path):
    p = _write(tmp_path, "[]")
    r = subprocess.run([sys.executable, "-m", "shapeshaper", "analyze", str(p)], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
