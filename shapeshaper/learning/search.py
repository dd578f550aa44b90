"""Multi-resolution exploration of the shaping parameters (Sect. 4.2.3, Fig. 12 left).

The paper's learning loop, over any parameter vector and any self-evaluation:

1. a coarse map spread over the whole box of parameters (a scrambled Sobol set: even coverage,
   deterministic for a seed);
2-4. each point is mentally simulated and its AMP scored against the CMG (the ``evaluate``
   callback: one batched call per map);
5. the points scoring at least ``S_min`` are shortlisted (the best ``shortlist`` of them);
6. a finer map is spread inside a smaller box around each shortlisted point;
7. repeat until a point reaches ``S_TG``.

When nothing reaches ``S_min`` a further coarse map is drawn (the next points of the same
sequence). A starting guess (from long-term memory, or from the previous FIFO stretch) replaces
the coarse map: it is tried first, alone, then refined with small maps around it whose size is
given per parameter (a parameter the memory knows is varied a little, an unknown one widely).
Every evaluated point is one mental simulation; the count is reported.

The search maximises whatever ``evaluate`` returns and stops on it. In learning that is the
rehearsal's self-evaluation (:meth:`~shapeshaper.learning.Rehearsal.evaluate`), which departs from
the paper's Eq. 7 in two ways stated in docs/learning.md: a tie-break of 0.01 per mm of the
imagined path's mean deviation from the perceived stroke is subtracted, and below ``S_TG`` the
robot's judgement stands in where it is higher. ``SearchResult.best_score`` is that objective, not
Eq. 7; learning reports the learned stroke's Eq. 7 and the tie-break apart
(``StrokeLearning.score``, ``StrokeLearning.path_penalty``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning.sobol import scrambled_sobol

__all__ = ["SearchConfig", "SearchLevel", "SearchResult", "multires_search"]


@dataclass(frozen=True)
class SearchConfig:
    """Numbers of the multi-resolution search.

    Attributes:
        s_tg: target score that ends the search (the paper's S_TG = 0.86).
        s_min: shortlisting threshold (the paper's S_min = 0.65).
        coarse_n: points of a coarse map over the whole box.
        fine_n: points of each finer map around a shortlisted point.
        seeded_n: points of each map around a starting guess.
        shortlist: at most this many shortlisted points are refined per level.
        shrink: a finer map's half-width relative to the previous level's (after progress).
        patience: levels without progress before the search looks wider again (a new coarse
            map, or a four times wider map around a starting guess).
        max_sims: budget of mental simulations (the search returns its best when spent).
        stall_sims: beyond the paper: once a point is shortlisted (``>= s_min``), the search also
            ends when its best score has not risen by ``stall_gain`` over this many mental
            simulations (a search stalled below ``s_tg`` hands its best to line following rather
            than spend the rest of the budget).
        stall_gain: see ``stall_sims``.
        seed: random seed (same seed, same maps, same result).
    """

    s_tg: float = config.S_TG
    s_min: float = config.S_MIN
    coarse_n: int = 32
    fine_n: int = 8
    seeded_n: int = 4
    shortlist: int = 4
    shrink: float = 0.5
    patience: int = 3
    max_sims: int = 2000
    stall_sims: int = 300
    stall_gain: float = 0.005
    seed: int = 0

    def __post_init__(self) -> None:
        if not (-1.0 <= self.s_min <= self.s_tg <= 1.0):
            raise InvalidArgumentError(f"scores must satisfy -1 <= S_min <= S_TG <= 1 "
                                       f"(got S_min={self.s_min}, S_TG={self.s_tg})")
        for name in ("coarse_n", "fine_n", "seeded_n", "shortlist", "max_sims", "patience", "stall_sims"):
            if getattr(self, name) < 1:
                raise InvalidArgumentError(f"search {name} must be >= 1 (got {getattr(self, name)})")
        if not (0.0 < self.shrink < 1.0):
            raise InvalidArgumentError(f"search shrink must be in (0, 1) (got {self.shrink})")


@dataclass(frozen=True)
class SearchLevel:
    """One map of the search: its kind (``start``, ``coarse``, ``fine``), size, relative width
    and the best score seen after it."""

    kind: str
    n: int
    width: float
    best_score: float


@dataclass(frozen=True, eq=False)
class SearchResult:
    """Outcome of a search.

    Attributes:
        best: (D,) best parameter vector found.
        best_score: its value of ``evaluate`` (the caller's objective).
        n_sims: mental simulations run (points evaluated).
        reached: the best reached ``s_tg``.
        levels: the maps, in order.
        first_score: ``evaluate`` of the first point evaluated (the starting guess, if any).
    """

    best: np.ndarray
    best_score: float
    n_sims: int
    reached: bool
    levels: tuple[SearchLevel, ...] = field(default=())
    first_score: float = float("nan")


def _sobol(d: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points of a scrambled Sobol set in [0, 1]^d (seeded by ``rng``)."""
    m = int(np.ceil(np.log2(max(n, 1))))
    return scrambled_sobol(d, m, rng)[:n]


def multires_search(
    evaluate: Callable[[np.ndarray], np.ndarray],
    lo,
    hi,
    *,
    start=None,
    start_width=None,
    cfg: SearchConfig = SearchConfig(),
) -> SearchResult:
    """Search the box ``[lo, hi]`` for a point scoring at least ``cfg.s_tg``.

    Args:
        evaluate: ``(B, D) -> (B,)`` objective values (one mental simulation per row); the
            search stops when one reaches ``cfg.s_tg``.
        lo, hi: (D,) bounds (a dimension with ``lo == hi`` is fixed).
        start: (D,) a starting guess (tried first), or None for a coarse map.
        start_width: (D,) half-width of the maps around ``start``, as fractions of ``hi - lo``
            (default 0.1 everywhere).
        cfg: thresholds, map sizes, budget and seed.

    Returns:
        The best point, its score, the number of mental simulations and the levels.
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.shape != hi.shape or lo.ndim != 1 or np.any(hi < lo):
        raise InvalidArgumentError("search bounds must be two (D,) vectors with lo <= hi")
    d = lo.size
    span = hi - lo
    rng = np.random.default_rng(cfg.seed)
    xs: list[np.ndarray] = []
    ss: list[np.ndarray] = []
    levels: list[SearchLevel] = []
    n_sims = 0
    best_seen = -np.inf
    sims_at_best = 0

    def run(x: np.ndarray, kind: str, width: float) -> bool:
        nonlocal n_sims, best_seen, sims_at_best
        room = cfg.max_sims - n_sims
        x = np.clip(x[:room], lo, hi)
        if len(x) == 0:
            return True
        s = np.asarray(evaluate(x), dtype=float).reshape(len(x))
        s = np.where(np.isfinite(s), s, -np.inf)
        n_sims += len(x)
        xs.append(x)
        ss.append(s)
        best = float(max(np.max(v) for v in ss))
        levels.append(SearchLevel(kind, len(x), float(width), best))
        if best >= best_seen + cfg.stall_gain:
            best_seen, sims_at_best = best, n_sims
        stalled = best >= cfg.s_min and n_sims - sims_at_best >= cfg.stall_sims
        return best >= cfg.s_tg or n_sims >= cfg.max_sims or stalled

    def around(c: np.ndarray, w: np.ndarray, n: int) -> np.ndarray:
        u = _sobol(d, n, rng)
        a = np.clip(c - w * span, lo, hi)
        b = np.clip(c + w * span, lo, hi)
        return a + u * (b - a)

    coarse_left = _sobol(d, 1 << 12, rng) if d else np.zeros((1, 0))
    coarse_pos = 0

    def coarse() -> bool:
        nonlocal coarse_pos
        u = coarse_left[coarse_pos: coarse_pos + cfg.coarse_n]
        coarse_pos += cfg.coarse_n
        if len(u) == 0:
            u = rng.random((cfg.coarse_n, d))
        return run(lo + u * span, "coarse", 1.0)

    if start is not None:
        start = np.clip(np.asarray(start, dtype=float).reshape(d), lo, hi)
        w0 = np.full(d, 0.1) if start_width is None else np.asarray(start_width, dtype=float).reshape(d)
        done = run(start[None], "start", 0.0)
        first = float(ss[0][0])
        width = w0.copy()
        n_map = cfg.seeded_n
    else:
        done = coarse()
        first = float(ss[0][0])
        width = np.full(d, 0.5 * cfg.shrink)
        n_map = cfg.fine_n
    best_prev = -np.inf
    stall = 0
    while not done:
        x_all = np.concatenate(xs)
        s_all = np.concatenate(ss)
        order = np.argsort(-s_all, kind="stable")
        short = [i for i in order[: cfg.shortlist] if s_all[i] >= cfg.s_min]
        if not short:
            if start is not None:  # the guess and its neighbourhood failed: widen around the best
                width = np.minimum(width * 2.0, 0.5)
                done = run(around(x_all[order[0]], width, n_map), "fine", float(np.max(width)))
            else:
                done = coarse()
            continue
        if stall >= cfg.patience:  # stuck at a local answer: look wider again
            stall = 0
            if start is not None:
                width = np.minimum(width * 4.0, 0.5)
            else:
                done = coarse()
                width = np.full(d, 0.5 * cfg.shrink)
                continue
        batch = np.concatenate([around(x_all[i], width, n_map) for i in short])
        done = run(batch, "fine", float(np.max(width)))
        best_now = levels[-1].best_score
        if best_now > best_prev + 1e-9:  # progress: refine further; else keep the resolution
            width = width * cfg.shrink
            stall = 0
        else:
            stall += 1
        best_prev = best_now
    x_all = np.concatenate(xs)
    s_all = np.concatenate(ss)
    i = int(np.argmax(s_all))
    return SearchResult(x_all[i].copy(), float(s_all[i]), n_sims, bool(s_all[i] >= cfg.s_tg), tuple(levels), first)
