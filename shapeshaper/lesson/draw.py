"""Drawing for real: execute the learned motor program, ink the paper, look at it, score it.

The motor program (:class:`~shapeshaper.learning.MotorProgram`) drives the position actuators
(:func:`shapeshaper.world.execute`, 100 Hz, commands and encoders only); every physics step the
brush-paper contact leaves ink (:class:`shapeshaper.world.Ink`). Then the robot lifts the brush,
moves it out of sight and looks at the paper with both eyes, leaning its trunk in toward the
drawing (:mod:`shapeshaper.lesson.look`, :func:`shapeshaper.vision.see_ink`).

Scores:

- ``ink_score``: the AMP of the ink (catastrophe-theory analysis in the paper plane, mm) against
  the CMG (Eq. 7) — what the paper would score had it seen the real drawing; the ink is analysed
  as the line the paper shows, its centre line at 1 mm detail (the brush's contact point jitters
  by hundredths of a millimetre while it slows, invisible in a 3.5 mm line, a cusp to the
  analysis);
- ``visual_score``: the same for the ink *as the eyes see it* (beyond the paper, which scored only
  the forward model's prediction);
- ``ink_judgement``, ``visual_judgement``: the robot's judgement of the same two (structure and
  line against the perceived demonstration as laid out, :mod:`~shapeshaper.learning.judgement`);
- evaluation against the demonstration as placed on the paper (simulator truth, never used by
  the robot): discrete Fréchet distance, coverage and gaps of the ink, and planarity (the tip's
  distance from the paper while drawing).

Correction (beyond the paper): when the drawing its eyes see falls short of ``S_TG`` by both Eq. 7
and the robot's judgement while the mental one did not, the robot compares what it sees with what
it imagined and re-plans once or twice (not a second time when the first did not raise what it
sees): where its imagined pen-down
path left no ink it presses deeper (a press-depth correction applied through its internal model's
Jacobian), and where the ink strayed from the imagined path it draws slower. Each attempt is
drawn on a sheet of its own (:class:`~shapeshaper.world.Ink` owns its texture; the board shows a
sheet when the eyes look at it). The drawing returned is the best its eyes saw: its sheet, ink,
scores and the corrections it was drawn with describe that drawing, and its sheet is on the
board at the end; the scores of every attempt made are listed apart (``every_attempt``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from shapeshaper import config
from shapeshaper.ct import analyze, score
from shapeshaper.goal import MotorGoal, PaperPlane, dot_if_tiny
from shapeshaper.lesson.seen_vs_plan import GAP_TOL_MM, diagnose, order_like_plan, planned_strokes_mm

if TYPE_CHECKING:
    from shapeshaper.world.execute import Execution
    from shapeshaper.world.ink import Ink

__all__ = ["AttemptScores", "DrawingResult", "draw", "draw_once", "ink_amp", "ink_judgement", "ink_score",
           "ink_trace_mm", "INK_DETAIL_MM", "COVERAGE_TOL_MM"]

PRESS_STEP_M = 0.0015
"""Extra press depth per correction, m."""
SLOW_FACTOR = 0.7
"""Speed factor per timing correction."""
MAX_CORRECTIONS = 2
MIN_GAIN = 0.01
"""A correction that raised the seen score by less than this is not followed by another."""


@dataclass(frozen=True)
class AttemptScores:
    """The scores of one drawing attempt (the kept one or one thrown away).

    Attributes:
        attempt: its number, 1 = the first drawing.
        kept: whether it is the drawing returned.
        correction: what the robot changed before drawing it (None for the first).
        ink_score, visual_score, ink_judgement, visual_judgement: as in :class:`DrawingResult`.
    """

    attempt: int
    kept: bool
    correction: str | None
    ink_score: float
    visual_score: float | None
    ink_judgement: float
    visual_judgement: float | None


@dataclass(frozen=True, eq=False)
class DrawingResult:
    """A real drawing and its scores.

    Attributes:
        ink: the :class:`~shapeshaper.world.Ink`, the sheet of this drawing (strokes, texture, PNG).
        ink_strokes_world: ink strokes in the world, m.
        ink_score: Eq. 7 of the ink's AMP against the CMG.
        visual_score: Eq. 7 of the ink as seen by the eyes against the CMG (None if not looked).
        amp_ink_types, amp_seen_types: the CP types of those AMPs.
        ink_judgement: the robot's judgement (:mod:`~shapeshaper.learning.judgement`) of the ink's
            centre lines against the perceived demonstration as laid out (NaN: not judged).
        visual_judgement: the same for the ink as the eyes see it (None if not looked); the
            robot's self-evaluation of its drawing.
        seen_strokes_world: the ink as reconstructed from the eyes, m.
        metrics: evaluation against the placed demonstration (simulator truth): ``frechet_mm``
            (largest over strokes), ``coverage``, ``longest_gap_mm``, ``planarity_mm`` (RMS
            distance of the tip from the paper while drawing), ``planarity_max_mm``.
        execution: the :class:`~shapeshaper.world.Execution` of this drawing.
        corrections: what the robot changed from its first drawing to this one (empty: this is
            the first drawing).
        kept_attempt: which attempt this drawing is, 1 = the first (``1 + len(corrections)``).
        every_attempt: the scores of every attempt made, in order, this one included
            (:class:`AttemptScores`, ``kept`` marks this one); later attempts were thrown away.
        seconds: wall time of all attempts, s.
        left, right: the eyes' images of this drawing (None if not looked).
        gaze: where the eyes looked from (:meth:`shapeshaper.lesson.look.Gaze.to_json`: the
            trunk's angles, whether home, mm per pixel on the paper along x and z per eye).
    """

    ink: Ink
    ink_strokes_world: tuple[np.ndarray, ...]
    ink_score: float
    visual_score: float | None
    amp_ink_types: tuple[str, ...]
    amp_seen_types: tuple[str, ...]
    seen_strokes_world: tuple[np.ndarray, ...]
    metrics: dict
    execution: Execution
    corrections: tuple[str, ...] = ()
    kept_attempt: int = 1
    seconds: float = 0.0
    left: np.ndarray | None = field(default=None, repr=False)
    right: np.ndarray | None = field(default=None, repr=False)
    ink_judgement: float = float("nan")
    visual_judgement: float | None = None
    every_attempt: tuple[AttemptScores, ...] = ()
    gaze: dict | None = None

    @property
    def drawings_made(self) -> int:
        """Attempts made, the kept one and those thrown away."""
        return max(1, len(self.every_attempt))


INK_DETAIL_MM = 1.0
"""Detail of the ink line the AMP of the ink is taken at (:func:`shapeshaper.metrics.centreline`),
mm: about a third of the painted line's width."""


def ink_amp(strokes_world, plane: PaperPlane):
    """The AMP of ink strokes (world m; strokes under 2 points ignored): their centre lines at
    :data:`INK_DETAIL_MM` in the paper plane's mm, a stroke smaller than a dot collapsed to a dot,
    catastrophe-theory analysis (None when there is no ink)."""
    from shapeshaper.metrics import centreline

    strokes = [dot_if_tiny(centreline(plane.to_mm(s), INK_DETAIL_MM)) for s in strokes_world if len(s) >= 2]
    if not strokes:
        return None
    return analyze(strokes, y_up=True, units="mm")


def ink_score(cmg: MotorGoal, strokes_world) -> float:
    """Eq. 7 score of ink strokes (world m) against the CMG, as a lesson scores its real drawing
    (:func:`ink_amp` against the CMG's critical points in paper-plane mm). No ink: ``-n`` (no
    template CP matched)."""
    return _score(cmg, strokes_world)[0]


def _score(cmg: MotorGoal, strokes_world) -> tuple[float, tuple[str, ...]]:
    """:func:`ink_score` and the CP types of the ink's AMP (empty when there is no ink)."""
    amp = ink_amp([np.asarray(s, float).reshape(-1, 3) for s in strokes_world], cmg.plane)
    if amp is None:
        return -float(len(cmg.critical_points)), ()
    return float(score(cmg.graph_mm(), amp)), amp.types


def ink_judgement(template_strokes_mm, strokes_world, plane: PaperPlane) -> float:
    """The robot's judgement of ink strokes (world m) against the drawing it meant (paper mm):
    the ink's centre lines at :data:`INK_DETAIL_MM`, as :func:`ink_amp` reads them. No ink: -1."""
    from shapeshaper.learning.judgement import judge_drawings
    from shapeshaper.metrics import centreline

    strokes = [dot_if_tiny(centreline(plane.to_mm(np.asarray(s, float).reshape(-1, 3)), INK_DETAIL_MM))
               for s in strokes_world if len(s) >= 2]
    if not strokes:
        return -1.0
    return float(judge_drawings(template_strokes_mm, strokes).value)


def _meant_mm(cmg: MotorGoal, offsets_mm=()) -> list[np.ndarray]:
    """The drawing the robot meant, paper mm: the perceived strokes, shifted by the word layout."""
    return [cmg.plane.to_mm(sw) + np.array([offsets_mm[k] if k < len(offsets_mm) else 0.0, 0.0])
            for k, sw in enumerate(cmg.strokes_world)]


def ink_trace_mm(strokes_world, placement) -> list[np.ndarray]:
    """Ink strokes (world m) mapped back through the placement, so that they overlay the shape as
    given: world (X, y, Z) -> ((X - cx)·1000/s, (Z - cz)·1000/s)."""
    return [placement.to_trace_mm(s) for s in strokes_world]


COVERAGE_TOL_MM = 3.0
"""A point of the demonstration counts as drawn when ink lies within this distance, mm."""


def _evaluate(execution, ink_world, placement, shape_trace, program=None) -> dict:
    """Metrics of a real drawing.

    Against the demonstration as placed on the paper (simulator truth, evaluation only):
    ``frechet_mm`` (largest over the demonstrated strokes, each against its nearest ink stroke),
    ``coverage`` (fraction of the demonstration with ink within 3 mm), ``planarity_mm`` (RMS of the
    tip's distance from the true paper plane while drawing). Of the execution: ``longest_gap_mm``, the longest
    break in the line of ink inside a stroke, along the robot's own planned pen-down path (the brush
    lost the paper; missed stroke ends not counted), and ``ink_vs_plan_frechet_mm``.
    """
    from shapeshaper.metrics import coverage, frechet_distance, ink_breaks

    ref = [placement.to_paper_mm(placement.to_world(s)) for s in shape_trace.strokes]
    ink = [placement.to_paper_mm(s) for s in ink_world if len(s) >= 2]
    out: dict = {"ink_strokes": len(ink), "demo_strokes": len(ref)}
    planned = planned_strokes_mm(program) if program is not None else []
    if ink:
        fr = []
        for r in ref:  # each demonstrated stroke against the ink stroke nearest to it
            if len(r) < 2:
                continue
            d = [np.mean(np.min(np.linalg.norm(r[:, None] - s[None, ::4], axis=2), axis=1)) for s in ink]
            fr.append(frechet_distance(r, ink[int(np.argmin(d))], resample=0.5))
        out["frechet_mm"] = float(max(fr)) if fr else float("nan")
        out["coverage"] = float(coverage(ref, ink, COVERAGE_TOL_MM))
        if planned:
            out["longest_gap_mm"] = float(ink_breaks(planned, ink, max_offset=GAP_TOL_MM).longest)
            out["ink_vs_plan_frechet_mm"] = float(max(frechet_distance(p, ink[int(np.argmin(
                [np.mean(np.min(np.linalg.norm(p[::8, None] - s[None, ::4], axis=2), axis=1)) for s in ink]))],
                resample=0.5) for p in planned))
    else:
        out.update({"frechet_mm": float("inf"), "coverage": 0.0, "longest_gap_mm": float("inf")})
    drawing = execution.drawing() & (execution.contact_force_n > 0.0)
    if drawing.any():
        d = placement.distance(execution.p_tip_world[drawing]) * 1000.0  # from the paper as it truly is
        out["planarity_mm"] = float(np.sqrt(np.mean(d**2)))
        out["planarity_max_mm"] = float(np.max(np.abs(d)))
    else:
        out["planarity_mm"] = out["planarity_max_mm"] = float("nan")
    return out


def _look(room, ink, calib, cmg, program=None, look_config=None):
    """Lift, move the brush out of sight, look at the paper with both eyes (from home or leaning in
    closer, :mod:`shapeshaper.lesson.look`), see the ink: (seen, left, right, gaze)."""
    from shapeshaper.lesson.look import look_at_drawing

    r = look_at_drawing(room, ink, calib, cmg, program, look_config)
    return r.seen, r.left, r.right, r.gaze


def draw_once(room, program, *, speed_factor: float = 1.0, press_extra_m: float = 0.0, on_step=None,
              paper: PaperPlane | None = None):
    """Execute a motor program once on a fresh sheet (an :class:`~shapeshaper.world.Ink` of its
    own); returns (execution, ink). ``paper``: the perceived paper plane (the CMG's): the pen-down
    and the deeper press go along its normal."""
    from shapeshaper.world.execute import execute
    from shapeshaper.world.ink import Ink
    from shapeshaper.world.tip_timing import sample_times

    q = program.q
    if press_extra_m > 0.0:
        q = _press_deeper(room.model, q, program.pen_down, press_extra_m,
                          normal_world=None if paper is None else paper.normal)
    t = sample_times(program.p_tip_world, q) / speed_factor
    room.reset()
    ink = Ink(room.model)
    ex = execute(room, q, t, ink=ink, on_step=on_step, paper=paper)
    return ex, ink


def _press_deeper(model, q: np.ndarray, pen_down: np.ndarray, extra_m: float, blend: int = 31,
                  normal_world=None) -> np.ndarray:
    """The joint trajectory with the pen-down samples' tip moved ``extra_m`` further into the
    paper (along the perceived normal ``normal_world``; None: world +y), through the internal
    model's Jacobian (damped least squares: the robot's own kinematics), blended in and out over
    ``blend`` samples so the press does not jump."""
    from shapeshaper.linalg import damped_least_squares
    from shapeshaper.motor.chain import chain_from_model

    w = np.convolve(np.asarray(pen_down, float), np.ones(blend) / blend, mode="same")
    idx = np.nonzero(w > 1e-9)[0]
    q = np.array(q, float)
    if not len(idx):
        return q
    _, J = chain_from_model(model).fk_jacobian(q[idx])
    n = np.array([0.0, 1.0, 0.0]) if normal_world is None else np.asarray(normal_world, float)
    dx = extra_m * n / np.linalg.norm(n)
    for k, i in enumerate(idx):
        q[i] += w[i] * damped_least_squares(J[k], dx, 1e-4)
    return q


def draw(room, program, cmg: MotorGoal, placement, shape_trace, calib, *, mental_score: float | None = None,
         look: bool = True, correct: bool = True, on_step=None, log=None, offsets_mm=(),
         look_config=None) -> DrawingResult:
    """Draw the learned program for real, look at the ink, score it, correct if needed.

    Args:
        room: the :class:`~shapeshaper.world.DrawingRoom`.
        program: the learned motor command set.
        cmg: the Concrete Motor Goal the drawing is scored against.
        placement, shape_trace: the demonstration as placed (evaluation only).
        calib: the eyes' calibration (to see the ink).
        mental_score: the mental simulation's score (corrections only when it reached S_TG).
        look: look at the drawing with the eyes (visual score).
        correct: allow the corrections described in the module docstring (only when looking:
            the ink record itself is the simulator's, which the robot does not have).
        on_step: called after every physics step (e.g. a recording).
        log: optional ``log(message)`` for progress.
        offsets_mm: per stroke, the shift along the paper x the word layout gave it, mm (the
            drawing the robot meant is the perceived one, laid out).
        look_config: how the eyes look (:class:`shapeshaper.lesson.look.LookConfig`; None: its
            :data:`~shapeshaper.lesson.look.DEFAULT_LOOK`, closer).
    """
    t0 = time.perf_counter()
    meant_mm = _meant_mm(cmg, offsets_mm)
    speed, press = 1.0, 0.0
    corrections: list[str] = []
    best = None
    best_eval = -np.inf
    results: list[DrawingResult] = []
    correct = correct and look  # the robot judges its drawing by what its eyes see, nothing else
    previous_seen = -np.inf
    seen_world: tuple[np.ndarray, ...]
    seen_types: tuple[str, ...]
    seen_score: Any  # a float when looking, the only case it is compared
    seen_judged: Any  # likewise
    for attempt in range(1 + (MAX_CORRECTIONS if correct else 0)):
        ex, ink = draw_once(room, program, speed_factor=speed, press_extra_m=press, on_step=on_step,
                            paper=cmg.plane)
        ink_world = tuple(s for s in ink.strokes_world if len(s) >= 2)
        ink_score, ink_types = _score(cmg, ink_world)
        ink_judged = ink_judgement(meant_mm, ink_world, cmg.plane)
        seen_world, seen_score, seen_types, left, right, seen_judged = (), None, (), None, None, None
        gaze = None
        if look:
            seen, left, right, gaze = _look(room, ink, calib, cmg, program, look_config)
            seen_world = order_like_plan([s for s in seen.strokes_world if len(s) >= 2], program)
            seen_score, seen_types = _score(cmg, seen_world)
            seen_judged = ink_judgement(meant_mm, seen_world, cmg.plane)
        metrics = _evaluate(ex, ink_world, placement, shape_trace, program)
        result = DrawingResult(ink, ink_world, ink_score, seen_score, ink_types, seen_types, seen_world, metrics,
                               ex, tuple(corrections), attempt + 1, 0.0, left, right, ink_judged, seen_judged,
                               gaze=None if gaze is None else gaze.to_json())
        results.append(result)
        # the robot's self-evaluation of the drawing its eyes see: the better of Eq. 7 and its judgement
        seen_eval = -np.inf if not look else max(seen_score, seen_judged)
        if best is None or (look and seen_eval > best_eval):  # the best drawing the eyes saw
            best, best_eval = result, seen_eval
        if not correct or seen_eval >= config.S_TG or (mental_score is not None and mental_score < config.S_TG):
            break
        if attempt == MAX_CORRECTIONS:
            break
        if attempt > 0 and seen_eval < previous_seen + MIN_GAIN:
            break  # the last correction did not help: another of the same kind will not either
        previous_seen = seen_eval
        # what the robot can compare: its imagined pen-down path vs the ink it sees
        change = diagnose(program, seen_world)
        if change == "press":
            press += PRESS_STEP_M
            corrections.append(f"pressed {press * 1000:.1f} mm deeper: part of the imagined path left no ink")
        else:
            speed *= SLOW_FACTOR
            corrections.append(f"drew at {speed:.2f}x speed: the ink strayed from the imagined path")
        if log:
            log(corrections[-1])
    assert best is not None
    if best is not results[-1]:  # the kept sheet back on the board, where the eyes see it
        best.ink.upload(room.renderer)
    every = tuple(AttemptScores(r.kept_attempt, r is best, r.corrections[-1] if r.corrections else None, r.ink_score,
                                r.visual_score, r.ink_judgement, r.visual_judgement) for r in results)
    return replace(best, seconds=time.perf_counter() - t0, every_attempt=every)


