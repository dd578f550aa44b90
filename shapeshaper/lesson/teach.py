"""A lesson, the whole loop of the paper's Fig. 1: watch the teacher, learn, draw for real.

observe the demonstration (both eyes render it, the room at its home pose) -> calibration (cached
under the home folder) -> AVPs and the CMG -> learning with long-term memory (multi-resolution
search, FIFO composition, pen-up / pen-down, words; :mod:`shapeshaper.learning`) -> execution of
the motor program on the actuators, ink, and the robot looking at its own drawing
(:mod:`shapeshaper.lesson.draw`) -> a :class:`LessonSummary`; :func:`write_outputs` saves it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from shapeshaper.errors import UserError

if TYPE_CHECKING:
    from shapeshaper.learning.compose import LearnedDrawing
    from shapeshaper.learning.program import MotorProgram
    from shapeshaper.lesson.both import BothHands
    from shapeshaper.lesson.demonstration import Demonstration
    from shapeshaper.lesson.draw import DrawingResult
    from shapeshaper.lesson.observe import Observation
    from shapeshaper.motor.pmp import BodyModel

__all__ = ["LessonSummary", "teach", "resolve_shape", "write_outputs"]


@dataclass(frozen=True, eq=False)
class LessonSummary:
    """What a lesson did (``to_json()`` is what ``shapeshaper teach --json`` prints).

    Attributes:
        shape: the shape's name.
        avp: the CMG's critical point types (the AVP as triangulated), in temporal order.
        eyes_agree: both eyes' AVPs had the same types.
        mental_simulations: explorative mental simulations run while learning.
        best_mental_score: Eq. 7 score of the learned drawing's AMP against the CMG.
        strokes: per stroke: types, score (Eq. 7), path_penalty (the search's tie-break, apart),
            mental simulations, recalled from memory, parameters
            (:meth:`~shapeshaper.learning.StrokeLearning.to_json`).
        pen_up_down: PUPD movements between strokes.
        memory: long-term memory file, entries before and after, associations added.
        timings: seconds per stage.
        wall_s: wall time of the lesson, s.
        seed, scale, mental_only: the lesson's settings (``scale``: the one asked for, or made from
            ``--size``; the placement gives the one used after fitting the drawing area).
        body: the body that drew (``left``, ``right``, ``planar3``, ``file:<stem>``); ``to_json``'s
            ``body`` adds which bodies learned its strokes.
        body_model: its internal body model (what the pictures re-imagine the learned strokes with).
        hands: with both hands (``--arm both``): what drawing with both did
            (:class:`~shapeshaper.lesson.both.BothHands`; ``to_json``'s ``both_hands``); the
            drawing and strokes are then the left halves as learned, the motor program both
            hands' and the best mental score their imagined drawing's against the whole CMG.
        motor_program: the learned motor command set (:class:`~shapeshaper.learning.MotorProgram`)
            for execution.
        drawing: the full learning result (:class:`~shapeshaper.learning.LearnedDrawing`).
        observation: what the robot perceived.
    """

    shape: str
    avp: tuple[str, ...]
    eyes_agree: bool
    mental_simulations: int
    best_mental_score: float
    strokes: tuple[dict, ...]
    pen_up_down: int
    memory: dict
    timings: dict
    wall_s: float
    seed: int
    scale: float
    mental_only: bool
    body: str = "left"
    body_model: BodyModel | None = field(repr=False, default=None)
    hands: BothHands | None = field(repr=False, default=None)
    motor_program: MotorProgram | None = field(repr=False, default=None)
    drawing: LearnedDrawing | None = field(repr=False, default=None)
    observation: Observation | None = field(repr=False, default=None)
    demonstration: Demonstration | None = field(repr=False, default=None)
    real: DrawingResult | None = field(repr=False, default=None)

    def _body_json(self) -> dict:
        """Which body drew, and which bodies' lessons its strokes come from."""
        learned_by = [s.get("learned_by") or self.body for s in self.strokes]
        return {"drew": self.body, "learned_by": sorted(set(learned_by)),
                "transferred_strokes": int(sum(bool(s.get("transferred")) for s in self.strokes))}

    def to_json(self) -> dict:
        out = {
            "shape": self.shape,
            "avp": list(self.avp),
            "eyes_agree": bool(self.eyes_agree),
            "mental_simulations": int(self.mental_simulations),
            "line_simulations": int(self.drawing.line_following_sims) if self.drawing is not None else 0,
            "best_mental_score": round(float(self.best_mental_score), 4),
            "mental_judgement": _num(None if self.drawing is None else self.drawing.judgement),
            "strokes_not_learned": 0 if self.drawing is None else int(self.drawing.strokes_not_learned),
            "strokes": list(self.strokes),
            "pen_up_down": int(self.pen_up_down),
            "memory": self.memory,
            "timings": {k: round(float(v), 3) for k, v in self.timings.items()},
            "wall_s": round(float(self.wall_s), 3),
            "seed": int(self.seed),
            "scale": float(self.scale),
            "mental_only": bool(self.mental_only),
            "body": self._body_json(),
        }
        if self.hands is not None:
            out["both_hands"] = self.hands.to_json()
        if self.demonstration is not None:  # where the shape went on the paper, at what scale
            out["placement"] = self.demonstration.placement.to_json()
        if self.motor_program is not None:
            out["motor_program"] = self.motor_program.to_json()
        if self.real is not None:
            r = self.real
            m = r.metrics
            out.update({
                "ink_score": round(float(r.ink_score), 4),
                "visual_score": None if r.visual_score is None else round(float(r.visual_score), 4),
                "ink_judgement": _num(r.ink_judgement),
                "visual_judgement": _num(r.visual_judgement),
                "amp_ink": list(r.amp_ink_types),
                "amp_seen": list(r.amp_seen_types),
                "frechet_mm": _num(m.get("frechet_mm")),
                "planarity_mm": _num(m.get("planarity_mm")),
                "planarity_max_mm": _num(m.get("planarity_max_mm")),
                "coverage": _num(m.get("coverage")),
                "longest_gap_mm": _num(m.get("longest_gap_mm")),
                "ink_vs_plan_frechet_mm": _num(m.get("ink_vs_plan_frechet_mm")),
                "ink_strokes": int(m.get("ink_strokes", 0)),
                "kept_attempt": int(r.kept_attempt),
                "corrections": list(r.corrections),
                "drawings_made": int(r.drawings_made),
                "every_attempt": [{"attempt": a.attempt, "kept": a.kept, "correction": a.correction,
                                   "ink_score": round(float(a.ink_score), 4), "visual_score": _num(a.visual_score),
                                   "ink_judgement": _num(a.ink_judgement),
                                   "visual_judgement": _num(a.visual_judgement)} for a in r.every_attempt],
                "robot_time_s": round(float(r.execution.duration_s), 3),
            })
        return out


def resolve_shape(shape=None, *, text: str | None = None, shape_file=None):
    """A :class:`~shapeshaper.shapes.Shape` from a name / Shape, a text, or a file (exactly one)."""
    from shapeshaper.shapes import Shape, get_shape, shape_from_file, shape_from_text

    given = [o for o in (shape, text, shape_file) if o is not None]
    if len(given) != 1:
        raise UserError("give exactly one of a shape name, a text or a shape file")
    if isinstance(shape, Shape):
        return shape
    if shape is not None:
        return get_shape(str(shape))
    if text is not None:
        if not text.strip():
            raise UserError("the text to write is empty")
        return shape_from_text(text)
    return shape_from_file(shape_file)


def _home_reserve_bytes(home_dir) -> int:
    """Room the home folder must have for a lesson: the calibration and twice the memory (the new
    memory is written beside the old before it replaces it), plus a margin, bytes."""
    from shapeshaper.learning.memory import MEMORY_FILE

    mem = home_dir / MEMORY_FILE
    return (256 << 10) + 2 * (mem.stat().st_size if mem.is_file() else 0)


def _num(v):
    """A JSON-safe rounded float (None for NaN / inf)."""
    import math

    if v is None or not math.isfinite(float(v)):
        return None
    return round(float(v), 4)


def teach(shape=None, *, text: str | None = None, shape_file=None, home=None, seed: int = 0,
          scale: float | None = None, size_mm: float | None = None, mental_only: bool = False, learn_cfg=None,
          room=None, progress: Callable[[str], None] | None = None, on_step: Callable | None = None,
          observer=None, board=None, body=None) -> LessonSummary:
    """Teach the robot a shape: demonstration, perception, learning in mental space.

    Args:
        shape: a built-in name or a :class:`~shapeshaper.shapes.Shape` (or give ``text`` /
            ``shape_file``).
        home: the robot's home folder (calibration, long-term memory); see
            :func:`shapeshaper.home.resolve_home`.
        seed: random seed of the search (same seed, same parameters).
        scale: size factor of the demonstration on the paper (default 1).
        size_mm: instead of ``scale``: the longest side of the drawing on the paper, mm (both:
            UserError).
        mental_only: stop after learning (no execution on the robot, no ink).
        learn_cfg: a :class:`~shapeshaper.learning.LearnConfig` (its search seed is replaced by
            ``seed``).
        room: a :class:`~shapeshaper.world.room.DrawingRoom` to reuse (its board is the scene's).
        board: without a ``room``: where the board of the lesson's room stands (a
            :class:`~shapeshaper.world.scene.BoardPose`; None: as the scene file has it). The
            robot is not told: it perceives the paper from the demonstration.
        body: without a ``room``: which body draws (a :class:`~shapeshaper.world.bodies.BodyChoice`;
            None: the iCub's left arm). What it recalls from long-term memory may have been learned
            by another body: such a stroke is drawn without exploring (``transferred``).
        progress: called with one line per stage.
        on_step: called as ``on_step(room)`` after every physics step of the real drawing (e.g.
            :meth:`shapeshaper.inspect.LessonRecording.on_step`).
        observer: an object told about the stages as they happen, through whichever of these
            methods it has: ``observed(demo, obs)`` after perception, ``mental(sim, scores,
            p_cp_world=..., label=...)`` for every batch of mental simulations, ``learned(drawing,
            obs)`` after learning (e.g. :class:`shapeshaper.inspect.LessonObserver`).
    """
    from shapeshaper.home import ensure_writable, resolve_home
    from shapeshaper.learning import LearnConfig, LongTermMemory, learn_drawing
    from shapeshaper.lesson.calibrate import get_calibration
    from shapeshaper.lesson.observe import watch
    from shapeshaper.motor import BodyModel
    from shapeshaper.shapes.placement import check_scale_or_size, scale_for_size

    say = progress or (lambda s: None)
    t_all = time.perf_counter()
    sh = resolve_shape(shape, text=text, shape_file=shape_file)
    scale, size_mm = check_scale_or_size(scale, size_mm)
    if size_mm is not None:
        scale_for_size(sh.trace, size_mm)  # a shape without extent cannot be sized: refused before any work
    from shapeshaper.shapes.timing import demonstrate

    demonstrate(sh.trace)  # a demonstration too long to give is refused before any work
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**63:
        raise UserError(f"--seed must be an integer in [0, 2**63), got {seed!r}")
    home_dir = resolve_home(home)
    ensure_writable(home_dir, _home_reserve_bytes(home_dir), what="home folder")  # before any work
    memory = LongTermMemory.open(home_dir)
    n_before = len(memory)
    timings = {}
    if room is None:  # the lesson's own room: its renderer (GL context) is closed whatever happens
        from shapeshaper.world.bodies import BodyChoice
        from shapeshaper.world.room import DrawingRoom
        from shapeshaper.world.scene import BoardPose

        with DrawingRoom(board=BoardPose() if board is None else board,
                         body=BodyChoice() if body is None else body) as own:
            return teach(sh, home=home_dir, seed=seed, scale=scale, size_mm=size_mm, mental_only=mental_only,
                         learn_cfg=learn_cfg, room=own, progress=progress, on_step=on_step, observer=observer)
    room.reset(fresh_paper=True)  # a new lesson, a new sheet: an earlier drawing's ink is gone
    if room.body.name not in ("left", "right", "both"):  # a body that cannot reach the area learns nothing
        from shapeshaper.world.area_reach import check_area_reach

        check_area_reach(room.model)
    t = time.perf_counter()
    calib, cached = get_calibration(home_dir, room=room)
    timings["calibration_s"] = time.perf_counter() - t
    say(f"calibration: {'cached' if cached else 'learned from arm babbling'}")
    t = time.perf_counter()
    room.reset()
    demo, obs = watch(room, sh, calib, scale=scale, size_mm=size_mm, say=say)  # again, arm away, if it hid the pen
    # the teacher drawing (and drawing again if the arm hid the pen) and the robot perceiving
    timings["observation_s"] = obs.seconds
    timings["demonstration_s"] = time.perf_counter() - t - obs.seconds
    say(f"demonstration: {demo.n_frames} frames seen by both eyes")
    if demo.placement.note:  # the requested scale did not fit the drawing area
        say(f"demonstration: {demo.placement.note}")
    for note in obs.notes:  # what the eyes could not see well even so (a lost pen, an occluded eye)
        say(f"observation: {note}")
    if hasattr(observer, "observed"):
        observer.observed(demo, obs)
    cmg = obs.cmg
    say(f"AVP (CMG): {' '.join(cmg.types)}")
    room.reset()
    q_now = room.joint_readings()
    cfg = learn_cfg or LearnConfig()
    cfg = LearnConfig(**{**cfg.__dict__, "search": type(cfg.search)(**{**cfg.search.__dict__, "seed": int(seed)})})
    if room.body.name == "both":  # two hands at once, a symmetric drawing (lesson.both)
        return _teach_both(room, sh, demo, obs, calib, memory, cfg, seed=seed, mental_only=mental_only, say=say,
                           timings=timings, t_all=t_all, n_before=n_before)
    _check_reach(room.model, q_now, cmg)
    body = BodyModel.from_model(room.model)
    from shapeshaper.learning.words import is_word

    as_word = is_word([cmg.plane.to_mm(s) for s in cmg.strokes_world])  # separate marks side by side, as perceived
    t = time.perf_counter()
    drawing = learn_drawing(body, q_now, cmg, memory=memory, cfg=cfg, as_word=as_word, shape_name=sh.name,
                            progress=say, observer=getattr(observer, "mental", None))
    if hasattr(observer, "learned"):
        observer.learned(drawing, obs)
    timings["learning_s"] = time.perf_counter() - t
    judged = "" if math.isnan(drawing.judgement) else f", judgement {drawing.judgement:.3f}"
    failed = drawing.strokes_not_learned
    say(f"learned: S = {drawing.score:.3f}{judged} in {drawing.n_sims} mental simulations"
        + (f"; {failed} stroke(s) not learned within the budget" if failed else ""))
    strokes = tuple(s.to_json(cmg.plane) for s in drawing.strokes)
    mem = _memory_report(memory, n_before, drawing)
    real = None
    if not mental_only:
        from shapeshaper.lesson.draw import draw

        t = time.perf_counter()
        mental = drawing.score if math.isnan(drawing.judgement) else max(drawing.score, drawing.judgement)
        real = draw(room, drawing.program, cmg, demo.placement, sh.trace, calib, mental_score=mental,
                    log=say, on_step=on_step, offsets_mm=drawing.offsets_mm)
        timings["drawing_s"] = time.perf_counter() - t
        seen = "n/a" if real.visual_score is None else f"{real.visual_score:.3f}"
        seen_j = "" if real.visual_judgement is None else f" (judgement {real.visual_judgement:.3f})"
        say(f"drew it: ink score {real.ink_score:.3f} (judgement {real.ink_judgement:.3f}), as seen by the eyes "
            f"{seen}{seen_j}"
            + (f" after {len(real.corrections)} correction(s)" if real.corrections else "")
            + (f"; kept attempt {real.kept_attempt} of {real.drawings_made}" if real.drawings_made > 1 else ""))
    summary = LessonSummary(
        shape=sh.name, avp=cmg.types, eyes_agree=obs.eyes_agree, mental_simulations=drawing.n_sims,
        best_mental_score=drawing.score, strokes=strokes, pen_up_down=drawing.program.n_pen_up_down, memory=mem,
        timings=timings, wall_s=time.perf_counter() - t_all, seed=int(seed),
        scale=float(demo.placement.requested_scale if demo.placement.requested_scale is not None
                    else demo.placement.scale),
        mental_only=bool(mental_only), body=room.body.name, body_model=body, motor_program=drawing.program,
        drawing=drawing, observation=obs, demonstration=demo, real=real)
    return summary


def _memory_report(memory, n_before: int, drawing) -> dict:
    """The summary's ``memory``: the file, its entries before and after, what the lesson added and
    how many targets started from a recalled gene."""
    return {"path": str(memory.path), "entries_before": n_before, "entries_after": len(memory),
            "associations_added": int(drawing.memory_added),
            "recalled_targets": int(sum(1 for s in drawing.strokes for r in s.recalled if r))}


def _teach_both(room, sh, demo, obs, calib, memory, cfg, *, seed, mental_only, say, timings, t_all,
                n_before) -> LessonSummary:
    """The rest of a lesson with both hands (:func:`shapeshaper.lesson.both.draw_with_both_hands`)."""
    from dataclasses import replace

    import numpy as np

    from shapeshaper.lesson.both import draw_with_both_hands
    from shapeshaper.lesson.draw import INK_DETAIL_MM, ink_trace_mm
    from shapeshaper.metrics import centreline, two_way_mm

    t = time.perf_counter()
    drawing, hands = draw_with_both_hands(room, obs.cmg, calib, memory=memory, cfg=cfg, shape_name=sh.name,
                                          say=say, mental_only=mental_only)
    timings["learning_and_drawing_s"] = time.perf_counter() - t
    if hands.ink is not None:  # the ink against the demonstration as placed (simulator truth: evaluation)
        pl = demo.placement
        ink_mm = [centreline(np.asarray(s) * pl.scale, INK_DETAIL_MM)
                  for s in ink_trace_mm(hands.ink_strokes_world, pl) if len(s) >= 2]
        if ink_mm:
            hands = replace(hands, ink_vs_demo_mm=two_way_mm([np.asarray(s) * pl.scale for s in sh.trace.strokes],
                                                              ink_mm))
        say(f"drew it with both hands: ink score {hands.ink_score:.3f} (judgement {hands.ink_judgement:.3f}), "
            f"as seen by the eyes {hands.visual_score:.3f}; the hands' timing differs by at most "
            f"{np.nanmax(hands.timing_mismatch_ms):.0f} ms")
    strokes = tuple(s.to_json(obs.cmg.plane) for s in drawing.strokes)
    mem = _memory_report(memory, n_before, drawing)
    return LessonSummary(
        shape=sh.name, avp=obs.cmg.types, eyes_agree=obs.eyes_agree, mental_simulations=drawing.n_sims,
        best_mental_score=hands.mental_score, strokes=strokes, pen_up_down=hands.program.n_pen_up_down, memory=mem,
        timings=timings, wall_s=time.perf_counter() - t_all, seed=int(seed),
        scale=float(demo.placement.requested_scale if demo.placement.requested_scale is not None
                    else demo.placement.scale),
        mental_only=bool(mental_only), body="both", motor_program=hands.program, drawing=drawing,
        observation=obs, demonstration=demo, real=None, hands=hands)


REACH_TOL_M = 0.003
"""A CMG critical point the internal body model cannot bring the brush tip nearer than this to is
out of reach, m."""


def _check_reach(model, q_start, cmg) -> None:
    """Refuse a shape whose critical points the arm cannot reach (UserError), before learning.

    Each point is reached with the robot's own kinematic model (damped least squares from the
    start posture, brush within 30 deg of the perceived paper normal, joints within limits).
    """
    import numpy as np

    from shapeshaper.world.reach import solve_tip_ik

    q = np.asarray(q_start, float)
    for cp in cmg.critical_points:
        # within a third of the tolerance is reached: the check needs no finer solution
        sol = solve_tip_ik(model, cp.pos, axis_world=cmg.plane.normal, q_init=q,
                           axis_tolerance_rad=np.radians(30.0), iterations=300, tol_m=REACH_TOL_M / 3)
        if sol.position_error_m > REACH_TOL_M:
            raise UserError(f"the arm cannot reach the shape: its {cp.type} point at ({cp.pos[0]:.3f}, "
                            f"{cp.pos[2]:.3f}) m stays {sol.position_error_m * 1000:.0f} mm out of reach; "
                            "draw it smaller (--scale) or nearer the drawing area's centre")
        q = sol.q


def write_outputs(summary: LessonSummary, out) -> dict:
    """Save a lesson in folder ``out``: the inked paper (``ink.png``), the ink as a trace file in the
    shape's own mm (``ink.json``, through the placement), the eyes' views of the drawing, the
    demonstration videos and ``summary.json``. Returns {name: path}."""
    from pathlib import Path

    import cv2
    import numpy as np

    from shapeshaper.atomic import write_json
    from shapeshaper.lesson.draw import ink_trace_mm
    from shapeshaper.media import write_video
    from shapeshaper.shapes.trace import Trace
    from shapeshaper.shapes.trace_io import save_trace

    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot create output folder {out}: {exc.strerror}") from exc
    paths: dict = {}
    demo = summary.demonstration
    if demo is not None:
        for eye, frames in (("left", demo.frames_left), ("right", demo.frames_right)):
            paths[f"demo_{eye}"] = str(write_video(out / f"demo_{eye}_eye.mp4", frames, demo.rate_hz))
    hands = getattr(summary, "hands", None)
    if hands is not None and hands.ink is not None and demo is not None:  # both hands: one sheet with both hands' ink
        paths["ink_png"] = str(hands.ink.save_png(out / "ink.png"))
        strokes = [s for s in ink_trace_mm(hands.ink_strokes_world, demo.placement) if len(s) >= 2]
        if strokes:
            save_trace(Trace(tuple(strokes), units="mm", name=f"{summary.shape} (ink, both hands)"), out / "ink.json")
            paths["ink_json"] = str(out / "ink.json")
        if hands.seen_left is not None and hands.seen_right is not None:
            cv2.imwrite(str(out / "seen.png"), cv2.cvtColor(np.hstack([hands.seen_left, hands.seen_right]),
                                                           cv2.COLOR_RGB2BGR))
            paths["seen_png"] = str(out / "seen.png")
    real = summary.real
    if real is not None:
        assert demo is not None
        paths["ink_png"] = str(real.ink.save_png(out / "ink.png"))
        strokes = [s for s in ink_trace_mm(real.ink_strokes_world, demo.placement) if len(s) >= 2]
        if strokes:
            save_trace(Trace(tuple(strokes), units="mm", name=f"{summary.shape} (ink)"), out / "ink.json")
            paths["ink_json"] = str(out / "ink.json")
        if real.left is not None:
            assert real.right is not None
            img = cv2.cvtColor(np.hstack([real.left, real.right]), cv2.COLOR_RGB2BGR)
            cv2.imwrite(str(out / "seen.png"), img)
            paths["seen_png"] = str(out / "seen.png")
    doc = summary.to_json()
    doc["outputs"] = {**paths, "summary": str(out / "summary.json")}
    write_json(out / "summary.json", doc)
    paths["summary"] = str(out / "summary.json")
    return paths
