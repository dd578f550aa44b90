"""A rerun stream with the lesson's clock: the base every part of a lesson recording logs through.

:class:`TimelineLog` sets the timelines of the next logs (:meth:`TimelineLog._at`), places each
stage's items on ``lesson_time`` one after the other (:meth:`TimelineLog._advance`), and counts
the wall time spent logging (:func:`timed`).
"""

from __future__ import annotations

import functools
import time

import rerun as rr

from shapeshaper.inspect.schema import STAGE_GAP_S

__all__ = ["TimelineLog", "timed"]


def timed(fn):
    """Add the wall time of a logging method to ``self.seconds``."""

    @functools.wraps(fn)
    def wrapper(self, *a, **kw):
        t0 = time.perf_counter()
        try:
            return fn(self, *a, **kw)
        finally:
            self.seconds += time.perf_counter() - t0

    return wrapper


class TimelineLog:
    """Logs into one rerun recording stream, on the lesson's timelines.

    Args:
        rec: the stream (created by the caller).

    Attributes:
        rec: the stream.
        seconds: wall time spent logging, s.
    """

    def __init__(self, rec: rr.RecordingStream):
        self.rec = rec
        self._kind: str | None = None  # the stage being logged on lesson_time, its cursor and end
        self._cursor = 0.0
        self._stage_end = 0.0
        self.seconds = 0.0

    def _at(self, **times) -> None:
        """Make the following logs carry exactly these timelines (durations in s)."""
        self.rec.reset_time()
        for name, value in times.items():
            if name in ("mental_time", "physics_time", "lesson_time"):
                self.rec.set_time(name, duration=float(value))
            else:
                self.rec.set_time(name, sequence=int(value))

    def _advance(self, kind: str, dt: float) -> float:
        """The ``lesson_time`` (s) of the next item of stage ``kind``: ``dt`` after the previous item
        of the same stage, or :data:`~shapeshaper.inspect.schema.STAGE_GAP_S` after the end of the
        previous stage."""
        if kind != self._kind:
            self._kind = kind
            self._cursor = self._stage_end + (STAGE_GAP_S if self._stage_end > 0 else 0.0)
        else:
            self._cursor += dt
        self._stage_end = max(self._stage_end, self._cursor)
        return self._cursor

    def _extend_to(self, t_lesson: float) -> None:
        """The current stage lasts at least until ``lesson_time`` ``t_lesson`` (s)."""
        self._cursor = self._stage_end = max(self._stage_end, float(t_lesson))

    def _log(self, path: str, *archetypes, static: bool = False) -> None:
        self.rec.log(path, *archetypes, static=static)
