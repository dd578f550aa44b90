"""``shapeshaper teach``: --mental-only JSON summary, exit 2 without it, bad input."""

import json

from shapeshaper.cli import main


def test_teach_mental_only_json(tmp_path, capsys):
    rc = main(["teach", "--shape", "line", "--mental-only", "--json", "--home", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 0
    j = json.loads(out.out)
    assert j["shape"] == "line" and j["mental_simulations"] >= 1 and j["strokes"][0]["score"] >= 0.86
    assert "teach:" in out.err  # progress on stderr


def test_teach_without_mental_only_exits_2(tmp_path, capsys):
    assert main(["teach", "--shape", "line", "--home", str(tmp_path)]) == 2
    assert "not available yet" in capsys.readouterr().err


def test_teach_needs_exactly_one_shape(tmp_path, capsys):
    assert main(["teach", "--mental-only", "--home", str(tmp_path)]) == 2
    assert main(["teach", "--shape", "nope", "--mental-only", "--home", str(tmp_path)]) == 2
