"""Interior meetings of two or more parts: X, Co and S (Sect. 3, Fig. 4).

Interior crossings are **X**, or **Co** when the two parts meet at less than ``contact_angle_deg``
(angles on chords of 8 % of the shape size) or touch within ``meet_frac`` without crossing; three
or more branches through one place are an **S**. Meetings near a T, A or P are part of it.
Positions and arc positions are in the input's units.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.ends import Anchors
from shapeshaper.ct.graph import CriticalPoint
from shapeshaper.ct.meeting_kernels import segment_hits, touch_candidates
from shapeshaper.ct.meeting_scene import ArcPoint, Meeting, MeetingScene

__all__ = ["segment_crossings", "touches", "interior_meetings"]


def segment_crossings(scene: MeetingScene) -> list[Meeting]:
    """Every crossing of two non-local segments of the coarse polyline, with its angle."""
    co = scene.co
    n = len(co.seg_v)
    events: list[Meeting] = []
    if n < 2 or not scene.close_any:
        return events
    hit_a, hit_b, hit_t, hit_u = segment_hits(*scene.segment_ends(), np.ascontiguousarray(co.seg_v, dtype=np.int64),
                                              scene.far)
    if not len(hit_a):
        return events
    seg_a, seg_b = co.a, co.b
    for ii, jj, tt, uu in zip(hit_a.tolist(), hit_b.tolist(), hit_t.tolist(), hit_u.tolist()):
        k1, k2 = int(co.sk[ii]), int(co.sk[jj])
        s1 = co.point_on_segment(ii, tt)
        s2 = co.point_on_segment(jj, uu)
        pt = seg_a[ii] + tt * (seg_b[ii] - seg_a[ii])
        ang = scene.meeting_angle((k1, float(s1)), (k2, float(s2)))
        events.append(Meeting("cross", pt, (k1, float(s1)), (k2, float(s2)), ang))
    return events


def touches(scene: MeetingScene) -> list[Meeting]:
    """Tangential touches without a crossing: interior vertices within ``meet`` of a non-local
    part's interior; of each run of such vertices along a stroke, the closest one."""
    co = scene.co
    contacts = []
    if len(co.seg_v) and scene.close_any:
        # vertices whose path from an end of their stroke stayed within ez are near that end; a
        # segment next to an end of its stroke at both its ends is the end's business (T, A)
        hv, hj, hd, ht = touch_candidates(co.vx, co.vy, np.ascontiguousarray(co.k, dtype=np.int64), co.exc,
                                          float(scene.ez), scene.far, co.seg_v, *scene.segment_ends(),
                                          float(scene.meet))
        for v, j, d, t in zip(hv.tolist(), hj.tolist(), hd.tolist(), ht.tolist()):
            s_b = co.point_on_segment(j, t)
            kb = int(co.sk[j])
            if scene.near_end(kb, s_b) >= 0:
                continue
            contacts.append((d, v, (int(co.k[v]), float(co.s[v])), (kb, float(s_b)), j))
    # keep the closest vertex of each run of close vertices
    events: list[Meeting] = []
    contacts.sort(key=lambda c: c[1])
    run: list = []
    for c in contacts + [None]:
        if c is not None and run and c[1] == run[-1][1] + 1 and co.k[c[1]] == co.k[run[-1][1]]:
            run.append(c)
            continue
        if run:
            _, v, va, vb, _j = min(run, key=lambda r: r[0])
            events.append(Meeting("touch", np.array((co.vx[v], co.vy[v])), va, vb, scene.meeting_angle(va, vb)))
        run = [c] if c is not None else []
    return events


def _same_pair(u1: ArcPoint, u2: ArcPoint, w1: ArcPoint, w2: ArcPoint, r: float) -> bool:
    """Whether the pairs of arc points (u1, u2) and (w1, w2) are the same two places of the same
    strokes, in either order, within ``r`` along the arc."""

    def near(x: ArcPoint, y: ArcPoint) -> bool:
        return x[0] == y[0] and abs(x[1] - y[1]) <= r

    return (near(u1, w1) and near(u2, w2)) or (near(u1, w2) and near(u2, w1))


def interior_meetings(
    scene: MeetingScene, crossings: list[Meeting], contacts: list[Meeting], anchors: Anchors
) -> list[CriticalPoint]:
    """X, Co and S: the crossings and touches away from the ``anchors`` (T, A, P), clustered
    (within 2 ``meet``, or shallow meetings of the same two branches within ``nonloc``) and
    typed by their branches and angles."""
    p, co, meet, nonloc = scene.p, scene.co, scene.meet, scene.nonloc
    reach = 0.2 * scene.size  # two parts leaving a T, A or P at a small angle stay close for a while
    cand = [
        ev
        for ev in crossings + contacts
        if all(np.hypot(*(ev.pos - a)) > 2 * meet for a in anchors.pos)
        and not any(_same_pair(ev.a, ev.b, w1, w2, reach) for w1, w2 in anchors.arcs)
    ]
    crossing_places = [ev.pos for ev in crossings]
    cand = [ev for ev in cand if ev.kind == "cross" or all(np.hypot(*(ev.pos - c)) > 2 * meet for c in crossing_places)]
    parent = list(range(len(cand)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    def shallow(ev: Meeting) -> bool:
        return ev.kind == "touch" or ev.angle_deg < 2 * p.contact_angle_deg

    for i in range(len(cand)):
        for j in range(i + 1, len(cand)):
            ei, ej = cand[i], cand[j]
            if np.hypot(*(ei.pos - ej.pos)) <= 2 * meet or (
                shallow(ei) and shallow(ej) and _same_pair(ei.a, ei.b, ej.a, ej.b, nonloc)
            ):
                parent[find(i)] = find(j)
    groups: dict[int, list[Meeting]] = {}
    for i, ev in enumerate(cand):
        groups.setdefault(find(i), []).append(ev)
    out: list[CriticalPoint] = []
    for evs in groups.values():
        branches: list[ArcPoint] = []
        at: list[int] = []  # the coarse vertex nearest each branch's arc point
        for ev in evs:
            for kb, sb in (ev.a, ev.b):
                # one branch: same stroke and the path between the two visits stayed close
                vb = co.vertex_at(kb, sb)
                if not any(
                    kb == k0 and (abs(sb - s0) <= nonloc or co.exc[vb, v0] <= scene.away)
                    for (k0, s0), v0 in zip(branches, at)
                ):
                    branches.append((kb, sb))
                    at.append(vb)
        # the mean position as np.mean computes it (the sum from zero, so a zero comes out
        # positive, over the count), without its wrapper
        pos = evs[0].pos + 0.0 if len(evs) == 1 else np.add.reduce(np.array([ev.pos for ev in evs]), axis=0) / len(evs)
        visits = sorted(scene.visit(k, s) for k, s in branches)
        crosses = [ev for ev in evs if ev.kind == "cross"]
        if len(branches) >= 3:
            typ = "S"
        elif any(ev.angle_deg >= p.contact_angle_deg for ev in crosses):
            typ = "X"
        elif len(crosses) == 1 and not any(ev.kind == "touch" for ev in evs):
            typ = "Co" if crosses[0].angle_deg < p.contact_angle_deg else "X"
        else:
            typ = "Co"
        # two crossings of the same two branches close together: a touch seen through noise
        if (
            typ == "X"
            and len(crosses) >= 2
            and len(branches) == 2
            and max(ev.angle_deg for ev in crosses) < 1.5 * p.contact_angle_deg
        ):
            typ = "Co"
        out.append(CriticalPoint._trusted(typ, pos, visits[0][0], visits[0][1], None, tuple(visits[1:])))
    return out
