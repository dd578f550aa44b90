"""The robot's judgement of a drawing against a demonstration, beyond the paper's Eq. 7.

Eq. 7 (:func:`shapeshaper.ct.score`) compares where the critical points fall, and only that: two
drawings with the same CPs score alike however the line runs between them, and a CP whose type
sits at a catastrophe's boundary (a short stroke read as a dot, a stroke ending on a line or
just short of it, a shallow bump or none) flips the score from near 1 to near 0 under a
perturbation no person would notice. The judgement keeps catastrophe theory's distinction
between what is stable and what is not, and adds the line:

**Structure** (``cp_agreement``). Each stroke is read as the sequence of its CPs' *roles* in
temporal order: an *end* (E, D, and the end point of a T or an A), a *turn* (B, W, C) or a
*meeting* with a line (X, S, P, Co, and the interior point under a T). Unstable CPs (codimension
>= 1) are the places where a small perturbation changes the type: the judgement counts a CP and
its unfoldings as one (a dot is a stroke's two ends brought together, a cusp a sharpened bump, a
wiggle two bumps merging or vanishing, a tangency two crossings or none, a T an end touching a
line). The template's and the candidate's sequences are aligned stroke by stroke (strokes in the
order drawn), by edit distance: the same role costs nothing; a turn may appear or vanish freely
(its geometry is the line's business, below); a meeting may appear or vanish freely only where
it is unstable - a tangency (Co), or within :attr:`JudgementConfig.worst_mm` of a stroke's end
(a line overshooting or stopping short of another); any other difference costs 1, as does every
event of a stroke that has no counterpart. ``cp_agreement = 1 - cost / n`` (``n``: the
template's events), floored at -1.

**The line** (``line_agreement``). Stroke k of the candidate is compared with stroke k of the
template (both resampled every :attr:`JudgementConfig.step_mm`): the discrete Fréchet distance
(which respects the direction and order of drawing) gives the worst deviation, the symmetric mean
distance the typical one. With ``x = max(worst / worst_mm, mean / mean_mm)`` (the largest over
the strokes for the worst, the length-weighted mean for the mean),
``line_agreement = S_TG ** (x ** sharpness)``: 1 for a line drawn on the demonstration, exactly
``S_TG`` at the tolerances, and falling fast beyond them (with the defaults, 0.91 at 4 mm worst,
0.80 at 5 mm). A missing or extra stroke gives 0.

``judgement = min(cp_agreement, line_agreement)``, in [-1, 1] as Eq. 7: a drawing is as good as
the weaker of its structure and its line. Positions are absolute (both drawings in one frame:
the paper's, or the frame two files share), unlike Eq. 7, which first overlaps the initial CPs.

The judgement uses only what the robot has: its perception of the demonstration (the CMG's
strokes and CPs) and its own imagined or seen drawing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.ct import analyze, score_detail
from shapeshaper.ct.graph import ShapeGraph
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.metrics import distances_to_polylines, frechet_distance, resample_polyline
from shapeshaper.shapes.geometry import path_length

__all__ = ["JudgementConfig", "CPEvent", "EventMatch", "StrokeLine", "Judgement", "judge", "judge_drawings",
           "stroke_events"]

END, TURN, MEET = "end", "turn", "meet"
"""The roles a CP plays on a stroke."""

_TURN_TYPES = frozenset({"B", "W", "C"})
_MEET_TYPES = frozenset({"X", "S", "P", "Co", "T", "A"})


@dataclass(frozen=True)
class JudgementConfig:
    """Tolerances of the judgement.

    Attributes:
        worst_mm: the worst deviation (Fréchet) at which the line agreement is exactly ``S_TG``, mm;
            also how near a stroke's end a meeting may appear or vanish freely.
        mean_mm: the mean deviation at which the line agreement is exactly ``S_TG``, mm.
        sharpness: how fast the line agreement falls beyond the tolerances (exponent, > 0).
        step_mm: resampling step of both drawings' strokes, mm.
    """

    worst_mm: float = 4.5
    mean_mm: float = 3.0
    sharpness: float = 4.0
    step_mm: float = 0.5

    def __post_init__(self) -> None:
        for name in ("worst_mm", "mean_mm", "sharpness", "step_mm"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidArgumentError(f"judgement {name} must be a positive number, got {v!r}")


@dataclass(frozen=True)
class CPEvent:
    """One visit of the pen to a critical point, on one stroke.

    Attributes:
        role: :data:`END`, :data:`TURN` or :data:`MEET`.
        type: the CP's type.
        pos: (2,) position, mm.
        cp: index of the CP in its graph.
        index: sample index on the stroke (orders the events).
    """

    role: str
    type: str
    pos: np.ndarray
    cp: int
    index: int


@dataclass(frozen=True)
class EventMatch:
    """One step of the alignment of a stroke's events.

    Attributes:
        stroke: stroke index.
        template: the template's event (None: an event only the candidate has).
        candidate: the candidate's event (None: an event only the template has).
        cost: what it costs (0 or 1).
    """

    stroke: int
    template: CPEvent | None
    candidate: CPEvent | None
    cost: float

    def to_json(self) -> dict:
        def ev(e: CPEvent | None):
            return None if e is None else {"type": e.type, "role": e.role, "pos": [float(v) for v in e.pos]}

        out = {"stroke": int(self.stroke), "template": ev(self.template), "candidate": ev(self.candidate),
               "cost": float(self.cost)}
        if self.template is not None and self.candidate is not None:
            out["distance_mm"] = float(np.linalg.norm(self.template.pos - self.candidate.pos))
        return out


@dataclass(frozen=True)
class StrokeLine:
    """How far one candidate stroke runs from its template stroke, mm (inf: no counterpart)."""

    stroke: int
    worst_mm: float
    mean_mm: float
    length_mm: float


@dataclass(frozen=True)
class Judgement:
    """The judgement of a drawing (see the module docstring).

    Attributes:
        value: ``min(cp_agreement, line_agreement)``, in [-1, 1].
        cp_agreement: structure: ``1 - cost / n`` of the aligned CP events, >= -1.
        line_agreement: the line: in [0, 1].
        eq7: Eq. 7 of the same two graphs, beside it.
        worst_mm: the largest Fréchet distance over the strokes, mm.
        mean_mm: the length-weighted symmetric mean distance, mm.
        strokes: per stroke, :class:`StrokeLine`.
        matches: the alignment, stroke by stroke.
    """

    value: float
    cp_agreement: float
    line_agreement: float
    eq7: float
    worst_mm: float
    mean_mm: float
    strokes: tuple[StrokeLine, ...]
    matches: tuple[EventMatch, ...]

    def to_json(self) -> dict:
        return {
            "judgement": float(self.value),
            "cp_agreement": float(self.cp_agreement),
            "line_agreement": float(self.line_agreement),
            "eq7": float(self.eq7),
            "worst_mm": _finite_or_none(self.worst_mm),
            "mean_mm": _finite_or_none(self.mean_mm),
            "matches": [m.to_json() for m in self.matches],
        }


def _finite_or_none(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def stroke_events(graph: ShapeGraph, stroke_lengths: Sequence[int]) -> list[list[CPEvent]]:
    """Each stroke's CP events in temporal order.

    Every visit of a CP (its first and its ``others``) is an event on the stroke visited; its role
    is :data:`END` at a stroke's first or last sample (a D counts as both ends of its stroke),
    else :data:`TURN` for B, W, C and :data:`MEET` for the meetings.

    Args:
        graph: the CPs (any units; the events keep them).
        stroke_lengths: samples of each stroke of the analysed drawing (the CPs' indices refer to
            them).
    """
    n_strokes = len(stroke_lengths)
    out: list[list[CPEvent]] = [[] for _ in range(n_strokes)]
    for c, cp in enumerate(graph.points):
        for stroke, index in ((cp.stroke, cp.index), *cp.others):
            if not 0 <= stroke < n_strokes:
                continue
            last = int(stroke_lengths[stroke]) - 1
            if cp.type == "D":
                out[stroke] += [CPEvent(END, "D", cp.pos, c, 0), CPEvent(END, "D", cp.pos, c, last)]
                continue
            if index <= 0 or index >= last:
                role = END
            elif cp.type in _TURN_TYPES:
                role = TURN
            elif cp.type in _MEET_TYPES:
                role = MEET
            else:  # an E away from the stroke's ends cannot be; read it as an end
                role = END
            out[stroke].append(CPEvent(role, cp.type, cp.pos, c, int(index)))
    for events in out:
        events.sort(key=lambda e: (e.index, e.cp))
    return out


def _free(e: CPEvent, ends_mm: np.ndarray, near_mm: float) -> bool:
    """An event that may appear or vanish without cost: a turn; a tangency; a meeting within
    ``near_mm`` of a stroke's end of either drawing (an overshoot or a line stopping just short of
    another)."""
    if e.role == TURN:
        return True
    if e.role == MEET:
        if e.type == "Co":
            return True
        return bool(len(ends_mm)) and float(np.min(np.linalg.norm(ends_mm - e.pos, axis=1))) <= near_mm
    return False


def _align(stroke: int, ta: list[CPEvent], ca: list[CPEvent], ends_mm: np.ndarray,
           near_mm: float) -> tuple[float, list[EventMatch]]:
    """Edit-distance alignment of two event sequences (roles): (cost, the alignment); ``ends_mm``:
    the stroke ends of both drawings."""
    n, m = len(ta), len(ca)
    del_cost = [0.0 if _free(e, ends_mm, near_mm) else 1.0 for e in ta]  # the candidate lacks it
    ins_cost = [0.0 if _free(e, ends_mm, near_mm) else 1.0 for e in ca]  # only the candidate has it
    D = np.zeros((n + 1, m + 1))
    D[1:, 0] = np.cumsum(del_cost)
    D[0, 1:] = np.cumsum(ins_cost)
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            sub = 0.0 if ta[i - 1].role == ca[j - 1].role else 1.0
            D[i, j] = min(D[i - 1, j - 1] + sub, D[i - 1, j] + del_cost[i - 1], D[i, j - 1] + ins_cost[j - 1])
    steps: list[EventMatch] = []
    i, j = n, m
    while i > 0 or j > 0:
        if i > 0 and j > 0:
            sub = 0.0 if ta[i - 1].role == ca[j - 1].role else 1.0
            if D[i, j] == D[i - 1, j - 1] + sub:
                steps.append(EventMatch(stroke, ta[i - 1], ca[j - 1], sub))
                i, j = i - 1, j - 1
                continue
        if i > 0 and D[i, j] == D[i - 1, j] + del_cost[i - 1]:
            steps.append(EventMatch(stroke, ta[i - 1], None, del_cost[i - 1]))
            i -= 1
        else:
            steps.append(EventMatch(stroke, None, ca[j - 1], ins_cost[j - 1]))
            j -= 1
    return float(D[n, m]), steps[::-1]


def _as_strokes(strokes, name: str) -> list[np.ndarray]:
    out = []
    for k, s in enumerate(strokes):
        a = np.asarray(s, dtype=float)
        if a.ndim != 2 or a.shape[1] != 2 or len(a) < 1 or not np.all(np.isfinite(a)):
            raise InvalidArgumentError(f"judgement: {name} stroke {k} must be a finite (N >= 1, 2) array, mm")
        out.append(a)
    if not out:
        raise InvalidArgumentError(f"judgement: the {name} has no strokes")
    return out


def _stroke_line(k: int, t: np.ndarray, c: np.ndarray, step: float) -> StrokeLine:
    tr = resample_polyline(t, step) if len(t) >= 2 else t
    cr = resample_polyline(c, step) if len(c) >= 2 else c
    length = path_length(tr) if len(tr) >= 2 else 0.0
    worst = frechet_distance(tr, cr)
    mean = 0.5 * (float(np.mean(distances_to_polylines(cr, [tr]))) + float(np.mean(distances_to_polylines(tr, [cr]))))
    return StrokeLine(k, float(worst), mean, length)


def _ends(strokes: list[np.ndarray]) -> np.ndarray:
    return np.array([p for s in strokes for p in (s[0], s[-1])]).reshape(-1, 2)


def judge(template: ShapeGraph, template_strokes_mm, candidate: ShapeGraph, candidate_strokes_mm,
          cfg: JudgementConfig = JudgementConfig()) -> Judgement:
    """Judge a candidate drawing against a template (both in one frame, mm).

    Args:
        template: the template's CPs (e.g. the CMG on the paper plane, :meth:`MotorGoal.graph_mm`).
        template_strokes_mm: the template's strokes (the perceived demonstration), (N_i, 2) mm, in
            the order drawn; the CPs' sample indices refer to them.
        candidate: the candidate's CPs (an AMP), mm.
        candidate_strokes_mm: the candidate's strokes (the imagined or seen drawing), mm.
        cfg: tolerances.

    Raises:
        InvalidArgumentError: graphs not in mm, empty or non-finite strokes.
    """
    for g, name in ((template, "template"), (candidate, "candidate")):
        if g.units != "mm":
            raise InvalidArgumentError(f"judgement: the {name} graph is in {g.units!r}, not mm")
    ts = _as_strokes(template_strokes_mm, "template")
    cs = _as_strokes(candidate_strokes_mm, "candidate")
    t_events = stroke_events(template, [len(s) for s in ts])
    c_events = stroke_events(candidate, [len(s) for s in cs])
    ends = np.vstack([_ends(ts), _ends(cs)])
    near = cfg.worst_mm
    cost = 0.0
    matches: list[EventMatch] = []
    lines: list[StrokeLine] = []
    for k in range(max(len(ts), len(cs))):
        ta = t_events[k] if k < len(ts) else []
        ca = c_events[k] if k < len(cs) else []
        if k < len(ts) and k < len(cs):
            c_k, steps = _align(k, ta, ca, ends, near)
            lines.append(_stroke_line(k, ts[k], cs[k], cfg.step_mm))
        else:  # a stroke with no counterpart: every event of it is a difference
            steps = [EventMatch(k, e, None, 1.0) for e in ta] + [EventMatch(k, None, e, 1.0) for e in ca]
            c_k = float(len(steps))
            lines.append(StrokeLine(k, math.inf, math.inf, 0.0))
        cost += c_k
        matches += steps
    n = max(1, sum(len(e) for e in t_events))
    cp_agreement = max(-1.0, 1.0 - cost / n)
    worst = max(s.worst_mm for s in lines)
    weights = np.array([max(s.length_mm, cfg.step_mm) for s in lines])
    means = np.array([s.mean_mm for s in lines])
    mean = float(np.sum(weights * means) / np.sum(weights)) if np.all(np.isfinite(means)) else math.inf
    if math.isfinite(worst) and math.isfinite(mean):
        x = max(worst / cfg.worst_mm, mean / cfg.mean_mm)
        line_agreement = float(config.S_TG ** (x**cfg.sharpness))
    else:
        line_agreement = 0.0
    eq7 = score_detail(template, candidate, region_mm=config.REGION_MM, d0_mm=config.D0_MM).score
    return Judgement(min(cp_agreement, line_agreement), cp_agreement, line_agreement, float(eq7), float(worst), mean,
                     tuple(lines), tuple(matches))


def judge_drawings(template_strokes_mm, candidate_strokes_mm, cfg: JudgementConfig = JudgementConfig()) -> Judgement:
    """Judge two drawings given as strokes only (mm, y up, one frame): each is analysed
    (:func:`shapeshaper.ct.analyze`, strokes sampled uniformly in time) and judged
    (:func:`judge`). What ``shapeshaper compare`` runs."""
    ts = _as_strokes(template_strokes_mm, "template")
    cs = _as_strokes(candidate_strokes_mm, "candidate")
    return judge(analyze(ts, units="mm"), ts, analyze(cs, units="mm"), cs, cfg)
