"""Files written atomically, and user files read with one-line errors.

Every file shapeshaper writes (calibration, memory, traces, pictures, the mesh cache) goes through
:func:`write_bytes`: a temporary file in the same folder, flushed to disk, given the usual mode,
then renamed over the target — a crash leaves the old file or the new one, never half of either.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from shapeshaper.errors import UserError

__all__ = ["write_bytes", "write_text", "write_json", "read_text", "MAX_INPUT_BYTES"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (parents created); UserError if it cannot be written."""
    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise UserError(f"cannot write {p}: {exc.strerror}") from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, p)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise UserError(f"cannot write {p}: {exc.strerror}") from exc
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def write_text(path: str | os.PathLike, text: str) -> Path:
    """:func:`write_bytes` of UTF-8 text."""
    return write_bytes(path, text.encode("utf-8"))


def write_json(path: str | os.PathLike, obj, *, indent: int | None = 1) -> Path:
    """:func:`write_text` of ``obj`` as JSON (NaN refused), with a final newline."""
    return write_text(path, json.dumps(obj, indent=indent, allow_nan=False) + "\n")


MAX_INPUT_BYTES = 16 * 2**20
"""The largest file a user may give (a trace, an SVG drawing, a plan), bytes: no drawing a robot
draws on an A3 sheet needs more, and a larger (or endless, e.g. ``/dev/zero``) file is refused
before it is parsed."""


def read_text(path: str | os.PathLike, what: str, error: type[UserError] = UserError, *,
              max_bytes: int = MAX_INPUT_BYTES) -> str:
    """The UTF-8 text of a user's file; ``error`` with one line naming the problem otherwise.

    At most ``max_bytes`` are read: a longer file (or a device that never ends) is refused.

    Args:
        what: what the file should be, for the message (e.g. ``"a trace file"``).
        max_bytes: the largest file accepted, bytes.
    """
    p = Path(path)
    try:
        with open(p, "rb") as f:
            data = f.read(max_bytes + 1)
    except FileNotFoundError:
        raise error(f"{p}: no such file") from None
    except IsADirectoryError:
        raise error(f"{p}: is a directory, not {what}") from None
    except OSError as exc:
        raise error(f"{p}: cannot read ({exc.strerror})") from None
    if len(data) > max_bytes:
        raise error(f"{p}: larger than {max_bytes / 2**20:g} MiB, the most a shape file may be")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise error(f"{p}: not {what} (not UTF-8 text)") from None
