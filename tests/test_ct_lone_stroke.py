"""A one-stroke drawing that the one-call check says meets nothing gets from the meeting steps
exactly its two end points (and no P), and the check says so for many such drawings."""

from __future__ import annotations

import shapeshaper.ct.meetings as meetings_mod
from shapeshaper.ct.analysis import analyze
from shapeshaper.ct.corpus import generate_corpus
from shapeshaper.ct.meeting_scene import lone_stroke_meets_nothing


def test_lone_stroke_check_agrees_with_the_meeting_steps(monkeypatch):
    seen: list = []
    steps = meetings_mod.meetings

    def both(live, size, p, cps):
        if len(live) == 1:
            quiet = lone_stroke_meets_nothing(live[0], size, p)[0]
            # the steps themselves, the check turned off
            monkeypatch.setattr(meetings_mod, "lone_stroke_meets_nothing", lambda *a: (False, False))
            mine = list(cps)
            out = steps(live, size, p, mine)
            monkeypatch.setattr(meetings_mod, "lone_stroke_meets_nothing", lone_stroke_meets_nothing)
            # nothing met: two E, and no cusp turned into a P
            seen.append((quiet, [cp.type for cp in out] + [cp.type for cp in mine if cp.type == "P"]))
        return steps(live, size, p, cps)

    monkeypatch.setattr("shapeshaper.ct.analysis.meetings", both)
    for it in generate_corpus(n_per=2, seed=1):
        analyze(it.strokes, y_up=it.y_up, units=it.units)
    assert all(types == ["E", "E"] for quiet, types in seen if quiet)
    assert sum(quiet for quiet, _ in seen) > 20
