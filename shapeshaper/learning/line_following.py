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
reported apart from the paper's exploration count.

Where the perceived line bends more than once between two CPs, one power-law bend per segment
cannot follow it: :func:`follow_line` is then given a rehearsal with interior via points
(:mod:`~shapeshaper.learning.vias`), genes with a row per motor target, and the score the search
reached to keep.

The path error (:meth:`~shapeshaper.learning.rehearsal.Rehearsal.path_error_mm`) is the symmetric
mean distance between the imagined path and the perceived stroke plus ``max_weight`` times the
largest (the discrete Fréchet distance is bounded below by the largest one-sided distance).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning.vias import ViaConfig

__all__ = ["LineFollowingConfig", "LineFollowingResult", "follow_line"]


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
        min_gain_mm: a path error improvement smaller than this is no progress, mm.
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
                or self.patience < 1):
            raise InvalidArgumentError("line-following weights, min_gain_mm and max_loss must be >= 0 "
                                       "and patience >= 1")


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


def follow_line(reh, genes, box, *, s_tg: float, cfg: LineFollowingConfig = LineFollowingConfig(),
                    seed: int = 0, keep_score: float | None = None) -> LineFollowingResult:
    """Fine-tune a whole stroke's genes (n_motor_targets, 4) toward the perceived line.

    Args:
        reh: the stroke's :class:`~shapeshaper.learning.rehearsal.Rehearsal` (its context, if any,
            is part of the Eq. 7 score; its via points, if any, are targets too).
        genes: the genes to start from (the search's, or those split at the via points).
        box: the :class:`~shapeshaper.learning.encoding.ParamBox`.
        s_tg: the target score (see :class:`LineFollowingConfig` ``max_loss``).
        cfg: budget and search numbers.
        seed: random seed (same seed, same result).
        keep_score: the Eq. 7 score to keep (``max_loss``); default: the given genes' score.
    """
    g0 = box.clip_stroke(np.asarray(genes, dtype=float))
    n = g0.shape[0]
    s0, e0 = reh.score_and_path_error(g0[None], max_weight=cfg.max_weight)
    s0, e0 = float(s0[0]), float(e0[0])
    s_ref = s0 if keep_score is None else float(keep_score)
    budget = cfg.sims_per_target * n
    floor = s_ref - cfg.max_loss
    if s_ref >= s_tg:
        floor = max(floor, float(s_tg))
    floor -= 1e-9
    if budget == 0 or not np.isfinite(e0):
        return LineFollowingResult(g0, s0, e0, e0, 1, bool(s0 >= floor))
    lo, hi = box.search_bounds(n)
    span = hi - lo

    def cost(s, e):
        return e + cfg.score_weight * (np.maximum(s_ref - s, 0.0) + np.maximum(float(s_tg) - s, 0.0))

    rng = np.random.default_rng([int(seed), 0xF1DE])
    best_g, best_s, best_e = g0, s0, e0
    kept = bool(s0 >= floor)
    best_c = float(cost(s0, e0)) if kept else np.inf
    mu = g0.copy()
    sig = cfg.sigma * span
    sims, stall = 1, 0
    while sims + cfg.population <= budget + 1 and stall < cfg.patience:
        pop = np.clip(mu + sig * rng.standard_normal((cfg.population, n, 4)), lo, hi)
        s, e = reh.score_and_path_error(pop, max_weight=cfg.max_weight)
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
