"""Curriculum plans: what a TOML plan means, and one-line errors (exit 2) for bad ones."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapeshaper.cli import main
from shapeshaper.curriculum.plan import LESSON_KEYS, PlanError, check_shapes, load_plan, parse_plan, plan_from_shapes

GOOD = """
mental_only = true
[[wave]]
name = "primitives"
lessons = [{shape = "bump-up", seed = 1}, {text = "ab"}, {shape_file = "x.json", size = 60}]
[[wave]]
lessons = [{shape = "S", scale = 0.8}, {shape = "eight"}]
"""


def _write(tmp_path: Path, text: str, name: str = "plan.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_a_plan_reads_as_waves_of_lessons_in_plan_order(tmp_path):
    (tmp_path / "x.json").write_text('{"strokes": [[[0, 0], [10, 0]]]}')
    plan = load_plan(_write(tmp_path, GOOD))
    assert plan.mental_only is True
    assert plan.names == ("primitives", "wave 2")
    assert [len(w) for w in plan.waves] == [3, 2]
    a, b, c = plan.waves[0]
    assert (a.shape, a.seed, a.scale, a.size_mm) == ("bump-up", 1, None, None)
    assert (b.text, b.seed) == ("ab", 0)
    assert c.shape_file == str((tmp_path / "x.json").resolve()) and c.size_mm == 60.0  # relative to the plan
    assert [s.index for s in plan.lessons] == [0, 1, 2, 3, 4]
    assert [s.wave for s in plan.lessons] == [0, 0, 0, 1, 1]
    assert plan.waves[1][0].scale == 0.8
    assert len({s.key for s in plan.lessons}) == 5  # one record file per lesson


def test_the_same_plan_has_the_same_fingerprint_and_another_seed_another(tmp_path):
    (tmp_path / "x.json").write_text('{"strokes": [[[0, 0], [10, 0]]]}')
    p = _write(tmp_path, GOOD)
    assert load_plan(p).fingerprint() == load_plan(p).fingerprint()
    q = _write(tmp_path, GOOD.replace("seed = 1", "seed = 2"), "other.toml")
    assert load_plan(q).fingerprint() != load_plan(p).fingerprint()


def test_shapes_make_a_one_wave_plan():
    plan = plan_from_shapes("S, line,eight", seed=3, mental_only=True)
    assert len(plan.waves) == 1
    assert [s.shape for s in plan.lessons] == ["S", "line", "eight"]
    assert {s.seed for s in plan.lessons} == {3}


@pytest.mark.parametrize("text, fragment", [
    ('[[wave]]\nlessons = [{shape = "S", arm = "left"}]', "unknown key 'arm' (valid keys: " + ", ".join(LESSON_KEYS)),
    ('[[wave]]\nlessons = [{shape = "S", body = "x"}]', "unknown key 'body'"),
    ('[[wave]]\nlessons = [{shape = "S", text = "a"}]', "exactly one of shape, text, shape_file"),
    ('[[wave]]\nlessons = [{seed = 1}]', "exactly one of shape, text, shape_file"),
    ('[[wave]]\nlessons = [{shape = "S", scale = 1, size = 60}]', "at most one of scale and size"),
    ('[[wave]]\nlessons = [{shape = "S", seed = -1}]', "seed must be an integer"),
    ('[[wave]]\nlessons = [{shape = "S", seed = 1.5}]', "seed must be an integer"),
    ('[[wave]]\nlessons = [{shape = "S", size = "big"}]', "size must be a number"),
    ('[[wave]]\nlessons = [{shape = "S", scale = -2}]', "wave 1, lesson 1"),
    ('[[wave]]\nlessons = []', "wave 1: no lessons"),
    ('[[wave]]\nname = "a"', "wave 1: no lessons"),
    ('[[wave]]\nlessons = ["S"]', "a lesson is a table"),
    ('speed = 2\n[[wave]]\nlessons = [{shape = "S"}]', "unknown key 'speed' (valid keys: wave, mental_only)"),
    ('[[wave]]\nlessons = [{shape = "S"}]\nspeed = 2', "wave 1: unknown key 'speed' (valid keys: lessons, name)"),
    ('[[wave]]\nlessons = [{shape = "S"}]\n[[wave]]\nlessons = [{shape = "S"}]\nlabel = 1', "wave 2: unknown key"),
    ('mental_only = "yes"\n[[wave]]\nlessons = [{shape = "S"}]', "mental_only must be true or false"),
    ('title = "nothing"', "unknown key 'title'"),
    ("", "no [[wave]] table"),
    ('[[wave]\nlessons = 3', "not a TOML plan"),
    ('[[wave]]\nlessons = [{shape_file = "nope.svg"}]', "no such file"),
])
def test_a_bad_plan_is_one_line_naming_the_fault(tmp_path, text, fragment):
    p = _write(tmp_path, text)
    with pytest.raises(PlanError) as err:
        load_plan(p)
    msg = str(err.value)
    assert fragment in msg and "\n" not in msg


def test_an_unknown_shape_is_refused_before_any_work():
    plan = plan_from_shapes("S,no-such-shape")
    with pytest.raises(PlanError, match="no-such-shape"):
        check_shapes(plan)


@pytest.mark.parametrize("args, fragment", [
    (["curriculum", "--out", "RUN"], "give either a PLAN file or --shapes"),
    (["curriculum", "PLAN", "--shapes", "S", "--out", "RUN"], "give either a PLAN file or --shapes"),
    (["curriculum", "--shapes", "S,,line", "--out", "RUN"], "comma-separated list"),
    (["curriculum", "--shapes", "S,bogus-shape", "--out", "RUN"], "bogus-shape"),
    (["curriculum", "--shapes", "S", "--out", "RUN", "--workers", "2", "--address", "auto"], "at most one of"),
    (["curriculum", "BAD", "--out", "RUN"], "unknown key 'arm'"),
    (["curriculum", "MISSING", "--out", "RUN"], "no such file"),
    (["curriculum", "/dev/zero", "--out", "RUN"], "larger than"),
    (["curriculum", "TMP", "--out", "RUN"], "is a directory"),
])
def test_the_command_exits_2_with_one_line(tmp_path, capsys, args, fragment):
    bad = _write(tmp_path, '[[wave]]\nlessons = [{shape = "S", arm = "right"}]', "bad.toml")
    subst = {"RUN": str(tmp_path / "run"), "BAD": str(bad), "MISSING": str(tmp_path / "missing.toml"),
             "PLAN": str(bad), "TMP": str(tmp_path)}
    rc = main([subst.get(a, a) for a in args] + ["--home", str(tmp_path / "home")])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert fragment in err and len(err.splitlines()) == 1
    assert not (tmp_path / "run" / "plan.json").exists()  # refused before any work


_values = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
                       lambda inner: st.lists(inner, max_size=3) | st.dictionaries(
                           st.sampled_from(["wave", "lessons", "shape", "text", "seed", "scale", "size", "name",
                                            "mental_only", "x"]), inner, max_size=4), max_leaves=12)


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(st.sampled_from(["wave", "mental_only", "other"]), _values, max_size=3))
def test_any_document_is_a_plan_or_one_plan_error(doc):
    try:
        plan = parse_plan(doc)
    except PlanError as exc:
        assert "\n" not in str(exc)
    else:
        assert plan.lessons and all(s.seed >= 0 for s in plan.lessons)
