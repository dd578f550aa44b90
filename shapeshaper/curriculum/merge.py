"""A wave's new long-term memory, merged deterministically.

Every lesson of a wave starts from the same memory snapshot (the one the previous waves left) and
learns into its own copy. What it learned is the list of entries its writes stamped
(:func:`new_entries`: new associations and improved ones, in the order of the lesson's memory).
:func:`merge_wave` merges those lists into the snapshot in plan order, one write stamp per lesson,
with the memory's own rule (:meth:`LongTermMemory.merge`: a better or equal score replaces the
same association): the result depends on the plan, its seeds and the snapshot
only, never on how many workers ran the lessons or in which order they finished.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence

from shapeshaper.learning.memory import LongTermMemory, MemoryEntry

__all__ = ["new_entries", "merge_wave", "memory_from_json", "canonical"]


def canonical(doc) -> str:
    """One JSON string per document (sorted keys): equal strings, equal memories bit for bit."""
    return json.dumps(doc, sort_keys=True, allow_nan=False)


def memory_from_json(doc: dict | None) -> LongTermMemory:
    """A memory in RAM from its file's JSON document (None: empty)."""
    if not doc:
        return LongTermMemory(None)
    return LongTermMemory(None, [MemoryEntry.from_json(e) for e in doc.get("entries", [])],
                          int(doc.get("n_writes", 0)))


def new_entries(snapshot: dict | None, final: dict) -> list[dict]:
    """The entries (JSON) of memory document ``final`` that a lesson started from ``snapshot``
    added or improved, in ``final``'s order, without their write stamps (the merge gives them new
    ones). They are the entries stamped after the snapshot's last write: every write of the
    lesson's memory stamps what it adds or improves with its own, later, count."""
    n = int((snapshot or {}).get("n_writes", 0))
    return [{k: v for k, v in e.items() if k != "stamp"} for e in final.get("entries", [])
            if int(e.get("stamp", 0)) > n]


def merge_wave(snapshot: dict | None, learned: Iterable[tuple[int, Sequence[dict]]]) -> tuple[LongTermMemory, int]:
    """The memory after a wave: ``snapshot`` (a memory file's JSON, None: empty) with each
    lesson's new entries merged in, in plan order whatever the order ``learned`` gives them in.

    Args:
        snapshot: the memory the wave started from.
        learned: ``(plan index, new entries)`` per lesson that ended well (the others are left out).

    Returns:
        (the merged memory in RAM, associations added or improved).
    """
    memory = memory_from_json(snapshot)
    changed = 0
    for _, entries in sorted(learned, key=lambda t: t[0]):
        if entries:
            changed += memory.merge([MemoryEntry.from_json(e) for e in entries])
    return memory, changed
