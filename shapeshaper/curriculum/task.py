"""What one worker does: one lesson in a home folder of its own, or the eyes' calibration.

Both functions take everything they need as arguments (the calibration file's bytes, the memory
snapshot as JSON) and give everything back as their result (plain JSON-able dicts and bytes): they
share no file with the coordinator or with each other, so that they run the same in-process, in a
local Ray worker or on another machine of a Ray cluster.
"""

from __future__ import annotations

import os
import socket
import tempfile
import time
import traceback
from pathlib import Path

__all__ = ["run_lesson", "calibrate_home", "worker_name", "ink_vs_demonstration_mm", "limit_threads"]


def worker_name() -> str:
    """``host:pid`` of the process running this."""
    return f"{socket.gethostname()}:{os.getpid()}"


def calibrate_home(calibration: bytes | None) -> dict:
    """The eyes' calibration file: ``calibration`` if it is a valid cache for this robot, else a
    new one learned by babbling. Returns ``status`` ``"done"`` with ``calibration`` (the file's
    bytes) and ``cached``, or ``status`` ``"failed"`` with ``error`` (one line)."""
    from shapeshaper.errors import ShapeshaperError
    from shapeshaper.home import CALIBRATION_FILE
    from shapeshaper.lesson.calibrate import get_calibration

    with tempfile.TemporaryDirectory(prefix="shapeshaper-calib-") as tmp:
        path = Path(tmp) / CALIBRATION_FILE
        if calibration is not None:
            path.write_bytes(calibration)
        try:
            _, cached = get_calibration(tmp)
        except ShapeshaperError as exc:
            return {"status": "failed", "error": f"{exc.__class__.__name__}: {exc}", "worker": worker_name()}
        return {"status": "done", "calibration": path.read_bytes(), "cached": bool(cached), "worker": worker_name()}


def ink_vs_demonstration_mm(summary, spec) -> float | None:
    """The two-way mean distance between the ink and the demonstration as placed on the paper,
    mm (simulator truth: evaluation only; None for a lesson that did not draw)."""
    import math

    import numpy as np

    from shapeshaper.lesson.draw import INK_DETAIL_MM, ink_trace_mm
    from shapeshaper.lesson.teach import resolve_shape
    from shapeshaper.metrics import centreline, two_way_mm

    if summary.real is None or summary.demonstration is None:
        return None
    pl = summary.demonstration.placement
    shape = resolve_shape(spec.shape, text=spec.text, shape_file=spec.shape_file)
    demo = [np.asarray(s, float) * pl.scale for s in shape.trace.strokes]
    ink = [centreline(np.asarray(s, float) * pl.scale, INK_DETAIL_MM)
           for s in ink_trace_mm(summary.real.ink_strokes_world, pl) if len(s) >= 2]
    mean, _ = two_way_mm(demo, ink)
    return round(mean, 3) if math.isfinite(mean) else None


def limit_threads(n: int | None) -> None:
    """Run numba's parallel loops (the batched mental simulations) on at most ``n`` threads in this
    process (None: leave them as they are). The results do not depend on it: every candidate is
    simulated on its own."""
    if n is None:
        return
    import numba

    numba.set_num_threads(max(1, min(int(n), int(getattr(numba.config, "NUMBA_NUM_THREADS", n)))))


def run_lesson(spec: dict, calibration: bytes | None, memory: dict | None, options: dict) -> dict:
    """One lesson of a curriculum (:class:`~shapeshaper.curriculum.plan.LessonSpec` as JSON) in a
    fresh home folder holding ``calibration`` (the file's bytes) and the memory snapshot
    ``memory`` (a memory file's JSON; None: empty).

    Args:
        options: ``mental_only`` (bool), ``rrd`` (bool: also record the lesson), ``threads`` (the
            threads of the lesson's parallel loops, :func:`limit_threads`; None: numba's default).

    Returns:
        ``status`` ``"done"`` with ``summary`` (what ``teach --json`` prints), ``new_entries`` (what
        the lesson added to or improved in the memory, :func:`~shapeshaper.curriculum.merge.new_entries`),
        ``ink_demo_mean_mm``, ``rrd`` (the recording's bytes or None); or ``status`` ``"failed"``
        with ``error`` (one line). Both with ``worker`` and ``wall_s``.
    """
    from shapeshaper.atomic import write_json
    from shapeshaper.curriculum.merge import new_entries
    from shapeshaper.curriculum.plan import LessonSpec
    from shapeshaper.home import CALIBRATION_FILE
    from shapeshaper.learning.memory import MEMORY_FILE, LongTermMemory
    from shapeshaper.lesson.teach import teach

    t0 = time.perf_counter()
    limit_threads(options.get("threads"))
    s = LessonSpec.from_json(spec)
    out: dict = {"key": s.key, "worker": worker_name()}
    with tempfile.TemporaryDirectory(prefix="shapeshaper-lesson-") as tmp:
        home = Path(tmp) / "home"
        home.mkdir()
        if calibration is not None:
            (home / CALIBRATION_FILE).write_bytes(calibration)
        if memory:
            write_json(home / MEMORY_FILE, memory)
        rrd_path = Path(tmp) / "lesson.rrd" if options.get("rrd") else None
        try:
            from shapeshaper.inspect import LessonObserver, cli_recording, record_lesson

            with cli_recording(rrd_path) as recording:
                observer = None if recording is None else LessonObserver(recording)
                summary = teach(s.shape, text=s.text, shape_file=s.shape_file, home=home, seed=s.seed,
                                scale=s.scale, size_mm=s.size_mm, mental_only=bool(options.get("mental_only")),
                                on_step=None if recording is None else recording.on_step, observer=observer)
                if recording is not None:
                    record_lesson(recording, summary, observer=observer)
            final = LongTermMemory.open(home).to_json()
            doc = summary.to_json()
            doc["memory"]["path"] = MEMORY_FILE  # the lesson's own copy is gone: name the file only
            out.update(status="done", summary=doc, new_entries=new_entries(memory, final),
                       ink_demo_mean_mm=ink_vs_demonstration_mm(summary, s),
                       rrd=rrd_path.read_bytes() if rrd_path is not None and rrd_path.is_file() else None)
        except Exception as exc:  # the lesson failed; the curriculum goes on
            from shapeshaper.errors import ShapeshaperError

            line = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
            kind = "" if isinstance(exc, ShapeshaperError) else f"{exc.__class__.__name__}: "
            out.update(status="failed", error=(kind + line) or exc.__class__.__name__)
            if not isinstance(exc, ShapeshaperError):
                out["traceback"] = traceback.format_exc(limit=8)
    out["wall_s"] = round(time.perf_counter() - t0, 3)
    return out
