"""Where parts of a drawing meet: the steps that find E, T, A, P, X, Co and S in order.

See :mod:`shapeshaper.ct.meeting_scene` (which parts can meet), :mod:`shapeshaper.ct.ends`
(T, A, E, P) and :mod:`shapeshaper.ct.crossings` (X, Co, S).
"""

from __future__ import annotations

from shapeshaper.ct.crossings import interior_meetings, segment_crossings, touches
from shapeshaper.ct.ends import Anchors, crossings_away_from_ends, end_meetings, ends_near_parts, mark_pecks
from shapeshaper.ct.graph import CriticalPoint
from shapeshaper.ct.meeting_scene import MeetingScene, lone_stroke_meets_nothing
from shapeshaper.ct.params import CTParams
from shapeshaper.ct.stroke import ResampledStroke

__all__ = ["meetings"]


def meetings(live: list[ResampledStroke], size: float, p: CTParams, cps: list[CriticalPoint]) -> list[CriticalPoint]:
    """E, T, A, X, Co and S of the strokes ``live`` (not dots; ``size``: the shape size, input
    units), in that order; turns the cusps of ``cps`` that lie on another part into P (edits
    ``cps``)."""
    quiet = False
    if len(live) == 1:
        nothing, quiet = lone_stroke_meets_nothing(live[0], size, p)
        if nothing:  # one stroke meeting nothing: its two end points are E
            st = live[0]
            return [CriticalPoint._trusted("E", st.raw[0], st.k, 0),
                    CriticalPoint._trusted("E", st.raw[len(st.raw) - 1], st.k, len(st.raw) - 1)]
    scene = MeetingScene(live, size, p, loud=len(live) == 1 and not quiet)
    if not scene.close_any:
        # no two non-local parts come within a segment: no crossings, touches, X, Co or S
        anchors = Anchors()
        out = end_meetings(scene, ends_near_parts(scene), anchors)
        mark_pecks(scene, cps, anchors)
        return out
    crossings = segment_crossings(scene)
    end_hit = ends_near_parts(scene)
    crossings = crossings_away_from_ends(scene, crossings, end_hit)
    anchors = Anchors()
    out = end_meetings(scene, end_hit, anchors)
    mark_pecks(scene, cps, anchors)
    out.extend(interior_meetings(scene, crossings, touches(scene), anchors))
    return out
