"""Faults in the world: an eye occluded for part or all of the demonstration (the paper's
"pathological conditions"), the marker lost for some frames, degenerate calibration data, a shape
beyond reach, and a physics divergence (BADQACC) detected and reported, never silently reset."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from shapeshaper.errors import CalibrationError, SimulationError, UserError
from shapeshaper.lesson.calibrate import BabbleConfig, babble
from shapeshaper.lesson.demonstration import record_demonstration
from shapeshaper.lesson.observe import MAX_BRIDGE_FRAMES, observe
from shapeshaper.shapes import get_shape


@pytest.fixture(scope="module")
def setup():
    from shapeshaper.world.room import DrawingRoom

    room = DrawingRoom()
    calib = babble(room, BabbleConfig()).calibration
    demos = {name: record_demonstration(room, get_shape(name)) for name in ("bump-up", "S")}
    clean = {name: observe(d, calib) for name, d in demos.items()}
    yield room, calib, demos, clean
    room.close()


def _occlude(demo, eye: str, a: int, b: int, *, background=None):
    """The demonstration with frames [a, b) of one eye hidden: black (a hand over the eye) or,
    with ``background``, the scene without the pen (the pen hidden behind something)."""
    key = f"frames_{eye}"
    frames = getattr(demo, key).copy()
    frames[a:b] = 0 if background is None else background
    return dataclasses.replace(demo, **{key: frames})


@pytest.mark.parametrize("eye", ["left", "right"])
def test_an_eye_blind_for_the_whole_demonstration_is_refused_naming_it(setup, eye):
    _, calib, demos, _ = setup
    d = demos["bump-up"]
    with pytest.raises(UserError, match=f"the {eye} eye saw the teacher's pen in only 0 of {d.n_frames} frames") as e:
        observe(_occlude(d, eye, 0, d.n_frames), calib)
    assert "cannot tell when the pen touches the paper" in str(e.value) and "\n" not in str(e.value)


def test_both_eyes_blind_is_refused(setup):
    _, calib, demos, _ = setup
    d = demos["bump-up"]
    d = _occlude(_occlude(d, "left", 0, d.n_frames), "right", 0, d.n_frames)
    with pytest.raises(UserError, match="neither eye saw the teacher's pen"):
        observe(d, calib)


@pytest.mark.parametrize("eye", ["left", "right"])
@pytest.mark.parametrize("name,k", [("bump-up", 1), ("S", 1), ("S", 3)])
def test_one_eye_occluded_at_a_critical_point_is_bridged_with_the_other(setup, eye, name, k):
    """Degraded: the other eye's ray meets the paper plane (estimated from the stereo frames).
    The CMG keeps its types and the hidden CP moves by less than the chord a time interpolation
    would cut through the hidden stretch."""
    _, calib, demos, clean = setup
    o0 = clean[name]
    f = o0.cmg.critical_points[k].frame
    a, b = f - MAX_BRIDGE_FRAMES // 2, f + MAX_BRIDGE_FRAMES // 2
    o = observe(_occlude(demos[name], eye, a, b), calib)
    assert o.cmg.types == o0.cmg.types
    assert o.avp_left.types == o.avp_right.types == o0.avp_left.types  # the blind eye got the other's view
    assert not o.notes
    err = [np.linalg.norm(p.pos - q.pos) * 1000 for p, q in zip(o.cmg.critical_points, o0.cmg.critical_points)]
    m = o0.marker_world
    chord = m[a - 1] + np.outer(np.linspace(0, 1, b - a + 2)[1:-1], m[b] - m[a - 1])
    sagitta = float(np.max(np.linalg.norm(chord - m[a:b], axis=1)) * 1000)
    assert err[k] < 2.5 and err[k] < sagitta, (err, sagitta)
    assert max(err[:k] + err[k + 1:]) < 1.0


def test_marker_lost_in_both_eyes_for_a_few_frames_is_bridged(setup):
    room, calib, demos, clean = setup
    room.reset()
    room.set_pen(None)
    left, right = room.render_pair()  # the scene without the pen
    d, o0 = demos["S"], clean["S"]
    a = o0.cmg.critical_points[2].frame + 3
    d = _occlude(_occlude(d, "left", a, a + 6, background=left), "right", a, a + 6, background=right)
    o = observe(d, calib)
    assert o.cmg.types == o0.cmg.types and len(o.stroke_frames) == 1
    assert np.all(np.isfinite(o.marker_world)) and not o.notes


def test_an_eye_lost_longer_than_a_bridge_is_said(setup):
    _, calib, demos, clean = setup
    o0 = clean["S"]
    f = o0.cmg.critical_points[2].frame
    o = observe(_occlude(demos["S"], "left", f - 10, f + 10), calib)
    assert len(o.notes) == 1 and o.notes[0].startswith("the left eye lost the pen for 20 frames")
    assert "taken as the pen lifted" in o.notes[0]
    assert len(o.stroke_frames) == 2  # said, and treated as a lift (the robot does not guess)


def test_calibration_from_too_few_or_degenerate_samples_is_refused(monkeypatch):
    from shapeshaper.vision.dlt import solve_dlt

    rng = np.random.default_rng(0)
    uv = rng.uniform(0, 300, size=(20, 2))
    cube = rng.uniform(-0.1, 0.1, size=(20, 3)) + [0, 0.3, 0]
    flat = cube * [1, 0, 1] + [0, 0.3, 0]  # all on one plane: the 11-parameter system is singular
    line = np.outer(np.linspace(0, 1, 20), [0.1, 0.05, 0.02])
    for xyz, n in ((cube[:5], 5), (flat, 20), (line, 20)):
        with pytest.raises(CalibrationError):
            solve_dlt(xyz, uv[:n])
    with pytest.raises(UserError, match="at least 6 poses"):
        BabbleConfig(n_poses=5)
    # the marker never seen (e.g. the brush lost): babbling refuses instead of fitting nothing
    from shapeshaper.lesson import calibrate as cal
    from shapeshaper.vision.tracking import Detection

    monkeypatch.setattr(cal, "locate", lambda img, spec: Detection(0.0, 0.0, 0.0, True))
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom() as room, pytest.raises(UserError, match="seen by both eyes in only 0 of"):
        babble(room, BabbleConfig(n_poses=8))


def test_a_shape_beyond_reach_is_refused_before_learning(setup):
    from shapeshaper.lesson.teach import _check_reach

    room, _, _, clean = setup
    cmg = clean["bump-up"].cmg
    _check_reach(room.model, room.q_home, cmg)  # the real one is reachable
    far = dataclasses.replace(cmg, critical_points=tuple(
        dataclasses.replace(cp, pos=cp.pos + [0.45, 0.0, 0.0]) for cp in cmg.critical_points))  # 45 cm to the right
    with pytest.raises(UserError, match="the arm cannot reach the shape"):
        _check_reach(room.model, room.q_home, far)


def test_a_divergence_while_drawing_is_reported_not_reset(tmp_path, capsys, monkeypatch):
    """BADQACC in the middle of the real drawing: SimulationError through teach, and the CLI says
    it in one line (exit 1); the memory learned before it is kept."""
    import importlib

    import mujoco

    from shapeshaper.cli import main
    from shapeshaper.learning.memory import LongTermMemory

    ex_mod = importlib.import_module("shapeshaper.world.execute")

    real = ex_mod.execute
    calls = {"n": 0}

    def kick(room):
        calls["n"] += 1
        if calls["n"] == 200:  # a bad actuator: an absurd generalised force on the elbow
            room.data.qfrc_applied[room.dof_adr[6]] = 1e30

    def execute(room, q, t, **kw):
        if kw.get("ink") is not None:  # the drawing itself (not the lift / look)
            inner = kw.get("on_step")
            kw["on_step"] = lambda r: (kick(r), inner(r) if inner else None)
        return real(room, q, t, **kw)

    monkeypatch.setattr(ex_mod, "execute", execute)
    rc = main(["teach", "--shape", "line", "--home", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 1, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("shapeshaper: SimulationError: MuJoCo warning mjWARN_BAD") and "diverged" in last
    assert "Traceback" not in err
    assert len(LongTermMemory.open(tmp_path)) > 0  # learned before the fault, kept
    # and the room itself: a diverging step raises, it is not silently reset
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom() as room:
        room.data.qfrc_applied[room.dof_adr[6]] = 1e30
        with pytest.raises(SimulationError, match="BADQACC"):
            room.step(5)
        assert room.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0
