"""Which parts of a drawing can meet, and the geometric questions the meeting steps ask.

Meetings are found on a coarse polyline (``coarse_resolution``) between parts that are non-local:
other strokes, or parts of one stroke joined by a path that went at least 2.5 ``meet_frac`` of the
shape size away from them (arc length is no measure: a resting pen's tremor adds arc without
moving), and never the two branches of one cusp. Lengths are in the input's units.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from shapeshaper.ct.coarse import CoarsePolyline
from shapeshaper.ct.kernels import bbox_kernel, chord_cos_pair_kernel, interp_one, near_end_kernel
from shapeshaper.ct.meeting_kernels import lone_stroke_kernel, quiet_reach_rows, reach_close
from shapeshaper.ct.params import CTParams
from shapeshaper.ct.sizes import pair_sizes
from shapeshaper.ct.stroke import ResampledStroke

__all__ = ["ArcPoint", "Meeting", "MeetingScene", "lone_stroke_meets_nothing"]

ArcPoint = tuple[int, float]
"""A point of the drawing as (stroke number, arc position in that stroke, input units)."""


class Meeting(NamedTuple):
    """Two parts of the drawing meeting inside their strokes: a segment crossing (``"cross"``) or
    a touch without crossing (``"touch"``) at ``pos`` (input units), between arc points ``a`` and
    ``b``, at an acute angle of ``angle_deg`` degrees."""

    kind: str
    pos: np.ndarray
    a: ArcPoint
    b: ArcPoint
    angle_deg: float


def _tip_arrays(cusp_tips: dict[int, list[tuple[float, np.ndarray]]]) -> tuple[np.ndarray, ...]:
    """The cusp tips ``stroke -> [(arc position, tip position)]`` as arrays ``(k, s, x, y)``."""
    tips = [(k, s_c, tip) for k, ts in cusp_tips.items() for s_c, tip in ts]
    return (np.array([t[0] for t in tips], dtype=np.int64), np.array([t[1] for t in tips], dtype=float),
            np.array([t[2][0] for t in tips], dtype=float), np.array([t[2][1] for t in tips], dtype=float))


def lone_stroke_meets_nothing(st: ResampledStroke, size: float, p: CTParams) -> tuple[bool, bool]:
    """Whether, in a drawing of the one stroke ``st`` (``size``: the shape size, input units),
    the meeting steps would find nothing but its two end points: no part comes close to another
    (:attr:`MeetingScene.close_any` false), no end near a part, no cusp tip near one. Told in one
    kernel call (:func:`~shapeshaper.ct.meeting_kernels.lone_stroke_kernel`), from the values
    :class:`MeetingScene` and the steps would compute: ``(nothing, quiet)``, whether nothing
    meets and whether no two parts come close (false where they might)."""
    stride = max(1, int(round((size / p.coarse_resolution) / float(st.s[1] - st.s[0])))) if len(st.q) > 1 else 1
    lo, hi = st.box if st.box is not None else bbox_kernel(np.ascontiguousarray(st.raw))
    meet = p.meet_frac * size
    tips = [st.cusp_tips[c] for c in st.cusps]
    status = int(lone_stroke_kernel(
        np.ascontiguousarray(st.q, dtype=float), np.ascontiguousarray(st.s, dtype=float), stride, st.k,
        np.asarray(lo, dtype=float), np.asarray(hi, dtype=float), float(p.end_meet_frac), float(2.5 * meet),
        float(meet), np.array([st.s[c] for c in st.cusps], dtype=float), np.array([t[0] for t in tips], dtype=float),
        np.array([t[1] for t in tips], dtype=float)))
    return status == 2, status > 0


class MeetingScene:
    """The strokes that can meet, their coarse polyline, which vertices can meet which segments,
    and the scales of the meeting tolerances.

    Attributes:
        live: the strokes that are not dots; ``by_k``: the same by stroke number.
        size: the shape size; ``meet``: ``meet_frac`` of it; ``nonloc``: ``nonlocal_frac`` of it;
            ``ez``: the end zone (``end_zone_frac``, at least 2 ``meet``); ``away``: 2.5 ``meet``,
            how far the path must go for one stroke to meet itself (all input units).
        co: the coarse polyline; ``far``: which vertices can meet which segments
            (:func:`~shapeshaper.ct.meeting_kernels.reach_far`: across strokes, or within one
            where the path between them went beyond ``away``, never the two branches of one cusp;
            where ``close_any`` is false for a drawing of one stroke, only in the rows of its ends
            and of the vertices nearest its cusp tips, the ones the meeting steps then read; False
            elsewhere, and ``co.exc`` the same:
            :func:`~shapeshaper.ct.meeting_kernels.quiet_reach_rows`).
        pair: :func:`~shapeshaper.ct.sizes.pair_sizes`; ``ez_frac``: the end zone as a fraction.
        close_any: whether any two non-local parts come within a segment length at all (a segment
            crossing another has a vertex that close): most single strokes never do.

    ``loud``: the drawing is known not to be quiet (:func:`lone_stroke_meets_nothing`), so
    ``far`` and the excursions are computed whole straight away.
    """

    def __init__(self, live: list[ResampledStroke], size: float, p: CTParams, loud: bool = False):
        self.live = live
        self.p = p
        self.size = size
        self.by_k = {st.k: st for st in live}
        self.meet = p.meet_frac * size
        self.nonloc = p.nonlocal_frac * size
        self.ez = max(p.end_zone_frac * size, 2.0 * self.meet)
        self.away = 2.5 * self.meet
        self.co = co = CoarsePolyline(live, size, p)
        cusp_tips = {st.k: [(st.s[c], st.cusp_tips[c]) for c in st.cusps] for st in live}
        tips = _tip_arrays(cusp_tips)
        # one stroke whose parts never come close: only the rows of far and exc the meeting steps
        # then read (its ends and cusps; quiet_reach_rows)
        quiet = False
        if len(live) == 1 and not loud:
            quiet, exc, far = quiet_reach_rows(co.k, co.s, co.vx, co.vy, float(self.away), float(self.meet),
                                               co.seg_len, *tips)
        if quiet:
            co.exc = exc
            close_any = False
        else:
            co.fill_matrices()
            # reach_far, and whether a pair it lets meet is within a segment (or meet) at all
            far, close_any = reach_close(co.k, co.s, co.vx, co.vy, co.exc, co.d, float(self.away), float(self.meet),
                                         co.seg_len, *tips)
        self.far = far
        self.close_any = bool(close_any)
        self.pair = pair_sizes(live)
        self.ez_frac = max(p.end_zone_frac, 2.0 * p.meet_frac)

    def segment_ends(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The coarse segments' ends as contiguous coordinate arrays ``(ax, ay, bx, by)``."""
        return self.co.segment_ends

    def meeting_angle(self, va: ArcPoint, vb: ArcPoint) -> float:
        """Acute angle between two strokes where they meet, degrees."""
        # each stroke's direction over a chord of +-4 % of the size (noise-proof), both in one call
        sa, sb = self.by_k[va[0]], self.by_k[vb[0]]
        d = 0.04 * self.size
        cosang = chord_cos_pair_kernel(sa.s, sa.q, float(va[1] - d), float(va[1] + d), sb.s, sb.q,
                                       float(vb[1] - d), float(vb[1] + d))
        return math.degrees(math.acos(min(1.0, cosang)))

    def visit(self, k: int, s_val: float) -> tuple[int, int]:
        """The visit (stroke, input sample index) of the arc point (k, s_val)."""
        st = self.by_k[k]
        return (k, int(round(float(interp_one(float(s_val), st.s, st.idx)))))

    def near_end(self, k: int, s_val: float, zone: float | None = None) -> int:
        """0 (start), 1 (end) or -1 (interior): near an end if the path from it stayed within
        ``zone`` (input units; default :attr:`ez`)."""
        if zone is None:
            zone = self.ez
        co = self.co
        return int(near_end_kernel(float(s_val), co.s, co.exc, co.first[k], co.last[k], float(zone)))

    def end_zone(self, k: int, j: int) -> float:
        """The end zone of stroke ``k`` where it meets stroke ``j``: ``ez`` on their scale."""
        return self.ez_frac * float(self.pair[k][j])
