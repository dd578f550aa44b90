"""Stereo calibration learned from the robot's own arm babbling (paper Appendix A).

The arm moves through random configurations around the home pose (trunk held, so the eyes stay
where they will be during the demonstration). Before calibrating, the robot knows no paper plane;
it knows its body and its home posture, taught to hold the brush just in front of the easel. So
a pose is kept only when the internal body model predicts the brush tip no more than
``BabbleConfig.reach_beyond_home_m`` farther forward (along the robot's forward axis) than at
home, the workspace prior that keeps the babbling off the easel; then a pose in which either eye
loses the marker (hidden by the hand, out of view) is dropped. At each kept pose the robot reads its joint encoders,
predicts where the magenta marker on its brush is with its internal body model (the kinematic
chain of its own MJCF, :mod:`shapeshaper.motor.chain`), and finds the marker in both eyes.
Those (x, y, z) <-> (u, v) pairs give each eye's 11 DLT parameters (:func:`shapeshaper.vision.dlt.solve_dlt`).

The simulator's truth (the marker's real position, the true cameras) is used only to *report*
how good the learned calibration is (``eval_*`` fields), never to build it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shapeshaper.errors import UserError
from shapeshaper.goal import PaperPlane
from shapeshaper.home import CALIBRATION_FILE, resolve_home
from shapeshaper.lesson.touch import TouchConfig, TouchResult, touch_sheet
from shapeshaper.vision.calib_io import StereoCalibration, load_cached_calibration, save_calibration, values_fingerprint
from shapeshaper.vision.dlt import back_project_to_plane, project, reconstruct, reprojection_errors, solve_dlt
from shapeshaper.vision.gaze import square_pixel_dlt
from shapeshaper.vision.tracking import BRUSH_MARKER, locate
from shapeshaper.world.model import SCENE

__all__ = ["BabbleConfig", "BabbleResult", "babble", "calibrate", "calibration_file", "get_calibration", "paper_dlt",
           "felt_paper_plane", "FELT_PLANE_MAX_DEG", "FELT_PLANE_MAX_MM", "paper_volume", "square_pixel_paper_dlt"]


MAX_POSES = 2000
"""The most arm configurations a calibration babbles through (~25 s of babbling)."""


@dataclass(frozen=True)
class BabbleConfig:
    """How the robot babbles to calibrate its eyes.

    Attributes:
        n_poses: random arm configurations tried.
        seed: random seed (same seed, same calibration).
        spread_rad: half-width of the uniform joint perturbation around home, rad (arm joints).
        move_s: duration of each smooth move between poses, s.
        settle_s: time the arm is held still before looking, s.
        reach_beyond_home_m: reject poses whose brush tip the internal body model predicts
            farther forward (world +y, the robot's forward axis) than this beyond the tip at the
            home pose, m (the body's workspace prior: the home posture holds the brush 3 cm in
            front of the easel; no paper plane is known before the eyes are calibrated).
        outlier_px: after a first fit, samples reprojecting worse than this are dropped (a marker
            half hidden by the hand biases its centroid).
        touch: after babbling, touch a calibration sheet at a grid over the drawing area and add
            the ink dots' pairs to the fit (:mod:`shapeshaper.lesson.touch`); None: babbling only
            (the paper's Appendix A).
    """

    n_poses: int = 80
    seed: int = 0
    spread_rad: float = 0.3
    move_s: float = 0.25
    settle_s: float = 0.15
    reach_beyond_home_m: float = 0.015
    outlier_px: float = 1.5
    touch: TouchConfig | None = TouchConfig()

    def __post_init__(self) -> None:
        if self.n_poses < 6:
            raise UserError(f"calibration needs at least 6 poses (got {self.n_poses})")
        if self.n_poses > MAX_POSES:
            raise UserError(f"calibration babbles through at most {MAX_POSES} poses (got {self.n_poses})")
        if self.seed < 0:
            raise UserError(f"the babbling seed must be >= 0 (got {self.seed})")
        if not (0.0 < self.spread_rad <= 1.5):
            raise UserError(f"babbling spread must be in (0, 1.5] rad (got {self.spread_rad})")
        if not (0.0 <= self.reach_beyond_home_m <= 0.1):
            raise UserError(f"babbling reach beyond home must be in [0, 0.1] m (got {self.reach_beyond_home_m})")


@dataclass(frozen=True)
class BabbleResult:
    """A learned calibration and how it was obtained.

    Attributes:
        calibration: the DLT parameters of both eyes.
        xyz_model: (N, 3) marker positions predicted by the internal body model, m (used).
        uv_left, uv_right: (N, 2) the marker's pixels (used).
        n_tried: poses tried; ``len(xyz_model)`` were used.
        seconds: wall time of babbling + fitting, s.
        eval: evaluation against the simulator's truth (never used to calibrate).
    """

    calibration: StereoCalibration
    xyz_model: np.ndarray
    uv_left: np.ndarray
    uv_right: np.ndarray
    n_tried: int
    seconds: float
    eval: dict = field(default_factory=dict)


def _sample_poses(room, chain, cfg: BabbleConfig) -> np.ndarray:
    rng = np.random.default_rng(cfg.seed)
    q_home = room.q_home
    lo, hi = room.q_min, room.q_max
    margin = 0.02 * (hi - lo)
    forward_limit = float(chain.fk(q_home)[1]) + cfg.reach_beyond_home_m
    arm = np.array([n not in room.body.trunk_joints for n in room.joint_names], dtype=bool)
    poses: list[np.ndarray] = []
    tries = 0
    while len(poses) < cfg.n_poses and tries < 50 * cfg.n_poses:
        tries += 1
        q = q_home.copy()
        q[arm] += rng.uniform(-cfg.spread_rad, cfg.spread_rad, size=int(arm.sum()))  # the trunk holds the head still
        q = np.clip(q, lo + margin, hi - margin)
        if chain.fk(q)[1] > forward_limit:
            continue  # the internal model predicts the brush beyond the home posture's workspace
        poses.append(q)
    return np.array(poses)


def babble(room, cfg: BabbleConfig = BabbleConfig()) -> BabbleResult:
    """Calibrate both eyes by babbling in ``room`` (a :class:`~shapeshaper.world.DrawingRoom`).

    Raises:
        UserError: too few usable views of the marker.
        CalibrationError: degenerate (e.g. coplanar) babbling.
    """
    from shapeshaper.motor.chain import chain_from_model
    from shapeshaper.profiles import minimum_jerk

    t0 = time.perf_counter()
    marker_chain = chain_from_model(room.model, site="brush_marker")
    tip_chain = chain_from_model(room.model, site="brush_tip")
    poses = _sample_poses(room, tip_chain, cfg)
    room.reset()
    dt = room.timestep
    n_move, n_settle = max(1, int(round(cfg.move_s / dt))), max(1, int(round(cfg.settle_s / dt)))
    xyz_seen, uvl_seen, uvr_seen, truth_seen = [], [], [], []
    q_prev = room.q_home
    contact = _PaperTouch(room)  # evaluation only: did the babbling touch the paper?
    # a minimum-jerk move (the teacher's profile; pure numpy, no compiled code), then a settle
    w = minimum_jerk(np.linspace(0.0, 1.0, n_move + 1)[1:])
    for q in poses:
        move = q_prev + w[:, None] * (q - q_prev)
        room.drive(np.vstack([move, np.tile(move[-1], (n_settle, 1))]), after_step=contact.check)
        q_prev = q
        q_read = room.joint_readings()  # the encoders, not the command
        left, right = room.render_pair()
        dl, dr = locate(left, BRUSH_MARKER), locate(right, BRUSH_MARKER)
        if dl.lost or dr.lost:
            continue
        xyz_seen.append(marker_chain.fk(q_read))
        uvl_seen.append((dl.u, dl.v))
        uvr_seen.append((dr.u, dr.v))
        truth_seen.append(room.data.site("brush_marker").xpos.copy())  # evaluation only
    room.reset()
    if len(xyz_seen) < 6:
        raise UserError(f"calibration failed: the brush marker was seen by both eyes in only {len(xyz_seen)} of "
                        f"{len(poses)} poses (need 6)")
    xyz, uvl, uvr, truth = (np.asarray(a, float) for a in (xyz_seen, uvl_seen, uvr_seen, truth_seen))
    keep = _fit_keep(xyz, uvl, uvr, np.ones(len(xyz)), cfg.outlier_px)
    fl, fr = solve_dlt(xyz[keep], uvl[keep]), solve_dlt(xyz[keep], uvr[keep])
    touch_meta: dict = {}
    if cfg.touch is not None:
        touched = touch_sheet(room, tip_chain, marker_chain, fl.L, fr.L, cfg.touch)
        touch_meta = _touch_meta(touched)
        if len(touched.p_contact_world) >= 4:
            # the eyes' DLT for what lies on the paper (ink): the babbling pairs and the touches'
            # dots; the calibration itself stays the babbling's, fitted to the same kind of ball
            # the teacher's pen carries (a ball's image centroid is biased where the hand or the
            # pen's shaft hides part of it, the same way for both balls: the babbling DLT maps the
            # biased centroids back onto the balls' centres)
            n_b = len(xyz)
            xyz_p = np.concatenate([xyz, touched.p_contact_world])
            uvl_p = np.concatenate([uvl, touched.uv_left])
            uvr_p = np.concatenate([uvr, touched.uv_right])
            w = np.concatenate([np.ones(n_b), np.full(len(touched.p_contact_world), float(cfg.touch.weight))])
            keep_p = _fit_keep(xyz_p, uvl_p, uvr_p, w, cfg.outlier_px)
            rep = np.repeat(np.flatnonzero(keep_p), w[keep_p].astype(int))
            pl, pr = solve_dlt(xyz_p[rep], uvl_p[rep]), solve_dlt(xyz_p[rep], uvr_p[rep])
            touch_meta.update(used=int(keep_p[n_b:].sum()), paper_dlt={
                "left": [float(v) for v in pl.L], "right": [float(v) for v in pr.L],
                "reprojection_rms_px": [float(pl.rms_px), float(pr.rms_px)]})
    seconds = time.perf_counter() - t0
    calib = StereoCalibration(
        left=fl.L,
        right=fr.L,
        scene_fingerprint=calibration_fingerprint(cfg, room.board, room.choice.scene),
        n_points=int(keep.sum()),
        reprojection_rms_px=(fl.rms_px, fr.rms_px),
        meta={"seed": cfg.seed, "n_poses": cfg.n_poses, "n_seen": int(len(xyz)), "spread_rad": cfg.spread_rad,
              **({"touch": touch_meta} if touch_meta else {})},
    )
    ev = {**evaluate(room, calib, xyz[keep], truth[keep], uvl[keep], uvr[keep]),
          "babbling_paper_contact_steps": contact.steps}
    if "paper_dlt" in touch_meta:
        paper = StereoCalibration(*paper_dlt(calib), calib.scene_fingerprint, calib.n_points,
                                  calib.reprojection_rms_px)
        ev["paper_dlt"] = {k: v for k, v in evaluate(room, paper, xyz[keep], truth[keep], uvl[keep],
                                                     uvr[keep]).items() if k != "model_vs_true_mm"}
    meta = {**calib.meta, "eval": ev}
    felt = felt_paper_plane(calib)
    if felt is not None and "paper_dlt" in touch_meta:
        # the closer look's cameras, fitted once here rather than in every lesson
        sl, sr = (square_pixel_dlt(L, paper_volume(felt)) for L in paper_dlt(calib))
        meta["touch"] = {**touch_meta, "square_pixel_dlt": {"left": [float(v) for v in sl],
                                                            "right": [float(v) for v in sr]}}
    calib = StereoCalibration(calib.left, calib.right, calib.scene_fingerprint, calib.n_points,
                              calib.reprojection_rms_px, meta=meta)
    return BabbleResult(calib, xyz[keep], uvl[keep], uvr[keep], len(poses), seconds, ev)


def _fit_keep(xyz: np.ndarray, uvl: np.ndarray, uvr: np.ndarray, weight: np.ndarray, outlier_px: float
              ) -> np.ndarray:
    """The samples a DLT fit can explain: fit (each sample ``weight`` times), drop those
    reprojecting worse than ``max(outlier_px, 3 x the median)`` in either eye, refit (twice)."""
    keep = np.ones(len(xyz), bool)
    for _ in range(2):
        rep = np.repeat(np.flatnonzero(keep), weight[keep].astype(int))
        fl, fr = solve_dlt(xyz[rep], uvl[rep]), solve_dlt(xyz[rep], uvr[rep])
        err = np.maximum(reprojection_errors(fl.L, xyz, uvl), reprojection_errors(fr.L, xyz, uvr))
        new_keep = err < max(outlier_px, 3.0 * np.median(err))
        if new_keep.sum() < 6 or np.array_equal(new_keep, keep):
            break
        keep = new_keep
    return keep


def paper_dlt(calib: StereoCalibration) -> tuple[np.ndarray, np.ndarray]:
    """The eyes' DLTs (left, right) for what lies on the paper: fitted with the touch calibration's
    ink dots where there are any (:mod:`shapeshaper.lesson.touch`), else the calibration's own."""
    d = (calib.meta.get("touch") or {}).get("paper_dlt")
    if d:
        left, right = np.asarray(d["left"], float), np.asarray(d["right"], float)
        if left.shape == right.shape == (11,) and np.all(np.isfinite(left)) and np.all(np.isfinite(right)):
            return left, right
    return np.asarray(calib.left, float), np.asarray(calib.right, float)


FELT_PLANE_MAX_DEG = 3.0
"""A perceived paper plane farther than this from the one the brush felt while calibrating means
the board moved since: the felt plane is not used, deg."""
FELT_PLANE_MAX_MM = 5.0
"""...or its point farther than this from the felt plane, mm."""


def felt_paper_plane(calib: StereoCalibration, perceived: PaperPlane | None = None) -> PaperPlane | None:
    """The paper's plane the brush felt while calibrating (the touches' plane: its front surface at
    rest), or None without touches or when ``perceived`` (e.g. the CMG's plane) says the board
    moved since (:data:`FELT_PLANE_MAX_DEG`, :data:`FELT_PLANE_MAX_MM`)."""
    t = calib.meta.get("touch") or {}
    if "paper_point" not in t or "paper_normal" not in t:
        return None
    point, normal = np.asarray(t["paper_point"], float), np.asarray(t["paper_normal"], float)
    if point.shape != (3,) or normal.shape != (3,) or not (np.all(np.isfinite(point)) and np.all(np.isfinite(normal))):
        return None
    felt = PaperPlane(point, normal / np.linalg.norm(normal))
    if perceived is not None:
        angle = float(np.degrees(np.arccos(np.clip(abs(float(perceived.normal @ felt.normal)), 0.0, 1.0))))
        offset_mm = 1000.0 * abs(float(felt.distance(perceived.point[None])[0]))
        if angle > FELT_PLANE_MAX_DEG or offset_mm > FELT_PLANE_MAX_MM:
            return None
    return felt


def paper_volume(paper: PaperPlane) -> np.ndarray:
    """Points (252, 3) where the eyes' DLTs for the paper were learned: a 9 x 7 grid over the
    drawing area on the paper and 2, 4 and 8 cm in front of it (toward the robot), world m."""
    e1, e2 = paper.basis()
    grid = np.array([paper.point + (a * e1 + b * e2) / 1000.0
                     for a in np.linspace(-100.0, 100.0, 9) for b in np.linspace(-75.0, 75.0, 7)])
    return np.vstack([grid - d * paper.normal for d in (0.0, 0.02, 0.04, 0.08)])


def square_pixel_paper_dlt(calib: StereoCalibration, paper: PaperPlane) -> tuple[np.ndarray, np.ndarray]:
    """The eyes' DLTs for the paper (:func:`paper_dlt`) as square-pixel, skew-free pinholes
    agreeing with them over :func:`paper_volume` of ``paper``
    (:func:`~shapeshaper.vision.gaze.square_pixel_dlt`): as stored by the calibration when
    ``paper`` is the plane the brush felt, else fitted now (~10 ms, and ~0.25 s to load the
    least-squares solver)."""
    felt = felt_paper_plane(calib)
    d = (calib.meta.get("touch") or {}).get("square_pixel_dlt")
    if (d and felt is not None and np.array_equal(felt.point, paper.point)
            and np.array_equal(felt.normal, paper.normal)):
        left, right = np.asarray(d["left"], float), np.asarray(d["right"], float)
        if left.shape == right.shape == (11,) and np.all(np.isfinite(left)) and np.all(np.isfinite(right)):
            return left, right
    sl, sr = (square_pixel_dlt(L, paper_volume(paper)) for L in paper_dlt(calib))
    return sl, sr


def _touch_meta(t: TouchResult) -> dict:
    out: dict = {"targets": t.n_targets, "touched": t.n_touched, "dots_seen": int(len(t.p_contact_world)),
                 "stiffness_n_m": float(np.median(t.stiffness_n_m)) if len(t.stiffness_n_m) else None}
    if np.all(np.isfinite(t.paper_normal_world)):
        out.update(paper_point=[float(v) for v in t.paper_point_world],
                   paper_normal=[float(v) for v in t.paper_normal_world], plane_rms_mm=t.plane_rms_mm)
    return out


class _PaperTouch:
    """Counts the physics steps with any contact of the robot with the paper (simulator truth,
    evaluation only: it reports whether the workspace prior kept the babbling off the easel)."""

    def __init__(self, room):
        self.room = room
        self.paper = room.model.geom("paper").id
        self.steps = 0

    def check(self, d) -> None:
        if any(self.paper in (int(d.contact[i].geom[0]), int(d.contact[i].geom[1])) for i in range(d.ncon)):
            self.steps += 1


def evaluate(room, calib: StereoCalibration, xyz_model, xyz_true, uvl, uvr) -> dict:
    """Errors of a calibration against the simulator's truth (evaluation only).

    ``model_vs_true_mm``: the internal model's marker prediction vs the real marker;
    ``calib_points_3d_rms_mm``: stereo reconstruction of the calibration views vs the real marker;
    ``area_grid_3d_rms_mm``: a 9 x 7 grid over the drawing area (on the board where it truly is),
    projected by the true cameras and reconstructed with the learned DLT.
    """
    rec = reconstruct(calib.left, calib.right, uvl, uvr)
    c, h = np.array(room.body.area_center_world), np.array(room.body.area_half_m)
    gx, gz = np.meshgrid(np.linspace(-h[0], h[0], 9), np.linspace(-h[1], h[1], 7))
    grid = room.board.transform(c + np.column_stack([gx.ravel(), np.zeros(gx.size), gz.ravel()]))
    cam_l, cam_r = room.true_camera("left_eye"), room.true_camera("right_eye")
    grid_rec = reconstruct(calib.left, calib.right, cam_l.project(grid), cam_r.project(grid))
    rms = lambda d: float(1000.0 * np.sqrt(np.mean(np.sum(np.square(d), axis=-1))))  # noqa: E731
    # the drawing volume: the paper plane and 2 cm in front of it (toward the robot), where the
    # teacher's pen and the robot's brush are while it matters
    volume = np.concatenate([grid, grid - np.array([0.0, 0.02, 0.0])])
    reproj = np.concatenate([project(L, volume) - cam.project(volume)
                             for L, cam in ((calib.left, cam_l), (calib.right, cam_r))])
    n_true = room.board.transform(c + np.array([0.0, 1.0, 0.0])) - room.board.transform(c)
    n_true = n_true / np.linalg.norm(n_true)  # the true paper's normal (the board may be tilted)
    bias = {}
    for eye, L, cam in (("left", calib.left, cam_l), ("right", calib.right, cam_r)):
        # one eye's ray through the true image of a paper point, met with the true paper plane
        d = back_project_to_plane(L, cam.project(grid), grid[0], n_true) - grid
        bias[eye] = float(1000.0 * np.linalg.norm(d.mean(axis=0)))
    return {
        "model_vs_true_mm": rms(xyz_model - xyz_true),
        "calib_points_3d_rms_mm": rms(rec - xyz_true),
        "area_grid_3d_rms_mm": rms(grid_rec - grid),
        "area_grid_in_plane_rms_mm": rms((grid_rec - grid)[:, [0, 2]]),
        "area_reprojection_rms_px": float(np.sqrt(np.mean(np.sum(np.square(reproj), axis=-1)))),
        "paper_backprojection_bias_mm": bias,
    }


def calibration_fingerprint(cfg: BabbleConfig, board=None, scene: str = SCENE) -> str:
    """Identifies the scene (its files, ``scene`` the scene file's name, and where its board
    stands, a :class:`~shapeshaper.world.scene.BoardPose`; None: nominal) and the babbling: a
    cached calibration is reused while it is unchanged. The eyes are the scene's: one calibration
    serves every body that draws in it."""
    from shapeshaper.world.model import model_files_fingerprint
    from shapeshaper.world.scene import BoardPose

    scene = model_files_fingerprint(scene, board=BoardPose() if board is None else board)
    extra = () if cfg.reach_beyond_home_m == 0.015 else (cfg.reach_beyond_home_m,)
    return values_fingerprint(scene, cfg.n_poses, cfg.seed, cfg.spread_rad, cfg.move_s, cfg.settle_s, *extra,
                              repr(cfg.touch))


def calibration_file(board=None, scene: str = SCENE) -> str:
    """The calibration's file name in the home folder for a scene: ``calibration.json`` for the
    nominal drawing room, a name of its own for another scene file or board (so switching scenes
    keeps both caches)."""
    stem, _, ext = CALIBRATION_FILE.rpartition(".")
    if scene != SCENE:
        stem = f"{stem}-{scene.removeprefix('drawing_room_')}"
    if board is None or board.nominal:
        return f"{stem}.{ext}"
    return f"{stem}-board-tilt{board.tilt_deg:g}-offset{board.offset_mm:g}.{ext}"


def calibrate(room=None, cfg: BabbleConfig = BabbleConfig(), *, board=None, body=None) -> BabbleResult:
    """Babble in ``room`` or in a fresh room (its board at ``board``, None: nominal; ``body`` a
    :class:`~shapeshaper.world.bodies.BodyChoice`, None: the left arm), and return the result
    (nothing is saved). A body that holds no marked brush (not an iCub arm) does not babble: the
    eyes of its scene are calibrated by the iCub arm that draws there
    (``BodyChoice.calibration_choice``)."""
    from shapeshaper.world.bodies import BodyChoice
    from shapeshaper.world.room import DrawingRoom
    from shapeshaper.world.scene import BoardPose

    if room is not None and room.body.is_icub_arm:
        return babble(room, cfg)
    if room is not None:
        board, body = room.board, room.choice
    choice = (BodyChoice() if body is None else body).calibration_choice
    with DrawingRoom(board=BoardPose() if board is None else board, body=choice) as r:
        return babble(r, cfg)


def get_calibration(home=None, *, room=None, cfg: BabbleConfig = BabbleConfig(), force: bool = False,
                    board=None, body=None) -> tuple[StereoCalibration, bool]:
    """The calibration cached under the home folder, or a new one (then cached); (calib, was_cached).

    The cache is kept per scene: ``room``'s scene file and board (or ``body``'s scene and
    ``board`` without a room) are part of its key; every body drawing in a scene shares it.
    """
    scene = SCENE if body is None else body.scene
    if room is not None:
        board, scene = room.board, room.choice.scene
    path = Path(resolve_home(home)) / calibration_file(board, scene)
    if not force:
        cached = load_cached_calibration(path, calibration_fingerprint(cfg, board, scene))
        if cached is not None:
            return cached, True
    result = calibrate(room, cfg, board=board, body=body)
    save_calibration(result.calibration, path)
    return result.calibration, False
