"""Stroke ends and cusp tips that meet other parts: T, A, E and P (Sect. 3, Fig. 4).

An end point within ``end_meet_frac`` of another part's interior is a **T**, of another end point
an **A** (a stroke starting where another ends, or a closed stroke); these end margins (and the end
zone that tells an A from a T) are fractions of the size of the two strokes that meet, not of the
whole drawing: a meeting is local, and a letter's ends keep their types whatever else is drawn on
the page. An end that meets nothing is an **E**. A cusp tip within ``meet_frac`` of another part
is a **P**. Positions are in the input's units.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shapeshaper.ct.graph import CriticalPoint
from shapeshaper.ct.meeting_kernels import nearest_nonlocal_segments, nearest_segments_below
from shapeshaper.ct.meeting_scene import ArcPoint, Meeting, MeetingScene

__all__ = ["EndHit", "Anchors", "ends_near_parts", "crossings_away_from_ends", "end_meetings", "mark_pecks"]

EndHit = tuple[float, ArcPoint, np.ndarray]
"""An end meeting another part: (distance, the arc point met, the end's position), input units."""


@dataclass
class Anchors:
    """The places of the T, A and P found (``pos``, input units) and their two branches
    (``arcs``): interior meetings near them are part of them, not X, Co or S."""

    pos: list[np.ndarray] = field(default_factory=list)
    arcs: list[tuple[ArcPoint, ArcPoint]] = field(default_factory=list)

    def add(self, pos: np.ndarray, a: ArcPoint, b: ArcPoint) -> None:
        self.pos.append(pos)
        self.arcs.append((a, b))


def ends_near_parts(scene: MeetingScene) -> dict[tuple[int, int], EndHit]:
    """Every stroke end (stroke, 0 start / 1 end) within ``end_meet_frac`` of the pair size of a
    non-local segment: the nearest such segment's point."""
    co, p = scene.co, scene.p
    end_hit: dict[tuple[int, int], EndHit] = {}
    if len(co.seg_v):
        ends = scene.segment_ends()
        for st in scene.live:
            k = st.k
            lim = p.end_meet_frac * scene.pair[k][co.sk]
            pts = (st.q[0], st.q[-1])
            js, dt = nearest_segments_below(np.array([pts[0][0], pts[1][0]]), np.array([pts[0][1], pts[1][1]]),
                                            np.array([co.first[k], co.last[k]], dtype=np.int64), scene.far,
                                            co.seg_v, *ends, lim)
            ds, ts = dt.tolist()
            for which, pt, j, dj, tj in zip((0, 1), pts, js.tolist(), ds, ts):
                if j < 0:
                    continue
                s_b = co.point_on_segment(j, tj)
                end_hit[(k, which)] = (float(dj), (int(co.sk[j]), float(s_b)), pt)
    return end_hit


def crossings_away_from_ends(scene: MeetingScene, crossings: list[Meeting],
                             end_hit: dict[tuple[int, int], EndHit]) -> list[Meeting]:
    """The crossings inside both strokes' end zones; a crossing near an end is that end meeting
    the other part, added to ``end_hit`` when the end has no meeting yet."""
    keep = []
    for ev in crossings:
        (k1, s1), (k2, s2) = ev.a, ev.b
        e1, e2 = scene.near_end(k1, s1, scene.end_zone(k1, k2)), scene.near_end(k2, s2, scene.end_zone(k2, k1))
        if e1 < 0 and e2 < 0:
            keep.append(ev)
            continue
        for kk, ee, other in ((k1, e1, (k2, s2)), (k2, e2, (k1, s1))):
            if ee >= 0 and (kk, ee) not in end_hit:
                end_hit[(kk, ee)] = (0.0, other, scene.by_k[kk].q[0 if ee == 0 else -1])
    return keep


def end_meetings(scene: MeetingScene, end_hit: dict[tuple[int, int], EndHit], anchors: Anchors) -> list[CriticalPoint]:
    """The A (an end on another end) and T (an end on an interior point) of ``end_hit``, in the
    order of their ends, then an E for every end that meets nothing; records the A and T in
    ``anchors``."""
    out: list[CriticalPoint] = []
    done_ends: set[tuple[int, int]] = set()
    for key in sorted(end_hit):
        if key in done_ends:
            continue
        _, (kb, sb), pt = end_hit[key]
        k, which = key
        eb = scene.near_end(kb, sb, scene.end_zone(kb, k))
        st = scene.by_k[k]
        v_end = (k, 0 if which == 0 else len(st.raw) - 1)
        if eb >= 0:
            other_key = (kb, eb)
            stb = scene.by_k[kb]
            v_other = (kb, 0 if eb == 0 else len(stb.raw) - 1)
            if other_key == key:
                continue
            done_ends.update((key, other_key))
            first, second = sorted((v_end, v_other))
            pos = 0.5 * (st.raw[0 if which == 0 else -1] + stb.raw[0 if eb == 0 else -1])
            out.append(CriticalPoint._trusted("A", pos, first[0], first[1], None, (second,)))
            anchors.add(pos, (k, 0.0 if which == 0 else st.length), (kb, 0.0 if eb == 0 else stb.length))
        else:
            done_ends.add(key)
            first, second = sorted((v_end, scene.visit(kb, sb)))
            pos = st.raw[0 if which == 0 else -1]
            out.append(CriticalPoint._trusted("T", pos, first[0], first[1], None, (second,)))
            anchors.add(pos, (k, 0.0 if which == 0 else st.length), (kb, sb))
    for st in scene.live:
        for which in (0, 1):
            if (st.k, which) not in done_ends:
                i = 0 if which == 0 else len(st.raw) - 1
                out.append(CriticalPoint._trusted("E", st.raw[i], st.k, i))
    return out


def mark_pecks(scene: MeetingScene, cps: list[CriticalPoint], anchors: Anchors) -> None:
    """Turn every cusp (C) of ``cps`` whose tip lies within ``meet`` of a non-local part into a P
    (edits ``cps`` in place); records the P in ``anchors``."""
    co = scene.co
    if not len(co.seg_v):
        return
    pecks = []  # (index in cps, the cusp, its stroke, arc position, tip)
    cusp_at: dict[int, list[float]] = {}  # stroke -> input sample index of each of its cusps
    for ci, cp in enumerate(cps):
        if cp.type != "C":
            continue
        st = scene.by_k[cp.stroke]
        if st.k not in cusp_at:
            cusp_at[st.k] = st.idx[st.cusps].tolist()
        # the cusp whose sample is nearest the CP's (the first of equals)
        gaps = [abs(a - cp.index) for a in cusp_at[st.k]]
        c_idx = st.cusps[gaps.index(min(gaps))]
        pecks.append((ci, cp, st, st.s[c_idx], st.cusp_tips.get(c_idx, cp.pos)))
    if not pecks:
        return
    tips = np.array([tip for *_, tip in pecks], dtype=float).reshape(-1, 2)
    js, dt = nearest_nonlocal_segments(
        co.s, np.array([co.first[st.k] for _, _, st, _, _ in pecks], dtype=np.int64),
        np.array([co.last[st.k] for _, _, st, _, _ in pecks], dtype=np.int64),
        np.array([s_c for _, _, _, s_c, _ in pecks], dtype=float), np.ascontiguousarray(tips[:, 0]),
        np.ascontiguousarray(tips[:, 1]), scene.far, co.seg_v, *scene.segment_ends())
    ds, ts = dt.tolist()
    for (ci, cp, st, s_c, _), j, dj, tj in zip(pecks, js.tolist(), ds, ts):
        if dj < scene.meet:
            s_b = co.point_on_segment(j, tj)
            first, second = sorted(((cp.stroke, cp.index), scene.visit(int(co.sk[j]), float(s_b))))
            cps[ci] = CriticalPoint._trusted("P", cp.pos, first[0], first[1], None, (second,))
            anchors.add(cp.pos, (st.k, float(s_c)), (int(co.sk[j]), float(s_b)))
