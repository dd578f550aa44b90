"""``shapeshaper teach --arm/--body/--tip``: other bodies drawing, and the bodies refused (exit 2, one line)."""

import json
from pathlib import Path

import pytest

from arms import write_arm
from shapeshaper.cli import main

ARM6 = Path(__file__).parent / "assets" / "arm6.xml"



def _refused(capsys, args: list[str], home: Path) -> str:
    """Run ``teach --shape line --mental-only`` with ``args``: exit 2, one error line, no traceback."""
    rc = main(["teach", "--shape", "line", "--mental-only", "--json", "--home", str(home), *args])
    out = capsys.readouterr()
    assert rc == 2, (args, out.err)
    assert out.out == ""
    assert "Traceback" not in out.err
    errors = [ln for ln in out.err.splitlines() if ln.startswith("shapeshaper:")]
    assert len(errors) == 1, out.err
    assert errors[0].startswith("shapeshaper: error: ")
    return errors[0]


def test_the_plotter_learns_a_line_and_says_it_drew(tmp_path, capsys):
    rc = main(["teach", "--shape", "line", "--body", "planar3", "--mental-only", "--json", "--home", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    j = json.loads(out.out)
    assert j["body"]["drew"] == "planar3"
    assert j["body"]["learned_by"] == ["planar3"]
    assert j["strokes"][0]["score"] >= 0.86


def test_an_unknown_arm_is_refused(tmp_path, capsys):
    assert "middle" in _refused(capsys, ["--arm", "middle"], tmp_path)


def test_an_unknown_body_is_refused(tmp_path, capsys):
    assert "nosuch" in _refused(capsys, ["--body", "nosuch"], tmp_path)


def test_a_body_file_without_a_tip_is_refused(tmp_path, capsys):
    assert "--tip" in _refused(capsys, ["--body", str(ARM6)], tmp_path)


def test_a_missing_body_file_is_refused(tmp_path, capsys):
    line = _refused(capsys, ["--body", str(tmp_path / "gone.xml"), "--tip", "pen_tip"], tmp_path)
    assert "not found" in line


def test_a_body_file_without_that_tip_site_is_refused(tmp_path, capsys):
    line = _refused(capsys, ["--body", str(ARM6), "--tip", "nib"], tmp_path)
    assert "'nib'" in line and "pen_tip" in line  # it names the sites the file has


def test_an_arm_for_the_plotter_is_refused(tmp_path, capsys):
    assert "--arm" in _refused(capsys, ["--arm", "right", "--body", "planar3"], tmp_path)


def test_an_arm_too_short_to_reach_the_area_is_refused(tmp_path, capsys):
    path = write_arm(tmp_path / "short.xml", l2="0.06", l3="0.06")  # 12 cm of arm
    line = _refused(capsys, ["--body", str(path), "--tip", "tip"], tmp_path / "home")
    assert "cannot reach its drawing area" in line
    home = tmp_path / "home"
    assert not (home / "calibration.json").exists() and not (home / "memory.json").exists()  # nothing learned


def test_the_lesson_refuses_a_body_out_of_reach_before_calibrating(tmp_path):
    """The lesson's own check: a plotter mounted 0.4 m too low (its scene built here, so that no
    builder checked it) is refused before the eyes are calibrated or anything is learned."""
    from shapeshaper.errors import UserError
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.bodies import BodyChoice
    from shapeshaper.world.foreign import planar3_spec
    from shapeshaper.world.room import DrawingRoom

    spec = planar3_spec()
    base = spec.body("planar3_base")
    base.pos = [base.pos[0], base.pos[1], base.pos[2] - 0.4]
    with DrawingRoom(spec.compile(), body=BodyChoice(body="planar3")) as room:
        with pytest.raises(UserError, match="cannot reach its drawing area"):
            teach("line", home=tmp_path, room=room, mental_only=True)
    assert not (tmp_path / "calibration.json").exists() and not (tmp_path / "memory.json").exists()


@pytest.mark.slow
def test_a_user_mjcf_arm_attached_and_drawing_a_line(tmp_path, capsys):
    rc = main(["teach", "--shape", "line", "--body", str(ARM6), "--tip", "pen_tip", "--json", "--home", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    j = json.loads(out.out)
    assert j["body"]["drew"] == "file:arm6"
    assert j["ink_strokes"] == 1 and j["ink_score"] >= 0.86
