"""The demo and calibrate commands: outputs, JSON, and clear errors (exit 2)."""

from __future__ import annotations

import json

import pytest

from shapeshaper.cli import main


@pytest.fixture(scope="module")
def home(tmp_path_factory):
    return tmp_path_factory.mktemp("home")


def test_calibrate_json_and_cache(home, capsys, tmp_path):
    out = tmp_path / "calib.json"
    assert main(["calibrate", "--home", str(home), "--json", "--poses", "30", "--out", str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["left"]) == 11 and len(doc["right"]) == 11
    assert doc["cached"] is False
    assert json.loads(out.read_text())["left"] == doc["left"]
    assert main(["calibrate", "--home", str(home), "--json", "--poses", "30"]) == 0
    assert json.loads(capsys.readouterr().out)["cached"] is True


def test_demo_writes_videos_tracks_and_json(home, capsys, tmp_path):
    assert main(["demo", "--shape", "bump-up", "--out", str(tmp_path), "--json", "--home", str(home)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc["placement"]) >= {"center", "scale"}
    assert [c["type"] for c in doc["avp_left"]] == ["E", "B", "E"]
    assert [c["type"] for c in doc["avp_right"]] == ["E", "B", "E"]
    cps = doc["cmg"]["critical_points"]
    assert [c["type"] for c in cps] == ["E", "B", "E"]
    assert all(len(c["pos"]) == 3 and abs(c["pos"][1] - 0.32) < 0.003 for c in cps)
    for eye in ("left", "right"):
        assert (tmp_path / f"{eye}_eye.mp4").stat().st_size > 1000
    tracks = json.loads((tmp_path / "tracks.json").read_text())
    assert len(tracks["left"]["u"]) == doc["frames"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["demo", "--shape", "circel", "--out", "X"], "unknown shape 'circel'"),
        (["demo", "--out", "X"], "exactly one of"),
        (["demo", "--shape", "S", "--text", "A", "--out", "X"], "exactly one of"),
        (["demo", "--shape", "S", "--scale", "-1", "--out", "X"], "--scale"),
        (["calibrate", "--poses", "2"], "at least 6"),
        (["calibrate", "--seed", "-4"], "--seed"),
    ],
)
def test_bad_input_exits_2_with_one_line(argv, message, capsys, tmp_path, home):
    argv = [str(tmp_path / a) if a == "X" else a for a in argv] + ["--home", str(home)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err
