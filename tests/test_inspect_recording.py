"""The rerun recording of a lesson: it verifies (``rerun rrd verify``), holds the listed entities on
their timelines, places the room's geometry where MuJoCo has it, follows the brush's ink, and the
commands write it with ``--rrd``."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess

import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.errors import UserError

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

from shapeshaper.inspect import (  # noqa: E402
    ENTITIES,
    geom_entity,
    open_recording,
    record_lesson,
)
from shapeshaper.learning.replay import SimulationLog, explore_stroke, learned_simulations  # noqa: E402

RERUN = shutil.which("rerun")


def _verify(path) -> subprocess.CompletedProcess:
    return subprocess.run([RERUN, "rrd", "verify", str(path)], capture_output=True, text=True, timeout=120)


def _read(path) -> dict:
    """entity path -> {"rows": n, "timelines": set, "static": bool, "chunks": [record batches]}."""
    out: dict = {}
    for ch in RrdReader(str(path)).store().stream():
        e = out.setdefault(ch.entity_path.lstrip("/"), {"rows": 0, "timelines": set(), "static": ch.is_static,
                                                         "chunks": []})
        e["rows"] += ch.num_rows
        e["timelines"].update(ch.timeline_names)
        e["chunks"].append(ch.to_record_batch())
    return out


def _at_scene_start(entity: dict, name: str):
    """The value of component ``name`` in the row logged by ``log_scene`` (the one with a demo_frame)."""
    for rb in entity["chunks"]:
        if name in rb.schema.names and "demo_frame" in rb.schema.names:
            for v, f in zip(rb.column(name).to_pylist(), rb.column("demo_frame").to_pylist()):
                if f == 0:
                    return np.array(v[0])
    raise AssertionError(f"no scene-start row of {name}")


def _column(entity: dict, name: str) -> list:
    vals = []
    for rb in entity["chunks"]:
        if name in rb.schema.names:
            vals.extend(rb.column(name).to_pylist())
    return vals


@pytest.fixture(scope="module")
def lesson(tmp_path_factory):
    """A small real lesson, recorded live: babbling, the teacher's 'bump-up', learning from
    scratch (mental simulations through a SimulationLog), two drawing attempts (shadow ink), the summary."""
    from shapeshaper.learning import LearnConfig, learn_drawing
    from shapeshaper.lesson.calibrate import BabbleConfig, babble
    from shapeshaper.lesson.demonstration import record_demonstration
    from shapeshaper.lesson.draw import draw_once
    from shapeshaper.lesson.observe import observe
    from shapeshaper.motor import BodyModel
    from shapeshaper.shapes import get_shape
    from shapeshaper.world.room import DrawingRoom

    path = tmp_path_factory.mktemp("rrd") / "lesson.rrd"
    room = DrawingRoom()
    try:
        rec = open_recording(path)
        rec.log_scene(room.model, room.data)
        home_xpos, home_xquat = room.data.xpos.copy(), room.data.xquat.copy()
        home_geom = (room.data.geom_xpos.copy(), room.data.geom_xmat.copy())
        bab = babble(room, BabbleConfig(n_poses=12, seed=3))
        rec.log_calibration(bab)
        demo = record_demonstration(room, get_shape("bump-up"))
        obs = observe(demo, bab.calibration, robot_model=room.model)
        rec.log_demonstration(demo, obs)
        room.reset()
        body = BodyModel.from_model(room.model)
        drawing = learn_drawing(body, room.joint_readings(), obs.cmg, memory=None, cfg=LearnConfig())
        from shapeshaper.learning.rehearsal import stroke_goals

        res, tap = explore_stroke(body, drawing.strokes[0].q[0], stroke_goals(obs.cmg)[0],
                                  log=SimulationLog(rec.log_explored, keep=8))
        snaps = learned_simulations(drawing, obs.cmg, body)
        n_explored = rec.mental_index
        for s in snaps:
            rec.log_mental_simulation(None, s)
        inks = []
        for _ in range(2):  # two attempts: the clock restarts, the recording's time goes on
            ex, ink = draw_once(room, drawing.program, on_step=rec.on_step)
            inks.append(ink)
            shadow = [s.copy() for s in rec._shadow.strokes]
        rec.log_execution(ex)
        rec.log_paper(ink)
        rec.log_final({"shape": demo.name, "best_mental_score": drawing.score, "ink_score": 0.5})
        rec.close()
        yield {"path": path, "demo": demo, "obs": obs, "bab": bab, "drawing": drawing, "snaps": snaps, "ink": inks[-1],
               "shadow_last": shadow, "ex": ex, "episodes": list(rec.episodes), "home_xpos": home_xpos,
               "home_xquat": home_xquat, "home_geom": home_geom, "model": room.model, "n_explored": n_explored,
               "tap": tap, "search": res, "seconds": rec.seconds, "entities": _read(path)}
    finally:
        room.close()


@pytest.mark.skipif(RERUN is None, reason="the rerun CLI is not installed")
def test_recording_verifies(lesson):
    r = _verify(lesson["path"])
    assert r.returncode == 0, r.stderr[-2000:]
    assert "verified without error" in (r.stdout + r.stderr)


def test_recording_holds_the_listed_entities(lesson):
    ents = lesson["entities"]
    for stage, paths in ENTITIES.items():
        for p in paths:
            assert any(e == p or e.startswith(p + "/") for e in ents), f"{stage}: {p} missing"
    for name in config.DRIVEN_JOINTS:
        assert any(e.startswith("robot/joints/J") and e.endswith(name) for e in ents), name
        assert any(e.startswith("robot/q_ref/J") and e.endswith(name) for e in ents), name
    m = lesson["model"]
    assert "world/bodies/l_hand" in ents and ents["world/bodies/l_hand"]["timelines"] >= {
        "demo_frame", "mental_sim", "physics_time", "babble_pose"}
    meshes = [e for e, v in ents.items() if any("Mesh3D:vertex_positions" in rb.schema.names for rb in v["chunks"])]
    n_mesh_geoms = sum(1 for g in range(m.ngeom) if m.geom_type[g] == 7 and m.geom_group[g] in (2, 3))
    assert len(meshes) == n_mesh_geoms and all(ents[e]["static"] for e in meshes)


def test_timelines_follow_the_lesson(lesson):
    ents, demo = lesson["entities"], lesson["demo"]
    for eye in ("left_eye", "right_eye"):
        img = ents[f"world/eyes/{eye}/image"]
        assert img["rows"] == demo.n_frames and "demo_frame" in img["timelines"]
        assert all(t == ["image/jpeg"] for t in _column(img, "EncodedImage:media_type"))
        assert ents[f"world/eyes/{eye}/calibration"]["rows"] == len(lesson["bab"].xyz_model)
    n_sims = lesson["n_explored"] + len(lesson["snaps"])
    assert lesson["n_explored"] == lesson["search"].n_sims == lesson["tap"].n_seen
    assert ents["world/mental/predicted"]["rows"] == n_sims
    assert ents["scores/mental"]["rows"] == n_sims
    assert "mental_time" in ents[f"mental/sim_{lesson['n_explored']:04d}/joints/J6_l_elbow"]["timelines"]
    # physics: ~30 Hz over both attempts, the second after the first
    (a0, a1), (b0, b1) = lesson["episodes"]
    assert b0 > a1 > a0 and b1 > b0
    n_exec = ents["world/brush/tip"]["rows"]
    expect = 30.0 * ((a1 - a0) + (b1 - b0))
    assert abs(n_exec - expect) <= 4, (n_exec, expect)
    assert ents["robot/q_ref/J6_l_elbow"]["rows"] == len(lesson["ex"].t)


def _times(entity: dict, timeline: str) -> np.ndarray:
    """The (non-null) times of an entity's rows on a duration timeline, s."""
    import pyarrow as pa

    out = []
    for rb in entity["chunks"]:
        if timeline in rb.schema.names:
            col = rb.column(timeline).drop_null().cast(pa.int64())
            out.extend(col.to_pylist())
    return np.array(out, float) * 1e-9


def test_lesson_time_runs_from_the_first_frame_to_the_last_ink(lesson):
    """One clock for the whole lesson: babbling, then the demonstration in real time, then the
    mental simulations, then the drawing (both attempts), then the final scores."""
    ents, demo = lesson["entities"], lesson["demo"]
    babble = _times(ents["world/calibration/marker_model"], "lesson_time")
    frames = _times(ents["world/eyes/left_eye/image"], "lesson_time")
    sims = _times(ents["world/mental/predicted"], "lesson_time")
    tip = _times(ents["world/brush/tip"], "lesson_time")
    ink = _times(ents["world/ink/strokes"], "lesson_time")
    final = _times(ents["scores/final/ink_score"], "lesson_time")
    assert len(frames) == demo.n_frames and len(tip) == ents["world/brush/tip"]["rows"]
    assert babble.max() < frames.min() < frames.max() < sims.min() < sims.max() < tip.min() <= tip.max() < final.min()
    np.testing.assert_allclose(np.diff(np.sort(frames)), 1.0 / demo.rate_hz, atol=1e-6)  # the teacher's real time
    phys = _times(ents["world/brush/tip"], "physics_time")
    np.testing.assert_allclose(np.sort(tip) - np.sort(phys), (np.sort(tip) - np.sort(phys))[0], atol=1e-6)
    assert ink.max() <= tip.max() + 1e-9


def test_logged_geometry_is_where_mujoco_has_it(lesson):
    """Body pose (logged at the scene's start) composed with the geom's static pose = MuJoCo's geom pose."""
    from scipy.spatial.transform import Rotation

    ents, m = lesson["entities"], lesson["model"]
    gxpos, gxmat = lesson["home_geom"]
    checked = 0
    for name in ("l_forearm", "l_hand", "brush", "chest"):
        b = m.body(name).id
        body = ents[f"world/bodies/{name}"]
        t_b = _at_scene_start(body, "Transform3D:translation")
        q_b = _at_scene_start(body, "Transform3D:quaternion")
        np.testing.assert_allclose(t_b, lesson["home_xpos"][b], atol=1e-6)
        R_b = Rotation.from_quat(q_b).as_matrix()
        for g in range(m.ngeom):
            if m.geom_bodyid[g] != b or m.geom_group[g] not in (0, 2, 3):
                continue
            e = ents[geom_entity(m, g)]
            t_g = np.array(_column(e, "Transform3D:translation")[0][0])
            R_g = Rotation.from_quat(_column(e, "Transform3D:quaternion")[0][0]).as_matrix()
            np.testing.assert_allclose(t_b + R_b @ t_g, gxpos[g], atol=1e-5)
            np.testing.assert_allclose(R_b @ R_g, gxmat[g].reshape(3, 3), atol=1e-5)
            checked += 1
    assert checked >= 4
    # the poses streamed as columns during execution: the first one (one physics step after the
    # home pose the drawing starts from) is the home pose, quaternion order included
    hand = ents["world/bodies/l_hand"]
    for rb in hand["chunks"]:
        if "physics_time" in rb.schema.names and "demo_frame" not in rb.schema.names:
            t = rb.column("physics_time").to_numpy()
            k = int(np.argmin(t))
            q = np.array(rb.column("Transform3D:quaternion").to_pylist()[k][0])
            x = np.array(rb.column("Transform3D:translation").to_pylist()[k][0])
            b = m.body("l_hand").id
            np.testing.assert_allclose(x, lesson["home_xpos"][b], atol=2e-3)
            np.testing.assert_allclose(np.abs(q @ lesson["home_xquat"][b][[1, 2, 3, 0]]), 1.0, atol=1e-3)
            break
    else:
        raise AssertionError("no streamed pose")


def test_2d_points_use_rerun_pixel_centres(lesson):
    """shapeshaper's pixel (i, j) has its centre at (i, j); rerun's at (i + 0.5, j + 0.5)."""
    ents, obs = lesson["entities"], lesson["obs"]
    pts = _column(ents["world/eyes/left_eye/avp"], "Points2D:positions")[0]
    np.testing.assert_allclose(np.array(pts), obs.avp_left.positions + 0.5, atol=1e-3)  # float32
    labels = _column(ents["world/eyes/left_eye/avp"], "Points2D:labels")[0]
    assert [s.split(":")[1] for s in labels] == list(obs.avp_left.types)
    cmg_labels = _column(ents["world/cmg/points"], "Points3D:labels")[0]
    assert [s.split(":")[1] for s in cmg_labels] == list(obs.cmg.types)


def test_shadow_ink_is_the_real_ink(lesson):
    """The recording's own Ink on a copy of the model records exactly the strokes of the real sheet."""
    real, shadow = lesson["ink"].strokes, lesson["shadow_last"]
    assert len(real) >= 1 and len(real) == len(shadow)
    for a, b in zip(real, shadow):
        np.testing.assert_array_equal(a, b)
    last = _column(lesson["entities"]["paper/ink"], "LineStrips2D:strips")[-1]
    assert len(last) == len(real)


def test_learned_simulation_replay_is_exact(lesson):
    for sl, snap in zip(lesson["drawing"].strokes, lesson["snaps"]):
        np.testing.assert_array_equal(snap.p_tip_world, sl.p_tip_world)
        assert snap.tbg_gain is not None and snap.tbg_gain.shape[1] == len(sl.genes)
        assert snap.score == pytest.approx(sl.score)


def test_simulation_log_keeps_a_spread_and_the_best(lesson):
    tap, res = lesson["tap"], lesson["search"]
    snaps = tap.snapshots
    assert 2 <= len(snaps) <= 8
    assert max(s.score for s in snaps) == pytest.approx(res.best_score)
    idx = [int(s.label[1:].split()[0]) for s in snaps]
    assert idx == sorted(idx) and idx[0] == 1


def test_final_summary_and_scores(lesson):
    ents = lesson["entities"]
    assert ents["summary"]["static"]
    text = _column(ents["summary"], "TextDocument:text")[0][0]
    assert "bump-up" in text and "best_mental_score" in text
    assert set(e for e in ents if e.startswith("scores/final/")) == {"scores/final/best_mental_score",
                                                                     "scores/final/ink_score"}
    assert ents["paper/texture"]["static"]


def test_open_recording_writes_atomically_and_refuses_bad_names(tmp_path):
    with pytest.raises(UserError, match=r"\.rrd"):
        open_recording(tmp_path / "lesson.txt")
    with pytest.raises(RuntimeError):
        with open_recording(tmp_path / "a.rrd") as rec:
            rec.log_final({"shape": "x"})
            assert not (tmp_path / "a.rrd").exists()  # not there until closed
            raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []  # aborted: nothing left behind
    with open_recording(tmp_path / "b.rrd") as rec:
        rec.log_final({"shape": "x"})
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE((tmp_path / "b.rrd").stat().st_mode) == 0o666 & ~mask
    assert [p.name for p in tmp_path.iterdir()] == ["b.rrd"]


def test_record_lesson_after_the_fact(lesson, tmp_path):
    """record_lesson logs a lesson summary's demonstration, learned simulations and summary."""
    from types import SimpleNamespace

    s = SimpleNamespace(observation=lesson["obs"], demonstration=lesson["demo"], drawing=lesson["drawing"], real=None,
                        to_json=lambda: {"shape": "bump-up", "best_mental_score": lesson["drawing"].score})
    with open_recording(tmp_path / "after.rrd") as rec:
        record_lesson(rec, s)
    ents = _read(tmp_path / "after.rrd")
    assert ents["world/eyes/right_eye/image"]["rows"] == lesson["demo"].n_frames
    assert ents["world/mental/predicted"]["rows"] == len(lesson["drawing"].strokes)
    assert "summary" in ents


@pytest.mark.skipif(RERUN is None, reason="the rerun CLI is not installed")
def test_demo_and_calibrate_commands_write_rrd(tmp_path, capsys):
    from shapeshaper.cli import main

    home = tmp_path / "home"
    assert main(["calibrate", "--home", str(home), "--poses", "12", "--rrd", str(tmp_path / "cal.rrd")]) == 0
    capsys.readouterr()
    assert main(["demo", "--shape", "line", "--out", str(tmp_path / "d"), "--home", str(home), "--json",
                 "--rrd", str(tmp_path / "demo.rrd"), "--spawn"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["outputs"]["rrd"] == str(tmp_path / "demo.rrd")
    assert (tmp_path / "d" / "demonstration.png").stat().st_size > 10_000
    for f in ("cal.rrd", "demo.rrd"):
        assert _verify(tmp_path / f).returncode == 0
    cal = _read(tmp_path / "cal.rrd")
    assert cal["world/calibration/marker_model"]["rows"] >= 6
    demo = _read(tmp_path / "demo.rrd")
    assert demo["world/eyes/left_eye/image"]["rows"] == doc["frames"]
    assert main(["demo", "--shape", "line", "--out", str(tmp_path / "d"), "--spawn"]) == 2
    assert "--spawn needs --rrd" in capsys.readouterr().err


def test_live_recording_streams_the_same_drawing(lesson, tmp_path):
    """live=True (a viewer watching) sends the drawing about once a second: same instants, same ink."""
    from shapeshaper.lesson.draw import draw_once
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom() as room, open_recording(tmp_path / "live.rrd", live=True) as rec:
        ex, ink = draw_once(room, lesson["drawing"].program, on_step=rec.on_step)
        sent_before_end = len(rec._buf) < rec.physics_hz  # all but the last second already sent
        rec.log_execution(ex)
    assert sent_before_end
    ents = _read(tmp_path / "live.rrd")
    (a0, a1), = rec.episodes
    assert abs(ents["world/brush/tip"]["rows"] - 30.0 * (a1 - a0)) <= 2
    last = _column(ents["paper/ink"], "LineStrips2D:strips")
    assert len(last[-1]) == len(ink.strokes) >= 1
    if RERUN is not None:
        assert _verify(tmp_path / "live.rrd").returncode == 0


@pytest.mark.skipif(RERUN is None, reason="the rerun CLI is not installed")
def test_teach_command_writes_rrd_and_pictures(tmp_path, capsys):
    from shapeshaper.cli import main

    out = tmp_path / "out"
    assert main(["teach", "--shape", "line", "--mental-only", "--home", str(tmp_path / "home"), "--json",
                 "--out", str(out), "--rrd", str(out / "lesson.rrd")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["outputs"]["rrd"] == str(out / "lesson.rrd")
    for name in ("demonstration", "mental_montage", "joints_gains"):
        assert doc["outputs"][f"{name}_png"] == str(out / f"{name}.png")
        assert (out / f"{name}.png").stat().st_size > 5_000
    assert _verify(out / "lesson.rrd").returncode == 0
    ents = _read(out / "lesson.rrd")
    # every explored mental simulation, those following the teacher's line, then each stroke's
    # learned one (with its series)
    assert doc["line_simulations"] > 0
    assert ents["world/mental/predicted"]["rows"] == (doc["mental_simulations"] + doc["line_simulations"]
                                                      + len(doc["strokes"]))
    assert "summary" in ents and "world/cmg/points" in ents


def test_teach_recording_holds_every_explored_simulation_in_lesson_order(tmp_path):
    """With a LessonObserver, teach logs the demonstration when seen, then every mental
    simulation learning explores (not only the learned one), then the drawing: on lesson_time
    the first mental simulation follows the last demonstration frame."""
    from shapeshaper.inspect import LessonObserver, open_recording, record_lesson
    from shapeshaper.lesson.teach import teach

    path = tmp_path / "lesson.rrd"
    with open_recording(path) as rec:
        obs = LessonObserver(rec)
        s = teach("bump-up", home=tmp_path / "home", mental_only=True, observer=obs)
        record_lesson(rec, s, observer=obs)
    assert obs.n_logged >= s.mental_simulations  # every explored one (below the cap) was logged
    assert _verify(path).returncode == 0
    data = _read(path)
    mental = data["world/mental/predicted"]
    assert mental["rows"] >= s.mental_simulations
    import pyarrow as pa

    def times(entity):
        return [v for rb in entity["chunks"] if "lesson_time" in rb.schema.names
                for v in rb.column("lesson_time").cast(pa.int64()).to_pylist() if v is not None]

    t_mental = times(mental)
    frames = [e for k, e in data.items() if k.startswith("world/eyes/") and "demo_frame" in e["timelines"]]
    t_demo = [v for e in frames for v in times(e)]
    assert t_mental and t_demo
    assert min(t_mental) > max(t_demo)
