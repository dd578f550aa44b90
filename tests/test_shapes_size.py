"""--size MM: the longest side of the drawing on the paper (placement, the CLI, teach(), the
environments), exclusive with --scale, bounded, and scaled down to fit like --scale."""

import json

import numpy as np
import pytest

from shapeshaper.cli import main
from shapeshaper.errors import UserError
from shapeshaper.shapes import DrawingArea, Trace, get_shape, place
from shapeshaper.shapes.placement import MAX_SIZE_MM, check_size, scale_for_size

AREA = DrawingArea(center_m=(-0.2, -0.05), half_extents_m=(0.1, 0.075))  # 200 x 150 mm


def _placed_extent_mm(trace, pl) -> np.ndarray:
    """(width, height) of the placed drawing on the paper, mm, from its world points."""
    w = pl.to_world(trace.points)
    return 1000.0 * (w[:, [0, 2]].max(axis=0) - w[:, [0, 2]].min(axis=0))


@pytest.mark.parametrize("name,size", [("S", 90.0), ("line", 40.0), ("gandhi", 120.0), ("bump-up", 3.0)])
def test_the_placed_drawing_has_the_size_asked_for(name, size):
    tr = get_shape(name).trace
    pl = place(tr, AREA, size_mm=size)
    assert abs(_placed_extent_mm(tr, pl).max() - size) <= 0.1
    assert pl.size_mm == size and pl.to_json()["size_mm"] == size and pl.note == ""
    assert pl.scale == pytest.approx(scale_for_size(tr, size))


def test_a_size_larger_than_the_paper_is_reduced_with_the_note():
    tr = get_shape("S").trace
    pl = place(tr, AREA, size_mm=500.0)
    w, h = _placed_extent_mm(tr, pl)
    assert w <= 190.0 + 1e-6 and h <= 140.0 + 1e-6 and max(w / 190.0, h / 140.0) == pytest.approx(1.0)
    assert "scaled down from" in pl.note and "--size 500 mm" in pl.note
    assert pl.requested_scale == pytest.approx(scale_for_size(tr, 500.0)) and pl.scale < pl.requested_scale


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -1.0, 0.0, 0.5, MAX_SIZE_MM * 1.001, 1e300, "x", None,
                                 True])
def test_bad_sizes_are_refused(bad):
    with pytest.raises(UserError, match="--size"):
        check_size(bad)


def test_size_and_scale_are_exclusive_and_a_dot_has_no_size():
    tr = get_shape("S").trace
    with pytest.raises(UserError, match="at most one of --scale and --size"):
        place(tr, AREA, 2.0, size_mm=50.0)
    with pytest.raises(UserError, match="extent"):
        place(Trace((np.zeros((2, 2)),)), AREA, size_mm=50.0)
    assert place(tr, AREA).scale == 1.0  # neither: scale 1, as before


def test_the_shapes_preview_at_a_size(capsys):
    assert main(["shapes", "--shape", "S", "--size", "80", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert abs(max(info["on_paper"]["size_mm"]) - 80.0) <= 0.1 and info["on_paper"]["requested_size_mm"] == 80.0
    assert main(["shapes", "--shape", "S", "--size", "80", "--scale", "2"]) == 2
    assert "at most one" in capsys.readouterr().err


@pytest.mark.parametrize("argv,needle", [
    (["teach", "--shape", "S", "--size", "50", "--scale", "2", "--mental-only"], "at most one of --scale and --size"),
    (["demo", "--shape", "S", "--size", "50", "--scale", "2", "--out", "{tmp}/d"], "at most one of --scale and --size"),
    (["teach", "--shape", "S", "--size", "1e9", "--mental-only"], "--size"),
    (["demo", "--shape", "S", "--size", "nan", "--out", "{tmp}/d"], "--size"),
    (["teach", "--shape", "dot", "--size", "50", "--mental-only"], "extent"),
])
def test_the_cli_refuses_bad_sizes(tmp_path, capsys, argv, needle):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv] + ["--home", str(tmp_path / "home")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and needle in err


def test_teach_at_a_size_through_the_api_and_the_cli(tmp_path, capsys):
    """teach(size_mm=...) and `teach --size`: the demonstration's placed drawing is that long, and
    the summary states the scale used and the size asked for."""
    from shapeshaper.learning import LearnConfig
    from shapeshaper.lesson.teach import teach

    fast = LearnConfig(samples_per_target=400, reach_samples=300)
    home = tmp_path / "home"
    s = teach("bump-up", home=home, size_mm=60.0, mental_only=True, learn_cfg=fast)
    pl = s.demonstration.placement
    assert abs(_placed_extent_mm(get_shape("bump-up").trace, pl).max() - 60.0) <= 0.1
    j = s.to_json()
    assert j["placement"]["size_mm"] == 60.0 and j["scale"] == pytest.approx(pl.scale)
    with pytest.raises(UserError, match="at most one"):
        teach("bump-up", home=home, size_mm=60.0, scale=2.0, mental_only=True)
    assert main(["teach", "--shape", "bump-up", "--size", "60", "--mental-only", "--json", "--home", str(home)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["placement"]["size_mm"] == 60.0 and out["placement"]["scale"] == pytest.approx(pl.scale)


def test_the_environment_at_a_size():
    from shapeshaper.env.task import EnvConfig

    assert EnvConfig().scale == 1.0 and EnvConfig().size_mm is None
    cfg = EnvConfig(shape="S", size_mm=80)
    assert cfg.size_mm == 80.0 and cfg.scale is None
    for kw in ({"size_mm": 80, "scale": 2.0}, {"size_mm": float("nan")}, {"size_mm": -1}, {"size_mm": 1e6}):
        with pytest.raises(UserError, match="--size|at most one"):
            EnvConfig(**kw)


@pytest.mark.slow
def test_the_environment_places_the_demonstration_at_the_size(tmp_path):
    from shapeshaper.env import drawing_env

    env = drawing_env("S", size_mm=70.0, home=tmp_path)
    try:
        pl = env.task.lesson.demo.placement
        assert pl.size_mm == 70.0
        assert abs(_placed_extent_mm(get_shape("S").trace, pl).max() - 70.0) <= 0.1
    finally:
        env.close()
