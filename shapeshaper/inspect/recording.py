"""A rerun recording of a lesson: from the teacher's first frame to the last drop of ink.

One :class:`LessonRecording` wraps one :class:`rerun.RecordingStream` that the caller created
and passes in (never a global stream); each method takes a stage's own objects and logs them:
the room (:class:`~shapeshaper.inspect.scene.SceneLog`), the calibration, the demonstration,
mental simulations, the drawing (:class:`~shapeshaper.inspect.execution.ExecutionLog`) and the
summary. The timelines and entity paths are listed in :mod:`shapeshaper.inspect.schema`;
:func:`~shapeshaper.inspect.files.open_recording` makes one that writes an ``.rrd`` file.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np
import rerun as rr

from shapeshaper import config
from shapeshaper.ct.palette import cp_colour_rgb
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.inspect.execution import ExecutionLog
from shapeshaper.inspect.schema import BABBLE_STEP_S, EYE_NAMES, MENTAL_STEP_S, rerun_px
from shapeshaper.inspect.timeline import timed
from shapeshaper.learning.replay import MentalSnapshot

__all__ = ["LessonRecording"]


class LessonRecording(ExecutionLog):
    """Logs a lesson's stages into one rerun recording stream.

    Args:
        rec: the stream (created by the caller; e.g. by :func:`~shapeshaper.inspect.open_recording`).
        jpeg_quality: JPEG quality of the eyes' images (1-100).
        physics_hz: rate at which the robot's bodies, tip, joints and ink are logged during
            execution, Hz (the physics runs at 500 Hz).
        ink_step_mm: ink strokes are thinned to points this far apart, mm.
        live: a viewer watches while it runs: execution is sent about once a second of physics
            (else it is kept and sent whole when the drawing ends - :meth:`log_execution`,
            :meth:`log_final` or ``close`` - so that on ``lesson_time`` it follows whatever stages
            were logged before it, e.g. a demonstration logged after the fact).

    Attributes:
        mental_index: the next free step on ``mental_sim``.
        best_mental: the best mental score logged so far (-inf before any).
        seconds: wall time spent logging, s.

    Raises:
        TypeError: ``rec`` is not a rerun stream. InvalidArgumentError: ``jpeg_quality`` or
            ``physics_hz`` out of range.
    """

    def __init__(self, rec: rr.RecordingStream, *, jpeg_quality: int = 80, physics_hz: float = 30.0,
                 ink_step_mm: float = 0.5, live: bool = False):
        if not isinstance(rec, rr.RecordingStream):
            raise TypeError("LessonRecording needs a rerun.RecordingStream")
        if not 1 <= int(jpeg_quality) <= 100:
            raise InvalidArgumentError(f"jpeg_quality must be in 1..100, got {jpeg_quality}")
        if not physics_hz > 0:
            raise InvalidArgumentError(f"physics_hz must be > 0, got {physics_hz}")
        super().__init__(rec, physics_hz=physics_hz, ink_step_mm=ink_step_mm, live=live)
        self.jpeg_quality = int(jpeg_quality)
        self.mental_index = 0
        self.best_mental = -np.inf

    # -- calibration ----------------------------------------------------------------------------
    @timed
    def log_calibration(self, result) -> None:
        """The babbling views of a :class:`~shapeshaper.lesson.calibrate.BabbleResult` (timeline
        ``babble_pose``): the marker where the internal body model predicts it, and where each eye
        saw it; the fit's numbers as a text document (only those, for a ``StereoCalibration``)."""
        if not hasattr(result, "xyz_model"):  # a StereoCalibration alone (e.g. cached): its numbers only
            cal = result
            doc = {"points": int(cal.n_points), "reprojection_rms_px": [round(float(v), 4) for v in
                                                                        cal.reprojection_rms_px],
                   "evaluation_vs_truth": _rounded(cal.meta.get("eval", {})),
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
                self._log(f"world/eyes/{eye}/calibration", rr.Points2D(rerun_px(uv[eye][: k + 1]), radii=1.5,
                                                                            colors=[(230, 0, 200)]))
        cal = result.calibration
        doc = {"points": int(cal.n_points), "tried": int(result.n_tried), "seconds": round(float(result.seconds), 3),
               "reprojection_rms_px": [round(float(v), 4) for v in cal.reprojection_rms_px],
               "evaluation_vs_truth": _rounded(result.eval or {})}
        self.rec.reset_time()
        self._log("calibration", rr.TextDocument("```json\n" + json.dumps(doc, indent=2) + "\n```",
                                                 media_type="text/markdown"), static=True)

    # -- the demonstration -----------------------------------------------------------------------
    @timed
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
                    self._log(f"world/eyes/{eye}/pen", rr.Points2D(
                        rerun_px([tr.u[i], tr.v[i]]), radii=3.0, colors=[col],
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
            self._log(f"world/eyes/{eye}/strokes", rr.LineStrips2D([rerun_px(s) for s in strokes[eye]],
                                                                        colors=[(255, 60, 60)], radii=0.8),
                      static=True)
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
        pos = rerun_px(graph.positions)
        labels = [f"{i}:{cp.type}" for i, cp in enumerate(graph.points)]
        cols = [cp_colour_rgb(cp.type) for cp in graph.points]
        return rr.Points2D(pos, radii=4.0, colors=cols, labels=labels, show_labels=True)

    def _log_cmg(self, cmg) -> None:
        p = cmg.positions_world
        if len(p):
            labels = [f"{i}:{cp.type}" for i, cp in enumerate(cmg.critical_points)]
            cols = [cp_colour_rgb(cp.type) for cp in cmg.critical_points]
            self._log("world/cmg/points", rr.Points3D(p, radii=0.004, colors=cols, labels=labels, show_labels=True),
                      static=True)
        self._log("world/cmg/strokes", rr.LineStrips3D([np.asarray(s) for s in cmg.strokes_world], radii=0.0012,
                                                       colors=[(60, 180, 60)]), static=True)
        c = np.asarray(cmg.plane.point, float)
        self._log("world/cmg/normal", rr.Arrows3D(origins=[c], vectors=[0.05 * np.asarray(cmg.plane.normal)],
                                                  colors=[(60, 180, 60)]), static=True)

    # -- mental simulations -----------------------------------------------------------------------
    @timed
    def log_mental_simulation(self, index: int | None, sim, scores=None, *, p_cp_world=None, label: str = "",
                              series: bool = True) -> int:
        """Mental simulations (timeline ``mental_sim``): a :class:`~shapeshaper.motor.MentalSimulation`
        batch (one step per candidate, from ``index``; None: after the last one logged) or a
        :class:`~shapeshaper.learning.MentalSnapshot`. Virtual and predicted paths as 3-D line strips, the score as a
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

    def log_explored(self, sim, scores, *, p_cp_world=None, label: str = "") -> int:
        """A batch of mental simulations a search explored (paths and scores, no per-sample
        series): the ``forward`` of a :class:`~shapeshaper.learning.SimulationLog`, or a
        :class:`~shapeshaper.learning.Rehearsal`'s observer. Returns the next free index."""
        return self.log_mental_simulation(None, sim, scores, p_cp_world=p_cp_world, label=label, series=False)

    def _send_series(self, base: str, index: int, s: MentalSnapshot) -> None:
        t = np.asarray(s.t, float)
        step = max(1, len(t) // 1000)
        t = t[::step]
        idx = [rr.TimeColumn("mental_sim", sequence=np.full(len(t), index)), rr.TimeColumn("mental_time", duration=t)]
        if s.q is not None:
            q = np.asarray(s.q, float)[::step]
            names = config.DRIVEN_JOINTS if q.shape[1] == len(config.DRIVEN_JOINTS) else tuple(
                f"q{j}" for j in range(q.shape[1]))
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

    # -- the end --------------------------------------------------------------------------------
    @timed
    def log_final(self, summary) -> None:
        """The lesson's summary (a ``LessonSummary``, or a dict) as a markdown document, and its
        scores as ``scores/final/<name>`` scalars at the end of every timeline."""
        self._flush_execution()
        doc = summary.to_json() if hasattr(summary, "to_json") else dict(summary)
        scores = {k: float(v) for k, v in doc.items() if "score" in k and isinstance(v, (int, float))}
        ends: dict[str, float] = {"mental_sim": max(self.mental_index - 1, 0)}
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


def _rounded(v, digits: int = 3):
    """Numbers (also inside dicts and lists) rounded for a readable JSON document."""
    if isinstance(v, dict):
        return {k: _rounded(x, digits) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_rounded(x, digits) for x in v]
    return round(float(v), digits) if isinstance(v, (int, float)) else v
