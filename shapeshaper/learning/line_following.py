"""Line following, beyond the paper: after Eq. 7 is satisfied, draw the teacher's *line*, not only
its critical points.

Eq. 7 scores only where the critical points of the imagined path fall: two candidates with the same
CPs score alike however the path runs between them, and the multi-resolution search stops at the
first that passes ``S_TG``: usually a path that runs nearly straight between the CPs, millimetres
from the teacher's line. The robot saw the whole stroke, not only its CPs (the CMG keeps the
demonstrated strokes as its eyes reconstructed them), so it can judge that too, in mental space,
with the same internal body model.

:func:`follow_line` fine-tunes a stroke's shaping parameters (all of them together, the whole
stroke imagined each time) to bring the imagined path nearer the perceived stroke, letting the
Eq. 7 score fall at most a little (``max_loss``) below what the search reached, never below
``S_TG`` once reached, and charging every lost point of score in the path error: a
cross-entropy search over the genes (a population drawn around the current mean, the best fraction
kept, the mean and spread moved to them), seeded, within a budget of mental simulations that is
reported apart from the paper's exploration count. It stops as soon as the imagined path is
within what execution reproduces (``good_enough_mm``): the brush's ink runs from the imagined path
by about as much as the path error it would still remove, so imagining finer is waste.

Where the perceived line bends more than once between two CPs, one power-law bend per segment
cannot follow it: :func:`follow_line` is then given a rehearsal with interior via points
(:mod:`~shapeshaper.learning.vias`), genes with a row per motor target, and the score the search
reached to keep.

The path error (:meth:`~shapeshaper.learning.rehearsal.Rehearsal.path_error_mm`) is the symmetric
mean distance between the imagined path and the perceived stroke plus ``max_weight`` times the
largest (the discrete Fréchet distance is bounded below by the largest one-sided distance), plus
the imagined path's *hooks*: where the overlapping TBG windows make it overshoot a target and
come back, it runs back along the teacher's line by up to a millimetre, which neither distance
sees and the ink shows (a wiggle on a flat stretch); each hook beyond ``hook_free_mm`` is charged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning.vias import ViaConfig

__all__ = ["GOOD_ENOUGH_MM", "LineFollowingConfig", "LineFollowingResult", "follow_line", "good_enough"]

GOOD_ENOUGH_MM = 0.5
"""Path error (mean + ``max_weight`` x largest, mm) within which execution reproduces the imagined path
no better: the ink of a real drawing runs this far from the robot's own imagined path in the same
measure, 0.46-0.97 mm (median 0.68; two-way mean 0.26-0.75 mm, largest 0.58-1.35 mm, Fréchet
0.67-1.35 mm) over the 19 strokes of 13 built-ins (``scripts/ink_vs_plan.py``, docs/learning.md,
2026-12-18): 0.5 mm is about the least the execution added to any of them."""


@dataclass(frozen=True)
class LineFollowingConfig:
    """Numbers of the line-following fine-tuning.

    Attributes:
        sims_per_target: budget of mental simulations per motor target of the stroke (its target
            CPs and via points; 0: switched off, Eq. 7 alone).
        population: candidates imagined per iteration (one batched mental simulation).
        elite: the best candidates the next iteration is drawn around.
        sigma: initial spread of the population, as a fraction of the parameter box.
        max_weight: weight of the largest deviation in the path error (the rest is the mean), 1.
        score_weight: path error (mm) charged per unit of Eq. 7 score lost from the search's
            (1 mm = 0.01 by default), and per unit still short of ``S_TG``.
        max_loss: the Eq. 7 score may fall at most this much below the search's, and never below
            ``S_TG`` if the search reached it.
        patience: iterations without a better path before stopping.
        good_enough_mm: a path error (charged as the search's cost: with the score lost, and short of
            ``S_TG``, in mm) at or below this ends the fine-tuning, or skips it
            (:data:`GOOD_ENOUGH_MM`: execution reproduces the imagined path no better; 0: never).
        min_gain_mm: a path error improvement smaller than this is no progress, mm.
        hook_weight, hook_free_mm: each hook of the imagined path (a run back along the perceived
            line, :meth:`~shapeshaper.learning.rehearsal.Rehearsal.hooks_mm`) is charged in the path
            error ``hook_weight`` times its length beyond ``hook_free_mm``.
        vias: where interior via points are added (:class:`~shapeshaper.learning.vias.ViaConfig`).
    """

    sims_per_target: int = 160
    population: int = 32
    elite: int = 8
    sigma: float = 0.12
    max_weight: float = 0.25
    score_weight: float = 100.0
    patience: int = 5
    min_gain_mm: float = 0.02
    max_loss: float = 0.02
    hook_weight: float = 1.0
    hook_free_mm: float = 0.5
    good_enough_mm: float = GOOD_ENOUGH_MM
    vias: ViaConfig = ViaConfig()

    def __post_init__(self) -> None:
        if self.sims_per_target < 0:
            raise InvalidArgumentError(f"line-following sims_per_target must be >= 0 (got {self.sims_per_target})")
        if not (1 <= self.elite < self.population):
            raise InvalidArgumentError(f"line-following elite must be in [1, population) (got elite={self.elite}, "
                            f"population={self.population})")
        if not (0.0 < self.sigma <= 0.5):
            raise InvalidArgumentError(f"line-following sigma must be in (0, 0.5] (got {self.sigma})")
        if (self.max_weight < 0 or self.score_weight < 0 or self.min_gain_mm < 0 or self.max_loss < 0
                or self.good_enough_mm < 0 or self.patience < 1 or self.hook_weight < 0 or self.hook_free_mm < 0):
            raise InvalidArgumentError("line-following weights, min_gain_mm, max_loss, good_enough_mm and "
                                       "hook_free_mm must be >= 0 and patience >= 1")

    def error_terms(self) -> dict:
        """The path error's terms as keywords of
        :meth:`~shapeshaper.learning.rehearsal.Rehearsal.path_error_mm` and ``score_and_path_error``."""
        return {"max_weight": self.max_weight, "hook_weight": self.hook_weight, "hook_free_mm": self.hook_free_mm}


@dataclass(frozen=True, eq=False)
class LineFollowingResult:
    """Outcome of :func:`follow_line`.

    Attributes:
        genes: (n_motor_targets, 4) the fine-tuned genes (the given ones if nothing better was found).
        score: their Eq. 7 score.
        error_mm: their path error; ``error0_mm``: the given genes' path error.
        n_sims: mental simulations spent.
        kept: the genes keep the score asked for (False only when the given genes did not and
            nothing found did).
    """

    genes: np.ndarray
    score: float
    error_mm: float
    error0_mm: float
    n_sims: int
    kept: bool = True


def good_enough(score: float, error_mm: float, *, s_tg: float, cfg: LineFollowingConfig) -> bool:
    """Whether a path of this score and path error needs no line following (kept as it is): its
    error, with what the score is short of ``s_tg`` charged as :func:`follow_line` charges it, is
    within ``cfg.good_enough_mm``."""
    if not (np.isfinite(score) and np.isfinite(error_mm)):
        return False
    return bool(_cost(score, error_mm, score, s_tg, cfg) <= cfg.good_enough_mm)


def _cost(s, e, s_ref: float, s_tg: float, cfg: LineFollowingConfig):
    """Path error plus ``score_weight`` per unit of score lost from ``s_ref`` and short of ``s_tg``, mm."""
    return e + cfg.score_weight * (np.maximum(s_ref - s, 0.0) + np.maximum(float(s_tg) - s, 0.0))


def follow_line(reh, genes, box, *, s_tg: float, cfg: LineFollowingConfig = LineFollowingConfig(),
                    seed: int = 0, keep_score: float | None = None,
                    start: tuple[float, float] | None = None) -> LineFollowingResult:
    """Fine-tune a whole stroke's genes (n_motor_targets, 4) toward the perceived line.

    Stops when the budget is spent, after ``patience`` iterations without progress, or as soon as
    the best path is good enough (:func:`good_enough`; then at once if the given genes are).

    Args:
        reh: the stroke's :class:`~shapeshaper.learning.rehearsal.Rehearsal` (its context, if any,
            is part of the Eq. 7 score; its via points, if any, are targets too).
        genes: the genes to start from (the search's, or those split at the via points).
        box: the :class:`~shapeshaper.learning.encoding.ParamBox`.
        s_tg: the target score (see :class:`LineFollowingConfig` ``max_loss``).
        cfg: budget and search numbers.
        seed: random seed (same seed, same result).
        keep_score: the Eq. 7 score to keep (``max_loss``); default: the given genes' score.
        start: the given genes' (score, path error) from ``reh.score_and_path_error`` if already
            known (not simulated again; ``n_sims`` then counts the fine-tuning's own only).
    """
    g0 = box.clip_stroke(np.asarray(genes, dtype=float))
    n = g0.shape[0]
    if start is None:
        s0, e0 = reh.score_and_path_error(g0[None], **cfg.error_terms())
        s0, e0, sims = float(s0[0]), float(e0[0]), 1
    else:
        (s0, e0), sims = (float(v) for v in start), 0
    s_ref = s0 if keep_score is None else float(keep_score)
    budget = cfg.sims_per_target * n
    floor = s_ref - cfg.max_loss
    if s_ref >= s_tg:
        floor = max(floor, float(s_tg))
    floor -= 1e-9
    kept = bool(s0 >= floor)
    if budget == 0 or not np.isfinite(e0) or (kept and _cost(s0, e0, s_ref, s_tg, cfg) <= cfg.good_enough_mm):
        return LineFollowingResult(g0, s0, e0, e0, sims, kept)
    lo, hi = box.search_bounds(n)
    span = hi - lo

    def cost(s, e):
        return _cost(s, e, s_ref, s_tg, cfg)

    rng = np.random.default_rng([int(seed), 0xF1DE])
    best_g, best_s, best_e = g0, s0, e0
    best_c = float(cost(s0, e0)) if kept else np.inf
    mu = g0.copy()
    sig = cfg.sigma * span
    budget += 1  # the given genes' simulation, known or not, is not the fine-tuning's
    spent, stall = 1, 0
    while spent + cfg.population <= budget and stall < cfg.patience and best_c > cfg.good_enough_mm:
        pop = np.clip(mu + sig * rng.standard_normal((cfg.population, n, 4)), lo, hi)
        s, e = reh.score_and_path_error(pop, **cfg.error_terms())
        spent += len(pop)
        sims += len(pop)
        s = np.where(np.isfinite(s), s, -np.inf)
        e = np.where(np.isfinite(e), e, np.inf)
        c = cost(s, e)
        c = np.where(s >= floor, c, np.inf)  # never worse than the score to keep
        order = np.argsort(c, kind="stable")
        i = int(order[0])
        if c[i] < best_c - cfg.min_gain_mm:
            best_g, best_s, best_e, best_c = pop[i].copy(), float(s[i]), float(e[i]), float(c[i])
            stall, kept = 0, True
        else:
            stall += 1
        keep = [j for j in order[: cfg.elite] if np.isfinite(c[j])]
        elite = np.concatenate([pop[keep], best_g[None]]) if keep else best_g[None]
        mu = elite.mean(axis=0)
        sig = np.maximum(0.6 * sig + 0.4 * elite.std(axis=0), 0.01 * cfg.sigma * span)
    return LineFollowingResult(best_g, best_s, best_e, e0, sims, kept)
