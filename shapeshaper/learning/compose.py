"""Composition (Sect. 5): learning a stroke with a FIFO of critical points, pen-up / pen-down
reaches between strokes, and the whole drawing as one motor command set.

**Single-stroke composition.** A stroke's targets are learned three CPs at a time - the *initial*
CP, *target 1* and *target 2* - with a FIFO: once a window reaches ``S_TG`` (scored on the path
from the CP before its initial CP to target 2, so that the initial CP - a bump or a cusp - is
judged as an interior point and is not spoilt by target 1's timing and stiffness,
:meth:`~shapeshaper.learning.rehearsal.Rehearsal.evaluate`),
target 1's parameters are committed (it leaves the FIFO), target 2 becomes target 1 and the
stroke's next CP enters as target 2. Every window starts from what is known: the previous window's
parameters for target 1, long-term memory for target 2 (else a coarse map), and is fine-tuned by
the multi-resolution search (:func:`~shapeshaper.learning.search.multires_search`). When memory
knows every target the whole stroke is tried first as recalled; the composed stroke is finally
checked whole and fine-tuned if needed. A stroke of one or two targets is one window.

**Multi-stroke composition.** Between strokes, a pen-up / pen-down (PUPD) movement: PMP reaches
(:func:`shapeshaper.motor.imagine`, straight, equal stiffness) lifting the brush off the paper
along the perceived normal by ``pen_lift_m``, across to above the next stroke's start, and down
onto it. The first stroke is approached the same way from the posture the robot is in.

The per-stroke learned joint trajectories and the reaches are concatenated into one
:class:`~shapeshaper.learning.program.MotorProgram` (joint trajectory, predicted tip path, pen
state, mental time) for execution.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.learning.encoding import DEFAULT_BOX, ParamBox, to_shaping_params
from shapeshaper.learning.judgement import JudgementConfig, judge_drawings
from shapeshaper.learning.line_following import LineFollowingConfig, LineFollowingResult, follow_line, good_enough
from shapeshaper.learning.memory import LineMemory, LongTermMemory
from shapeshaper.learning.program import MotorProgram, assemble_program
from shapeshaper.learning.rehearsal import Rehearsal, StrokeGoal, drawing_template, path_mm, score_graphs
from shapeshaper.learning.search import SearchConfig, multires_search
from shapeshaper.learning.vias import ViaPoints, find_via_points
from shapeshaper.motor.pmp import BodyModel, PmpConfig, ShapingParams, imagine

__all__ = ["LearnConfig", "StrokeLearning", "LearnedDrawing", "pen_reach", "learn_stroke", "learn_drawing"]

REACH_STIFFNESS = 3.0
"""Equal stiffness of the PUPD reaches (straight virtual paths)."""


@dataclass(frozen=True)
class LearnConfig:
    """How the robot learns a drawing.

    Attributes:
        search: the multi-resolution search (thresholds, map sizes, budget, seed).
        box: bounds of the explored parameters.
        samples_per_target: mental-simulation samples per target CP (5 targets of an 'S': 7500).
        seed_width: half-width (fraction of the box) of the maps around a recalled gene.
        carry_width: half-width around target 1's gene carried from the previous FIFO window.
        pen_lift_m: how far the brush leaves the paper (toward the robot) between strokes, m.
        reach_samples: samples of each PUPD reach.
        use_memory: recall from long-term memory (False: learn from scratch, still store).
        judge_later: judge a stroke within the whole drawing, the strokes still to learn taken as
            the teacher drew them (default: within the drawing so far).
        path_tiebreak_per_mm: beyond the paper, at no cost in simulations: among candidates that
            Eq. 7 scores alike, prefer the one whose imagined path keeps closer to the
            demonstrated stroke: the search maximises (and stops on) Eq. 7 minus this much per mm
            of mean deviation (0: Eq. 7 alone). It turns near-ties only (1 mm costs 0.01). The
            learned stroke's ``score`` stays Eq. 7; the tie-break is its ``path_penalty``.
        line_following: beyond the paper: once the search is done, each stroke is fine-tuned to
            follow the perceived line between its CPs without losing Eq. 7 score
            (:mod:`~shapeshaper.learning.line_following`); its mental simulations are counted apart
            (``sims_per_target=0``: Eq. 7 alone, as in the paper).
        judgement: beyond the paper: the search stops on the better of Eq. 7 and the robot's
            judgement of the imagined stroke (:mod:`~shapeshaper.learning.judgement`), and a stroke
            counts as learned when its judgement reaches ``S_TG`` (None: Eq. 7 alone, as in the
            paper).
        line_done_judgement: a stroke whose line, followed keeping Eq. 7, is judged below this is
            followed further keeping the judgement alone (0.99: within about 0.7 mm mean and 2.2 mm
            worst of the perceived line, what execution then reproduces within the 1 mm the ink
            adds).
    """

    search: SearchConfig = SearchConfig()
    box: ParamBox = DEFAULT_BOX
    samples_per_target: int = config.N_SAMPLES_S // 5
    seed_width: float = 0.08
    carry_width: float = 0.25
    pen_lift_m: float = 0.03
    reach_samples: int = 1000
    use_memory: bool = True
    judge_later: bool = False
    path_tiebreak_per_mm: float = 0.01
    line_following: LineFollowingConfig = LineFollowingConfig()
    judgement: JudgementConfig | None = JudgementConfig()
    line_done_judgement: float = 0.99


@dataclass(frozen=True, eq=False)
class StrokeLearning:
    """What learning one stroke produced.

    Attributes:
        stroke: stroke index.
        types: the stroke's AVP types.
        genes: (n_motor_targets, 4) learned parameters, one row per target of the virtual
            trajectory: the target CPs and, if the line-following added any, the via points in
            drawing order (``vias``); empty for a dot.
        score: Eq. 7 score of the whole stroke's AMP against its AVP (no tie-break or penalty in it).
        n_sims: mental simulations spent on it.
        first_score: the search's objective on the first mental simulation (the recalled stroke, if
            any): as ``windows``' objective.
        recalled: targets whose starting gene came from memory (``"stroke"``, ``"cp"`` or None each).
        windows: (initial CP, target 2 CP, sims, objective) of each FIFO window learned, the
            objective being what the search maximised (:meth:`~shapeshaper.learning.Rehearsal.evaluate`):
            Eq. 7, or the judgement capped at ``S_TG`` where that is higher, minus ``path_penalty``'s
            tie-break - not Eq. 7.
        t, q, p_tip_world: the learned stroke's mental time (n,), joint trajectory (n, 10) and
            predicted tip path (n, 3).
        seconds: wall time, s.
        line_following_sims: mental simulations of the line-following fine-tuning (not in
            ``n_sims``).
        line_error0_mm, line_error_mm: the imagined path's error from the perceived stroke before
            and after it (:meth:`~shapeshaper.learning.rehearsal.Rehearsal.path_error_mm`), mm.
        line_error_drawn_mm: the same error of the learned stroke's path imagined as it will be
            drawn (relaxing at every sample; line following imagines coarser): what long-term
            memory keeps of the followed line, and what recalling it measures again, mm.
        vias: the via points among ``genes`` (:class:`~shapeshaper.learning.vias.ViaPoints`).
        memory_genes: (n_targets, 4) the CP targets' genes as long-term memory keeps them: the
            learned genes when the stroke has no via points, else the search's (a CP's gene acts
            together with its via points'; alone, it is what Eq. 7 found).
        judgement: the robot's judgement of the learned stroke against the perceived one
            (:mod:`~shapeshaper.learning.judgement`; Eq. 7 for a dot, NaN if not judged).
        path_penalty: the tie-break the search subtracted from the learned stroke's Eq. 7
            (``LearnConfig.path_tiebreak_per_mm`` times its mean deviation from the perceived
            stroke, mm; 0 when off or for a dot); reported apart, never in ``score``.
        learned_by: the body whose lesson the stroke's genes come from: the drawing body's own
            name when it searched for them, another body's when they were transferred.
        transferred: the whole stroke was recalled as another body learned it and drawn by this
            one without exploring (motor equivalence: the genes shape the virtual trajectory in
            the paper plane; this body's PMP relaxation follows it and the line-following adjusts
            the path).
    """

    stroke: int
    types: tuple[str, ...]
    genes: np.ndarray
    score: float
    n_sims: int
    first_score: float
    recalled: tuple
    windows: tuple
    t: np.ndarray
    q: np.ndarray
    p_tip_world: np.ndarray
    seconds: float = 0.0
    line_following_sims: int = 0
    line_error0_mm: float = float("nan")
    line_error_mm: float = float("nan")
    line_error_drawn_mm: float = float("nan")
    vias: ViaPoints = ViaPoints.none()
    memory_genes: np.ndarray = None  # type: ignore[assignment]  # None: the genes, set in __post_init__
    judgement: float = float("nan")
    path_penalty: float = 0.0
    learned_by: str = ""
    transferred: bool = False

    @property
    def explorative_sims(self) -> int:
        """Mental simulations the search spent exploring (its FIFO windows and whole-stroke
        searches): ``n_sims`` less the one imagining a recalled stroke as memory had it."""
        return int(sum(int(w[2]) for w in self.windows))

    @property
    def learned(self) -> bool:
        """The stroke reached ``S_TG`` by its judgement (or by Eq. 7 when it was not judged)."""
        value = self.score if np.isnan(self.judgement) else self.judgement
        return bool(value >= config.S_TG)

    def __post_init__(self) -> None:
        if self.memory_genes is None:
            object.__setattr__(self, "memory_genes", self.genes)

    def to_json(self, plane=None) -> dict:
        """JSON-able summary; ``params`` has one entry per motor target (``"via": true`` for a
        via point), ``via_points`` their positions in paper mm (given the perceived ``plane``)."""
        from shapeshaper.learning.encoding import gene_to_dict

        via_rows = set(int(r) for r in self.vias.via_rows())
        params = [{**gene_to_dict(g), **({"via": True} if i in via_rows else {})} for i, g in enumerate(self.genes)]
        out = {"stroke": self.stroke, "types": list(self.types), "score": round(float(self.score), 4),
               "path_penalty": round(float(self.path_penalty), 4),
               "mental_simulations": int(self.n_sims), "explorative_simulations": self.explorative_sims,
               "learned_by": self.learned_by, "transferred": bool(self.transferred),
               "first_score": round(float(self.first_score), 4),
               "recalled": [r for r in self.recalled], "windows": [list(w) for w in self.windows],
               "params": params, "seconds": round(self.seconds, 3),
               "line_simulations": int(self.line_following_sims),
               "line_error_mm": _rounded(self.line_error0_mm, self.line_error_mm),
               "mental_judgement": None if np.isnan(self.judgement) else round(float(self.judgement), 4),
               "learned": self.learned}
        out["via_points"] = self.vias.to_json(plane)
        return out


def _rounded(*v) -> list | None:
    """[before, after] rounded to 0.01, or None when not measured."""
    if not all(np.isfinite(x) for x in v):
        return None
    return [round(float(x), 2) for x in v]


def pen_reach(body: BodyModel, q0, p_via_world: np.ndarray, *, n_samples: int = 1000, pmp: PmpConfig | None = None):
    """A PMP reach through ``p_via_world`` (m, one TBG per point, in turn); returns the mental
    simulation (joints stored). Used for pen-up / pen-down movements."""
    p = np.atleast_2d(np.asarray(p_via_world, dtype=float))
    n = len(p)
    base = pmp or PmpConfig()
    pmp_free = PmpConfig(**{**base.__dict__, "plane_constraint": False})
    k = np.full((n, 3), REACH_STIFFNESS)
    params = ShapingParams.of(k, np.arange(n, dtype=float), np.ones(n))
    return imagine(body, q0, p, params, n_samples=n * n_samples + 1, pmp=pmp_free)


def _recall(memory: LongTermMemory | None, goal: StrokeGoal):
    """Recalled genes for a stroke's targets: (genes (n, 4) or None per row, source per target,
    the body that learned the stroke when it is recalled whole, else None, and its followed line
    when memory kept one, else None)."""
    n = goal.n_targets
    if memory is None or len(memory) == 0:
        return [None] * n, (None,) * n, None, None
    whole = memory.recall_stroke(goal.template)
    if whole is not None:
        return [g for g in whole.genes], ("stroke",) * n, whole.entry.body, whole.line
    genes, src = [], []
    for j in range(1, n + 1):
        r = memory.recall_cp(goal.template, j)
        genes.append(None if r is None else r.genes[0])
        src.append(None if r is None else "cp")
    return genes, tuple(src), None, None


LINE_RECALL_TIME_TOL = 0.05
"""A remembered via point is where this stroke's own is when their time fractions (between the CPs
around it) differ by at most this."""
LINE_RECALL_SLACK_MM = 0.05
"""A remembered line is drawn as it was followed when its path error here is within this of the
error it was remembered with, mm (else the line is followed anew)."""
LINE_RECALL_SCORE_SLACK = 0.005
"""... and its Eq. 7 and judgement within this of what they were (or of ``S_TG``, if lower)."""


def _deeper_vias(cfg: LearnConfig) -> LearnConfig:
    """The learning settings whose line following looks for more via points: along rounded corners,
    and at bows half as deep (what following the line keeping the judgement uses)."""
    from dataclasses import replace

    fcfg = cfg.line_following
    v = fcfg.vias
    return replace(cfg, line_following=replace(fcfg, vias=replace(
        v, split_bows=True, deep_frac=v.deep_frac / 2, cross_frac=v.cross_frac / 2)))


def _recalled_line(reh: Rehearsal, goal: StrokeGoal, line: LineMemory, cfg: LearnConfig, s_tg: float,
                   progress) -> tuple[LineFollowingResult, ViaPoints] | None:
    """The stroke drawn along its line as memory kept it, when this perceived stroke puts its via
    points where they were (:data:`LINE_RECALL_TIME_TOL`) and, imagined once, the path comes as
    near this perceived line and scores as well as it did when it was learned
    (:data:`LINE_RECALL_SLACK_MM`, :data:`LINE_RECALL_SCORE_SLACK`); else None (one simulation
    spent when the via points matched)."""
    fcfg = cfg.line_following
    for vcfg in (fcfg.vias, _deeper_vias(cfg).line_following.vias):
        vias = find_via_points(goal, vcfg)
        if (tuple(int(c) for c in vias.before_cp) == line.before_cp
                and np.all(np.abs(np.asarray(vias.time_frac) - line.time_frac) <= LINE_RECALL_TIME_TOL)):
            break
    else:
        return None
    r = reh.with_vias(vias) if len(vias) else reh
    genes = cfg.box.clip(np.asarray(line.genes, dtype=float))[None]
    sim = r.program(genes)  # as the learned stroke was scored (and will be drawn)
    eq7 = float(r.score_simulation(sim, genes, tiebreak=False)[0])
    err = r.path_error_mm(sim.p_tip_world[0], 0, len(goal.template.points) - 1, **fcfg.error_terms())
    ok = err <= line.error_mm + LINE_RECALL_SLACK_MM
    ok = ok and eq7 >= min(line.score, s_tg) - LINE_RECALL_SCORE_SLACK
    if reh.judgement is not None and np.isfinite(line.judgement):
        judged = float(r.judge_simulation(sim, genes)[0])
        ok = ok and judged >= min(line.judgement, max(s_tg, cfg.line_done_judgement)) - LINE_RECALL_SCORE_SLACK
    if not ok:
        return None
    progress(f"stroke {goal.stroke}: drawn along the line as memory followed it ({len(vias)} via point(s)): "
             f"path error {err:.2f} mm")
    return LineFollowingResult(genes[0], eq7, err, err, 1), vias


def learn_stroke(body: BodyModel, q_start, goal: StrokeGoal, *, memory: LongTermMemory | None = None,
                 cfg: LearnConfig = LearnConfig(), pmp: PmpConfig | None = None, context=None,
                 progress: Callable[[str], None] | None = None, observer=None) -> StrokeLearning:
    """Learn one stroke in mental space (FIFO composition, multi-resolution search, memory seeds).

    ``context``: ``(template, prior_mm)`` of the drawing so far (see :class:`Rehearsal`)."""
    t0 = time.perf_counter()
    say = progress or (lambda s: None)
    reh = Rehearsal(body, q_start, goal, pmp=pmp, samples_per_target=cfg.samples_per_target, context=context,
                    observer=observer, path_tiebreak_per_mm=cfg.path_tiebreak_per_mm, judgement=cfg.judgement)
    box = cfg.box
    s_tg = cfg.search.s_tg
    n = goal.n_targets
    if goal.is_dot:  # a dab: press at the point and leave (one simulation to predict it)
        g = box.neutral(1)
        g[:, 3] = box.dur_min
        sim = imagine(body, q_start, reh.p_start[None], to_shaping_params(g), n_samples=cfg.samples_per_target + 1,
                      pmp=reh.program_pmp)  # the dab is its own motor command set
        assert sim.q is not None
        s = float(reh.score_simulation(sim, g[None], tiebreak=False)[0])
        return StrokeLearning(goal.stroke, goal.template.types, np.zeros((0, 4)), s, 1, s, (), (), sim.t,
                              sim.q[0], sim.p_tip_world[0], time.perf_counter() - t0,
                              judgement=s if cfg.judgement is not None else float("nan"), learned_by=body.name)

    seeds, sources, learned_by, recalled_line = _recall(memory if cfg.use_memory else None, goal)
    # a stroke another body learned is drawn as it was learned: the genes shape the virtual
    # trajectory in the paper plane, this body's own PMP relaxation follows it (no exploration)
    transferred = learned_by is not None and learned_by != body.name
    first = np.nan
    genes = None
    windows = []
    search_i = 0

    def next_search_config() -> SearchConfig:
        """The search's settings with a seed of its own for each search of this stroke."""
        nonlocal search_i
        search_i += 1
        return SearchConfig(**{**cfg.search.__dict__, "seed": cfg.search.seed * 1000 + 17 * goal.stroke + search_i})

    if all(s is not None for s in seeds):  # memory knows every target: try the stroke as recalled
        trial = box.clip_stroke(np.array(seeds))
        s = float(reh.evaluate(trial[None])[0])
        first = s
        say(f"stroke {goal.stroke}: recalled from memory"
            + (f" (learned by the {learned_by} body)" if transferred else "")
            + f", first mental simulation S = {s:.3f}")
        if s >= s_tg or transferred:
            genes = trial
    if genes is None and n <= 2:
        lo, hi = box.search_bounds(n)
        start, width = _start(seeds, box, cfg.seed_width)
        res = multires_search(lambda x: reh.evaluate(x.reshape(len(x), n, 4)), lo.ravel(), hi.ravel(),
                              start=start, start_width=width, cfg=next_search_config())
        genes = res.best.reshape(n, 4)
        windows.append((0, n, res.n_sims, round(res.best_score, 4)))
        if np.isnan(first):
            first = res.first_score
    elif genes is None:
        committed = np.zeros((0, 4))
        carry = seeds[0]
        for k in range(n - 1):  # window: initial CP k, targets k+1 and k+2 (genes k, k+1)
            fixed = committed.copy()
            lo, hi = box.search_bounds(2, from_stroke_start=k == 0)
            start, width = _start([carry, seeds[k + 1]], box, cfg.seed_width)
            if start is not None and carry is not None and not (k == 0 and sources[0]):
                # target 1 was the *end* of the previous window: its arrival was never judged
                width[:4] = cfg.carry_width

            def ev(x, fixed=fixed, k=k):
                free = x.reshape(len(x), 2, 4)
                full = np.concatenate([np.broadcast_to(fixed, (len(x),) + fixed.shape), free], axis=1)
                return reh.evaluate(full, window=(max(k - 1, 0), k + 2))

            res = multires_search(ev, lo.ravel(), hi.ravel(), start=start, start_width=width, cfg=next_search_config())
            best = res.best.reshape(2, 4)
            windows.append((k, k + 2, res.n_sims, round(res.best_score, 4)))
            if np.isnan(first):
                first = res.first_score
            say(f"stroke {goal.stroke}: FIFO window CP {k}-{k + 2}: S = {res.best_score:.3f} "
                f"({res.n_sims} mental simulations)")
            committed = np.concatenate([committed, best[:1]])
            carry = best[1]
        genes = np.concatenate([committed, carry[None]])
        s = float(reh.evaluate(genes[None])[0])
        if s < s_tg:  # the composed stroke, fine-tuned whole
            lo, hi = box.search_bounds(n)
            res = multires_search(lambda x: reh.evaluate(x.reshape(len(x), n, 4)), lo.ravel(), hi.ravel(),
                                  start=genes.ravel(), start_width=np.full(lo.size, 0.5 * cfg.seed_width),
                                  cfg=next_search_config())
            genes = res.best.reshape(n, 4)
            windows.append((0, n, res.n_sims, round(res.best_score, 4)))
    genes = box.clip_stroke(genes)
    sims = reh.n_sims
    search_genes = genes
    line, vias, final = None, ViaPoints.none(), reh
    if cfg.line_following.sims_per_target > 0:
        kept = None
        if recalled_line is not None and not windows:  # the stroke recalled whole, as it was followed
            kept = _recalled_line(reh, goal, recalled_line, cfg, s_tg, say)
        line, vias = kept if kept is not None else _follow(reh, goal, genes, cfg, s_tg, progress=say)
        genes = line.genes
        if len(vias):
            final = reh.with_vias(vias)
    sim = final.program(genes[None])
    assert sim.q is not None
    score = float(final.score_simulation(sim, genes[None], tiebreak=False)[0])  # Eq. 7 alone
    penalty = cfg.path_tiebreak_per_mm * final.path_deviation_mm(sim.p_tip_world[0], 0, len(goal.template.points) - 1)
    judged = float("nan") if cfg.judgement is None else float(final.judge_simulation(sim, genes[None])[0])
    # the followed line's error on the path as it will be drawn (the search imagined it coarser):
    # what memory keeps, and what a recall of it measures again
    line_error = float("nan") if line is None else final.path_error_mm(
        sim.p_tip_world[0], 0, len(goal.template.points) - 1, **cfg.line_following.error_terms())
    verdict = "" if np.isnan(judged) else f", judgement {judged:.3f}"
    say(f"stroke {goal.stroke}: learned {''.join(goal.template.types)}: S = {score:.3f}{verdict} in {sims} "
        "mental simulations")
    return StrokeLearning(goal.stroke, goal.template.types, genes, score, sims, float(first), sources,
                          tuple(windows), sim.t, sim.q[0], sim.p_tip_world[0], time.perf_counter() - t0,
                          line_following_sims=0 if line is None else line.n_sims,
                          line_error0_mm=float("nan") if line is None else line.error0_mm,
                          line_error_mm=float("nan") if line is None else line.error_mm,
                          line_error_drawn_mm=line_error,
                          vias=vias, memory_genes=search_genes if len(vias) else genes, judgement=judged,
                          path_penalty=float(penalty), learned_by=learned_by if transferred else body.name,
                          transferred=transferred)


def _follow(reh: Rehearsal, goal: StrokeGoal, genes: np.ndarray, cfg: LearnConfig, s_tg: float, progress):
    """Follow the teacher's line (:mod:`~shapeshaper.learning.line_following`): through via
    points where the perceived line bends more than once between CPs (:mod:`~shapeshaper.learning.vias`),
    if that keeps the score and comes nearer the line than the search did; else with the CP
    targets alone. Returns the :class:`LineFollowingResult` (its simulations all counted) and the
    via points used.

    When the rehearsal judges: where the search reached ``S_TG`` by Eq. 7, the line is first
    followed keeping Eq. 7 (the paper's score); if the result's judgement still falls short (a
    corner the line needs turns a bump into a cusp, which Eq. 7 refuses), or where Eq. 7 was never
    reached, the line is followed keeping the robot's judgement, which the line itself raises,
    through more via points (along rounded corners, and at bows half as deep), and the better
    judged of the two is kept."""
    from dataclasses import replace

    fcfg = cfg.line_following
    if reh.judgement is None:
        return _follow_keeping(reh, goal, genes, cfg, s_tg, progress, spent=0)
    eq7, err = (float(v[0]) for v in reh.judging(None).score_and_path_error(genes[None], **fcfg.error_terms()))
    spent = 1
    tried = []
    if eq7 >= s_tg:
        line, vias = _follow_keeping(reh.judging(None), goal, genes, cfg, s_tg, progress, spent=spent,
                                     known=(eq7, err))
        judged = (reh.with_vias(vias) if len(vias) else reh).judge_genes(line.genes)
        spent = line.n_sims + 1
        if judged >= max(s_tg, cfg.line_done_judgement):
            return replace(line, n_sims=spent), vias
        tried.append((judged, line, vias))
        if not len(vias):  # go on from where it got to (else from the search's genes: other via points)
            genes = line.genes
        progress(f"stroke {goal.stroke}: judged {judged:.3f} keeping Eq. 7: following the line keeping the judgement")
    # more via points: along rounded corners, and at bows half as deep
    deeper = _deeper_vias(cfg)
    line, vias = _follow_keeping(reh.judging(reh.judgement, only=True), goal, genes, deeper, s_tg, progress,
                                 spent=spent)
    spent = line.n_sims + 1
    tried.append(((reh.with_vias(vias) if len(vias) else reh).judge_genes(line.genes), line, vias))
    best = max(tried, key=lambda t: t[0])
    return replace(best[1], n_sims=spent), best[2]


def _follow_keeping(reh: Rehearsal, goal: StrokeGoal, genes: np.ndarray, cfg: LearnConfig, s_tg: float, progress,
                    *, spent: int, known: tuple[float, float] | None = None):
    """Line following keeping ``reh``'s score (Eq. 7, or Eq. 7 with the judgement): via points
    first, where there are any, else (or if they do not help) the CP targets alone; none at all
    when the given genes' path is already good enough
    (:func:`~shapeshaper.learning.line_following.good_enough`). ``spent`` simulations already
    counted; ``known``: the given genes' (score, path error) under ``reh``, if already simulated."""
    from dataclasses import replace

    fcfg = cfg.line_following
    seed = cfg.search.seed * 1000 + 17 * goal.stroke + 7
    if known is None:
        s_b, e_b = reh.score_and_path_error(genes[None], **fcfg.error_terms())
        known = (float(s_b[0]), float(e_b[0]))
        spent += 1
    s_ref, e_ref = known
    found = ViaPoints.none() if good_enough(s_ref, e_ref, s_tg=s_tg, cfg=fcfg) else find_via_points(goal, fcfg.vias)
    if len(found):
        via = follow_line(reh.with_vias(found), found.split_genes(genes, cfg.box), cfg.box, s_tg=s_tg, cfg=fcfg,
                          seed=seed, keep_score=s_ref)
        spent += via.n_sims
        if via.kept and via.error_mm < e_ref - fcfg.min_gain_mm:
            progress(f"stroke {goal.stroke}: following the teacher's line through {len(found)} via point(s): "
                     f"path error {e_ref:.2f} -> {via.error_mm:.2f} mm ({spent} mental simulations)")
            return replace(via, error0_mm=e_ref, n_sims=spent), found
    line = follow_line(reh, genes, cfg.box, s_tg=s_tg, cfg=fcfg, seed=seed, start=(s_ref, e_ref))
    progress(f"stroke {goal.stroke}: following the teacher's line: path error {line.error0_mm:.2f} -> "
             f"{line.error_mm:.2f} mm ({spent + line.n_sims} mental simulations)")
    return replace(line, n_sims=spent + line.n_sims), ViaPoints.none()


def _line_memory(sl: StrokeLearning) -> LineMemory | None:
    """How a learned stroke's line was followed, for long-term memory (None if it was not)."""
    if sl.line_following_sims <= 0 or not np.isfinite(sl.line_error_drawn_mm):
        return None
    return LineMemory(tuple(int(c) for c in sl.vias.before_cp), np.asarray(sl.vias.time_frac, dtype=float),
                      np.asarray(sl.genes, dtype=float), float(sl.line_error_drawn_mm), float(sl.score),
                      float(sl.judgement))


def _start(seeds, box: ParamBox, seed_width: float):
    """A starting vector and per-dimension widths from known / unknown genes (None: a coarse map)."""
    if all(s is None for s in seeds):
        return None, None
    neutral = box.neutral(1)[0]
    start = np.concatenate([box.clip(np.asarray(s)) if s is not None else neutral for s in seeds])
    width = np.concatenate([np.full(4, seed_width if s is not None else 0.5) for s in seeds])
    return start, width


@dataclass(frozen=True, eq=False)
class LearnedDrawing:
    """A whole drawing learned in mental space.

    Attributes:
        strokes: per-stroke learning, in drawing order.
        program: the motor command set of the whole drawing (reaches and strokes).
        score: Eq. 7 score of the AMP of all predicted strokes against the CMG.
        n_sims: mental simulations (exploration) in total.
        n_reach_sims: PMP reaches simulated for the pen-up / pen-down movements.
        offsets_mm: per stroke, the shift along the paper x applied by the word layout, mm.
        characters: stroke groups (characters) when laid out as a word, else empty.
        min_char_gap_mm: smallest gap between consecutive characters as predicted (words only).
        memory_added: associations added or improved in long-term memory.
        seconds: wall time, s.
        judgement: the robot's judgement of the whole imagined drawing against the perceived
            demonstration (as laid out), NaN if not judged.
    """

    strokes: tuple[StrokeLearning, ...]
    program: MotorProgram
    score: float
    n_sims: int
    n_reach_sims: int
    offsets_mm: tuple[float, ...] = ()
    characters: tuple[tuple[int, ...], ...] = ()
    min_char_gap_mm: float | None = None
    memory_added: int = 0
    seconds: float = 0.0
    judgement: float = float("nan")

    @property
    def strokes_not_learned(self) -> int:
        """Strokes whose learning ended below ``S_TG`` (its budgets spent): failures to count."""
        return int(sum(not s.learned for s in self.strokes))

    @property
    def line_following_sims(self) -> int:
        """Mental simulations of the line-following fine-tuning, all strokes (not in ``n_sims``)."""
        return int(sum(s.line_following_sims for s in self.strokes))


def learn_drawing(body: BodyModel, q_now, cmg, *, memory: LongTermMemory | None = None,
                  cfg: LearnConfig = LearnConfig(), as_word: bool = False, shape_name: str = "",
                  pmp: PmpConfig | None = None, progress: Callable[[str], None] | None = None,
                  observer=None) -> LearnedDrawing:
    """Learn every stroke of a CMG in turn (from the posture ``q_now``, the joint readings), with
    pen-up / pen-down reaches between them; store what reached ``S_TG`` in ``memory``.

    ``as_word``: lay the strokes out as characters of a word (:mod:`~shapeshaper.learning.words`).
    ``observer``: sees every batch of mental simulations (see :class:`~shapeshaper.learning.Rehearsal`).
    """
    from shapeshaper.learning import words
    from shapeshaper.learning.rehearsal import stroke_goals

    t0 = time.perf_counter()
    say = progress or (lambda s: None)
    goals = list(stroke_goals(cmg))
    plane = cmg.plane
    nrm = np.asarray(plane.normal, dtype=float)
    e1 = plane.basis()[0]
    base = pmp or PmpConfig()
    press = base.press_depth_m
    demo_mm = [plane.to_mm(g.p_demo_world) for g in goals]
    groups = words.group_characters(demo_mm) if as_word else [[k] for k in range(len(goals))]
    char_of = {k: c for c, grp in enumerate(groups) for k in grp}
    gap = words.even_gap_mm(demo_mm, groups) if as_word else 0.0
    offsets = [0.0] * len(goals)
    drawn_right: dict[int, float] = {}
    q = np.asarray(q_now, dtype=float)
    pen_down = False
    p_tip = body.chain.fk(q[None])[0]
    pieces = []
    learned: list[StrokeLearning] = []
    n_reach = 0
    for k, goal in enumerate(goals):
        c = char_of[k]
        if as_word and c > 0:
            if k == groups[c][0]:  # a new character: the word module places it
                dx = words.next_offset_mm(drawn_right[c - 1], [demo_mm[i] for i in groups[c]], gap)
                for i in groups[c]:
                    offsets[i] = dx
            goal = goal.translated(offsets[k] / 1000.0 * e1)
        start = goal.pressed(press)[0]
        via = ([p_tip - cfg.pen_lift_m * nrm] if pen_down else []) + [start - cfg.pen_lift_m * nrm, start]
        reach = pen_reach(body, q, np.array(via), n_samples=cfg.reach_samples, pmp=base)
        n_reach += 1
        pieces.append(("reach", k, reach.t, reach.q[0], reach.p_tip_world[0]))
        say(f"stroke {k}: {'pen up, ' if pen_down else ''}reach to the start, pen down")
        context = None
        if len(goals) > 1:  # judged within the drawing: its meetings with the other strokes count
            shifted = [demo_mm[i] + np.array([offsets[i] if i <= k else offsets[k], 0.0]) for i in range(len(goals))]
            if not cfg.judge_later:  # the drawing so far
                shifted = shifted[: k + 1]
            context = (drawing_template(shifted), [path_mm(plane, s.p_tip_world) for s in learned], shifted[k + 1:])
        sl = learn_stroke(body, reach.q_final[0], goal, memory=memory, cfg=cfg, pmp=base, context=context,
                          progress=progress, observer=observer)
        learned.append(sl)
        pieces.append(("stroke", k, sl.t, sl.q, sl.p_tip_world))
        q = sl.q[-1]
        p_tip = sl.p_tip_world[-1]
        pen_down = True
        x_mm = plane.to_mm(sl.p_tip_world)[:, 0]
        drawn_right[c] = max(drawn_right.get(c, -np.inf), float(x_mm.max()))
    lift = pen_reach(body, q, (p_tip - cfg.pen_lift_m * nrm)[None], n_samples=cfg.reach_samples, pmp=base)
    n_reach += 1
    pieces.append(("reach", len(goals) - 1, lift.t, lift.q[0], lift.p_tip_world[0]))
    program = assemble_program(pieces, body.joint_names)
    # the whole drawing's AMP (all predicted strokes) against the CMG
    from shapeshaper.ct import analyze

    amp = analyze([path_mm(plane, s.p_tip_world) for s in learned], y_up=True, units="mm")
    score = score_graphs(cmg.graph_mm(), amp)
    min_gap = None
    if as_word and len(groups) > 1:
        pred_mm = [plane.to_mm(s.p_tip_world) for s in learned]
        min_gap = float(min(words.gaps_mm(pred_mm, groups)))
    added = 0
    if memory is not None:  # keep what works
        # a stroke is kept when Eq. 7 reached S_TG, or when the judgement did; kept with the better
        # of the two (the path tie-break is not in either)
        new = [a for goal_k, sl in zip(goals, learned) if len(sl.genes) and (sl.score >= cfg.search.s_tg or sl.learned)
               if not sl.transferred  # what another body learned stays its lesson
               for a in memory.associations(goal_k.template, sl.memory_genes,
                                            sl.score if np.isnan(sl.judgement) else max(sl.score, sl.judgement),
                                            shape_name, body.name, _line_memory(sl))]
        if new:
            added = memory.merge(new)
    judged = float("nan")
    if cfg.judgement is not None:
        laid_out = [demo_mm[i] + np.array([offsets[i], 0.0]) for i in range(len(goals))]
        judged = judge_drawings(laid_out, [path_mm(plane, s.p_tip_world) for s in learned], cfg.judgement).value
    return LearnedDrawing(tuple(learned), program, float(score), int(sum(s.n_sims for s in learned)), n_reach,
                          tuple(offsets), tuple(tuple(g) for g in groups) if as_word else (), min_gap, added,
                          time.perf_counter() - t0, judged)
