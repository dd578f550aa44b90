"""Recording files: a lesson recording that writes an ``.rrd`` file, and the commands' ``--rrd`` / ``--spawn``.

:func:`open_recording` makes a :class:`~shapeshaper.inspect.LessonRecording` on a stream that
writes a rerun ``.rrd`` file atomically (a temporary file beside it, moved in place on
``close()``; dropped on ``abort()``) and, with ``spawn``, also streams to a viewer it starts.
:func:`cli_recording` turns a command's options into one. Both check what the user gave (the
file's name and folder, ``--spawn`` without ``--rrd``) and raise
:class:`~shapeshaper.errors.UserError` (the CLI prints it on one line, exit code 2).
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from pathlib import Path

import rerun as rr
import rerun.blueprint as rrb

from shapeshaper.errors import UserError
from shapeshaper.inspect.recording import LessonRecording
from shapeshaper.inspect.schema import APPLICATION_ID, default_blueprint

__all__ = ["FileRecording", "open_recording", "cli_recording", "has_display"]


def has_display() -> bool:
    """A display is available to open a viewer (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class FileRecording(LessonRecording):
    """A :class:`LessonRecording` that owns its file: written to a temporary path, moved in place
    on :meth:`close` (or at the end of a ``with`` block without an error), removed on :meth:`abort`.

    Args:
        rec: the stream, writing to ``tmp``.
        path: where the recording goes.
        tmp: the temporary file the stream writes.
        **kw: as for :class:`LessonRecording`.
    """

    def __init__(self, rec: rr.RecordingStream, path: Path, tmp: str, **kw):
        super().__init__(rec, **kw)
        self.path = path
        self._tmp = tmp
        self._closed = False

    def close(self) -> Path:
        """Flush the stream and move the recording to its path; returns the path."""
        if self._closed:
            return self.path
        self._closed = True
        self._flush_execution()
        self.rec.flush()
        self.rec.disconnect()
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(self._tmp, 0o666 & ~mask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(self._tmp, self.path)
        return self.path

    def abort(self) -> None:
        """Discard the recording (an error happened)."""
        if self._closed:
            return
        self._closed = True
        try:
            self.rec.disconnect()
        finally:
            if os.path.exists(self._tmp):
                os.unlink(self._tmp)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, *exc):
        if exc_type is None:
            self.close()
        else:
            self.abort()


def open_recording(path, *, spawn: bool = False, recording_id: str | None = None,
                   blueprint: rrb.Blueprint | None = None, **kw) -> FileRecording:
    """A :class:`LessonRecording` writing a rerun ``.rrd`` file at ``path`` (atomically, on
    ``close()`` or at the end of a ``with`` block), with :func:`default_blueprint`.

    Args:
        path: the file (must end in ``.rrd``; its folder is made if missing).
        spawn: also stream to a rerun viewer it starts (only where a display exists; ignored
            otherwise - check :func:`has_display`).
        recording_id: rerun recording id (default: the file's stem).
        blueprint: the viewer's layout (default :func:`default_blueprint`).
        **kw: as for :class:`LessonRecording` (``live`` defaults to whether a viewer was started).

    Raises:
        UserError: the name does not end in ``.rrd``, or the file cannot be written there.
    """
    path = Path(path)
    if path.suffix != ".rrd":
        raise UserError(f"a rerun recording file must end in .rrd, got {path}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
    except OSError as exc:
        raise UserError(f"cannot write the recording {path}: {exc.strerror}") from exc
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id or path.stem, send_properties=True)
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    bp = blueprint or default_blueprint()
    if spawn and has_display():
        rec.spawn(connect=False)
        rec.set_sinks(rr.FileSink(tmp), rr.GrpcSink(), default_blueprint=bp)
    else:
        rec.save(tmp, default_blueprint=bp)
    kw.setdefault("live", bool(spawn and has_display()))
    return FileRecording(rec, path, tmp, **kw)


def cli_recording(rrd, spawn: bool = False):
    """The recording of a command's ``--rrd FILE`` / ``--spawn`` options, as a context manager:
    ``with cli_recording(rrd, spawn) as rec:`` gives None without ``--rrd``, else a
    :class:`LessonRecording` written when the block ends (dropped if it raises). ``--spawn``
    without a display is noted on stderr (the file is still written).

    Raises:
        UserError: ``--spawn`` without ``--rrd``; a bad ``--rrd`` file (see :func:`open_recording`).
    """
    if rrd is None:
        if spawn:
            raise UserError("--spawn needs --rrd FILE")
        return contextlib.nullcontext()
    if spawn and not has_display():
        print("--spawn: no display here; open the recording later with `rerun FILE`", file=sys.stderr)
    return open_recording(rrd, spawn=spawn)
