import json

from shapeshaper.cli import main
from shapeshaper.shapes import BUILTIN_NAMES


def test_list(capsys):
    assert main(["shapes"]) == 0
    out = capsys.readouterr().out
    for n in BUILTIN_NAMES:
        assert any(line.split()[0] == n for line in out.splitlines() if line.strip())


def test_list_json(capsys):
    assert main(["shapes", "--json"]) == 0
    names = [s["name"] for s in json.loads(capsys.readouterr().out)["shapes"]]
    assert names == list(BUILTIN_NAMES)


def test_preview_shape_text_file(capsys, tmp_path):
    assert main(["shapes", "--shape", "gandhi", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["n_strokes"] == 5 and len(info["points_per_stroke"]) == 5 and info["intended_avp"]
    assert main(["shapes", "--text", "Hi"]) == 0
    assert "stroke(s)" in capsys.readouterr().out
    f = tmp_path / "a.svg"
    f.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="50mm" viewBox="0 0 50 50">'
                 '<path stroke="black" d="M0 0 L 50 50"/></svg>')
    assert main(["shapes", "--shape-file", str(f), "--json"]) == 0
    assert abs(json.loads(capsys.readouterr().out)["size_mm"][0] - 50.0) < 1e-9


def test_errors_exit_2_with_one_line(capsys, tmp_path):
    assert main(["shapes", "--shape", "bumpup"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bump-up" in err[0]
    assert main(["shapes", "--shape-file", str(tmp_path / "missing.svg")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert main(["shapes", "--shape", "S", "--text", "x"]) == 2


def test_every_commands_help_prints_its_options(capsys):
    from shapeshaper.cli import COMMAND_MODULES

    for name in COMMAND_MODULES:
        assert main([name, "--help"]) == 0, name
        out = capsys.readouterr().out
        assert "--help" in out, name
    main(["teach", "--help"])
    assert "lasa:NAME[/K]" in capsys.readouterr().out
