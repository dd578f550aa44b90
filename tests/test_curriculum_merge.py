"""A wave's memory merge: plan order whatever the order lessons end in; what a lesson learned."""

from __future__ import annotations

import random

import numpy as np

from shapeshaper.curriculum.merge import canonical, merge_wave, new_entries
from shapeshaper.learning.memory import LongTermMemory, MemoryEntry


def _entry(kind: str, bump: float, score: float, shape: str) -> dict:
    """An association as a lesson returns it (no stamp); ``bump`` moves its geometry."""
    if kind == "stroke":
        geom = np.array([[0.0, 0.0], [0.5, bump], [1.0, 0.0]])
        genes = np.array([[0.1, 0.2, 0.0, 1.0], [0.3, 0.1, 0.1, 1.2]])
        e = MemoryEntry("stroke", ("E", "B", "E"), (None, "Vmax", None), geom, genes, score, shape)
    else:
        geom = np.array([[-1.0, -bump], [0.0, 0.0], [1.0, -bump]])
        e = MemoryEntry("cp", ("E", "B", "E"), (None, "Vmax", None), geom, np.array([[0.2, 0.1, 0.0, 1.0]]),
                        score, shape)
    d = e.to_json()
    d.pop("stamp")
    return d


def _lessons() -> list[tuple[int, list[dict]]]:
    """Five lessons' new entries: overlapping associations (the same one learned twice, with
    scores that tie and that differ), so that the merge order matters."""
    return [
        (0, [_entry("stroke", 0.5, 0.90, "a"), _entry("cp", 0.5, 0.90, "a")]),
        (1, [_entry("stroke", 0.5, 0.95, "b")]),                      # improves lesson 0's stroke
        (2, [_entry("stroke", 0.5, 0.95, "c"), _entry("cp", 0.9, 0.8, "c")]),  # ties lesson 1: the later wins
        (3, []),
        (4, [_entry("cp", 0.5, 0.85, "e")]),                          # worse than lesson 0's cp: kept out
    ]


def test_the_merge_is_the_same_bit_for_bit_whatever_order_the_lessons_end_in():
    snapshot = LongTermMemory(None, [MemoryEntry.from_json({**_entry("cp", 2.0, 0.7, "old"), "stamp": 1})],
                              n_writes=1).to_json()
    reference, changed = merge_wave(snapshot, _lessons())
    ref = canonical(reference.to_json())
    rng = random.Random(0)
    for _ in range(20):
        shuffled = _lessons()
        rng.shuffle(shuffled)
        m, c = merge_wave(snapshot, shuffled)
        assert canonical(m.to_json()) == ref and c == changed


def test_the_merge_follows_plan_order_with_the_memorys_own_rule():
    merged, changed = merge_wave(None, _lessons())
    by_shape = {(e.kind, e.shape): e for e in merged.entries}
    strokes = [e for e in merged.entries if e.kind == "stroke"]
    assert len(strokes) == 1 and strokes[0].shape == "c"  # a tie goes to the later lesson of the plan
    cps = sorted(e.shape for e in merged.entries if e.kind == "cp")
    assert cps == ["a", "c"]  # lesson 4's worse cp does not replace lesson 0's
    assert by_shape[("cp", "c")].stamp == 3  # one write per lesson with entries: lessons 0, 1, 2 -> stamps 1..3
    assert merged.n_writes == 4  # lessons 0, 1, 2, 4 wrote
    assert changed == 2 + 1 + 2 + 0


def test_new_entries_are_what_the_lesson_stamped():
    snap = LongTermMemory(None)
    snap.merge([MemoryEntry.from_json(_entry("cp", 0.5, 0.9, "old"))])
    snapshot = snap.to_json()
    lesson = LongTermMemory(None, list(snap.entries), snap.n_writes)  # the lesson's own copy learns
    lesson.merge([MemoryEntry.from_json(_entry("stroke", 0.5, 0.9, "new"))])
    lesson.merge([MemoryEntry.from_json(_entry("cp", 0.5, 0.95, "better"))])  # improves the old cp
    got = new_entries(snapshot, lesson.to_json())
    assert [(e["kind"], e["shape"]) for e in got] == [("cp", "better"), ("stroke", "new")]
    assert all("stamp" not in e for e in got)
    assert new_entries(snapshot, snapshot) == []
    assert len(new_entries(None, lesson.to_json())) == 2  # from an empty memory: all of it


def test_update_reads_changes_and_writes_a_memory_file_once(tmp_path):
    """``LongTermMemory.update`` on a memory file as earlier versions wrote it (entries without a
    stamp): what the change returns is the new file, readable as before."""
    import json

    legacy = _entry("cp", 0.5, 0.9, "old")  # no "stamp": files of the first format version
    (tmp_path / "memory.json").write_text(json.dumps({"format": "shapeshaper-motor-memory", "version": 1,
                                                      "n_writes": 3, "entries": [legacy]}))
    seen = {}

    def change(current):
        seen["n"], seen["entries"] = current.n_writes, len(current)
        merged, _ = merge_wave(current.to_json(), [(0, [_entry("stroke", 0.5, 0.9, "new")])])
        return merged

    mem = LongTermMemory.update(tmp_path, change)
    assert seen == {"n": 3, "entries": 1}
    back = LongTermMemory.open(tmp_path)
    assert canonical(back.to_json()) == canonical(mem.to_json())
    assert back.n_writes == 4 and sorted(e.shape for e in back.entries) == ["new", "old"]
    assert not list(tmp_path.glob(".memory.json.*.tmp"))  # written atomically: no temporary file left
