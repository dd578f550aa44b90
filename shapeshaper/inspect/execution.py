"""The robot drawing in a recording: bodies, brush tip, joints, contact force and ink over physics time.

:class:`ExecutionLog` is called after every physics step (:meth:`ExecutionLog.on_step`), keeps
an instant every ``1 / physics_hz`` s of physics and sends them as columns (about once a second
with a viewer watching, else when the drawing ends). The ink it logs is that of a
:class:`~shapeshaper.world.ink.Ink`: the one the execution feeds if the caller passes it
(:meth:`ExecutionLog.execution_hook`), else one the recording feeds itself from the same physics
states, a sheet of its own (the same contact rule, so the same strokes; each
:class:`~shapeshaper.world.ink.Ink` owns its texture, so the real sheet is not touched).
"""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr

from shapeshaper import config
from shapeshaper.ct.palette import cp_colour_rgb
from shapeshaper.inspect.scene import SceneLog
from shapeshaper.inspect.schema import EYE_NAMES, rerun_px
from shapeshaper.inspect.timeline import timed
from shapeshaper.shapes.geometry import arc_length
from shapeshaper.world.ink import Ink, brush_paper_contact

__all__ = ["ExecutionLog", "thin_polyline"]

EPISODE_GAP_S = 0.5
"""``physics_time`` between the end of one drawing attempt and the start of the next, s."""


def thin_polyline(points: np.ndarray, min_step: float) -> np.ndarray:
    """Points of a polyline about ``min_step`` apart along it (one per ``min_step`` of arc length,
    in the points' unit; first and last kept)."""
    p = np.asarray(points, float)
    if len(p) <= 2 or min_step <= 0:
        return p
    s = arc_length(p)
    bins = np.floor(s / min_step).astype(np.int64)
    keep = np.flatnonzero(np.diff(bins, prepend=-1) > 0)
    if keep[-1] != len(p) - 1:
        keep = np.append(keep, len(p) - 1)
    return p[keep]


class ExecutionLog(SceneLog):
    """Logs the robot drawing (see the module docstring).

    Args:
        rec: the stream.
        physics_hz: rate of the logged instants, Hz.
        ink_step_mm: ink strokes are thinned to points this far apart, mm.
        live: send about once a second of physics (a viewer watches) instead of when the drawing ends.

    Attributes:
        episodes: (start, end) ``physics_time`` of each drawing attempt, s.
    """

    def __init__(self, rec: rr.RecordingStream, *, physics_hz: float = 30.0, ink_step_mm: float = 0.5,
                 live: bool = False):
        super().__init__(rec)
        self.live = bool(live)
        self.physics_hz = float(physics_hz)
        self.ink_step_mm = float(ink_step_mm)
        self.episodes: list[tuple[float, float]] = []
        self._exec_lesson0: float | None = None
        self._next_log_t = -np.inf
        self._ink: Ink | None = None  # the execution's own ink, if the caller passed it
        self._shadow: Ink | None = None  # else the recording's, fed from the same physics states
        self._buf: list = []
        self._episode_marks: list[tuple[int, float]] = []
        self._thin_cache: dict = {}
        self._last_raw_t: float | None = None
        self._last_t: float | None = None
        self._time_offset = 0.0
        self._cmg = None  # the CMG drawn on the paper (set when the demonstration is logged)
        self._paper_cmg_logged = False

    def execution_hook(self, ink: Ink | None = None):
        """``on_step`` for :func:`shapeshaper.world.execute` that logs the robot at ``physics_hz``.

        ``ink``: the :class:`~shapeshaper.world.Ink` the execution feeds, if the caller has it;
        otherwise (e.g. :func:`shapeshaper.lesson.draw.draw`, which makes its own sheet) the
        recording follows the brush with a shadow :class:`~shapeshaper.world.Ink` of its own."""
        self._ink = ink
        return self.on_step

    def _joint_names(self) -> tuple[str, ...]:
        """The drawing body's driven joints (the scene's model says which)."""
        if self._model is None:
            return config.DRIVEN_JOINTS
        from shapeshaper.world.bodies import body_info

        return body_info(self._model).joints

    def on_step(self, room) -> None:
        """``execute(..., on_step=recording.on_step)``: called after every physics step.

        The first call logs the scene if :meth:`log_scene` was not called. A physics clock that
        goes back (``room.reset()`` before another attempt) starts a new *episode*: a fresh sheet,
        and ``physics_time`` continued :data:`EPISODE_GAP_S` after the previous episode."""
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
            self._time_offset = self.episodes[-1][1] + EPISODE_GAP_S - t_raw if self._last_t is not None else 0.0
        self.episodes.append((t_raw + self._time_offset - float(room.model.opt.timestep), t_raw + self._time_offset))
        self._next_log_t = -np.inf
        if self._ink is None:
            if self._shadow is None:
                self._shadow = Ink(room.model)
            else:
                self._shadow.clear()
        self._episode_marks.append((len(self.episodes), self.episodes[-1][0]))

    def _lesson0(self) -> float:
        """``lesson_time`` minus ``physics_time`` for the execution (fixed when it is first needed:
        the execution follows the stages logged before it), s."""
        if self._exec_lesson0 is None:
            t0 = self.episodes[0][0] if self.episodes else 0.0
            self._exec_lesson0 = self._advance("execution", 0.0) - t0
        return self._exec_lesson0

    @timed
    def log_execution_step(self, t: float, data: mujoco.MjData, q: np.ndarray, *, ink: Ink | None = None) -> None:
        """One logged instant of the robot drawing at ``physics_time`` ``t`` (s): body and eye
        poses, brush tip, joint angles (readings, rad), brush-paper force, the ink so far (what
        ``ink`` holds now). Kept and sent as columns (see ``live``)."""
        if self._model is None:
            raise RuntimeError("log_scene(model, data) must come first")
        self._last_t = t
        if self.episodes:
            self.episodes[-1] = (self.episodes[-1][0], t)
        assert self._contact_geoms is not None
        f, _ = brush_paper_contact(self._model, data, *self._contact_geoms)
        ids = [b for b, _ in self._bodies]
        cams = [self._model.camera(e).id for e in EYE_NAMES]
        ink_state = None
        if ink is not None:
            if not self._paper_cmg_logged:
                self._log_paper_cmg(ink, data)
            ink_state = (ink, len(ink.strokes), ink.n_drawing)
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
        for j, name in enumerate(self._joint_names()):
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
        self._extend_to(off + float(t[-1]))
        self.rec.reset_time()

    def _log_paper_cmg(self, ink: Ink, data: mujoco.MjData) -> None:
        """The CMG on the paper (``paper/cmg``, ``paper/cmg_points``, texels), static."""
        self._paper_cmg_logged = True
        if self._cmg is None:
            return
        tx = [rerun_px(ink.paper_mm_to_texel(ink.world_to_paper_mm(data, np.asarray(sw))))
              for sw in self._cmg.strokes_world]
        self._log("paper/cmg", rr.LineStrips2D(tx, radii=1.0, colors=[(60, 180, 60)]), static=True)
        p = self._cmg.positions_world
        if len(p):
            cps = rerun_px(ink.paper_mm_to_texel(ink.world_to_paper_mm(data, p)))
            self._log("paper/cmg_points", rr.Points2D(
                cps, radii=4.0, labels=[f"{i}:{cp.type}" for i, cp in enumerate(self._cmg.critical_points)],
                colors=[cp_colour_rgb(cp.type) for cp in self._cmg.critical_points],
                show_labels=True), static=True)

    def _log_ink(self, ink: Ink, n_done: int, n_cur: int) -> None:
        """The ink of an instant: the first ``n_done`` strokes of ``ink`` and ``n_cur`` points of
        the one being drawn; ``paper/ink`` in texels of the paper's texture (``paper/texture``)
        and ``world/ink/strokes`` in 3-D."""
        mm, world = list(ink.strokes[:n_done]), list(ink.strokes_world[:n_done])
        if n_cur:
            if len(ink.strokes) > n_done:  # that stroke has finished since
                mm.append(ink.strokes[n_done][:n_cur])
                world.append(ink.strokes_world[n_done][:n_cur])
            elif ink.n_drawing:
                xy, p_world = ink.drawing_stroke(n_cur)
                mm.append(xy)
                world.append(p_world)
        strokes_tx = [rerun_px(ink.paper_mm_to_texel(self._thinned(("mm", k), s, self.ink_step_mm)))
                      for k, s in enumerate(mm)]
        self._log("paper/ink", rr.LineStrips2D(strokes_tx, radii=0.5 * ink.cfg.brush_width_mm / ink.mm_per_texel[0],
                                               colors=[(18, 18, 28)]))
        world = [self._thinned(("world", k), w, self.ink_step_mm / 1000.0) for k, w in enumerate(world)
                 if len(w) and np.all(np.isfinite(w))]
        self._log("world/ink/strokes", rr.LineStrips3D(world, radii=0.5e-3 * ink.cfg.brush_width_mm,
                                                       colors=[(18, 18, 28)]))

    def _thinned(self, key, points: np.ndarray, step: float) -> np.ndarray:
        """:func:`thin_polyline`, remembered while the stroke does not grow (finished strokes: once)."""
        hit = self._thin_cache.get(key)
        if hit is not None and hit[0] == len(points):
            return hit[1]
        out = thin_polyline(points, step)
        self._thin_cache[key] = (len(points), out)
        return out

    @timed
    def log_execution(self, execution, *, t0_s: float | None = None) -> None:
        """The per-tick record of an :class:`~shapeshaper.world.Execution` (timeline
        ``physics_time``, from ``t0_s``, default: the start of the last episode :meth:`on_step` saw):
        the reference joints ``robot/q_ref/<J>``, the peak force ``robot/contact_force_max`` and
        the phase ``robot/phase``."""
        self._flush_execution()
        t0 = (self.episodes[-1][0] if self.episodes else 0.0) if t0_s is None else float(t0_s)
        t = t0 + np.asarray(execution.t, float)
        idx = [rr.TimeColumn("physics_time", duration=t), rr.TimeColumn("lesson_time", duration=self._lesson0() + t)]
        for j, name in enumerate(self._joint_names()):
            self.rec.send_columns(f"robot/q_ref/J{j}_{name}", indexes=idx,
                                  columns=rr.Scalars.columns(scalars=execution.q_ref[:, j]))
        self.rec.send_columns("robot/contact_force_max", indexes=idx,
                              columns=rr.Scalars.columns(scalars=execution.contact_force_n))
        self.rec.send_columns("robot/phase", indexes=idx,
                              columns=rr.Scalars.columns(scalars=execution.phase.astype(float)))

    @timed
    def log_paper(self, ink: Ink, *, t: float | None = None) -> None:
        """The paper as the ink left it (its texture, 0.5 mm per pixel), at ``physics_time`` ``t``
        (s; None: static)."""
        img = ink.texture_image()
        if t is None:
            self.rec.reset_time()
            self._log("paper/texture", rr.Image(img).compress(jpeg_quality=90), static=True)
        else:
            self._at(physics_time=t)
            self._log("paper/texture", rr.Image(img).compress(jpeg_quality=90))
            self.rec.reset_time()
