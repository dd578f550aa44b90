"""Pictures of a lesson: they are written (atomically, PNG), have the promised layout, and show
what they claim (the eyes' frames, the CPs' colours, one line per joint and TBG, ink over the
demonstration)."""

from __future__ import annotations

import os
import stat

import cv2
import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.inspect import pictures as P
from shapeshaper.learning.replay import MentalSnapshot


@pytest.fixture(scope="module")
def seen():
    """The teacher's 'bump-up', watched with a small babbled calibration."""
    from shapeshaper.lesson.calibrate import BabbleConfig, babble
    from shapeshaper.lesson.demonstration import record_demonstration
    from shapeshaper.lesson.observe import observe
    from shapeshaper.shapes import get_shape
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom() as room:
        bab = babble(room, BabbleConfig(n_poses=12, seed=3))
        demo = record_demonstration(room, get_shape("bump-up"))
        obs = observe(demo, bab.calibration, robot_model=room.model)
    return demo, obs


@pytest.fixture(scope="module")
def sims(seen):
    """Real mental simulations of the bump: a batch of 6 candidates, scored (Eq. 7)."""
    from shapeshaper.learning import DEFAULT_BOX, Rehearsal, stroke_goals
    from shapeshaper.motor import BodyModel
    from shapeshaper.world.model import load_model
    from shapeshaper.world.reach import solve_tip_ik

    _, obs = seen
    model = load_model()
    body = BodyModel.from_model(model)
    goal = stroke_goals(obs.cmg)[0]
    q0 = solve_tip_ik(model, goal.pressed()[0]).q
    reh = Rehearsal(body, q0, goal)
    rng = np.random.default_rng(0)
    genes = DEFAULT_BOX.lo + rng.random((6, goal.n_targets, 4)) * (DEFAULT_BOX.hi - DEFAULT_BOX.lo)
    genes[:, 0, 2] = 0.0
    sim = reh.simulate(genes, store=True)
    scores = reh.score_simulation(sim, genes)
    cps = np.vstack([reh.p_start[None], reh.p_targets])
    return [MentalSnapshot(f"c{b}", cps, sim.p_virtual_world[b], sim.p_tip_world[b], float(scores[b]), sim.t,
                           sim.q[b], sim.tbg_gain[b]) for b in range(6)], obs.cmg.plane


def _has(img: np.ndarray, rgb, tol: int = 12, min_px: int = 5) -> bool:
    d = np.abs(img.astype(int) - np.asarray(rgb, int)).max(axis=2)
    return int((d <= tol).sum()) >= min_px


def _not_blank(img: np.ndarray) -> None:
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.std() > 10.0
    assert len(np.unique(img.reshape(-1, 3)[::7], axis=0)) > 50  # drawn, not a flat fill


def _read_png(path) -> np.ndarray:
    bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
    assert bgr is not None, path
    return bgr[:, :, ::-1]


def test_demonstration_png(seen, tmp_path):
    demo, obs = seen
    img = P.demonstration_png(demo, obs, tmp_path / "demo.png")
    np.testing.assert_array_equal(_read_png(tmp_path / "demo.png"), img)
    assert img.shape[1] == 2 * 640 + 8 and img.shape[0] > 480 + 2 * 300
    _not_blank(img)
    top = img[30:510]
    assert _has(top, (255, 40, 40), tol=30, min_px=200)  # the red pen-down track over the eyes' frames
    assert _has(top, (20, 90, 200), tol=10)  # a B point's colour (the bump)
    assert _has(top, (200, 40, 40), tol=10)  # an E point's colour
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE((tmp_path / "demo.png").stat().st_mode) == 0o666 & ~mask
    assert [p.name for p in tmp_path.iterdir()] == ["demo.png"]  # no temporary file left


def test_mental_montage_grid_and_score_colours(sims, tmp_path):
    snaps, plane = sims
    img = P.mental_montage_png(snaps, plane, tmp_path / "m.png", cols=4, panel_px=200)
    assert img.shape == (30 + 2 * 200 + 3 * 6, 4 * 200 + 5 * 6, 3)
    _not_blank(img)
    for n, s in enumerate(snaps):  # each panel: predicted path drawn, start star green, score coloured
        r, c = divmod(n, 4)
        y0, x0 = 30 + 6 + r * 206, 6 + c * 206
        panel = img[y0:y0 + 200, x0:x0 + 200]
        assert _has(panel, (20, 20, 120), tol=20, min_px=30), n
        assert _has(panel, (0, 170, 0), tol=10), n
        score_box = panel[170:200, :110]
        good = s.score >= config.S_TG
        assert _has(score_box, (0, 140, 0), tol=10) == good, (n, s.score)
        assert _has(score_box, (200, 40, 40), tol=10) == (not good), (n, s.score)
    assert (tmp_path / "m.png").stat().st_size > 5000
    with pytest.raises(InvalidArgumentError, match="no mental simulation"):
        P.mental_montage_png([], plane)


def test_joints_and_gains_png_draws_each_joint_and_tbg(sims, tmp_path):
    snaps, _ = sims
    s = snaps[0]
    img = P.joints_and_gains_png(s, tmp_path / "j.png", width=1000)
    assert img.shape[1] == 1000 and img.shape[0] == 30 + 230 + 330 + 250
    _not_blank(img)
    joints = img[30 + 230: 30 + 230 + 330 - 60]  # the joints plot, above its legend
    drawn = sum(_has(joints, c, tol=25, min_px=20) for c in P.PALETTE[:10])
    assert drawn >= 9  # lines of (nearly) every joint; two may overlap
    gains = img[30 + 230 + 330: 30 + 230 + 330 + 250 - 40]
    for k in range(s.tbg_gain.shape[1]):
        assert _has(gains, P.PALETTE[k], tol=25, min_px=20), k
    with pytest.raises(InvalidArgumentError, match="joint trajectory"):
        P.joints_and_gains_png(MentalSnapshot("x", None, s.p_virtual_world, s.p_tip_world))


def test_ink_over_demo_shows_ink_on_the_demonstration(seen, tmp_path):
    """A sheet inked exactly along the placed demonstration: ink pixels where the demo is green."""
    import mujoco

    from shapeshaper.world.ink import Ink
    from shapeshaper.world.model import load_model

    demo, obs = seen
    model = load_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_kinematics(model, data)
    ink = Ink(model)
    tl = demo.timeline
    p = tl.p_world(demo.placement)[(tl.stroke == 0) & (tl.lift_m <= 1e-4)]
    ink.add_stroke(ink.world_to_paper_mm(data, p))
    img = P.ink_over_demo_png(ink, demo, data, tmp_path / "ink.png", cmg=obs.cmg)
    _not_blank(img)
    body = img[30:]
    assert 500 <= max(body.shape[:2]) <= 700  # auto zoom: the longer side ~600 px
    dark = lambda im: int((im.astype(int).sum(axis=2) < 3 * 70).sum())  # noqa: E731
    shade = P.DEMO_ALPHA * np.array(P.DEMO_RGB) + (1 - P.DEMO_ALPHA) * 255.0  # the demo's green on white paper
    green = lambda im: int((np.abs(im.astype(float) - shade).max(axis=2) <= 25).sum())  # noqa: E731
    assert dark(body) > 2000  # the ink line
    assert _has(body, (20, 90, 200), tol=10)  # the CMG's B point
    blank = P.ink_over_demo_png(Ink(model), demo, None, cmg=obs.cmg)[30:]
    assert dark(blank) < 300  # a blank sheet: no ink (the scale bar's text only)
    assert green(blank) > 1000  # the demonstration, all visible
    assert green(body) < 0.2 * green(blank)  # the ink drawn along it lies on top of it


def test_the_pictures_load_without_rerun_and_every_inspect_name_resolves():
    """A lesson's pictures need no rerun (only recordings do): importing them leaves rerun
    unloaded; every name of ``shapeshaper.inspect.__all__`` still resolves, from its submodule."""
    import subprocess
    import sys

    code = ("import sys, shapeshaper.inspect.pictures, shapeshaper.inspect as i; "
            "assert 'rerun' not in sys.modules, 'rerun loaded'; "
            "assert i.lesson_pictures is shapeshaper.inspect.pictures.lesson_pictures; "
            "[getattr(i, n) for n in i.__all__]; assert 'rerun' in sys.modules; "
            "assert sorted(set(i.__all__)) == sorted(i._EXPORTS); print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
