"""The robot's home folder: where what it learns (calibration, long-term memory) is kept.

Resolved as ``--home DIR`` if given, else ``$SHAPESHAPER_HOME``, else the user data folder
(``$XDG_DATA_HOME/shapeshaper``, default ``~/.local/share/shapeshaper``). Everything written there
is written atomically (a temporary file in the same folder, then ``os.replace``).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from shapeshaper.errors import UserError

__all__ = ["resolve_home", "atomic_write_text", "atomic_write_json", "CALIBRATION_FILE"]

CALIBRATION_FILE = "calibration.json"


def resolve_home(home: str | os.PathLike | None = None, *, create: bool = True) -> Path:
    """The home folder (created if needed); a clear :class:`UserError` if it cannot be used."""
    if home is not None:
        path = Path(home).expanduser()
    elif os.environ.get("SHAPESHAPER_HOME"):
        path = Path(os.environ["SHAPESHAPER_HOME"]).expanduser()
    else:
        base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
        path = Path(base) / "shapeshaper"
    if path.exists() and not path.is_dir():
        raise UserError(f"home folder {path} is a file, not a folder")
    if create:
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot create home folder {path}: {exc.strerror}") from exc
        if not os.access(path, os.W_OK):
            raise UserError(f"home folder {path} is not writable")
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically; a crash leaves the old file or the new, never half."""
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    except OSError as exc:
        raise UserError(f"cannot write {p}: {exc.strerror}") from exc
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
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


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_json(path: str | os.PathLike, obj) -> Path:
    """:func:`atomic_write_text` of ``obj`` as indented JSON (no NaN allowed)."""
    return atomic_write_text(path, json.dumps(obj, indent=1, allow_nan=False) + "\n")
