"""Trace files: read, validate and write the JSON form of a :class:`~shapeshaper.shapes.trace.Trace`.

The file format::

    {"units": "mm" | "px",          # optional, default "mm"
     "rate_hz": 60,                 # optional: sampling rate of the points, Hz (> 0) or null
     "name": "S",                   # optional
     "strokes": [[[x, y], ...], ...]}

``"mm"`` traces have y up (as written on the paper); ``"px"`` traces are image coordinates with
v down. Every stroke needs at least 2 points of 2 finite numbers each; a file has at most
:data:`MAX_POINTS` points and :data:`~shapeshaper.atomic.MAX_INPUT_BYTES` bytes, and reading it
takes time proportional to its size. Anything else raises
:class:`~shapeshaper.errors.InvalidTraceError` with one line saying what is wrong and where.
Files are written atomically (temporary file + ``os.replace``).
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from shapeshaper.atomic import read_text, write_text
from shapeshaper.errors import InvalidTraceError
from shapeshaper.shapes.trace import UNITS, Trace

__all__ = ["load_trace", "save_trace", "trace_from_dict", "trace_to_dict", "trace_from_json", "trace_to_json",
           "MAX_COORD", "MAX_POINTS"]

MAX_COORD = 1.0e6
"""The largest coordinate a trace may have (1 km in mm, a million pixels): beyond it sizes and
timings overflow."""
MAX_POINTS = 200_000
"""The most points a trace file may have, over all its strokes (100 m of line at 0.5 mm): a
larger file is refused before its points are read one by one."""


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _finite(v: int | float) -> bool:
    """A finite number (an int too large for a float is not)."""
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


def _parse_strokes(raw: Any, where: str) -> tuple[np.ndarray, ...]:
    if not isinstance(raw, list):
        raise InvalidTraceError(f"{where}: 'strokes' must be a list of strokes, got {type(raw).__name__}")
    if not raw:
        raise InvalidTraceError(f"{where}: 'strokes' is empty (need at least one stroke)")
    n_points = sum(len(stroke) for stroke in raw if isinstance(stroke, list))
    if n_points > MAX_POINTS:
        raise InvalidTraceError(f"{where}: {n_points} points (at most {MAX_POINTS} in a trace)")
    strokes = []
    for k, stroke in enumerate(raw):
        if not isinstance(stroke, list):
            raise InvalidTraceError(f"{where}: stroke {k} must be a list of [x, y] points, got {type(stroke).__name__}")
        if len(stroke) < 2:
            raise InvalidTraceError(f"{where}: stroke {k} has {len(stroke)} point(s) (need at least 2)")
        for i, p in enumerate(stroke):
            if not isinstance(p, list) or len(p) != 2:
                raise InvalidTraceError(f"{where}: stroke {k} point {i} must be a pair [x, y], "
                                        f"got {json.dumps(p)[:40]}")
            for c in p:
                if not _is_number(c):
                    raise InvalidTraceError(f"{where}: stroke {k} point {i} has a non-number {json.dumps(c)[:40]}")
                if isinstance(c, int) and abs(c) > MAX_COORD:  # an int too large for a float
                    raise InvalidTraceError(f"{where}: stroke {k} point {i} is out of range "
                                            f"(|coordinates| <= {MAX_COORD:g})")
                if not math.isfinite(c):
                    raise InvalidTraceError(f"{where}: stroke {k} point {i} is not finite ({c})")
                if abs(c) > MAX_COORD:
                    raise InvalidTraceError(f"{where}: stroke {k} point {i} is out of range ({c:g}; "
                                            f"|coordinates| <= {MAX_COORD:g})")
        strokes.append(np.asarray(stroke, dtype=float))
    return tuple(strokes)


def trace_from_dict(obj: Any, *, where: str = "trace") -> Trace:
    """Validate a decoded JSON object and build a :class:`Trace`.

    Args:
        obj: the decoded JSON value.
        where: how to name the source in error messages (e.g. the file name).

    Raises:
        InvalidTraceError: on any problem, with one line naming it.
    """
    if not isinstance(obj, dict):
        raise InvalidTraceError(f"{where}: expected a JSON object with 'strokes', got {type(obj).__name__}")
    if "strokes" not in obj:
        raise InvalidTraceError(f"{where}: no 'strokes' key")
    units = obj.get("units", "mm")
    if units not in UNITS:
        raise InvalidTraceError(f"{where}: unknown units {units!r} (valid: {', '.join(UNITS)})")
    rate = obj.get("rate_hz")
    if rate is not None:
        if not _is_number(rate) or not _finite(rate) or rate <= 0:
            raise InvalidTraceError(f"{where}: 'rate_hz' must be a positive number or null, "
                                    f"got {json.dumps(rate)[:40]}")
        rate = float(rate)
    name = obj.get("name", "")
    if not isinstance(name, str):
        raise InvalidTraceError(f"{where}: 'name' must be a string, got {type(name).__name__}")
    strokes = _parse_strokes(obj["strokes"], where)
    return Trace(strokes=strokes, units=units, rate_hz=rate, name=name)


def trace_to_dict(trace: Trace) -> dict:
    """The JSON-able dict of a trace (the inverse of :func:`trace_from_dict`)."""
    out: dict[str, Any] = {"units": trace.units}
    if trace.rate_hz is not None:
        out["rate_hz"] = float(trace.rate_hz)
    if trace.name:
        out["name"] = trace.name
    out["strokes"] = [[[float(x), float(y)] for x, y in np.asarray(s, dtype=float)] for s in trace.strokes]
    return out


def _reject_constant(token: str) -> float:
    raise InvalidTraceError(f"non-number {token} in the file")


def trace_from_json(text: str, *, where: str = "trace") -> Trace:
    """Parse and validate the JSON text of a trace. Raises :class:`InvalidTraceError`."""
    try:
        obj = json.loads(text, parse_constant=_reject_constant)
    except InvalidTraceError as exc:
        raise InvalidTraceError(f"{where}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise InvalidTraceError(f"{where}: not JSON ({exc.msg} at line {exc.lineno} column {exc.colno})") from None
    except RecursionError:
        raise InvalidTraceError(f"{where}: not a trace (JSON nested too deeply)") from None
    return trace_from_dict(obj, where=where)


def trace_to_json(trace: Trace, *, indent: int | None = None) -> str:
    """The JSON text of a trace."""
    for k, s in enumerate(trace.strokes):
        if len(s) < 2 or not np.all(np.isfinite(s)):
            raise InvalidTraceError(f"trace: stroke {k} needs at least 2 finite points to be saved")
    if trace.units not in UNITS:
        raise InvalidTraceError(f"trace: unknown units {trace.units!r} (valid: {', '.join(UNITS)})")
    return json.dumps(trace_to_dict(trace), indent=indent)


def load_trace(path: str | os.PathLike) -> Trace:
    """Read and validate a trace file.

    Raises:
        InvalidTraceError: the file is missing, unreadable, not JSON, or not a valid trace.
    """
    p = Path(path)
    text = read_text(p, "JSON", InvalidTraceError)
    tr = trace_from_json(text, where=str(p))
    if not tr.name:
        tr = Trace(strokes=tr.strokes, units=tr.units, rate_hz=tr.rate_hz, name=p.stem)
    return tr


def save_trace(trace: Trace, path: str | os.PathLike, *, indent: int | None = None) -> Path:
    """Write a trace file atomically (temporary file in the same folder + ``os.replace``).

    Returns:
        The path written.
    """
    return write_text(path, trace_to_json(trace, indent=indent) + "\n")
