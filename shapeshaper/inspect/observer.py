"""Recording a lesson: live while ``teach`` runs it (:class:`LessonObserver`), or after the fact
(:func:`record_lesson`), from the objects the stages hand over."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from shapeshaper.inspect.recording import LessonRecording
from shapeshaper.learning.replay import MentalSnapshot, SimulationLog, learned_simulations

__all__ = ["LessonObserver", "record_lesson"]


def _body_model(model=None):
    """The internal body model of ``model`` (default: the drawing room's)."""
    from shapeshaper.motor import BodyModel
    from shapeshaper.world.model import load_model

    return BodyModel.from_model(model if model is not None else load_model())


def record_lesson(recording: LessonRecording, summary, *, model=None, data=None, demo=None, babble=None,
                  body=None, snapshots: Iterable[MentalSnapshot] | None = None, observer=None) -> None:
    """Log a lesson (a :class:`~shapeshaper.lesson.teach.LessonSummary`) after the fact: the
    scene (if not logged yet), the calibration (a ``BabbleResult``, if one is given), the
    demonstration (``demo``, default ``summary.demonstration``, with ``summary.observation``),
    the learned mental simulations (``snapshots``, default
    :func:`~shapeshaper.learning.learned_simulations`), the real drawing's execution record and
    paper (``summary.real``), and the summary.

    ``observer``: the :class:`LessonObserver` that logged the lesson while it ran, if any (what
    it logged is not logged again). ``body``: the internal body model for the replay (default:
    that of ``model``, or of the drawing room).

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
            body = _body_model(model)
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
    (past ``max_logged`` only those that improve on the best), the learned ones (with joints and
    TBG gains) when learning ends, then the drawing (``on_step``).

    Args:
        recording: the lesson's recording.
        model: the robot model for replaying the learned simulations (default: the drawing room).
        max_logged: explored simulations logged in full before only improvements are.
        keep: explored simulations kept for a montage (``explored``).

    Attributes:
        explored: a :class:`~shapeshaper.learning.SimulationLog` of the explored simulations.
        n_logged: explored simulations logged.
        best: the best explored score so far.
    """

    def __init__(self, recording: LessonRecording, *, model=None, max_logged: int = 400, keep: int = 12):
        self.recording = recording
        self.model = model
        self.max_logged = int(max_logged)
        self.explored = SimulationLog(keep=keep)
        self.n_logged = 0
        self.best = -np.inf
        self.logged_demonstration = False
        self.logged_learned = False

    def observed(self, demo, obs) -> None:
        """The robot has seen the demonstration ``demo`` as ``obs`` (an ``Observation``)."""
        self.recording.log_demonstration(demo, obs)
        self.logged_demonstration = True

    def mental(self, sim, scores, *, p_cp_world=None, label: str = "") -> None:
        """Learning scored a batch of mental simulations (a learning observer)."""
        scores = np.asarray(scores, float).reshape(sim.p_tip_world.shape[0])
        self.explored(sim, scores, p_cp_world=p_cp_world, label=label)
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
        """Learning ended with ``drawing`` (a ``LearnedDrawing``) for ``obs``: its learned
        simulations, replayed, with their series."""
        for snap in learned_simulations(drawing, obs.cmg, _body_model(self.model)):
            self.recording.log_mental_simulation(None, snap)
        self.logged_learned = True
