"""Bad input, end to end: every CLI command refuses malformed, empty, NaN-filled, huge or
self-contradictory trace and SVG files and out-of-range numbers with exit code 2 and one line (no
traceback); the trace and SVG readers, the text option and the environment's settings are fuzzed
(hypothesis, 2,000 examples each): they return a valid result or raise a one-line UserError, never
anything else, and each example runs under a hard time limit (SIGALRM, ``tests/time_limits.py``) so
that no input can hang the suite."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st

from shapeshaper.cli import main
from shapeshaper.errors import InvalidTraceError, UserError
from shapeshaper.shapes.svg import MAX_DEPTH, MAX_LENGTH_MM, MAX_SEGMENTS, svg_trace
from shapeshaper.shapes.trace_io import MAX_COORD, MAX_POINTS, load_trace, trace_from_json
from time_limits import EXAMPLE_LIMIT_S, time_limit

SVG = '<svg xmlns="http://www.w3.org/2000/svg" stroke="black">{}</svg>'  # stroked lines: what a robot draws
LAUGHS = ('<?xml version="1.0"?><!DOCTYPE l [<!ENTITY a "aaaaaaaaaa">'
          + "".join(f'<!ENTITY {c} "{("&" + p + ";") * 10}">' for p, c in zip("abcdefgh", "bcdefghi"))
          + ']><svg xmlns="http://www.w3.org/2000/svg"><title>&i;</title><line x1="0" y1="0" x2="9" y2="0"/></svg>')

# (file name, content, a word the one-line error must contain)
BAD_FILES = [
    ("empty.json", "", "not JSON"),
    ("truncated.json", '{"strokes": [[[0, 0], [1', "not JSON"),
    ("nan.json", '{"strokes": [[[0, 0], [NaN, 1]]]}', "NaN"),
    ("infinity.json", '{"strokes": [[[0, 0], [Infinity, 1]]]}', "Infinity"),
    ("overflow.json", '{"strokes": [[[0, 0], [1e999, 1]]]}', "not finite"),
    ("huge.json", '{"strokes": [[[0, 0], [1e308, 1e308], [-1e308, 0]]]}', "out of range"),
    ("bigint.json", '{"strokes": [[[0, 1' + "0" * 400 + '], [1, 2]]]}', "out of range"),
    ("deep.json", "[" * 100000 + "]" * 100000, "nested too deeply"),
    ("binary.json", b"\xff\xfe\x00\x01", "UTF-8"),
    ("list.json", "[1, 2]", "JSON object"),
    ("nostrokes.json", '{"units": "mm"}', "no 'strokes'"),
    ("emptystrokes.json", '{"strokes": []}', "empty"),
    ("onepoint.json", '{"strokes": [[[0, 0]]]}', "at least 2"),
    ("triple.json", '{"strokes": [[[0, 0, 0], [1, 1, 1]]]}', "pair"),
    ("string.json", '{"strokes": [[["0", 0], [1, 1]]]}', "non-number"),
    ("bool.json", '{"strokes": [[[true, 0], [1, 1]]]}', "non-number"),
    ("units.json", '{"units": "inch", "strokes": [[[0, 0], [1, 1]]]}', "units"),
    ("pixels.json", '{"units": "px", "strokes": [[[0, 0], [10, 5]]]}', "in mm"),
    ("rate0.json", '{"rate_hz": 0, "strokes": [[[0, 0], [10, 5]]]}', "rate_hz"),
    ("ratebig.json", '{"rate_hz": 1' + "0" * 400 + ', "strokes": [[[0, 0], [10, 5]]]}', "rate_hz"),
    ("rateslow.json", '{"rate_hz": 1e-300, "strokes": [[[0, 0], [10, 5]]]}', "at most 120 s"),
    ("manystrokes.json", json.dumps({"strokes": [[[i, 0], [i, 1]] for i in range(3000)]}), "at most 120 s"),
    ("name.json", '{"name": 5, "strokes": [[[0, 0], [1, 1]]]}', "'name'"),
    ("empty.svg", "", "not a readable SVG"),
    ("binary.svg", b"\x00\x01\x02", "not a readable SVG"),
    ("html.svg", "<html><body/></html>", "not <svg>"),
    ("nothing.svg", SVG.format(""), "no drawable paths"),
    ("badpath.svg", SVG.format('<path d="M 0 0 L x 1"/>'), "bad character"),
    ("nanpath.svg", SVG.format('<path d="M 0 0 L nan 1"/>'), "bad character"),
    ("numberfirst.svg", SVG.format('<path d="0 0 L 1 1"/>'), "must start with a command"),
    ("infline.svg", SVG.format('<line x1="0" y1="0" x2="1e400" y2="0"/>'), "cannot read x2"),
    ("bigline.svg", SVG.format('<line x1="0" y1="0" x2="1e12" y2="0"/>'), "away"),
    ("bigcircle.svg", SVG.format('<circle cx="0" cy="0" r="1e12"/>'), "too large"),
    ("bigarc.svg", SVG.format('<path d="M 0 0 A 1e10 1e10 0 1 1 1 0"/>'), "too large"),
    ("overflowtransform.svg", SVG.format('<g transform="scale(1e300)"><g transform="scale(1e300)">'
                                         '<line x1="0" y1="0" x2="10" y2="0"/></g></g>'), "non-finite"),
    ("faraway.svg", SVG.format('<circle cx="1e300" cy="0" r="1"/>'), "away"),
    ("zeroscale.svg", SVG.format('<g transform="scale(0)"><line x1="0" y1="0" x2="10" y2="0"/></g>'),
     "no drawable paths"),
    ("badtransform.svg", SVG.format('<g transform="rotate(1, 2)"><line x1="0" y1="0" x2="10" y2="0"/></g>'),
     "transform"),
    ("viewbox.svg", '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 0 0"><line x2="9"/></svg>', "viewBox"),
    ("text.svg", SVG.format("<text>S</text>"), "convert it to paths"),
    ("use.svg", SVG.format('<use href="#a"/>'), "not in the file"),
    ("use_outside.svg", SVG.format('<use href="other.svg#a"/>'), "outside this file"),
    ("use_cycle.svg", SVG.format('<g id="a"><line x2="9"/><use href="#a"/></g>'), "never end"),
    ("use_bomb.svg", SVG.format('<defs><path id="u0" d="M0 0 L1 1"/>'
                                + "".join(f'<g id="u{i + 1}"><use href="#u{i}"/><use href="#u{i}"/></g>'
                                          for i in range(40))
                                + '</defs><use href="#u40"/>'), "copies <use> makes"),
    ("fill_only.svg", '<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0h24v24H0z"/><circle r="3"/></svg>',
     "2 elements are filled only"),
    ("icon_box_only.svg", SVG.format('<path stroke="none" d="M0 0h24v24H0z" fill="none"/>'), "neither stroke nor fill"),
    ("hidden.svg", SVG.format('<g visibility="hidden"><line x2="9"/></g><line x2="9" stroke-opacity="0"/>'),
     "hidden or transparent"),
    ("arcflag.svg", SVG.format('<path d="M0 0 A 5 5 0 2 1 9 0"/>'), "flags are 0 or 1"),
    ("laughs.svg", LAUGHS, "not a readable SVG"),
    ("xxe.svg", '<?xml version="1.0"?><!DOCTYPE s [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
                + SVG.format("<desc>&x;</desc><line x2='9'/>"), "not a readable SVG"),
    ("polyline.svg", SVG.format('<polyline points="0 0 1"/>'), "even number"),
    ("numbers_after_z.svg", SVG.format('<path d="M10 10 L50 50 Z 0 3"/>'), "takes no numbers"),
    ("deep_groups.svg", SVG.format("<g>" * 5000 + '<line x2="9"/>' + "</g>" * 5000), f"more than {MAX_DEPTH} deep"),
    ("many_segments.svg", SVG.format('<path d="M0 0 ' + "l0.1 0.1 " * 200_000 + '"/>'),
     f"{MAX_SEGMENTS} path segments"),
    ("many_points.json", json.dumps({"strokes": [[[i * 1e-3, 0.0] for i in range(MAX_POINTS + 1)]]}), "points"),
]

HANG_INPUTS = {n: c for n, c, _ in BAD_FILES if n in ("numbers_after_z.svg", "deep_groups.svg", "many_segments.svg")}


@pytest.mark.parametrize("name", sorted(HANG_INPUTS))
def test_inputs_that_hung_or_crashed_exit_2_within_2_s(tmp_path, name):
    """Numbers after Z (looped forever), 5,000 nested groups (RecursionError), 200,000 segments
    (19 s): through the installed entry point, one line, exit 2, within 2 s of the reader's work."""
    f = tmp_path / name
    f.write_text(HANG_INPUTS[name])
    env = {**os.environ, "MUJOCO_GL": "egl"}
    code = ("import sys, time; from shapeshaper.cli import main; t = time.perf_counter(); "
            "rc = main(['shapes', '--shape-file', sys.argv[1]]); "
            "print(f'{time.perf_counter() - t:.3f}'); sys.exit(rc)")
    p = subprocess.run([sys.executable, "-c", code, str(f)], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 2, p.stderr
    assert float(p.stdout.strip()) < 2.0
    _one_error_line(p.stderr, "")


def test_a_file_that_never_ends_is_refused(capsys):
    assert main(["shapes", "--shape-file", "/dev/zero"]) == 2
    _one_error_line(capsys.readouterr().err, "MiB")


def _write(path, content) -> None:
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)


def _one_error_line(err: str, needle: str) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("teach: ")]
    assert len(lines) == 1, err
    assert lines[0].startswith("shapeshaper: error: "), err
    assert needle in lines[0], (needle, lines[0])
    assert "Traceback" not in err


@pytest.mark.parametrize("command", ["shapes", "teach", "demo"])
@pytest.mark.parametrize("name,content,needle", BAD_FILES, ids=[f[0] for f in BAD_FILES])
def test_bad_shape_files_exit_2_with_one_line(tmp_path, capsys, command, name, content, needle):
    if command == "shapes" and "120 s" in needle:
        pytest.skip("a preview does not time the demonstration")
    f = tmp_path / name
    _write(f, content)
    args = {"shapes": ["shapes", "--shape-file", str(f)],
            "teach": ["teach", "--shape-file", str(f), "--home", str(tmp_path / "home"), "--mental-only"],
            "demo": ["demo", "--shape-file", str(f), "--out", str(tmp_path / "out"), "--home", str(tmp_path / "h")]}
    t = time.perf_counter()
    rc = main(args[command])
    assert time.perf_counter() - t < 10.0  # refused before any rendering
    assert rc == 2
    _one_error_line(capsys.readouterr().err, needle)
    assert not (tmp_path / "home" / "memory.json").exists()  # nothing learned from it


@pytest.mark.parametrize("name,content,needle", [f for f in BAD_FILES if f[0].endswith(".json")
                                                 and f[0] not in ("pixels.json", "rateslow.json", "manystrokes.json")])
def test_analyze_refuses_bad_trace_files(tmp_path, capsys, name, content, needle):
    f = tmp_path / name
    _write(f, content)
    assert main(["analyze", str(f)]) == 2
    _one_error_line(capsys.readouterr().err, needle)


BAD_OPTIONS = [
    (["teach", "--shape", "nope"], "unknown shape 'nope'"),
    (["teach", "--shape", "Bump-up"], "did you mean"),
    (["teach"], "exactly one"),
    (["teach", "--shape", "S", "--text", "S"], "exactly one"),
    (["teach", "--text", "   "], "empty"),
    (["teach", "--text", "\u20ac"], "cannot draw"),
    (["teach", "--text", "ab " * 40_000], "at most 200"),
    (["shapes", "--text", "x" * 100_000], "at most 200"),
    (["teach", "--shape-file", "/no/such/file.json"], "no such file"),
    (["teach", "--shape", "line", "--scale", "0"], "--scale"),
    (["teach", "--shape", "line", "--scale", "-1"], "--scale"),
    (["teach", "--shape", "line", "--scale", "nan"], "--scale"),
    (["teach", "--shape", "line", "--scale", "inf"], "--scale"),
    (["teach", "--shape", "line", "--scale", "big"], "--scale"),
    (["teach", "--shape", "line", "--seed", "-1"], "--seed"),
    (["teach", "--shape", "line", "--seed", "abc"], "--seed"),
    (["teach", "--shape", "line", "--seed", str(2**64)], "--seed"),
    (["teach", "--shape", "line", "--bogus"], "No such option"),
    (["demo", "--shape", "line", "--scale", "0", "--out", "{tmp}/d"], "--scale"),
    (["demo", "--shape", "nope", "--out", "{tmp}/d"], "unknown shape"),
    (["teach", "--shape", "line", "--size", "nan"], "--size"),
    (["teach", "--shape", "line", "--size", "-1"], "--size"),
    (["teach", "--shape", "line", "--size", "1e9"], "--size"),
    (["teach", "--shape", "line", "--size", "50", "--scale", "2"], "at most one of --scale and --size"),
    (["demo", "--shape", "line", "--size", "0", "--out", "{tmp}/d"], "--size"),
    (["teach", "--shape", "lasa:nope"], "nope"),  # unknown LASA shape, or the extra missing: both name it
    (["teach", "--shape", "lasa:Sshape/9"], "Sshape"),
    (["teach", "--shape", "kanji:xx"], "xx"),
    (["shapes", "--source", "nope"], "unknown shape source"),
    (["calibrate", "--poses", "3"], "at least 6 poses"),
    (["calibrate", "--poses", "-5"], "at least 6 poses"),
    (["calibrate", "--poses", "1000000"], "at most"),
    (["calibrate", "--seed", "-1"], "--seed"),
    (["bench", "--only", "nope"], "unknown benchmark"),
    (["analyze"], "Missing argument"),
    (["nope"], "No such command"),
]


@pytest.mark.parametrize("argv,needle", BAD_OPTIONS, ids=[" ".join(a) for a, _ in BAD_OPTIONS])
def test_bad_options_exit_2_with_one_line(tmp_path, capsys, argv, needle):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    if argv[0] in ("teach", "calibrate", "demo") and "--home" not in argv:
        argv += ["--home", str(tmp_path / "home")]
    if argv[0] == "teach":
        argv.append("--mental-only")
    assert main(argv) == 2
    _one_error_line(capsys.readouterr().err, needle)


@pytest.mark.parametrize("argv,needle", [
    (["teach", "--shape", "line", "--home", "{tmp}/afile"], "is a file"),
    (["teach", "--shape", "line", "--home", "{tmp}/afile/sub"], "home folder"),
    (["teach", "--shape", "line", "--home", "{tmp}/h", "--out", "{tmp}/afile"], "output folder"),
    (["teach", "--shape", "line", "--home", "{tmp}/h", "--out", "{tmp}/afile/out"], "output folder"),
    (["demo", "--shape", "line", "--home", "{tmp}/h", "--out", "{tmp}/afile"], "output folder"),
    (["calibrate", "--home", "{tmp}/afile"], "is a file"),
    (["render", "--out", "{tmp}/afile"], "output folder"),
    (["analyze", "{tmp}", "--json"], "directory"),
])
def test_unusable_folders_exit_2(tmp_path, capsys, argv, needle):
    (tmp_path / "afile").write_text("not a folder")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(argv) == 2
    _one_error_line(capsys.readouterr().err, needle)


def test_the_installed_command_prints_no_traceback(tmp_path):
    """Through the real entry point (a new interpreter): exit status 2, one stderr line."""
    bad = tmp_path / "nan.json"
    bad.write_text('{"strokes": [[[0, 0], [NaN, 1]]]}')
    env = {**os.environ, "MUJOCO_GL": "egl"}
    for argv in (["teach", "--shape-file", str(bad), "--home", str(tmp_path)], ["teach", "--seed", "x"],
                 ["calibrate", "--poses", "2", "--home", str(tmp_path)]):
        p = subprocess.run([sys.executable, "-m", "shapeshaper", *argv], capture_output=True, text=True, env=env,
                           timeout=120)
        assert p.returncode == 2, (argv, p.stderr)
        assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


# -- fuzzing ---------------------------------------------------------------------------------------

def _check_trace(tr) -> None:
    assert tr.strokes
    for s in tr.strokes:
        assert s.ndim == 2 and s.shape[1] == 2 and len(s) >= 2
        assert np.all(np.isfinite(s))


NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([0, 1e-320, 1e308, -1e308, MAX_COORD, MAX_COORD * 1.0000001]),
)
JSON_LEAF = st.one_of(st.none(), st.booleans(), NUMBERS, st.text(max_size=8))
JSON_VALUE = st.recursive(JSON_LEAF, lambda c: st.lists(c, max_size=5) | st.dictionaries(
    st.sampled_from(["strokes", "units", "rate_hz", "name", "x"]), c, max_size=5), max_leaves=40)
POINT = st.lists(NUMBERS, min_size=0, max_size=3)
TRACE_LIKE = st.fixed_dictionaries(
    {"strokes": st.lists(st.lists(POINT | st.tuples(NUMBERS, NUMBERS).map(list), max_size=6), max_size=4)},
    optional={"units": st.sampled_from(["mm", "px", "cm", 3, None]),
              "rate_hz": st.one_of(st.none(), NUMBERS, st.text(max_size=3)),
              "name": st.one_of(st.text(max_size=5), st.integers())})


def _json_text(obj) -> str:
    return json.dumps(obj, allow_nan=True)  # NaN / Infinity literals on purpose


def _read_or_refuse(read, text):
    """``read(text, where="fuzz")`` under the example's time limit: a valid trace (returned), or a
    one-line InvalidTraceError naming the source (None)."""
    with time_limit(EXAMPLE_LIMIT_S):
        try:
            tr = read(text, where="fuzz")
        except InvalidTraceError as exc:
            assert str(exc).startswith("fuzz") and "\n" not in str(exc)
            return None
    _check_trace(tr)
    assert np.abs(tr.points).max() <= MAX_COORD
    return tr


FUZZ = settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow],
                phases=[Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink])  # no 'explain': slow tracer
"""2,000 examples per reader; failures are kept in hypothesis' example database (.hypothesis/) and
replayed first; every bug found is also an explicit @example."""


@FUZZ
@given(st.one_of(JSON_VALUE.map(_json_text), TRACE_LIKE.map(_json_text), st.text(max_size=60)))
@example('{"strokes": ' + "[" * 100_000 + "]" * 100_000 + "}")
def test_fuzz_trace_reader(text):
    tr = _read_or_refuse(trace_from_json, text)
    if tr is not None:
        assert tr.rate_hz is None or (math.isfinite(tr.rate_hz) and tr.rate_hz > 0)


@FUZZ
@given(st.binary(max_size=200))
def test_fuzz_trace_and_svg_files_of_random_bytes(tmp_path_factory, data):
    from shapeshaper.shapes.svg import load_svg

    d = tmp_path_factory.mktemp("bytes")
    for name, loader in (("x.json", load_trace), ("x.svg", load_svg)):
        (d / name).write_bytes(data)
        with time_limit(EXAMPLE_LIMIT_S):
            try:
                _check_trace(loader(d / name))
            except InvalidTraceError as exc:
                assert "\n" not in str(exc)


SVG_NUM = st.one_of(
    st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).map(lambda v: f"{v:.6g}"),
    st.sampled_from(["0", "-0", ".5", "1e400", "-1e400", "1e12", "1e-400", "1e308", "3.", "+2", "nan", "--1", "1e"]),
)
PATH_TOKEN = st.one_of(st.sampled_from(list("MmLlHhVvCcSsQqTtAaZz") + [" ", ",", "x"]), SVG_NUM)
PATH_D = st.lists(PATH_TOKEN, max_size=25).map(" ".join)
TRANSFORM = st.one_of(st.none(), st.builds(
    lambda name, args: f"{name}({' '.join(args)})",
    st.sampled_from(["matrix", "translate", "scale", "rotate", "skewX", "skewY", "bogus"]),
    st.lists(SVG_NUM, max_size=7)))


def _attrs(d: dict) -> str:
    return " ".join(f'{k}="{v}"' for k, v in d.items() if v is not None)


ELEMENT = st.one_of(
    st.builds(lambda d, t: f"<path {_attrs({'d': d, 'transform': t})}/>", PATH_D, TRANSFORM),
    st.builds(lambda a, b, c, e, t: f"<line {_attrs({'x1': a, 'y1': b, 'x2': c, 'y2': e, 'transform': t})}/>",
              SVG_NUM, SVG_NUM, SVG_NUM, SVG_NUM, TRANSFORM),
    st.builds(lambda a, b, r: f"<circle {_attrs({'cx': a, 'cy': b, 'r': r})}/>", SVG_NUM, SVG_NUM, SVG_NUM),
    st.builds(lambda a, b, rx, ry: f"<ellipse {_attrs({'cx': a, 'cy': b, 'rx': rx, 'ry': ry})}/>",
              SVG_NUM, SVG_NUM, SVG_NUM, SVG_NUM),
    st.builds(lambda a, b, w, h: f"<rect {_attrs({'x': a, 'y': b, 'width': w, 'height': h})}/>",
              SVG_NUM, SVG_NUM, SVG_NUM, SVG_NUM),
    st.builds(lambda pts, tag: f'<{tag} points="{" ".join(pts)}"/>', st.lists(SVG_NUM, max_size=9),
              st.sampled_from(["polyline", "polygon"])),
)
GROUP = st.builds(lambda t, kids: f"<g {_attrs({'transform': t})}>{''.join(kids)}</g>", TRANSFORM,
                  st.lists(ELEMENT, max_size=3))
ROOT_ATTRS = st.fixed_dictionaries({}, optional={
    "width": st.sampled_from(["100mm", "10cm", "4in", "300", "0", "-5mm", "1e400mm", "50%", "abc"]),
    "viewBox": st.one_of(st.lists(SVG_NUM, min_size=3, max_size=5).map(" ".join), st.just("0 0 100 100"))})
SVG_DOC = st.builds(lambda attrs, kids: f'<svg xmlns="http://www.w3.org/2000/svg" stroke="black" {_attrs(attrs)}>'
                    f"{''.join(kids)}</svg>", ROOT_ATTRS, st.lists(ELEMENT | GROUP, max_size=4))


@FUZZ
@given(st.one_of(SVG_DOC, st.text(max_size=80)))
@example(SVG.format('<path d="M10 10 L50 50 Z 0 3"/>'))  # looped forever: close-path takes no numbers
@example(SVG.format('<path d="M0 0 Z Z 1"/>'))
@example(SVG.format("<g>" * 5000 + '<line x2="9"/>' + "</g>" * 5000))  # RecursionError
@example(SVG.format('<path d="M0 0 ' + "l0.1 0.1 " * 200_000 + '"/>'))  # 19 s
@example(SVG.format('<polyline points="' + "1 2 " * 200_000 + '"/>'))
@example(LAUGHS)
@example(SVG.format('<g transform="rotate(1e400)"></g>'))  # math domain error
@example(SVG.format('<g transform="skewX(1e400)"></g>'))
def test_fuzz_svg_reader(text):
    tr = _read_or_refuse(svg_trace, text)
    if tr is not None:  # sampled at <= 0.5 mm, never more line than the limit allows
        assert len(tr.points) <= 2 * MAX_LENGTH_MM / 0.5 + 100 * len(tr.strokes)


@FUZZ
@given(st.text(max_size=300))
@example("ab " * 40_000)
def test_fuzz_text_option(text):
    """``--text`` of any content: a trace in mm, or a one-line UserError; never slow."""
    from shapeshaper.shapes.registry import shape_from_text

    with time_limit(EXAMPLE_LIMIT_S):
        try:
            sh = shape_from_text(text)
        except UserError as exc:
            assert "\n" not in str(exc)
        else:
            _check_trace(sh.trace)


ENV_NUMBER = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10**30), 10**30),
                       st.sampled_from([0, 1, 1e-300, 1e308, True, "1", None]))


@FUZZ
@given(st.dictionaries(st.sampled_from(["scale", "seed", "control_hz", "time_limit_s", "ink_mm_per_px", "max_cps",
                                        "max_tip_step_m", "tip_damping_m", "start_noise_rad", "stray_mm",
                                        "stray_weight", "score_weight", "coverage_tol_mm"]), ENV_NUMBER, max_size=4)
       | st.fixed_dictionaries({"image_size": st.lists(ENV_NUMBER, max_size=3)}))
@example({"image_size": [10**6, 10**6]})
@example({"max_cps": 10**9})
def test_fuzz_environment_settings(kw):
    """The environment's settings: accepted within their stated bounds, else a one-line UserError
    (checked before any room is built, so huge sizes allocate nothing)."""
    from shapeshaper.env.task import EnvConfig

    with time_limit(EXAMPLE_LIMIT_S):
        try:
            cfg = EnvConfig(**kw)
        except UserError as exc:
            assert "\n" not in str(exc)
        else:
            assert cfg.image_size is None or max(cfg.image_size) <= 4096
            assert 1 <= cfg.max_cps <= 1024 and 0 < cfg.time_limit_s <= 3600


def test_the_example_time_limit_stops_an_endless_loop():
    """The per-example limit the fuzz tests rely on does fire, from outside the looping call."""
    from time_limits import ExampleTimeout

    t = time.perf_counter()
    with pytest.raises(ExampleTimeout):
        with time_limit(0.2):
            while True:
                pass
    assert time.perf_counter() - t < 2.0
