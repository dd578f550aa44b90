"""Mental simulations as inspection shows them: kept from a search, or replayed from what was learned.

- :class:`MentalSnapshot`: one mental simulation (targets, virtual trajectory, predicted tip,
  score; optionally its joints and TBG gains over mental time).
- :class:`SimulationLog`: an observer of a search's mental simulations that keeps a spread of
  them and the best (for a montage), and can forward every batch (e.g. to a recording).
- :func:`explore_stroke`: one stroke learned from scratch by the multi-resolution search, every
  mental simulation shown to a :class:`SimulationLog` (Figs. 13 and 15).
- :func:`learned_simulations`: each stroke of a :class:`~shapeshaper.learning.LearnedDrawing`
  replayed with its learned genes, with the virtual trajectory and TBG gains that learning does
  not keep.

Positions are in the world frame (the paper's egocentric frame), m; mental time is in TBG time
units (one per target).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning.encoding import DEFAULT_BOX
from shapeshaper.learning.rehearsal import Rehearsal, StrokeGoal, stroke_goals
from shapeshaper.learning.search import SearchConfig, SearchResult, multires_search

__all__ = ["MentalSnapshot", "SimulationLog", "explore_stroke", "learned_simulations"]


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
    p_cp_world: np.ndarray | None
    p_virtual_world: np.ndarray
    p_tip_world: np.ndarray
    score: float = float("nan")
    t: np.ndarray | None = None
    q: np.ndarray | None = None
    tbg_gain: np.ndarray | None = None


SimulationObserver = Callable[..., object]
"""Called as ``observer(sim, scores, p_cp_world=..., label=...)`` with a scored batch of mental
simulations (a :class:`~shapeshaper.motor.MentalSimulation` and its (B,) scores)."""


class SimulationLog:
    """An observer of mental simulations that keeps a spread of them and the best.

    Call it as ``log(sim, scores, p_cp_world=..., label=...)`` wherever simulations are scored (a
    :class:`~shapeshaper.learning.Rehearsal` takes it as its ``observer``; :func:`explore_stroke`
    calls it). Each batch is first passed on to ``forward`` (if any), then kept, subsampled, as
    :class:`MentalSnapshot` s (paths and scores, no per-sample series).

    Args:
        forward: also called with every batch, with the same arguments (e.g.
            ``LessonRecording.log_explored`` of :mod:`shapeshaper.inspect`); None: only keep.
        keep: how many snapshots to keep (every ``stride``-th simulation, the stride doubling when
            full, so that they spread over the whole search; the best so far is always kept).

    Attributes:
        n_seen: simulations seen so far.
        best: (index, snapshot) of the best-scored simulation seen, or None.
    """

    def __init__(self, forward: SimulationObserver | None = None, *, keep: int = 12):
        self.forward = forward
        self.keep = max(2, int(keep))
        self.n_seen = 0
        self._stride = 1
        self._kept: list[tuple[int, MentalSnapshot]] = []
        self.best: tuple[int, MentalSnapshot] | None = None

    def __call__(self, sim, scores, *, p_cp_world=None, label: str = "") -> None:
        scores = np.asarray(scores, float).reshape(sim.p_tip_world.shape[0])
        if self.forward is not None:
            self.forward(sim, scores, p_cp_world=p_cp_world, label=label)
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


def explore_stroke(body, q_start, goal: StrokeGoal, *, log: SimulationLog | None = None,
                   search: SearchConfig | None = None,
                   samples_per_target: int = config.N_SAMPLES_S // 5) -> tuple[SearchResult, SimulationLog]:
    """Learn one stroke of at most two targets from scratch with the multi-resolution search
    (:func:`~shapeshaper.learning.multires_search` over :class:`~shapeshaper.learning.Rehearsal`
    in :data:`~shapeshaper.learning.DEFAULT_BOX`, as learning does for a one-window stroke without
    memory), every mental simulation shown to ``log`` (a new :class:`SimulationLog` if None).

    Args:
        body: the internal body model (:class:`~shapeshaper.motor.BodyModel`).
        q_start: (10,) joint configuration with the brush on the stroke's start, rad.
        goal: the stroke (1 or 2 targets).
        log: the observer of the simulations.
        search: the search's numbers (default :class:`SearchConfig`).
        samples_per_target: mental-simulation samples per target.

    Returns:
        (the search's result, the log).

    Raises:
        InvalidArgumentError: the stroke has no target or more than two.
    """
    if goal.n_targets < 1 or goal.n_targets > 2:
        raise InvalidArgumentError(f"explore_stroke takes a stroke of 1 or 2 targets, this one has {goal.n_targets}")
    log = log if log is not None else SimulationLog()
    reh = Rehearsal(body, q_start, goal, samples_per_target=samples_per_target)
    n = goal.n_targets
    cps = np.vstack([reh.p_start[None], reh.p_targets])
    lo, hi = DEFAULT_BOX.search_bounds(n)

    def evaluate(x: np.ndarray) -> np.ndarray:
        genes = x.reshape(len(x), n, 4)
        sim = reh.simulate(genes)
        s = reh.score_simulation(sim, genes)
        log(sim, s, p_cp_world=cps)
        return s

    res = multires_search(evaluate, lo.ravel(), hi.ravel(), cfg=search or SearchConfig())
    return res, log


def learned_simulations(drawing, cmg, body, *,
                        samples_per_target: int = config.N_SAMPLES_S // 5) -> list[MentalSnapshot]:
    """The learned mental simulation of each stroke of a
    :class:`~shapeshaper.learning.LearnedDrawing`, replayed with its learned genes so that the
    virtual trajectory and the TBG gains (which learning does not keep) can be shown.

    The replay is the same computation as the one learning scored (same start posture, goal, via
    points and genes): its predicted tip path equals the stored one.

    Args:
        drawing: the learned drawing.
        cmg: the CMG it was learned for (its strokes and paper plane).
        body: the internal body model it was learned with.
        samples_per_target: mental-simulation samples per target (as learning used).

    Returns:
        One :class:`MentalSnapshot` per stroke, labelled ``"stroke <k>"``, with ``t``, ``q`` and
        (except for a dot) ``tbg_gain``.
    """
    goals = stroke_goals(cmg)
    e1 = cmg.plane.basis()[0]
    out = []
    for sl in drawing.strokes:
        goal = goals[sl.stroke]
        if drawing.offsets_mm and drawing.offsets_mm[sl.stroke]:
            goal = goal.translated(drawing.offsets_mm[sl.stroke] / 1000.0 * e1)
        reh = Rehearsal(body, sl.q[0], goal, samples_per_target=samples_per_target, vias=sl.vias)
        cps = np.vstack([reh.p_start[None], reh.p_targets])
        if len(sl.genes) == 0:  # a dot: no targets to replay
            out.append(MentalSnapshot(f"stroke {sl.stroke}", cps, sl.p_tip_world, sl.p_tip_world, float(sl.score),
                                      sl.t, sl.q, None))
            continue
        sim = reh.program(np.asarray(sl.genes)[None])
        assert sim.q is not None and sim.tbg_gain is not None
        out.append(MentalSnapshot(f"stroke {sl.stroke}", cps, sim.p_virtual_world[0], sim.p_tip_world[0],
                                  float(sl.score), sim.t, sim.q[0], sim.tbg_gain[0]))
    return out
