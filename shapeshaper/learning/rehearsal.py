"""Mental rehearsal of one stroke and its self-evaluation (Sect. 4.2.3, steps 2-4).

A batch of candidate genes (:mod:`~shapeshaper.learning.encoding`) is turned into shaping
parameters, mentally simulated by the PMP internal body model (VTGS and PMP together,
:func:`shapeshaper.motor.imagine`), the predicted brush-tip path is analysed with the same
catastrophe-theory analysis as the teacher's demonstration (the AMP, in paper-plane mm) and scored
against the goal (Eq. 7, :func:`shapeshaper.ct.score`).

Only what the robot knows enters: the CMG (perceived critical points, the perceived paper plane and
the demonstrated strokes reconstructed by its eyes), its internal body model and its joint readings.

A stroke's goal is the AVP of the demonstrated stroke alone (its CPs in temporal order, in mm on
the perceived paper), plus its contacts (Co) with strokes drawn before it: the first CP is the
stroke's start, the others are the *targets* that pull the virtual trajectory, one TBG each. A
rehearsal can be restricted to a *window* (``initial``, ``target 1``, ``target 2`` of the FIFO,
Sect. 5): the simulation runs up to the last target of the window and only the predicted path
between the window's first and last CP is scored, against the window's CPs (its two ends counted as
end points).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.ct import CriticalPoint, ShapeGraph, analyze
from shapeshaper.ct.params import DEFAULT_PARAMS
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.goal import MotorGoal, PaperPlane, dot_if_tiny
from shapeshaper.learning.encoding import to_shaping_params, total_duration
from shapeshaper.learning.judgement import JudgementConfig
from shapeshaper.motor.pmp import BodyModel, MentalSimulation, PmpConfig, imagine

__all__ = ["LOCAL_TYPES", "AMP_MAX_POINTS", "HOOK_POINTS", "HOOK_CUSP_CLEAR_MM", "PROGRAM_RELAX_EVERY", "StrokeGoal",
           "Rehearsal", "amp_of_path", "path_mm", "drawing_template", "strokes_part", "score_graphs", "stroke_goals"]

LOCAL_TYPES = frozenset({"E", "B", "W", "C"})
"""CP types a piece of one stroke shows by itself; meeting types (X, T, A, Co, P, S) need the
rest of the drawing and are not scored inside a FIFO window."""

AMP_MAX_POINTS = 1000
"""The predicted path is subsampled uniformly in time to at most this many points for the AMP."""

HOOK_POINTS = 600
"""The imagined path is subsampled uniformly in time to at least this many points to find its hooks
(:meth:`Rehearsal.hooks_mm`): a step of a 100 mm stroke is then ~0.2 mm, finer than the hooks
that matter (0.3-0.7 mm)."""

HOOK_CUSP_CLEAR_MM = 3.0
"""Runs back along the line that turn within this distance of a cusp of the perceived stroke (mm,
about the brush's width) are the cusp's own turn, not hooks (:meth:`Rehearsal.hooks_mm`)."""

PROGRAM_RELAX_EVERY = 1
"""The learned stroke's motor command set (:meth:`Rehearsal.program`) is imagined with the PMP
relaxing at every sample: the paper's S x 10 joints, the brush's path as finely as it was
before the search imagined coarser (its candidates relax at every
:data:`~shapeshaper.config.PMP_RELAX_EVERY`-th sample)."""


def score_graphs(template: ShapeGraph, candidate: ShapeGraph) -> float:
    """Eq. 7 between two graphs in mm (:func:`shapeshaper.ct.score`, the paper's numbers)."""
    from shapeshaper.ct import score  # the one place Eq. 7 lives

    return float(score(template, candidate, region_mm=config.REGION_MM, d0_mm=config.D0_MM))


def path_mm(plane: PaperPlane, p_world: np.ndarray) -> np.ndarray:
    """A predicted path (n, 3), world m, as the AMP sees it: in paper-plane mm, subsampled
    uniformly in time to at most :data:`AMP_MAX_POINTS`, and collapsed to its mean if shorter
    than a dot (the same rule the eyes apply to the teacher's strokes)."""
    step = max(1, int(np.ceil(len(p_world) / AMP_MAX_POINTS)))
    idx = np.r_[np.arange(0, len(p_world) - 1, step), len(p_world) - 1]
    return dot_if_tiny(plane.to_mm(np.asarray(p_world)[idx]))


def amp_of_path(plane: PaperPlane, p_world: np.ndarray, prior_mm=(), later_mm=()) -> ShapeGraph | None:
    """The AMP of a predicted path (n, 3), world m, drawn after the strokes ``prior_mm`` and
    before ``later_mm`` (paper mm): CT analysis in paper-plane mm (None if the analysis refuses
    the path)."""
    try:
        return analyze(list(prior_mm) + [path_mm(plane, p_world)] + list(later_mm), y_up=True, units="mm")
    except ValueError:
        return None


def strokes_part(graph: ShapeGraph, stroke: int) -> ShapeGraph:
    """The CPs of a drawing's graph that the pen visits on stroke ``stroke`` (its own CPs and its
    meetings with earlier strokes): what that stroke contributes to the drawing."""
    pts = []
    for cp in graph.points:
        on = [v[1] for v in cp.visits if v[0] == stroke]
        if on:  # ordered along this stroke: its start is the initial point Eq. 7 overlaps
            pts.append(CriticalPoint(cp.type, cp.pos, stroke, min(on), cp.orientation))
    return ShapeGraph(tuple(pts), units=graph.units, y_up=graph.y_up, size=graph.size, n_strokes=graph.n_strokes)


def drawing_template(strokes_mm) -> ShapeGraph:
    """The AVP of (part of) a drawing from its strokes in paper mm, as the eyes judge it."""
    out = []
    for mm in strokes_mm:
        out.append(dot_if_tiny(np.asarray(mm, dtype=float)))
    return analyze(out, y_up=True, units="mm")


@dataclass(frozen=True, eq=False)
class StrokeGoal:
    """What one stroke must look like and where its CPs are.

    Attributes:
        stroke: index of the stroke in the drawing.
        template: the stroke's AVP in paper mm (y up); ``template.points[0]`` is the start.
        p_cp_world: (n_cp, 3) its CPs in the world, on the perceived paper, m.
        plane: the perceived paper plane (its ``normal`` points into the board).
        p_demo_world: (N, 3) the demonstrated stroke on the paper, m.
    """

    stroke: int
    template: ShapeGraph
    p_cp_world: np.ndarray
    plane: PaperPlane
    p_demo_world: np.ndarray

    @property
    def n_targets(self) -> int:
        return len(self.template.points) - 1

    @property
    def is_dot(self) -> bool:
        return len(self.template.points) == 1

    def pressed(self, press_depth_m: float = config.PRESS_DEPTH_M) -> np.ndarray:
        """(n_cp, 3) CPs pushed ``press_depth_m`` into the paper along its normal, m."""
        return self.p_cp_world + press_depth_m * np.asarray(self.plane.normal)

    def window_template(self, i0: int, i2: int) -> ShapeGraph:
        """The CPs ``i0..i2`` of the stroke as a piece of stroke: ends are E, meeting types dropped."""
        pts = []
        for i in range(i0, i2 + 1):
            cp = self.template.points[i]
            if i in (i0, i2):
                pts.append(CriticalPoint("E", cp.pos, 0, i))
            elif cp.type in LOCAL_TYPES:
                pts.append(CriticalPoint(cp.type, cp.pos, 0, i, cp.orientation))
        return ShapeGraph(tuple(pts), units="mm", y_up=True, size=self.template.size, n_strokes=1)

    def translated(self, offset_world: np.ndarray) -> StrokeGoal:
        """The same stroke moved by ``offset_world`` (m) along the paper (for word layout)."""
        off = np.asarray(offset_world, dtype=float)
        off_mm = self.plane.to_mm(self.plane.point + off)[0]
        pts = tuple(CriticalPoint(cp.type, cp.pos + off_mm, cp.stroke, cp.index, cp.orientation, cp.others)
                    for cp in self.template.points)
        tmpl = ShapeGraph(pts, units="mm", y_up=True, size=self.template.size, n_strokes=1)
        return StrokeGoal(self.stroke, tmpl, self.p_cp_world + off, self.plane, self.p_demo_world + off)


def stroke_goals(cmg: MotorGoal) -> tuple[StrokeGoal, ...]:
    """One goal per demonstrated stroke of a CMG: the AVP of each stroke alone, in paper mm, plus
    the contact points (Co) the stroke makes with strokes drawn before it
    (:func:`_with_contacts`)."""
    plane = cmg.plane
    e = plane.basis()
    goals = []
    strokes_mm = [dot_if_tiny(plane.to_mm(sw)) for sw in cmg.strokes_world]  # as the eyes judged them
    contacts = _contacts_by_stroke(strokes_mm)
    for k, sw in enumerate(cmg.strokes_world):
        mm = strokes_mm[k]
        g = analyze([mm], y_up=True, units="mm")
        pts: tuple[CriticalPoint, ...]
        if g.types and g.types[0] == "D":
            pts = (CriticalPoint("D", g.points[0].pos, 0, 0),)
        else:
            pts = tuple(CriticalPoint(cp.type, cp.pos, 0, cp.index, cp.orientation) for cp in g.points)
        g = ShapeGraph(pts, units="mm", y_up=True, size=g.size, n_strokes=1)
        g = _as_the_eyes_saw(g, cmg, mm)
        g = _with_contacts(g, contacts.get(k, ()))
        p_cp = np.array([plane.point + (cp.pos / 1000.0) @ e for cp in g.points])
        goals.append(StrokeGoal(k, g, p_cp, plane, np.asarray(sw, dtype=float)))
    return tuple(goals)


def _contacts_by_stroke(strokes_mm) -> dict[int, list[tuple[np.ndarray, int]]]:
    """The contact points (Co) between strokes of a drawing (paper mm), filed under the stroke
    that makes the contact: the one whose visit comes later in drawing order, where the pen
    arrives at a line already on the paper. ``{stroke: [(position mm, sample index), ...]}``."""
    if len(strokes_mm) < 2:
        return {}
    g = analyze(list(strokes_mm), y_up=True, units="mm")
    out: dict[int, list[tuple[np.ndarray, int]]] = {}
    for cp in g.points:
        visits = cp.visits
        if cp.type != "Co" or len({k for k, _ in visits}) < 2:
            continue  # a stroke touching itself: its own AVP has the Co already
        k, i = max(visits)
        out.setdefault(int(k), []).append((np.asarray(cp.pos, dtype=float), int(i)))
    return out


def _with_contacts(g: ShapeGraph, contacts, pin_frac: float = DEFAULT_PARAMS.nonlocal_frac) -> ShapeGraph:
    """A stroke's goal with its contacts with earlier strokes (:func:`_contacts_by_stroke`) as
    targets, in temporal order.

    A crossing (X) stays where it is when both strokes follow their lines, so the stroke's own
    CPs are enough to learn it. A contact is unstable (codimension 1, Sect. 3): the two lines
    are tangent there, so a lateral error ``d`` of the touching stroke slides the meeting along the
    line by about ``sqrt(2 R d)`` (R its radius of curvature: 2.5 mm for 0.1 mm at R = 30 mm), or
    turns it into two crossings. Nothing of the stroke's own AVP pins it (an oblique arc has no B),
    so the perceived contact becomes a target of the stroke, one TBG like any CP (Sect. 4.2.1);
    Eq. 7 still judges it as a Co, within the drawing. A contact within ``pin_frac`` of the
    stroke's size from a CP of its own (the B of a bump resting on a line) is pinned by that CP
    and adds no target."""
    if not contacts or len(g.points) < 2 or g.types[0] == "D":
        return g
    pts = list(g.points)
    first, last = pts[0].index, pts[-1].index
    for pos, idx in contacts:
        if not first < idx < last:
            continue
        if min(float(np.hypot(*(cp.pos - pos))) for cp in pts) <= pin_frac * g.size:
            continue
        pts.append(CriticalPoint("Co", pos, 0, idx))
    pts.sort(key=lambda cp: cp.index)
    return ShapeGraph(tuple(pts), units="mm", y_up=True, size=g.size, n_strokes=1)


def _as_the_eyes_saw(g: ShapeGraph, cmg: MotorGoal, stroke_mm: np.ndarray) -> ShapeGraph:
    """A stroke's goal with the CMG's own critical points where they differ from the analysis of
    the reconstructed stroke alone: when both eyes agreed on an AVP the rectified stroke does not show
    (e.g. an unstable W at an S's inflection, seen by neither eye), the CMG keeps the eyes' points
    (:func:`~shapeshaper.lesson.observe.observe`) and the stroke must be learned against the same
    goal the drawing is finally judged by. Only single-stroke drawings whose CMG runs from end
    point to end point are replaced; each point is indexed at the nearest sample of the stroke."""
    if len(cmg.strokes_world) != 1:  # a multi-stroke CMG files meeting points under one stroke only
        return g
    mine = list(cmg.critical_points)
    types = tuple(cp.type for cp in mine)
    if (len(mine) < 2 or types == g.types or not set(types) <= LOCAL_TYPES or "D" in g.types
            or types[0] != "E" or types[-1] != "E"):
        return g
    pos_mm = cmg.plane.to_mm(np.array([cp.pos for cp in mine]))
    d = np.linalg.norm(stroke_mm[None, :, :] - pos_mm[:, None, :], axis=2)
    idx = np.maximum.accumulate(np.argmin(d, axis=1))
    idx[0], idx[-1] = 0, len(stroke_mm) - 1
    pts = tuple(CriticalPoint(cp.type, pos_mm[i], 0, int(idx[i]), cp.orientation) for i, cp in enumerate(mine))
    return ShapeGraph(pts, units="mm", y_up=True, size=g.size, n_strokes=1)


class Rehearsal:
    """Batched mental rehearsal and self-evaluation of one stroke from a start posture.

    Args:
        body: the internal body model.
        q_start: (10,) joint configuration with the brush on the stroke's start, rad.
        goal: the stroke.
        pmp: PMP numbers (the CPs are pressed along the perceived normal, so the plane constraint
            of :class:`PmpConfig` is switched off here).
        context: for a stroke of a multi-stroke drawing, ``(template, prior_mm, later_mm)``: the
            AVP of the whole demonstrated drawing, the paths (paper mm) predicted for the strokes
            already learned and the strokes still to learn as the teacher drew them. The whole
            stroke is then scored by what it contributes to the drawing: the CPs the pen visits on
            it, its meetings with the other strokes (X, T, Co, A...) included
            (:func:`strokes_part`); a stroke that strays onto another stroke, or misses a meeting,
            loses score. FIFO windows stay local.
        samples_per_target: mental-simulation samples per target CP (the paper's 'S': 5 targets,
            7500 samples). Via points add none (:meth:`n_samples`): they cut the same line into
            more pieces, not a longer one.
        path_tiebreak_per_mm: score lost per mm of mean deviation of the imagined path from the
            demonstrated stroke (see :class:`~shapeshaper.learning.LearnConfig`).
        observer: called as ``observer(sim, scores, p_cp_world=..., label=...)`` after every batch
            :meth:`evaluate` scores (e.g. :class:`shapeshaper.learning.SimulationLog`).
        vias: interior via points (:class:`~shapeshaper.learning.vias.ViaPoints`): more targets
            of the virtual trajectory, in drawing order among the CP targets, one gene each; genes
            then have a row per *motor* target, and only whole strokes are scored (Eq. 7 still on
            the CPs alone).
        judgement: beyond the paper: the search's self-evaluation (:meth:`evaluate`) is then the
            better of Eq. 7 and the robot's judgement of the imagined stroke against the perceived
            one (:mod:`~shapeshaper.learning.judgement`), so that a stroke whose line is right is
            learned even where a CP near a type boundary keeps Eq. 7 low (None: Eq. 7 alone).

    ``n_sims`` counts the candidates simulated so far; ``p_targets`` are the motor targets
    (pressed into the paper), ``p_start`` the stroke's start.
    """

    def __init__(self, body: BodyModel, q_start, goal: StrokeGoal, *, pmp: PmpConfig | None = None,
                 samples_per_target: int = config.N_SAMPLES_S // 5, context=None, observer=None,
                 path_tiebreak_per_mm: float = 0.0, vias=None, judgement: JudgementConfig | None = None,
                 judgement_only: bool = False):
        self.path_tiebreak_per_mm = float(path_tiebreak_per_mm)
        self.judgement = judgement
        self.judgement_only = bool(judgement_only and judgement is not None)
        self._demo_parts: dict[tuple[int, int], tuple[ShapeGraph, np.ndarray] | None] = {}
        self.observer = observer
        self.context = context
        self._context_template = None if context is None else strokes_part(context[0], len(context[1]))
        self.body = body
        self.q_start = np.asarray(q_start, dtype=float)
        self.goal = goal
        base = pmp or PmpConfig()
        self.pmp = PmpConfig(**{**base.__dict__, "plane_constraint": False})
        self.samples_per_target = int(samples_per_target)
        self.p_start = goal.pressed(self.pmp.press_depth_m)[0]
        self.p_targets = goal.pressed(self.pmp.press_depth_m)[1:]
        self.vias = vias if vias is not None and len(vias) else None
        if self.vias is not None:
            press = self.pmp.press_depth_m * np.asarray(goal.plane.normal, dtype=float)
            self.p_targets = self.vias.motor_targets(self.p_targets, press)
        self.n_sims = 0
        self._amps: dict[tuple, ShapeGraph | None] = {}

    def _analyze(self, strokes_mm) -> ShapeGraph | None:
        """The CT analysis of strokes in paper mm (None if it refuses them), once per input: the
        score and the judgement of a whole stroke analyse the same imagined path. Remembered for
        the current batch only (:meth:`simulate` forgets)."""
        arrs = [np.ascontiguousarray(s, dtype=float) for s in strokes_mm]
        key = tuple((a.shape, a.tobytes()) for a in arrs)
        if key not in self._amps:
            try:
                self._amps[key] = analyze(arrs, y_up=True, units="mm")
            except ValueError:
                self._amps[key] = None
        return self._amps[key]

    def with_vias(self, vias) -> Rehearsal:
        """The same rehearsal (body, start, goal, context, observer) with via points added."""
        return Rehearsal(self.body, self.q_start, self.goal, pmp=self.pmp, samples_per_target=self.samples_per_target,
                         context=self.context, observer=self.observer, path_tiebreak_per_mm=self.path_tiebreak_per_mm,
                         vias=vias, judgement=self.judgement, judgement_only=self.judgement_only)

    def _imagine(self, genes: np.ndarray, pmp: PmpConfig, store: bool) -> MentalSimulation:
        genes = np.asarray(genes, dtype=float)
        if genes.ndim == 2:
            genes = genes[None]
        m = genes.shape[1]
        self._amps = {}
        return imagine(self.body, self.q_start, self.p_targets[:m], to_shaping_params(genes, total=float(m)),
                       n_samples=self.n_samples(m), duration=float(m), p_start_world=self.p_start,
                       pmp=pmp, store_joints=store, store_gains=store)

    def n_samples(self, m: int) -> int:
        """Samples of a mental simulation of the first ``m`` motor targets: ``samples_per_target``
        per CP target among them, via points adding none. The path a stroke's samples cover is
        the same with or without via points; more samples per unit of its length would only
        refine the PMP's relaxation, already within 0.03 mm RMS of its virtual trajectory at the
        CP targets' rate (docs/learning.md)."""
        n_cp = m if self.vias is None else m - int(np.count_nonzero(self.vias.via_rows() < m))
        return self.samples_per_target * max(n_cp, 1) + 1

    def simulate(self, genes: np.ndarray, *, store: bool = False) -> MentalSimulation:
        """Mentally simulate genes (B, m, 4) for the first ``m`` targets (counts ``B`` sims)."""
        sim = self._imagine(genes, self.pmp, store)
        self.n_sims += sim.n_candidates
        return sim

    def program(self, genes: np.ndarray) -> MentalSimulation:
        """The motor command set of whole-stroke genes (1, n_targets, 4): one simulation, joints
        and gains kept, the PMP relaxing at every :data:`PROGRAM_RELAX_EVERY` samples (not
        counted: the stroke is learned, this is what execution plays)."""
        return self._imagine(genes, self.program_pmp, True)

    @property
    def program_pmp(self) -> PmpConfig:
        """The relaxation numbers of a motor command set (:data:`PROGRAM_RELAX_EVERY`)."""
        from dataclasses import replace

        return replace(self.pmp, relax_every=PROGRAM_RELAX_EVERY)

    def evaluate(self, genes: np.ndarray, window: tuple[int, int] | None = None) -> np.ndarray:
        """(B,) scores of genes (B, m, 4) for the first ``m`` targets.

        ``window = (i0, i2)``: score only the path from CP ``i0`` to CP ``i2 = m`` (CP indices,
        0 = the start) against :meth:`StrokeGoal.window_template`; ``None``: the whole stroke
        (``m`` must be all the targets) against the stroke's AVP.
        """
        genes = np.asarray(genes, dtype=float)
        if genes.ndim == 2:
            genes = genes[None]
        nb, m, _ = genes.shape
        sim = self.simulate(genes)
        scores = self.score_simulation(sim, genes, window)
        if self.judgement is not None:
            scores = self._with_judgement(scores, self.judge_simulation(sim, genes, window))
        self._tell(sim, scores, m, f"stroke {self.goal.stroke}")
        return scores

    @staticmethod
    def _with_judgement(eq7: np.ndarray, judged: np.ndarray) -> np.ndarray:
        """The self-evaluation of a judging rehearsal: Eq. 7 where it reaches ``S_TG``; elsewhere
        the judgement, capped at ``S_TG``, where it is the higher - a candidate whose line the
        robot judges right ends the search, and Eq. 7 still ranks the candidates that reach it."""
        return np.where(eq7 >= config.S_TG, eq7, np.maximum(eq7, np.minimum(judged, config.S_TG)))

    def judging(self, judgement: JudgementConfig | None, *, only: bool = False) -> Rehearsal:
        """The same rehearsal with the judgement switched on (a config) or off (None); ``only``:
        line following (:meth:`score_and_path_error`) keeps the judgement alone, not Eq. 7."""
        return Rehearsal(self.body, self.q_start, self.goal, pmp=self.pmp, samples_per_target=self.samples_per_target,
                         context=self.context, observer=self.observer, path_tiebreak_per_mm=self.path_tiebreak_per_mm,
                         vias=self.vias, judgement=judgement, judgement_only=only)

    def _demo_part(self, i0: int, i2: int) -> tuple[ShapeGraph, np.ndarray] | None:
        """The perceived stroke between CPs ``i0`` and ``i2`` (paper mm) and its own AVP (cached);
        None for a dot or a piece too short to analyse."""
        key = (i0, i2)
        if key not in self._demo_parts:
            pts = self.goal.template.points
            part = None
            if i2 < len(pts) and i0 < len(pts):
                a, z = sorted((int(pts[i0].index), int(pts[i2].index)))
                demo = self.goal.plane.to_mm(self.goal.p_demo_world[a: z + 1])
                if len(demo) >= 2:
                    try:
                        part = (analyze([demo], y_up=True, units="mm"), demo)
                    except ValueError:
                        part = None
            self._demo_parts[key] = part
        return self._demo_parts[key]

    def judge_genes(self, genes: np.ndarray) -> float:
        """The judgement of one whole-stroke candidate (n_targets, 4): one mental simulation,
        counted and shown to the observer."""
        g = np.asarray(genes, dtype=float)[None]
        sim = self.simulate(g)
        judged = self.judge_simulation(sim, g)
        self._tell(sim, judged, g.shape[1], f"stroke {self.goal.stroke} (judged)")
        return float(judged[0])

    def judge_simulation(self, sim: MentalSimulation, genes: np.ndarray, window=None) -> np.ndarray:
        """(B,) the robot's judgement (:func:`~shapeshaper.learning.judgement.judge`) of each imagined
        stroke (or window: the path from CP ``i0`` to CP ``i2``) against the perceived stroke between
        the same CPs, each analysed alone (-inf where the path cannot be analysed)."""
        from shapeshaper.learning.judgement import judge

        cfg = self.judgement or JudgementConfig()
        nb, m, _ = genes.shape
        i0, i2 = (0, len(self.goal.template.points) - 1) if window is None else window
        part = self._demo_part(i0, i2)
        out = np.full(nb, -np.inf)
        if part is None:
            return out
        t_graph, t_mm = part
        n = sim.p_tip_world.shape[1]
        dead = np.cumsum(genes[:, :, 3], axis=1)
        dur = total_duration(genes)
        m_cp = i2 if window is not None else m
        for b in range(nb):
            a = 0 if i0 == 0 else int(round(dead[b, i0 - 1] / dur[b] * (n - 1)))
            z = int(round(dead[b, m_cp - 1] / dur[b] * (n - 1))) if window is not None else n - 1
            c_mm = path_mm(self.goal.plane, sim.p_tip_world[b, a: z + 1])
            amp = self._analyze([c_mm])  # the AMP of the path alone
            if amp is None:
                continue
            out[b] = judge(t_graph, [t_mm], amp, [c_mm], cfg).value
        return out

    def _tell(self, sim: MentalSimulation, scores: np.ndarray, m: int, label: str) -> None:
        """Show a scored batch of the first ``m`` targets to the observer (e.g. a recording,
        :class:`shapeshaper.learning.SimulationLog`), if any."""
        if self.observer is not None:
            self.observer(sim, scores, p_cp_world=np.vstack([self.p_start[None], self.p_targets[:m]]), label=label)

    def score_and_path_error(self, genes: np.ndarray, *, max_weight: float, hook_weight: float = 0.0,
                             hook_free_mm: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Whole-stroke genes (B, n_targets, 4) -> (scores (B,), path errors (B,) mm) of their mental
        simulations (:meth:`path_error_mm`). The score is Eq. 7 (no tie-break); with the judgement
        as in :meth:`evaluate` when this rehearsal judges; the judgement alone when it judges only
        (:meth:`judging`). Counts ``B`` sims."""
        genes = np.asarray(genes, dtype=float)
        if genes.ndim == 2:
            genes = genes[None]
        sim = self.simulate(genes)
        scores = self.score_simulation(sim, genes, tiebreak=False)
        if self.judgement is not None:
            judged = self.judge_simulation(sim, genes)
            scores = judged if self.judgement_only else self._with_judgement(scores, judged)
        self._tell(sim, scores, genes.shape[1], f"stroke {self.goal.stroke} (following the line)")
        i2 = len(self.goal.template.points) - 1
        err = np.array([self.path_error_mm(sim.p_tip_world[b], 0, i2, max_weight=max_weight,
                                           hook_weight=hook_weight, hook_free_mm=hook_free_mm)
                        for b in range(len(genes))])
        return scores, err

    def score_simulation(self, sim: MentalSimulation, genes: np.ndarray, window=None, *,
                         tiebreak: bool = True) -> np.ndarray:
        """(B,) scores of an already run simulation of ``genes`` (``tiebreak``: with the path
        tie-break, if this rehearsal has one)."""
        nb, m, _ = genes.shape
        prior = ()
        later = ()
        own = None
        if window is not None and self.vias is not None:
            raise InvalidArgumentError("a rehearsal with via points scores whole strokes only")
        if window is None:
            tmpl = self.goal.template
            i0, i2 = 0, m
            if self.context is not None:
                prior = self.context[1]
                own = len(prior)
                later = self.context[2] if len(self.context) > 2 else ()
                assert self._context_template is not None
                tmpl = self._context_template
        else:
            i0, i2 = window
            tmpl = self.goal.window_template(i0, i2)
        c2 = len(self.goal.template.points) - 1 if window is None else i2  # the last CP scored
        n = sim.p_tip_world.shape[1]
        dead = np.cumsum(genes[:, :, 3], axis=1)
        dur = total_duration(genes)
        out = np.empty(nb)
        for b in range(nb):
            a = 0 if i0 == 0 else int(round(dead[b, i0 - 1] / dur[b] * (n - 1)))
            z = int(round(dead[b, i2 - 1] / dur[b] * (n - 1)))
            amp = self._analyze(list(prior) + [path_mm(self.goal.plane, sim.p_tip_world[b, a: z + 1])] + list(later))
            if amp is not None and own is not None:
                amp = strokes_part(amp, own)
            out[b] = -np.inf if amp is None else score_graphs(tmpl, amp)
            if tiebreak and self.path_tiebreak_per_mm and np.isfinite(out[b]) and out[b] > 0:
                out[b] -= self.path_tiebreak_per_mm * self.path_deviation_mm(sim.p_tip_world[b, a: z + 1], i0, c2)
        return out

    def path_deviation_mm(self, p_world: np.ndarray, i0: int, i2: int) -> float:
        """Symmetric mean distance (mm, in the paper plane) between an imagined path and the
        demonstrated stroke between the same CPs (as the eyes reconstructed it): how faithfully the
        drawing follows the teacher's line between the critical points, which Eq. 7 ignores."""
        return self.path_error_mm(p_world, i0, i2, max_weight=0.0)

    def path_error_mm(self, p_world: np.ndarray, i0: int, i2: int, *, max_weight: float = 0.0,
                      hook_weight: float = 0.0, hook_free_mm: float = 0.0) -> float:
        """:meth:`path_deviation_mm` plus ``max_weight`` times the largest distance of either line
        from the other, plus ``hook_weight`` times the imagined path's hooks
        (:meth:`hooks_mm`) beyond ``hook_free_mm`` each, mm."""
        from shapeshaper.metrics import distances_to_polylines

        demo = self._demo_mm(i0, i2)
        if demo is None:  # a dot: no path between CPs to compare
            return 0.0
        plane = self.goal.plane
        pred = plane.to_mm(p_world[:: max(1, len(p_world) // 150)])
        if len(demo) < 2 or len(pred) < 2:
            return 0.0
        d1 = distances_to_polylines(pred, [demo])
        d2 = distances_to_polylines(demo, [pred])
        err = 0.5 * (float(np.mean(d1)) + float(np.mean(d2)))
        if max_weight:
            err += float(max_weight) * max(float(np.max(d1)), float(np.max(d2)))
        if hook_weight:
            runs = self.hooks_mm(p_world, i0, i2)
            err += float(hook_weight) * float(np.sum(np.maximum(runs - hook_free_mm, 0.0)))
        return err

    def hooks_mm(self, p_world: np.ndarray, i0: int, i2: int) -> np.ndarray:
        """Where an imagined path runs back along the demonstrated stroke between CPs ``i0`` and
        ``i2`` (as the eyes reconstructed it): the backward travel of each run, mm
        (:func:`~shapeshaper.metrics.backtracks`, the path at :data:`HOOK_POINTS` points or more).
        A cusp (C) is where the line itself turns back: runs that turn within
        :data:`HOOK_CUSP_CLEAR_MM` of one of the stroke's cusps are its tip, not hooks.

        Overlapping TBG windows make hooks: the next target's field has pulled the virtual point
        past a target before its own TBG's deadline, and the terminal attractor pulls it back
        (Appendix B). Neither Eq. 7 nor the path's distance from the line sees a hook of a
        millimetre; the ink does (a wiggle where it falls on a flat stretch)."""
        from shapeshaper.metrics import backtracks

        demo = self._demo_mm(i0, i2)
        if demo is None or len(demo) < 2:
            return np.zeros(0)
        pred = self.goal.plane.to_mm(p_world[:: max(1, len(p_world) // HOOK_POINTS)])
        runs, at = backtracks(pred, demo, starts=True)
        cusps = np.array([p.pos for p in self.goal.template.points if p.type == "C"], float).reshape(-1, 2)
        if len(cusps) and len(runs):
            near = np.min(np.linalg.norm(pred[at][:, None, :] - cusps[None], axis=2), axis=1)
            runs = runs[near > HOOK_CUSP_CLEAR_MM]
        return runs

    def _demo_mm(self, i0: int, i2: int) -> np.ndarray | None:
        """The demonstrated stroke between CPs ``i0`` and ``i2``, paper mm (None for a dot)."""
        pts = self.goal.template.points
        if i2 >= len(pts) or i0 >= len(pts):
            return None
        a, z = sorted((int(pts[i0].index), int(pts[i2].index)))
        return self.goal.plane.to_mm(self.goal.p_demo_world[a: z + 1])
