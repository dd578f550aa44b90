"""The robot's home folder: where what it learns (calibration, long-term memory) is kept.

Resolved as ``--home DIR`` if given, else ``$SHAPESHAPER_HOME``, else the user data folder
(``$XDG_DATA_HOME/shapeshaper``, default ``~/.local/share/shapeshaper``). Everything written there
is written atomically (:mod:`shapeshaper.atomic`). Ground floor: every stage that keeps something
there (the eyes' calibration, long-term memory) may use it.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from shapeshaper.errors import UserError

__all__ = ["resolve_home", "ensure_writable", "CALIBRATION_FILE"]

CALIBRATION_FILE = "calibration.json"
"""The eyes' calibration, a file of the home folder."""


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


def ensure_writable(folder: str | os.PathLike, reserve_bytes: int = 1 << 20, *, what: str = "folder") -> Path:
    """Check, before any work, that ``folder`` takes a file of ``reserve_bytes``: write, fsync and
    delete one (a permission check alone misses a full disk or a read-only mount).

    Raises:
        UserError: the folder cannot be created or written (naming it and why).
    """
    p = Path(folder)
    try:
        p.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".write-probe.", suffix=".tmp", dir=p)
    except OSError as exc:
        raise UserError(f"{what} {p} is not writable: {exc.strerror}") from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            block = b"\0" * min(reserve_bytes, 1 << 16)
            left = reserve_bytes
            while left > 0:
                fh.write(block[: min(left, len(block))])
                left -= len(block)
            fh.flush()
            os.fsync(fh.fileno())
    except OSError as exc:
        raise UserError(f"{what} {p} is not writable: {exc.strerror}") from exc
    finally:
        Path(tmp).unlink(missing_ok=True)
    return p

