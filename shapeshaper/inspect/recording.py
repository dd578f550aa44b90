"""A rerun recording of a lesson: from the teacher's first frame to the last drop of ink.

One :class:`LessonRecording` wraps one :class:`rerun.RecordingStream` that the caller created
and passes in (never a global stream); each method takes a stage's own objects and logs them.
:func:`open_recording` makes a stream that writes an ``.rrd`` file (atomically: a temporary
file replaced on :meth:`LessonRecording.close`) and, with ``spawn``, also streams to a viewer.

**Timelines**

- ``lesson_time`` (duration, s): the whole lesson on one clock, stage after stage in the order
  logged (babbling 0.1 s per view, the demonstration in real time, 0.25 s per mental simulation,
  the drawing in physics time; 0.5 s between stages): play it from the teacher's first frame to
  the last drop of ink.
- ``babble_pose`` (sequence): the calibration views of the arm's babbling.
- ``demo_frame`` (sequence): the teacher's demonstration, one step per camera frame (30 fps).
- ``mental_sim`` (sequence): one step per mental simulation logged.
- ``mental_time`` (duration; 1 s = 1 TBG time unit): samples inside one mental simulation.
- ``physics_time`` (duration, s): the simulator's clock while the robot draws.

**Entities** (world frame = the paper's egocentric frame, metres; see :data:`ENTITIES`)

- ``world/bodies/<body>``: each body's pose (``rr.Transform3D`` from ``xpos``/``xquat``), with its
  visual geoms as static children ``world/bodies/<body>/<geom>`` (robot meshes as ``rr.Mesh3D``
  from ``model.mesh_vert``/``mesh_face``; boxes, capsules, spheres, cylinders of the room).
- ``world/eyes/<eye>``: camera pose + pinhole (MuJoCo cameras look along -z, y up: RUB);
  ``.../image`` (JPEG), ``.../pen`` (the tracked marker), ``.../strokes`` (pen-down strokes),
  ``.../avp`` (the eye's AVP, labelled critical points), ``.../calibration`` (babbling views).
- ``world/teacher/pen`` (the marker as reconstructed by the learned stereo DLT),
  ``world/teacher/pen_true`` (simulator truth, for evaluation).
- ``world/cmg/points`` (labelled CPs), ``world/cmg/strokes``, ``world/cmg/normal``.
- ``world/mental/virtual``, ``world/mental/predicted``, ``world/mental/targets`` per mental sim;
  ``scores/mental`` and ``scores/best_mental``; ``mental/sim_<i>/joints/<J>`` and
  ``mental/sim_<i>/tbg/cp<k>`` over ``mental_time`` for simulations that stored them.
- ``world/brush/tip``, ``world/ink/strokes``, ``paper/ink`` and ``paper/cmg`` (texels of the paper),
  ``robot/joints/<J>``,
  ``robot/q_ref/<J>``, ``robot/contact_force``, during execution; ``paper/texture`` at the end.
- ``summary`` (markdown) and ``scores/final/<name>``.

Pixel convention: shapeshaper puts pixel (i, j)'s centre at (i, j); rerun at (i + 0.5, j + 0.5).
2-D points and the principal point are shifted by half a pixel when logged.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from shapeshaper import config
from shapeshaper.shapes.geometry import arc_length

__all__ = [
    "APPLICATION_ID",
    "TIMELINES",
    "ENTITIES",
    "LessonRecording",
    "MentalSnapshot",
    "open_recording",
    "cli_recording",
    "default_blueprint",
    "has_display",
    "geom_entity",
    "learned_simulations",
    "MentalTap",
    "explore_stroke",
    "record_lesson",
]

APPLICATION_ID = "shapeshaper"
"""rerun application id of every shapeshaper recording."""

TIMELINES = ("lesson_time", "babble_pose", "demo_frame", "mental_sim", "mental_time", "physics_time")
"""The timelines of a lesson recording."""

ENTITIES = {
    "scene": ("world/bodies", "world/eyes/left_eye", "world/eyes/right_eye"),
    "calibration": ("world/calibration/marker_model", "world/eyes/left_eye/calibration",
                    "world/eyes/right_eye/calibration"),
    "demonstration": ("world/eyes/left_eye/image", "world/eyes/right_eye/image", "world/eyes/left_eye/pen",
                      "world/eyes/right_eye/pen", "world/eyes/left_eye/avp", "world/eyes/right_eye/avp",
                      "world/teacher/pen", "world/cmg/points", "world/cmg/strokes"),
    "mental": ("world/mental/virtual", "world/mental/predicted", "scores/mental"),
    "execution": ("world/brush/tip", "world/ink/strokes", "paper/ink", "robot/contact_force"),
    "final": ("summary",),
}
"""Entity paths each stage logs (prefixes; per-body, per-joint and per-simulation children too)."""

EYE_NAMES = ("left_eye", "right_eye")

STAGE_GAP_S = 0.5
"""Gap between two stages on ``lesson_time``, s."""
BABBLE_STEP_S = 0.1
"""``lesson_time`` per babbling view, s."""
MENTAL_STEP_S = 0.25
"""``lesson_time`` per mental simulation, s (imagination is shown compressed)."""

_CP_COLORS = {  # RGB, as in shapeshaper.ct.plot (which is BGR)
    "E": (200, 40, 40), "B": (20, 90, 200), "W": (160, 40, 160), "D": (140, 140, 0), "X": (0, 130, 0),
    "C": (230, 100, 0), "T": (0, 70, 130), "S": (90, 0, 90), "Co": (90, 160, 0), "P": (120, 30, 30),
    "A": (0, 120, 120),
}
_GEOM_GROUPS_SHOWN = (0, 2, 3)  # room, robot visual, head (group 4 = collision capsules, 1 = hidden)


def geom_entity(model: mujoco.MjModel, g: int) -> str:
    """Entity path of geom ``g``: ``world/bodies/<body>/<geom name>`` (an unnamed mesh geom is
    named after its mesh, ``<mesh>_g<id>``; any other unnamed geom ``geom<id>``)."""
    b = int(model.geom_bodyid[g])
    name = model.geom(g).name
    if not name:
        t = int(model.geom_type[g])
        name = (f"{model.mesh(int(model.geom_dataid[g])).name}_g{g}" if t == mujoco.mjtGeom.mjGEOM_MESH
                else f"geom{g}")
    return f"world/bodies/{model.body(b).name or f'body{b}'}/{name}"


def has_display() -> bool:
    """A display is available to open a viewer (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _rgba8(rgba) -> tuple[int, int, int, int]:
    c = np.clip(np.asarray(rgba, float), 0.0, 1.0)
    return tuple(int(round(255 * v)) for v in c)


def _xyzw(quat_wxyz) -> list[float]:
    w, x, y, z = (float(v) for v in quat_wxyz)
    return [x, y, z, w]


def _px(uv: np.ndarray) -> np.ndarray:
    """shapeshaper pixel coordinates (centre of pixel i at i) -> rerun's (centre at i + 0.5)."""
    return np.asarray(uv, float).reshape(-1, 2) + 0.5


def _thin(points: np.ndarray, min_step: float) -> np.ndarray:
    """Points of a polyline about ``min_step`` apart along it (one per ``min_step`` of arc length;
    first and last kept)."""
    p = np.asarray(points, float)
    if len(p) <= 2 or min_step <= 0:
        return p
    s = arc_length(p)
    bins = np.floor(s / min_step).astype(np.int64)
    keep = np.flatnonzero(np.diff(bins, prepend=-1) > 0)
    if keep[-1] != len(p) - 1:
        keep = np.append(keep, len(p) - 1)
    return p[keep]


def _vertex_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    n = np.zeros_like(v)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])  # area-weighted face normals
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(ln > 0, ln, 1.0)


def _timed(fn):
    """Add the wall time of a logging method to ``self.seconds``."""
    import functools

    @functools.wraps(fn)
    def wrapper(self, *a, **kw):
        t0 = time.perf_counter()
        try:
            return fn(self, *a, **kw)
        finally:
            self.seconds += time.perf_counter() - t0

    return wrapper


@dataclass(frozen=True, eq=False)
class MentalSnapshot:
    """One mental simulation as a picture or a log entry shows it.

    Attributes:
        label: e.g. ``"stroke 0"`` or ``"#12"``.
        p_cp_world: (n_cp, 3) the critical points aimed at (start first), m.
        p_virtual_world: (n, 3) the virtual trajectory (VTGS), m.
        p_tip_world: (n, 3) the brush tip predicted by the internal body model, m.
        score: Eq. 7 score of its AMP (nan if not scored).
        t: (n,) mental time, TBG time units (optional).
        q: (n, 10) joint trajectory, rad (optional).
        tbg_gain: (n, n_targets) TBG gains, 1/time unit (optional).
    """

    label: str
    p_cp_world: np.ndarray
    p_virtual_world: np.ndarray
    p_tip_world: np.ndarray
    score: float = float("nan")
    t: np.ndarray | None = None
    q: np.ndarray | None = None
    tbg_gain: np.ndarray | None = None


class LessonRecording:
    """Logs a lesson's stages into one rerun recording stream.

    Args:
        rec: the stream (created by the caller; e.g. by :func:`open_recording`).
        jpeg_quality: JPEG quality of the eyes' images (1-100).
        physics_hz: rate at which the robot's bodies, tip, joints and ink are logged during
            execution, Hz (the physics runs at 500 Hz).
        ink_step_mm: ink strokes are thinned to points this far apart, mm.
        live: a viewer watches while it runs: execution is sent about once a second of physics
            (else it is kept and sent whole when the drawing ends - :meth:`log_execution`,
            :meth:`log_final` or ``close`` - so that on ``lesson_time`` it follows whatever stages
            were logged before it, e.g. a demonstration logged after the fact).
    """

    def __init__(self, rec: rr.RecordingStream, *, jpeg_quality: int = 80, physics_hz: float = 30.0,
                 ink_step_mm: float = 0.5, live: bool = False):
        if not isinstance(rec, rr.RecordingStream):
            raise TypeError("LessonRecording needs a rerun.RecordingStream")
        if not 1 <= int(jpeg_quality) <= 100:
            raise ValueError(f"jpeg_quality must be in 1..100, got {jpeg_quality}")
        if not physics_hz > 0:
            raise ValueError(f"physics_hz must be > 0, got {physics_hz}")
        self.rec = rec
        self.live = bool(live)
        self._kind: str | None = None  # the stage being logged on lesson_time, its cursor and end
        self._cursor = 0.0
        self._stage_end = 0.0
        self._exec_lesson0: float | None = None
        self.jpeg_quality = int(jpeg_quality)
        self.physics_hz = float(physics_hz)
        self.ink_step_mm = float(ink_step_mm)
        self.mental_index = 0
        self.best_mental = -np.inf
        self._model: mujoco.MjModel | None = None
        self._bodies: list[tuple[int, str]] = []
        self._next_log_t = -np.inf
        self._ink = None
        self._shadow = None
        self._pen_body = None
        self._buf: list = []
        self._episode_marks: list[tuple[int, float]] = []
        self._thin_cache: dict = {}
        self._last_raw_t: float | None = None
        self._last_t: float | None = None
        self._time_offset = 0.0
        self.episodes: list[tuple[float, float]] = []  # (start, end) physics_time of each execution
        self._tip_site = -1
        self._contact_geoms: tuple[int, int] | None = None
        self._joint_adr: np.ndarray | None = None
        self._cmg = None
        self._paper_cmg_logged = False
        self.seconds = 0.0  # wall time spent logging, s

    # -- helpers --------------------------------------------------------------------------------
    def _at(self, **times) -> None:
        """Make the following logs carry exactly these timelines."""
        self.rec.reset_time()
        for name, value in times.items():
            if name in ("mental_time", "physics_time", "lesson_time"):
                self.rec.set_time(name, duration=float(value))
            else:
                self.rec.set_time(name, sequence=int(value))

    def _advance(self, kind: str, dt: float) -> float:
        """The ``lesson_time`` of the next item of stage ``kind``: ``dt`` after the previous item of
        the same stage, or :data:`STAGE_GAP_S` after the end of the previous stage."""
        if kind != self._kind:
            self._kind = kind
            self._cursor = self._stage_end + (STAGE_GAP_S if self._stage_end > 0 else 0.0)
        else:
            self._cursor += dt
        self._stage_end = max(self._stage_end, self._cursor)
        return self._cursor

    def _log(self, path: str, *archetypes, static: bool = False) -> None:
        self.rec.log(path, *archetypes, static=static)

    # -- the room -------------------------------------------------------------------------------
    @_timed
    def log_scene(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """The room's visual geoms, once, as static assets under ``world/bodies/<body>/<geom>``,
        and every body's and eye's pose now, on every timeline (the start of each stage).
        Logged once: later calls do nothing."""
        if self._model is not None:
            return
        self._model = model
        self._log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        bodies = set()
        for g in range(model.ngeom):
            if int(model.geom_group[g]) not in _GEOM_GROUPS_SHOWN:
                continue
            b = int(model.geom_bodyid[g])
            path = geom_entity(model, g)
            arch = self._geom_archetype(model, g)
            if arch is None:
                continue
            self._log(path, rr.Transform3D(translation=model.geom_pos[g], quaternion=_xyzw(model.geom_quat[g])),
                      arch, static=True)
            bodies.add(b)
        self._bodies = [(b, self._body_name(model, b)) for b in sorted(bodies) if b != 0]
        self._tip_site = model.site("brush_tip").id
        pb = model.body("teacher_pen").id
        self._pen_body = (pb, self._body_name(model, pb), _xyzw(data.xquat[pb])) if pb in bodies else None
        self._contact_geoms = (model.geom("brush_tip_geom").id, model.geom("paper").id)
        from shapeshaper.world.model import joint_addresses

        self._joint_adr = joint_addresses(model).qpos_adr
        for eye in EYE_NAMES:
            cam = model.camera(eye)
            w, h = (int(v) for v in model.cam_resolution[cam.id])
            f = (h / 2.0) / np.tan(np.radians(model.cam_fovy[cam.id]) / 2.0)
            self._log(f"world/eyes/{eye}", rr.Pinhole(focal_length=float(f), width=w, height=h,
                                                      principal_point=[w / 2.0, h / 2.0],
                                                      camera_xyz=rr.ViewCoordinates.RUB, image_plane_distance=0.08),
                      static=True)
        self._at(**{k: 0 for k in ("babble_pose", "demo_frame", "mental_sim")}, physics_time=float(data.time),
                 lesson_time=0.0)
        self._log_poses(data)
        self.rec.reset_time()

    @staticmethod
    def _body_name(model, b: int) -> str:
        return model.body(b).name or f"body{b}"

    @staticmethod
    def _geom_archetype(model, g: int):
        t = int(model.geom_type[g])
        mat = int(model.geom_matid[g])
        rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
        col = _rgba8(rgba)
        s = model.geom_size[g]
        G = mujoco.mjtGeom
        if t == G.mjGEOM_MESH:
            m = int(model.geom_dataid[g])
            va, vn = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
            fa, fnum = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
            v = np.asarray(model.mesh_vert[va:va + vn], np.float32)
            f = np.asarray(model.mesh_face[fa:fa + fnum], np.uint32)
            return rr.Mesh3D(vertex_positions=v, triangle_indices=f, vertex_normals=_vertex_normals(v, f),
                             albedo_factor=col)
        if t == G.mjGEOM_BOX:
            return rr.Boxes3D(half_sizes=[s], colors=[col], fill_mode="solid")
        if t == G.mjGEOM_PLANE:
            hx = s[0] if s[0] > 0 else 2.0
            hy = s[1] if s[1] > 0 else 2.0
            return rr.Boxes3D(half_sizes=[[hx, hy, 1e-4]], colors=[col], fill_mode="solid")
        if t == G.mjGEOM_SPHERE:
            return rr.Ellipsoids3D(half_sizes=[[s[0]] * 3], colors=[col], fill_mode="solid")
        if t == G.mjGEOM_ELLIPSOID:
            return rr.Ellipsoids3D(half_sizes=[s[:3]], colors=[col], fill_mode="solid")
        if t == G.mjGEOM_CAPSULE:  # MuJoCo: centred, half-length s[1] along z; rerun: from the origin along +z
            return rr.Capsules3D(lengths=[2 * s[1]], radii=[s[0]], translations=[[0, 0, -s[1]]], colors=[col],
                                 fill_mode="solid")
        if t == G.mjGEOM_CYLINDER:
            return rr.Cylinders3D(lengths=[2 * s[1]], radii=[s[0]], colors=[col], fill_mode="solid")
        return None

    def _log_poses(self, data: mujoco.MjData) -> None:
        for b, name in self._bodies:
            self._log(f"world/bodies/{name}", rr.Transform3D(translation=data.xpos[b],
                                                             quaternion=_xyzw(data.xquat[b])))
        m = self._model
        for eye in EYE_NAMES:
            c = m.camera(eye).id
            self._log(f"world/eyes/{eye}", rr.Transform3D(translation=data.cam_xpos[c],
                                                          mat3x3=data.cam_xmat[c].reshape(3, 3)))

    # -- calibration ----------------------------------------------------------------------------
    @_timed
    def log_calibration(self, result) -> None:
        """The babbling views of a :class:`~shapeshaper.lesson.calibrate.BabbleResult` (timeline
        ``babble_pose``): the marker where the internal body model predicts it, and where each eye
        saw it; the fit's numbers as a text document (only those, for a ``StereoCalibration``)."""
        if not hasattr(result, "xyz_model"):  # a StereoCalibration alone (e.g. cached): its numbers only
            cal = result
            doc = {"points": int(cal.n_points), "reprojection_rms_px": [round(float(v), 4) for v in
                                                                        cal.reprojection_rms_px],
                   "evaluation_vs_truth": {k: round(float(v), 3) for k, v in cal.meta.get("eval", {}).items()},
                   "note": "cached calibration: the babbling views are not in this recording"}
            self.rec.reset_time()
            self._log("calibration", rr.TextDocument("```json\n" + json.dumps(doc, indent=2) + "\n```",
                                                     media_type="text/markdown"), static=True)
            return
        xyz = np.asarray(result.xyz_model, float)
        uv = {"left_eye": np.asarray(result.uv_left, float), "right_eye": np.asarray(result.uv_right, float)}
        for k in range(len(xyz)):
            self._at(babble_pose=k, lesson_time=self._advance("babble", BABBLE_STEP_S))
            self._log("world/calibration/marker_model", rr.Points3D(xyz[: k + 1], radii=0.003,
                                                                    colors=[(230, 0, 200)]))
            for eye in EYE_NAMES:
                self._log(f"world/eyes/{eye}/calibration", rr.Points2D(_px(uv[eye][: k + 1]), radii=1.5,
                                                                       colors=[(230, 0, 200)]))
        cal = result.calibration
        doc = {"points": int(cal.n_points), "tried": int(result.n_tried), "seconds": round(float(result.seconds), 3),
               "reprojection_rms_px": [round(float(v), 4) for v in cal.reprojection_rms_px],
               "evaluation_vs_truth": {k: round(float(v), 3) for k, v in (result.eval or {}).items()}}
        self.rec.reset_time()
        self._log("calibration", rr.TextDocument("```json\n" + json.dumps(doc, indent=2) + "\n```",
                                                 media_type="text/markdown"), static=True)

    # -- the demonstration -----------------------------------------------------------------------
    @_timed
    def log_demonstration(self, demo, obs) -> None:
        """Both eyes' frames (JPEG), the tracked pen, the pen in 3-D (timeline ``demo_frame``);
        static: each eye's pen-down strokes and AVP (labelled CPs), the CMG in 3-D with labels."""
        tracks = {"left_eye": obs.track_left, "right_eye": obs.track_right}
        frames = {"left_eye": demo.frames_left, "right_eye": demo.frames_right}
        down = np.asarray(obs.pen_down, bool)
        rate = float(demo.rate_hz)
        for i in range(demo.n_frames):
            self._at(demo_frame=i, lesson_time=self._advance("demonstration", 1.0 / rate))
            for eye in EYE_NAMES:
                self._log(f"world/eyes/{eye}/image", rr.Image(frames[eye][i]).compress(jpeg_quality=self.jpeg_quality))
                tr = tracks[eye]
                if tr.lost[i]:
                    self._log(f"world/eyes/{eye}/pen", rr.Clear(recursive=False))
                else:
                    col = (255, 60, 60) if down[i] else (255, 220, 0)
                    self._log(f"world/eyes/{eye}/pen", rr.Points2D(_px([tr.u[i], tr.v[i]]), radii=3.0, colors=[col],
                                                                   labels=["pen down" if down[i] else "pen up"]))
            if self._pen_body is not None:  # the teacher's pen as the scene had it (its mocap body)
                self._log(f"world/bodies/{self._pen_body[1]}", rr.Transform3D(
                    translation=demo.p_pen_world_true[i], quaternion=self._pen_body[2]))
            col = (255, 60, 60) if down[i] else (255, 220, 0)
            self._log("world/teacher/pen", rr.Points3D([obs.marker_world[i]], radii=0.004, colors=[col]))
            self._log("world/teacher/pen_true", rr.Points3D([demo.p_pen_world_true[i]], radii=0.002,
                                                            colors=[(120, 120, 120)]))
            self._log("demo/pen_down", rr.Scalars(float(down[i])))
            self._log("demo/time_s", rr.Scalars(i / rate))
        self.rec.reset_time()
        strokes = {"left_eye": obs.strokes_left, "right_eye": obs.strokes_right}
        avps = {"left_eye": obs.avp_left, "right_eye": obs.avp_right}
        for eye in EYE_NAMES:
            self._log(f"world/eyes/{eye}/strokes", rr.LineStrips2D([_px(s) for s in strokes[eye]],
                                                                   colors=[(255, 60, 60)], radii=0.8), static=True)
            g = avps[eye]
            if len(g):
                self._log(f"world/eyes/{eye}/avp", self._cp_points2d(g), static=True)
        self._log_cmg(obs.cmg)
        self._cmg = obs.cmg
        doc = {"shape": demo.name, "frames": int(demo.n_frames), "rate_hz": rate,
               "avp_left": list(obs.avp_left.types), "avp_right": list(obs.avp_right.types),
               "cmg": list(obs.cmg.types), "eyes_agree": bool(obs.eyes_agree),
               "placement": demo.placement.to_json()}
        self._log("demonstration", rr.TextDocument("```json\n" + json.dumps(doc, indent=2) + "\n```",
                                                   media_type="text/markdown"), static=True)

    @staticmethod
    def _cp_points2d(graph):
        pos = _px(graph.positions)
        labels = [f"{i}:{cp.type}" for i, cp in enumerate(graph.points)]
        cols = [_CP_COLORS.get(cp.type, (0, 0, 0)) for cp in graph.points]
        return rr.Points2D(pos, radii=4.0, colors=cols, labels=labels, show_labels=True)

    def _log_cmg(self, cmg) -> None:
        p = cmg.positions_world
        if len(p):
            labels = [f"{i}:{cp.type}" for i, cp in enumerate(cmg.critical_points)]
            cols = [_CP_COLORS.get(cp.type, (0, 0, 0)) for cp in cmg.critical_points]
            self._log("world/cmg/points", rr.Points3D(p, radii=0.004, colors=cols, labels=labels, show_labels=True),
                      static=True)
        self._log("world/cmg/strokes", rr.LineStrips3D([np.asarray(s) for s in cmg.strokes_world], radii=0.0012,
                                                       colors=[(60, 180, 60)]), static=True)
        c = np.asarray(cmg.plane.point, float)
        self._log("world/cmg/normal", rr.Arrows3D(origins=[c], vectors=[0.05 * np.asarray(cmg.plane.normal)],
                                                  colors=[(60, 180, 60)]), static=True)

    # -- mental simulations -----------------------------------------------------------------------
    @_timed
    def log_mental_simulation(self, index: int | None, sim, scores=None, *, p_cp_world=None, label: str = "",
                              series: bool = True) -> int:
        """Mental simulations (timeline ``mental_sim``): a :class:`~shapeshaper.motor.MentalSimulation`
        batch (one step per candidate, from ``index``; None: after the last one logged) or a
        :class:`MentalSnapshot`. Virtual and predicted paths as 3-D line strips, the score as a
        scalar; joint angles and TBG gains over ``mental_time`` when the simulation stored them
        (``series``). Returns the next free index."""
        snaps = self._snapshots(sim, scores, p_cp_world, label)
        i = self.mental_index if index is None else int(index)
        for s in snaps:
            self._at(mental_sim=i, lesson_time=self._advance("mental", MENTAL_STEP_S))
            tip = np.asarray(s.p_tip_world, float)
            step = max(1, len(tip) // 1500)  # at most ~1500 points per line strip
            self._log("world/mental/virtual", rr.LineStrips3D([s.p_virtual_world[::step]], radii=0.0008,
                                                              colors=[(150, 150, 255)], labels=[f"virtual {s.label}"]))
            self._log("world/mental/predicted", rr.LineStrips3D([tip[::step]], radii=0.0012, colors=[(20, 20, 120)],
                                                                labels=[f"{s.label} S={s.score:.3f}"]))
            if s.p_cp_world is not None and len(s.p_cp_world):
                cols = [(0, 170, 0)] + [(0, 90, 255)] * (len(s.p_cp_world) - 1)  # start green, targets blue
                self._log("world/mental/targets", rr.Points3D(s.p_cp_world, radii=0.003, colors=cols))
            if np.isfinite(s.score):
                self._log("scores/mental", rr.Scalars(float(s.score)))
                self.best_mental = max(self.best_mental, float(s.score))
                self._log("scores/best_mental", rr.Scalars(self.best_mental))
            if series and s.t is not None and (s.q is not None or s.tbg_gain is not None):
                self._send_series(f"mental/sim_{i:04d}", i, s)
            i += 1
        self.mental_index = max(self.mental_index, i)
        self.rec.reset_time()
        return i

    def _send_series(self, base: str, index: int, s: MentalSnapshot) -> None:
        t = np.asarray(s.t, float)
        step = max(1, len(t) // 1000)
        t = t[::step]
        idx = [rr.TimeColumn("mental_sim", sequence=np.full(len(t), index)), rr.TimeColumn("mental_time", duration=t)]
        if s.q is not None:
            names = config.DRIVEN_JOINTS
            q = np.asarray(s.q, float)[::step]
            for j in range(q.shape[1]):
                self.rec.send_columns(f"{base}/joints/J{j}_{names[j]}", indexes=idx,
                                      columns=rr.Scalars.columns(scalars=q[:, j]))
        if s.tbg_gain is not None:
            g = np.asarray(s.tbg_gain, float)[::step]
            for k in range(g.shape[1]):
                self.rec.send_columns(f"{base}/tbg/cp{k + 1}", indexes=idx, columns=rr.Scalars.columns(scalars=g[:, k]))

    @staticmethod
    def _snapshots(sim, scores, p_cp_world, label) -> list[MentalSnapshot]:
        if isinstance(sim, MentalSnapshot):
            return [sim]
        if isinstance(sim, Sequence) and sim and isinstance(sim[0], MentalSnapshot):
            return list(sim)
        nb = sim.p_tip_world.shape[0]
        sc = np.full(nb, np.nan) if scores is None else np.asarray(scores, float).reshape(nb)
        cps = None if p_cp_world is None else np.asarray(p_cp_world, float)
        out = []
        for b in range(nb):
            cp_b = None if cps is None else (cps[b] if cps.ndim == 3 else cps)
            out.append(MentalSnapshot(
                label=label or f"candidate {b}", p_cp_world=cp_b, p_virtual_world=sim.p_virtual_world[b],
                p_tip_world=sim.p_tip_world[b], score=float(sc[b]), t=sim.t,
                q=None if sim.q is None or sim.q.shape[1] != len(sim.t) else sim.q[b],
                tbg_gain=None if sim.tbg_gain is None or sim.tbg_gain.shape[1] != len(sim.t) else sim.tbg_gain[b]))
        return out

    # -- execution --------------------------------------------------------------------------------
    def execution_hook(self, ink=None):
        """``on_step`` for :func:`shapeshaper.world.execute` that logs the robot at ``physics_hz``.

        ``ink``: the :class:`~shapeshaper.world.Ink` the execution feeds, if the caller has it;
        otherwise (e.g. :func:`shapeshaper.lesson.draw.draw`, which makes its own sheet) the
        recording follows the brush with a shadow :class:`~shapeshaper.world.Ink` of its own on a
        copy of the model (the same contact rule, so the same strokes; the real sheet's texture is
        not touched)."""
        self._ink = ink
        return self.on_step

    def on_step(self, room) -> None:
        """``execute(..., on_step=recording.on_step)``: called after every physics step.

        The first call logs the scene if :meth:`log_scene` was not called. A physics clock that
        goes back (``room.reset()`` before another attempt) starts a new *episode*: a fresh sheet,
        and ``physics_time`` continued half a second after the previous episode."""
        d = room.data
        if self._model is None:
            self.log_scene(room.model, d)
        t_raw = float(d.time)
        if self._last_raw_t is None or t_raw < self._last_raw_t - 1e-12:
            self._new_episode(room, t_raw)
        self._last_raw_t = t_raw
        if self._ink is None and self._shadow is not None:
            self._shadow.on_step(d)
        t = t_raw + self._time_offset
        if t + 1e-12 < self._next_log_t:
            return
        self._next_log_t = t + 1.0 / self.physics_hz
        self.log_execution_step(t, d, room.joint_readings(), ink=self._ink if self._ink is not None else self._shadow)

    def _new_episode(self, room, t_raw: float) -> None:
        self._flush_execution()
        self._thin_cache = {}
        if self.episodes:
            self._time_offset = self.episodes[-1][1] + 0.5 - t_raw if self._last_t is not None else 0.0
        self.episodes.append((t_raw + self._time_offset - float(room.model.opt.timestep), t_raw + self._time_offset))
        self._next_log_t = -np.inf
        if self._ink is None:
            if self._shadow is None:
                import copy

                from shapeshaper.world.ink import Ink

                self._shadow = Ink(copy.deepcopy(room.model))
            else:
                self._shadow.clear()
        self._episode_marks.append((len(self.episodes), self.episodes[-1][0]))

    def _lesson0(self) -> float:
        """``lesson_time`` minus ``physics_time`` for the execution (fixed when it is first needed:
        the execution follows the stages logged before it)."""
        if self._exec_lesson0 is None:
            t0 = self.episodes[0][0] if self.episodes else 0.0
            self._exec_lesson0 = self._advance("execution", 0.0) - t0
        return self._exec_lesson0

    @_timed
    def log_execution_step(self, t: float, data: mujoco.MjData, q: np.ndarray, *, ink=None) -> None:
        """One logged instant of the robot drawing at ``physics_time`` ``t`` (s): body and eye
        poses, brush tip, joint angles (readings, rad), brush-paper force, the ink so far (what
        ``ink`` holds now). Kept and sent as columns (see ``live``)."""
        if self._model is None:
            raise RuntimeError("log_scene(model, data) must come first")
        self._last_t = t
        if self.episodes:
            self.episodes[-1] = (self.episodes[-1][0], t)
        from shapeshaper.world.ink import brush_paper_contact

        f, _ = brush_paper_contact(self._model, data, *self._contact_geoms)
        ids = [b for b, _ in self._bodies]
        cams = [self._model.camera(e).id for e in EYE_NAMES]
        ink_state = None
        if ink is not None:
            if not self._paper_cmg_logged:
                self._log_paper_cmg(ink, data)
            ink_state = (ink, len(ink.strokes), len(ink._cur) if ink._cur else 0)
        self._buf.append((t, np.array(q, float), float(f), data.xpos[ids].copy(), data.xquat[ids].copy(),
                          data.cam_xpos[cams].copy(), data.cam_xmat[cams].copy(),
                          data.site_xpos[self._tip_site].copy(), ink_state))
        if self.live and len(self._buf) >= self.physics_hz:
            self._flush_execution()

    def _flush_execution(self) -> None:
        """Send the kept execution instants: poses, joint readings (``robot/joints/<J>``) and
        contact forces (``robot/contact_force``) as columns, then the brush tip and the ink of
        each instant, on ``physics_time`` and ``lesson_time``."""
        if not self._buf:
            return
        if self._shadow is not None and not self.live:
            self._shadow.finish()  # the episode is over: its last stroke is complete
        rows, self._buf = self._buf, []
        t = np.array([r[0] for r in rows])
        q = np.array([r[1] for r in rows])
        f = np.array([r[2] for r in rows])
        xpos, xquat = np.array([r[3] for r in rows]), np.array([r[4] for r in rows])
        cpos, cmat = np.array([r[5] for r in rows]), np.array([r[6] for r in rows])
        off = self._lesson0()
        idx = [rr.TimeColumn("physics_time", duration=t), rr.TimeColumn("lesson_time", duration=off + t)]
        for k, (_, name) in enumerate(self._bodies):
            self.rec.send_columns(f"world/bodies/{name}", indexes=idx, columns=rr.Transform3D.columns(
                translation=xpos[:, k], quaternion=xquat[:, k][:, [1, 2, 3, 0]]))
        for k, eye in enumerate(EYE_NAMES):
            self.rec.send_columns(f"world/eyes/{eye}", indexes=idx, columns=rr.Transform3D.columns(
                translation=cpos[:, k], mat3x3=cmat[:, k].reshape(-1, 3, 3)))
        for j, name in enumerate(config.DRIVEN_JOINTS):
            self.rec.send_columns(f"robot/joints/J{j}_{name}", indexes=idx, columns=rr.Scalars.columns(scalars=q[:, j]))
        self.rec.send_columns("robot/contact_force", indexes=idx, columns=rr.Scalars.columns(scalars=f))
        for n, mark in self._episode_marks:
            self._at(physics_time=mark, lesson_time=off + mark)
            self._log("robot/episode", rr.TextLog(f"drawing attempt {n} starts"))
        self._episode_marks = []
        for r in rows:
            self._at(physics_time=r[0], lesson_time=off + r[0])
            self._log("world/brush/tip", rr.Points3D([r[7]], radii=0.003, colors=[(255, 0, 0)]))
            if r[8] is not None:
                self._log_ink(*r[8])
        self._cursor = self._stage_end = max(self._stage_end, off + float(t[-1]))
        self.rec.reset_time()

    def _log_paper_cmg(self, ink, data) -> None:
        """The CMG on the paper (``paper/cmg``, ``paper/cmg_points``, texels), static."""
        self._paper_cmg_logged = True
        if self._cmg is None:
            return
        tx = [_px(ink.paper_mm_to_texel(ink.world_to_paper_mm(data, np.asarray(sw)))) for sw in self._cmg.strokes_world]
        self._log("paper/cmg", rr.LineStrips2D(tx, radii=1.0, colors=[(60, 180, 60)]), static=True)
        p = self._cmg.positions_world
        if len(p):
            cps = _px(ink.paper_mm_to_texel(ink.world_to_paper_mm(data, p)))
            self._log("paper/cmg_points", rr.Points2D(
                cps, radii=4.0, labels=[f"{i}:{cp.type}" for i, cp in enumerate(self._cmg.critical_points)],
                colors=[_CP_COLORS.get(cp.type, (0, 0, 0)) for cp in self._cmg.critical_points],
                show_labels=True), static=True)

    def _log_ink(self, ink, n_done: int, n_cur: int) -> None:
        """The ink of an instant: the first ``n_done`` strokes of ``ink`` and ``n_cur`` points of
        the one being drawn; ``paper/ink`` in texels of the paper's texture (``paper/texture``)
        and ``world/ink/strokes`` in 3-D."""
        mm, world = list(ink.strokes[:n_done]), list(ink.strokes_world[:n_done])
        if n_cur:
            if len(ink.strokes) > n_done:  # that stroke has finished since
                mm.append(ink.strokes[n_done][:n_cur])
                world.append(ink.strokes_world[n_done][:n_cur])
            elif ink._cur:
                cur = np.asarray(ink._cur[:n_cur], float)
                mm.append(cur[:, 0:2])
                world.append(cur[:, 4:7])
        strokes_tx = [_px(ink.paper_mm_to_texel(self._thinned(("mm", k), s, self.ink_step_mm)))
                      for k, s in enumerate(mm)]
        self._log("paper/ink", rr.LineStrips2D(strokes_tx, radii=0.5 * ink.cfg.brush_width_mm / ink.mm_per_texel[0],
                                               colors=[(18, 18, 28)]))
        world = [self._thinned(("world", k), w, self.ink_step_mm / 1000.0) for k, w in enumerate(world)
                 if len(w) and np.all(np.isfinite(w))]
        self._log("world/ink/strokes", rr.LineStrips3D(world, radii=0.5e-3 * ink.cfg.brush_width_mm,
                                                       colors=[(18, 18, 28)]))

    def _thinned(self, key, points: np.ndarray, step: float) -> np.ndarray:
        """:func:`_thin`, remembered while the stroke does not grow (finished strokes: once)."""
        hit = self._thin_cache.get(key)
        if hit is not None and hit[0] == len(points):
            return hit[1]
        out = _thin(points, step)
        self._thin_cache[key] = (len(points), out)
        return out

    @_timed
    def log_execution(self, execution, *, t0_s: float | None = None) -> None:
        """The per-tick record of an :class:`~shapeshaper.world.Execution` (timeline
        ``physics_time``, from ``t0_s``, default: the start of the last episode :meth:`on_step` saw):
        the reference joints ``robot/q_ref/<J>`` and the peak force ``robot/contact_force_max``."""
        self._flush_execution()
        t0 = (self.episodes[-1][0] if self.episodes else 0.0) if t0_s is None else float(t0_s)
        t = t0 + np.asarray(execution.t, float)
        idx = [rr.TimeColumn("physics_time", duration=t), rr.TimeColumn("lesson_time", duration=self._lesson0() + t)]
        for j, name in enumerate(config.DRIVEN_JOINTS):
            self.rec.send_columns(f"robot/q_ref/J{j}_{name}", indexes=idx,
                                  columns=rr.Scalars.columns(scalars=execution.q_ref[:, j]))
        self.rec.send_columns("robot/contact_force_max", indexes=idx,
                              columns=rr.Scalars.columns(scalars=execution.contact_force_n))
        self.rec.send_columns("robot/phase", indexes=idx,
                              columns=rr.Scalars.columns(scalars=execution.phase.astype(float)))

    @_timed
    def log_paper(self, ink, *, t: float | None = None) -> None:
        """The paper as the ink left it (its texture, 0.5 mm per pixel), at ``physics_time`` ``t``
        (None: static)."""
        img = ink.texture_image()
        if t is None:
            self.rec.reset_time()
            self._log("paper/texture", rr.Image(img).compress(jpeg_quality=90), static=True)
        else:
            self._at(physics_time=t)
            self._log("paper/texture", rr.Image(img).compress(jpeg_quality=90))
            self.rec.reset_time()

    # -- the end --------------------------------------------------------------------------------
    @_timed
    def log_final(self, summary) -> None:
        """The lesson's summary (a ``LessonSummary``, or a dict) as a markdown document, and its
        scores as ``scores/final/<name>`` scalars at the end of every timeline."""
        self._flush_execution()
        doc = summary.to_json() if hasattr(summary, "to_json") else dict(summary)
        scores = {k: float(v) for k, v in doc.items() if "score" in k and isinstance(v, (int, float))}
        ends = {"mental_sim": max(self.mental_index - 1, 0)}
        if self._last_t is not None:
            ends["physics_time"] = self._last_t
        ends["lesson_time"] = self._advance("final", 0.0)
        for name, v in scores.items():
            self._at(**ends)
            self._log(f"scores/final/{name}", rr.Scalars(v))
        self.rec.reset_time()
        lines = [f"# {doc.get('shape', 'lesson')}", ""]
        lines += [f"- **{k}**: {v:.4f}" for k, v in scores.items()]
        lines += ["", "```json", json.dumps(doc, indent=2, default=str), "```"]
        self._log("summary", rr.TextDocument("\n".join(lines), media_type="text/markdown"), static=True)


def default_blueprint() -> rrb.Blueprint:
    """The layout: the 3-D world on the left; both eyes, scores and joint angles on the right."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="world", origin="world"),
            rrb.Vertical(
                rrb.Horizontal(
                    rrb.Spatial2DView(name="left eye", origin="world/eyes/left_eye"),
                    rrb.Spatial2DView(name="right eye", origin="world/eyes/right_eye"),
                ),
                rrb.Tabs(
                    rrb.TimeSeriesView(name="scores", origin="scores"),
                    rrb.TimeSeriesView(name="joints (drawing)", origin="robot/joints"),
                    rrb.TimeSeriesView(name="mental joints & TBGs", origin="mental"),
                    rrb.Spatial2DView(name="paper", origin="paper"),
                    rrb.TextDocumentView(name="summary", origin="summary"),
                ),
                row_shares=[1, 1],
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(state="expanded", timeline="lesson_time"),
        collapse_panels=False,
    )


class _FileRecording(LessonRecording):
    """A LessonRecording that owns its file: written to a temporary path, moved in place on close."""

    def __init__(self, rec, path: Path, tmp: str, **kw):
        super().__init__(rec, **kw)
        self.path = path
        self._tmp = tmp
        self._closed = False

    def close(self) -> Path:
        """Flush the stream and move the recording to its path; returns the path."""
        if self._closed:
            return self.path
        self._closed = True
        self._flush_execution()
        self.rec.flush()
        self.rec.disconnect()
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(self._tmp, 0o666 & ~mask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(self._tmp, self.path)
        return self.path

    def abort(self) -> None:
        """Discard the recording (an error happened)."""
        if self._closed:
            return
        self._closed = True
        try:
            self.rec.disconnect()
        finally:
            if os.path.exists(self._tmp):
                os.unlink(self._tmp)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, *exc):
        if exc_type is None:
            self.close()
        else:
            self.abort()


def open_recording(path, *, spawn: bool = False, recording_id: str | None = None,
                   blueprint: rrb.Blueprint | None = None, **kw) -> _FileRecording:
    """A :class:`LessonRecording` writing a rerun ``.rrd`` file at ``path`` (atomically, on
    ``close()`` or at the end of a ``with`` block), with :func:`default_blueprint`.

    ``spawn``: also stream to a rerun viewer it starts (only where a display exists; ignored
    otherwise - check :func:`has_display`). ``recording_id`` defaults to the file's stem.
    """
    from shapeshaper.errors import UserError

    path = Path(path)
    if path.suffix != ".rrd":
        raise UserError(f"a rerun recording file must end in .rrd, got {path}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
    except OSError as exc:
        raise UserError(f"cannot write the recording {path}: {exc.strerror}") from exc
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id or path.stem, send_properties=True)
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    bp = blueprint or default_blueprint()
    if spawn and has_display():
        rec.spawn(connect=False)
        rec.set_sinks(rr.FileSink(tmp), rr.GrpcSink(), default_blueprint=bp)
    else:
        rec.save(tmp, default_blueprint=bp)
    kw.setdefault("live", bool(spawn and has_display()))
    return _FileRecording(rec, path, tmp, **kw)


def cli_recording(rrd, spawn: bool = False):
    """The recording of a command's ``--rrd FILE`` / ``--spawn`` options, as a context manager:
    ``with cli_recording(rrd, spawn) as rec:`` gives None without ``--rrd``, else a
    :class:`LessonRecording` written when the block ends (dropped if it raises). ``--spawn``
    without a display is noted on stderr (the file is still written)."""
    import contextlib
    import sys

    from shapeshaper.errors import UserError

    if rrd is None:
        if spawn:
            raise UserError("--spawn needs --rrd FILE")
        return contextlib.nullcontext()
    if spawn and not has_display():
        print("--spawn: no display here; open the recording later with `rerun FILE`", file=sys.stderr)
    return open_recording(rrd, spawn=spawn)


class MentalTap:
    """An observer of mental simulations: each batch it is given (a ``MentalSimulation`` and its
    scores) is logged to ``recording`` (if any; paths and scores, no per-sample series) and kept,
    subsampled, as :class:`MentalSnapshot` s for a montage.

    Call it as ``tap(sim, scores, p_cp_world=..., label=...)`` from wherever simulations are scored
    (see :func:`explore_stroke`; a learning loop can take it as its observer).

    Args:
        recording: where to log (None: only keep).
        keep: how many snapshots to keep (every ``stride``-th simulation, stride doubling when
            full, so that they spread over the whole search; the best so far is always kept).
    """

    def __init__(self, recording: LessonRecording | None = None, *, keep: int = 12):
        self.recording = recording
        self.keep = max(2, int(keep))
        self.n_seen = 0
        self._stride = 1
        self._kept: list[tuple[int, MentalSnapshot]] = []
        self.best: tuple[int, MentalSnapshot] | None = None

    def __call__(self, sim, scores, *, p_cp_world=None, label: str = "") -> None:
        scores = np.asarray(scores, float).reshape(sim.p_tip_world.shape[0])
        if self.recording is not None:
            self.recording.log_mental_simulation(None, sim, scores, p_cp_world=p_cp_world, label=label, series=False)
        for b in range(len(scores)):
            n = self.n_seen
            self.n_seen += 1
            is_best = self.best is None or scores[b] > self.best[1].score
            if n % self._stride and not is_best:
                continue
            snap = MentalSnapshot(f"#{n + 1}{' ' + label if label else ''}", None if p_cp_world is None else
                                  np.asarray(p_cp_world, float), sim.p_virtual_world[b].copy(),
                                  sim.p_tip_world[b].copy(), float(scores[b]))
            if is_best:
                self.best = (n, snap)
            if n % self._stride == 0:
                self._kept.append((n, snap))
            while len(self._kept) > self.keep - 1:  # room for the best
                self._stride *= 2
                self._kept = [(i, s) for i, s in self._kept if i % self._stride == 0]

    @property
    def snapshots(self) -> list[MentalSnapshot]:
        """The kept simulations in the order they were run (the best included)."""
        items = dict(self._kept)
        if self.best is not None:
            items[self.best[0]] = self.best[1]
        return [items[i] for i in sorted(items)]


def explore_stroke(body, q_start, goal, *, tap: MentalTap | None = None, search=None,
                   samples_per_target: int = config.N_SAMPLES_S // 5):
    """Learn one stroke of at most two targets from scratch with the multi-resolution search
    (:func:`shapeshaper.learning.multires_search` over :class:`~shapeshaper.learning.Rehearsal`,
    as learning does for a one-window stroke without memory), every mental simulation going
    through ``tap``. Returns (SearchResult, tap). For pictures like Figs. 13 and 15."""
    from shapeshaper.errors import UserError
    from shapeshaper.learning import DEFAULT_BOX, Rehearsal, SearchConfig, multires_search

    if goal.n_targets < 1 or goal.n_targets > 2:
        raise UserError(f"explore_stroke takes a stroke of 1 or 2 targets, this one has {goal.n_targets}")
    tap = tap if tap is not None else MentalTap()
    reh = Rehearsal(body, q_start, goal, samples_per_target=samples_per_target)
    n = goal.n_targets
    cps = np.vstack([reh.p_start[None], reh.p_targets])
    lo, hi = np.tile(DEFAULT_BOX.lo, (n, 1)), np.tile(DEFAULT_BOX.hi, (n, 1))
    lo[0, 2] = hi[0, 2] = 0.0  # the first target's lead is unused

    def evaluate(x: np.ndarray) -> np.ndarray:
        genes = x.reshape(len(x), n, 4)
        sim = reh.simulate(genes)
        s = reh.score_simulation(sim, genes)
        tap(sim, s, p_cp_world=cps)
        return s

    res = multires_search(evaluate, lo.ravel(), hi.ravel(), cfg=search or SearchConfig())
    return res, tap


def learned_simulations(drawing, cmg, body, *,
                        samples_per_target: int = config.N_SAMPLES_S // 5) -> list[MentalSnapshot]:
    """The learned mental simulation of each stroke of a
    :class:`~shapeshaper.learning.LearnedDrawing`, replayed with its learned parameters so that
    the virtual trajectory and the TBG gains (which learning does not keep) can be shown.

    The replay is the same computation as the one learning scored (same start posture, goal and
    genes): its predicted tip path equals the stored one (checked by the tests)."""
    from shapeshaper.learning.rehearsal import Rehearsal, stroke_goals

    goals = stroke_goals(cmg)
    e1 = cmg.plane.basis()[0]
    out = []
    for k, sl in enumerate(drawing.strokes):
        goal = goals[sl.stroke]
        if drawing.offsets_mm and drawing.offsets_mm[sl.stroke]:
            goal = goal.translated(drawing.offsets_mm[sl.stroke] / 1000.0 * e1)
        reh = Rehearsal(body, sl.q[0], goal, samples_per_target=samples_per_target, vias=sl.vias)
        cps = np.vstack([reh.p_start[None], reh.p_targets])
        if len(sl.genes) == 0:  # a dot: no targets to replay
            out.append(MentalSnapshot(f"stroke {sl.stroke}", cps, sl.p_tip_world, sl.p_tip_world, float(sl.score),
                                      sl.t, sl.q, None))
            continue
        sim = reh.simulate(np.asarray(sl.genes)[None], store=True)
        out.append(MentalSnapshot(f"stroke {sl.stroke}", cps, sim.p_virtual_world[0], sim.p_tip_world[0],
                                  float(sl.score), sim.t, sim.q[0], sim.tbg_gain[0]))
    return out


def record_lesson(recording: LessonRecording, summary, *, model=None, data=None, demo=None, babble=None,
                  body=None, snapshots: Iterable[MentalSnapshot] | None = None, observer=None) -> None:
    """Log a lesson (a :class:`~shapeshaper.lesson.teach.LessonSummary`) after the fact: the
    scene (if not logged yet), the calibration (a ``BabbleResult``, if one is given), the
    demonstration (``demo``, default ``summary.demonstration``, with ``summary.observation``),
    the learned mental simulations (``snapshots``, default :func:`learned_simulations`), the
    real drawing's execution record and paper (``summary.real``), and the summary.

    The execution itself is best logged live: pass ``recording.on_step`` to ``teach`` / ``draw``
    / ``execute``."""
    if model is not None and data is not None:
        recording.log_scene(model, data)
    if babble is not None:
        recording.log_calibration(babble)
    obs = getattr(summary, "observation", None)
    demo = demo if demo is not None else getattr(summary, "demonstration", None)
    live = observer if isinstance(observer, LessonObserver) else None
    if demo is not None and obs is not None and not (live and live.logged_demonstration):
        recording.log_demonstration(demo, obs)
    drawing = getattr(summary, "drawing", None)
    if live is not None and live.logged_learned:
        snapshots = ()
    if snapshots is None and drawing is not None and obs is not None:
        if body is None:
            from shapeshaper.motor import BodyModel
            from shapeshaper.world.model import load_model

            body = BodyModel.from_model(model if model is not None else load_model())
        snapshots = learned_simulations(drawing, obs.cmg, body)
    for s in snapshots or ():
        recording.log_mental_simulation(None, s)
    real = getattr(summary, "real", None)
    if real is not None:
        if recording.episodes:
            recording.log_execution(real.execution)
        recording.log_paper(real.ink)
    recording.log_final(summary)


class LessonObserver:
    """Logs a lesson into a recording while ``teach`` runs it (pass it as ``teach(observer=...)``
    and then to :func:`record_lesson`), so that ``lesson_time`` follows the lesson: the
    demonstration when the robot has seen it, every mental simulation as learning explores it
    (through a :class:`MentalTap`; past ``max_logged`` only those that improve on the best), the
    learned ones (with joints and TBG gains) when learning ends, then the drawing (``on_step``).

    Args:
        recording: the lesson's recording.
        model: the robot model for replaying the learned simulations (default: the drawing room).
        max_logged: explored simulations logged in full before only improvements are.
    """

    def __init__(self, recording: LessonRecording, *, model=None, max_logged: int = 400, keep: int = 12):
        self.recording = recording
        self.model = model
        self.max_logged = int(max_logged)
        self.tap = MentalTap(None, keep=keep)
        self.n_logged = 0
        self.best = -np.inf
        self.logged_demonstration = False
        self.logged_learned = False

    def observed(self, demo, obs) -> None:
        self.recording.log_demonstration(demo, obs)
        self.logged_demonstration = True

    def mental(self, sim, scores, *, p_cp_world=None, label: str = "") -> None:
        scores = np.asarray(scores, float).reshape(sim.p_tip_world.shape[0])
        self.tap(sim, scores, p_cp_world=p_cp_world, label=label)  # kept for montages
        for b in range(len(scores)):
            better = bool(np.isfinite(scores[b]) and scores[b] > self.best)
            if self.n_logged < self.max_logged or better:
                one = MentalSnapshot(label, None if p_cp_world is None else np.asarray(p_cp_world, float),
                                     sim.p_virtual_world[b], sim.p_tip_world[b], float(scores[b]))
                self.recording.log_mental_simulation(None, one, series=False)
                self.n_logged += 1
            if better:
                self.best = float(scores[b])

    def learned(self, drawing, obs) -> None:
        from shapeshaper.motor import BodyModel
        from shapeshaper.world.model import load_model

        body = BodyModel.from_model(self.model if self.model is not None else load_model())
        for snap in learned_simulations(drawing, obs.cmg, body):
            self.recording.log_mental_simulation(None, snap)
        self.logged_learned = True
