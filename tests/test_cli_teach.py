"""``shapeshaper teach``: the end-to-end lesson (JSON summary, outputs), --mental-only, bad input."""

import json

from shapeshaper.cli import main


def test_teach_mental_only_json(tmp_path, capsys):
    rc = main(["teach", "--shape", "line", "--mental-only", "--json", "--home", str(tmp_path)])
    out = capsys.readouterr()
    assert rc == 0
    j = json.loads(out.out)
    assert j["shape"] == "line" and j["mental_simulations"] >= 1 and j["strokes"][0]["score"] >= 0.86
    assert "teach:" in out.err  # progress on stderr


def test_teach_draws_for_real_and_writes_outputs(tmp_path, capsys):
    out_dir = tmp_path / "out"
    rc = main(["teach", "--shape", "bump-up", "--json", "--home", str(tmp_path / "home"), "--out", str(out_dir)])
    assert rc == 0
    j = json.loads(capsys.readouterr().out)
    for key in ("shape", "avp", "mental_simulations", "best_mental_score", "ink_score", "visual_score",
                "frechet_mm", "planarity_mm", "ink_strokes", "wall_s", "outputs"):
        assert key in j, key
    assert j["avp"] == ["E", "B", "E"]
    assert j["ink_strokes"] == 1 and j["ink_score"] >= 0.86
    assert j["planarity_mm"] <= 2.0
    for name in ("ink.png", "ink.json", "summary.json", "seen.png", "demo_left_eye.mp4"):
        assert (out_dir / name).exists(), name
    ink = json.loads((out_dir / "ink.json").read_text())
    assert ink["units"] == "mm" and len(ink["strokes"]) == 1
    # the ink, mapped back through the placement, overlays the shape as given (mm)
    import numpy as np

    from shapeshaper.shapes import get_shape

    given = get_shape("bump-up").trace.strokes[0]
    drawn = np.asarray(ink["strokes"][0])
    d = np.min(np.linalg.norm(drawn[:, None] - given[None], axis=2), axis=1)
    assert np.median(d) < 5.0


def test_teach_needs_exactly_one_shape(tmp_path, capsys):
    assert main(["teach", "--mental-only", "--home", str(tmp_path)]) == 2
    assert main(["teach", "--shape", "nope", "--mental-only", "--home", str(tmp_path)]) == 2
