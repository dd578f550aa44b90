"""Similarity of two shapes' abstract programs (Sect. 4.2.3, Eq. 7, Fig. 11).

The template S1 (the teacher's AVP, or the CMG's CPs on the paper plane) and a candidate S2 (the
AMP of a mentally simulated drawing) are compared through their critical points, both in mm.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from shapeshaper.config import D0_MM, REGION_MM
from shapeshaper.ct.graph import ShapeGraph
from shapeshaper.errors import ShapeAnalysisError

__all__ = ["ScoreDetail", "score", "score_detail"]


@dataclass(frozen=True)
class ScoreDetail:
    """Everything Eq. 7 counts, for inspection.

    Attributes:
        score: S.
        n: template CPs; m: candidate CPs; p: matched pairs; q: unmatched candidate CPs
            (``m - p``); r: unmatched template CPs (``n - p``), the correction of the printed formula.
        pairs: ``(template index, candidate index, distance mm, same type)`` of every match.
    """

    score: float
    n: int
    m: int
    p: int
    q: int
    r: int
    pairs: tuple[tuple[int, int, float, bool], ...]


def _points(g: ShapeGraph | Sequence, name: str) -> tuple[list[str], np.ndarray]:
    if isinstance(g, ShapeGraph):
        if g.units != "mm":
            raise ShapeAnalysisError(f"score: the {name} is in {g.units!r}; both shapes must be in mm (use .scaled())")
        return list(g.types), g.positions
    types = [t for t, _ in g]
    pos = np.array([p for _, p in g], dtype=float).reshape(-1, 2)
    return types, pos


def score_detail(
    template: ShapeGraph | Sequence[tuple[str, Sequence[float]]],
    candidate: ShapeGraph | Sequence[tuple[str, Sequence[float]]],
    *,
    region_mm: float = REGION_MM,
    d0_mm: float = D0_MM,
) -> ScoreDetail:
    """Eq. 7 with its matching, returning the counts as well as the score. See :func:`score`."""
    t_types, t_pos = _points(template, "template")
    c_types, c_pos = _points(candidate, "candidate")
    n, m = len(t_types), len(c_types)
    if n == 0 or m == 0:
        return ScoreDetail(1.0 if n == m else -float(n + m), n, m, 0, m, n, ())
    # 1. overlap the initial points (the first CP in temporal order of each shape)
    c_pos = c_pos - c_pos[0] + t_pos[0]
    # 2. regions of influence: candidate CPs within region_mm of a template CP; the same type is
    #    preferred, then the nearest; one-to-one (greedy over all pairs in that order)
    d = np.hypot(t_pos[:, None, 0] - c_pos[None, :, 0], t_pos[:, None, 1] - c_pos[None, :, 1])
    cand = [
        (t_types[i] != c_types[j], float(d[i, j]), i, j)
        for i in range(n)
        for j in range(m)
        if d[i, j] <= region_mm
    ]
    cand.sort()
    used_t: set[int] = set()
    used_c: set[int] = set()
    pairs = []
    for differ, dist, i, j in cand:
        if i in used_t or j in used_c:
            continue
        used_t.add(i)
        used_c.add(j)
        pairs.append((i, j, dist, not differ))
    p = len(pairs)
    q = m - p
    r = n - p
    # 3. S = (1/p) sum Phi * Psi - (q + r) / p, Phi = same type, Psi = exp(-d^2 / d0^2)
    total = sum(math.exp(-(dist * dist) / (d0_mm * d0_mm)) for _, _, dist, same in pairs if same)
    s = (total - q - r) / max(p, 1)
    return ScoreDetail(float(s), n, m, p, q, r, tuple(sorted(pairs)))


def score(
    template: ShapeGraph | Sequence[tuple[str, Sequence[float]]],
    candidate: ShapeGraph | Sequence[tuple[str, Sequence[float]]],
    *,
    region_mm: float = REGION_MM,
    d0_mm: float = D0_MM,
) -> float:
    """Similarity score of a candidate shape to a template (Eq. 7), both in mm.

    1. The candidate is translated so that its initial CP (first in temporal order) lies on the
       template's initial CP.
    2. A candidate CP within ``region_mm`` (30 mm) of a template CP can match it; among several,
       one of the same type is preferred, then the nearest; matching is one-to-one.
    3. ``S = (1/p) * sum_matched(Phi * Psi) - (q + r)/p`` with ``Phi = 1`` for equal types (else
       0), ``Psi = exp(-d^2/d0^2)``, ``d0 = 5 mm``, ``p`` matched pairs, ``q = m - p`` unmatched
       candidate CPs.

    The correction of the printed formula: as printed (``- q/p`` only) a candidate that reproduces only
    some of the template's CPs, exactly, scores 1 — drawing half of a shape would end learning.
    Here the ``r = n - p`` template CPs that no candidate CP matched count as unmatched too, so
    ``S = 1`` exactly when every CP of each shape has a partner of the same type at the same place
    (n = m = p, all d = 0). An extra candidate CP, or a missing one, lowers S by ``1/p``; a CP moved
    by ``d`` lowers it by ``(1 - exp(-d^2/d0^2))/p``; a wrong type at the right place gives no
    credit. With no match at all (``p = 0``) S = ``-(q + r)``.

    Args:
        template, candidate: :class:`ShapeGraph` in mm, or sequences of ``(type, (x, y))`` in mm.
        region_mm: radius of a template CP's region of influence, mm.
        d0_mm: distance scale of ``Psi``, mm.

    Returns:
        S (1 for a perfect match; can be negative).
    """
    return score_detail(template, candidate, region_mm=region_mm, d0_mm=d0_mm).score
