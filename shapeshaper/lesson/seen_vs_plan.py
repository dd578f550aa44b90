"""What the robot sees of its drawing against what it planned: the seen ink put in the order of
the plan, and what a drawing that fell short needs.

A picture of ink has no time. The robot knows its own plan (the imagined pen-down path of its
motor program), so the strokes its eyes find on the paper are matched to the planned strokes:
cut where one seen line runs from one planned stroke into another (:func:`split_by_plan`),
ordered and turned like the plan, and pieces of one planned stroke that follow each other end to
start joined (:func:`order_like_plan`). Only what the eyes saw is kept: no point is added (where
a stroke ran inside another's line and its skeleton followed the other, its pieces stay apart).
Laid along the plan, the seen ink also tells what to correct (:func:`diagnose`): where the
imagined path left no line of ink, a deeper press; where the ink strayed from it, slower drawing.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.masks import runs
from shapeshaper.metrics import distances_to_polylines, ink_breaks
from shapeshaper.shapes.geometry import arc_length
from shapeshaper.shapes.geometry import path_length as length

__all__ = [
    "UNSEEN_FRAC",
    "END_SHORT_MM",
    "SLIVER_M",
    "JOIN_M",
    "SWITCH_M",
    "MIN_RUN_M",
    "GAP_TOL_MM",
    "planned_strokes_mm",
    "order_like_plan",
    "split_by_plan",
    "diagnose",
]

UNSEEN_FRAC = 0.05
"""Press deeper when more than this fraction of the imagined pen-down path has no seen ink."""
END_SHORT_MM = 2.5
"""Missed ends up to this long are not missing ink, mm: the brush lands and lifts over its path's
first and last millimetres, and the eyes, at ~1 mm per pixel along x and ~2 along z, place a
line's end to a millimetre or two."""
SLIVER_M = 0.005
"""A seen piece shorter than this lying on a longer stroke is a skeleton artefact, m."""
JOIN_M = 0.008
"""Seen pieces of one planned stroke closer than this end to start are one stroke, m."""
SWITCH_M = 0.001
"""A seen stroke passes to another planned stroke when that one is nearer by this much, m."""
MIN_RUN_M = 0.004
"""A stretch of a seen stroke nearer another planned stroke that is shorter than this (a crossing,
a junction's blur) is not a stroke of its own, m."""
GAP_TOL_MM = 3.0
"""Ink within this distance of the planned pen-down path is laid onto it to find the breaks in the
line of ink (:func:`~shapeshaper.metrics.ink_breaks`), mm."""


def planned_strokes_mm(program) -> list[np.ndarray]:
    """The imagined pen-down path of a motor program, one polyline per pen-down run (at least 2
    samples), world x-z in mm."""
    return [program.p_tip_world[a:b][:, [0, 2]] * 1000.0 for a, b in runs(program.pen_down) if b - a >= 2]


def order_like_plan(seen_world: list[np.ndarray], program) -> tuple[np.ndarray, ...]:
    """Give the strokes seen on the paper the order and direction the robot drew them in.

    A picture of ink has no time: the robot knows its own plan, so each seen stroke is matched to
    the planned pen-down stroke it lies along (mean distance), put in that stroke's place, and
    turned to start at the end nearer the planned stroke's start. The strokes returned hold the
    seen points only (slivers dropped, strokes cut and joined, none added).
    """
    planned = [p / 1000.0 for p in planned_strokes_mm(program)]
    if not planned or not seen_world:
        return tuple(seen_world)
    # a sliver of skeleton lying on another stroke (at a junction) is not a stroke of its own
    kept = []
    for i, sw in enumerate(seen_world):
        others = [o for j, o in enumerate(seen_world) if j != i and length(o) > length(sw)]
        if length(sw) < SLIVER_M and others:
            pts = np.concatenate(others)
            if np.min(np.linalg.norm(pts[None, :, :] - sw[:, None, :], axis=2), axis=1).max() < 0.003:
                continue
        kept.append(sw)
    seen_world = [piece for sw in kept for piece in split_by_plan(sw, planned)]
    keyed = []
    for sw in seen_world:
        xz = sw[:, [0, 2]]
        d = [np.mean(np.min(np.linalg.norm(xz[::4, None] - p[None, ::8], axis=2), axis=1)) for p in planned]
        k = int(np.argmin(d))
        p = planned[k]
        # position along the planned stroke of the seen stroke's two ends
        ia = int(np.argmin(np.linalg.norm(p - xz[0], axis=1)))
        ib = int(np.argmin(np.linalg.norm(p - xz[-1], axis=1)))
        if ib < ia:
            sw, ia = sw[::-1], ib
        keyed.append((k, ia, sw))
    keyed.sort(key=lambda t: (t[0], t[1]))
    # a crossing can cut one drawn stroke in two in the picture: join pieces of the same planned
    # stroke that follow each other end to start
    out: list[list] = []
    for k, _, sw in keyed:
        if out and out[-1][0] == k and np.linalg.norm(out[-1][1][-1] - sw[0]) < JOIN_M:
            out[-1][1] = np.vstack([out[-1][1], sw])
        else:
            out.append([k, sw])
    return tuple(sw for _, sw in out)


def split_by_plan(sw: np.ndarray, planned: list[np.ndarray]) -> list[np.ndarray]:
    """Cut a seen stroke where it passes from one planned stroke to another.

    Where two strokes meet (an angle, a stroke ending on another), their lines are one connected
    figure in the picture and its skeleton runs from one into the other; the robot knows it lifted
    the pen there. Each sample of the seen stroke belongs to the planned stroke nearest it, with
    hysteresis (it changes only when another is nearer by :data:`SWITCH_M`, so a stretch where two
    strokes run within a line of each other stays with one), then each cut is moved back to where
    the next stroke became the nearer; a run shorter than :data:`MIN_RUN_M` (a crossing) belongs to
    its neighbour.
    """
    if len(planned) < 2 or len(sw) < 4:
        return [sw]
    xz = sw[:, [0, 2]]
    d = np.column_stack([distances_to_polylines(xz, [p]) for p in planned])
    lab = np.empty(len(sw), int)
    cur = int(np.argmin(d[0]))
    for i in range(len(sw)):
        k = int(np.argmin(d[i]))
        if k != cur and d[i, k] + SWITCH_M < d[i, cur]:
            cur = k
        lab[i] = cur
    arc = arc_length(xz)
    while True:  # absorb the shortest run shorter than MIN_RUN_M into a neighbour until none is left
        cuts = np.flatnonzero(np.diff(lab)) + 1
        if not len(cuts):
            break
        starts, ends = np.r_[0, cuts], np.r_[cuts, len(lab)]
        lengths = arc[ends - 1] - arc[starts]
        r = int(np.argmin(lengths))
        if lengths[r] >= MIN_RUN_M:
            break
        lab[starts[r]:ends[r]] = lab[starts[r] - 1] if r > 0 else lab[ends[r]]
    cuts = np.flatnonzero(np.diff(lab)) + 1
    for n, c in enumerate(cuts):  # the hysteresis cuts late: move each cut back to where the next is nearer
        a, b, lo = lab[c - 1], lab[c], (cuts[n - 1] if n else 0) + 1
        while c - 1 > lo and d[c - 1, b] < d[c - 1, a]:
            c -= 1
        cuts[n] = c
    return [piece for piece in np.split(sw, cuts) if len(piece) >= 2]


def diagnose(program, ink_world) -> str:
    """``"press"`` if more than :data:`UNSEEN_FRAC` of the imagined pen-down path is seen with no
    line of ink along it, else ``"slow"``.

    The seen ink is laid along the imagined path (:func:`~shapeshaper.metrics.ink_breaks`, ink
    within :data:`GAP_TOL_MM` of it): its breaks count, and so do its missed stroke ends beyond
    :data:`END_SHORT_MM` each. Ink running beside the path, however far within the tolerance, is
    ink: that is the timing's fault, not the press depth's.
    """
    planned = planned_strokes_mm(program)
    seen = [s[:, [0, 2]] * 1000.0 for s in ink_world if len(s) >= 2]
    if not planned or not seen:
        return "press"
    length = sum(float(arc_length(p)[-1]) for p in planned)
    gaps = ink_breaks(planned, seen, max_offset=GAP_TOL_MM)
    allowance = len(planned) * END_SHORT_MM
    unseen = gaps.total + max(0.0, gaps.start_miss - allowance) + max(0.0, gaps.end_miss - allowance)
    return "press" if unseen > UNSEEN_FRAC * length else "slow"
