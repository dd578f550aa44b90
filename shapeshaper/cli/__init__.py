"""The ``shapeshaper`` command line.

Each subcommand lives in its own module of this package and registers itself on :data:`app`
through a ``register(app)`` function; :data:`COMMAND_MODULES` lists them in help order.
A :class:`~shapeshaper.errors.UserError` or :class:`~shapeshaper.errors.InvalidArgumentError`
anywhere below exits with code 2 and one line; any other detected failure (e.g. a
:class:`~shapeshaper.errors.SimulationError`: MuJoCo's BADQACC) with code 1 and one line; Ctrl-C
with code 130 and one line saying what was kept (:class:`~shapeshaper.errors.Interrupted`, raised
by a command that knows; files are always written atomically, so nothing is half-written).
"""

from __future__ import annotations

import importlib
import sys

import typer

from shapeshaper.errors import CalibrationError, Interrupted, InvalidArgumentError, ShapeshaperError, UserError

__all__ = ["app", "main", "entry", "exit_process", "COMMAND_MODULES"]

COMMAND_MODULES: tuple[str, ...] = ("shapes", "render", "analyze", "compare", "calibrate", "demo", "teach",
                                    "curriculum", "bench")

app = typer.Typer(
    name="shapeshaper",
    help="A simulated iCub that learns to draw shapes by watching a teacher.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    # Help texts are plain: option syntax such as `lasa:NAME[/K]` is not Rich markup.
    rich_markup_mode=None,
)


@app.callback()
def _root() -> None:
    """A simulated iCub that learns to draw shapes by watching a teacher (Mohan et al. 2011)."""


for _name in COMMAND_MODULES:
    importlib.import_module(f"{__name__}.{_name}").register(app)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the process exit code (0 ok, 1 simulation failure, 2 user error,
    130 interrupted)."""
    try:
        rv = app(args=argv, standalone_mode=False)
    except (UserError, InvalidArgumentError, CalibrationError) as exc:
        print(f"shapeshaper: error: {exc}", file=sys.stderr)
        return 2
    except Interrupted as exc:
        print(f"shapeshaper: interrupted: {exc}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print(f"shapeshaper: interrupted: {_NOTHING_HALF_WRITTEN}", file=sys.stderr)
        return 130
    except ShapeshaperError as exc:  # detected and explained (e.g. the simulation diverged)
        print(f"shapeshaper: {exc.__class__.__name__}: {exc}", file=sys.stderr)
        return 1
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        print("shapeshaper: aborted", file=sys.stderr)
        return 130
    except Exception as exc:  # click usage errors (typer vendors its own click)
        if _is_click_error(exc):
            msg = exc.format_message() if hasattr(exc, "format_message") else str(exc)
            print(f"shapeshaper: error: {msg}", file=sys.stderr)
            return 2 if _is_usage_error(exc) else int(getattr(exc, "exit_code", 1) or 1)
        raise
    if rv == 130:  # typer turns a Ctrl-C it catches into exit code 130
        print(f"shapeshaper: interrupted: {_NOTHING_HALF_WRITTEN}", file=sys.stderr)
        return 130
    return int(rv) if isinstance(rv, int) and not isinstance(rv, bool) else 0


_NOTHING_HALF_WRITTEN = "nothing half-written (every file is written atomically)"


def entry() -> int:
    """The installed command's (and ``python -m shapeshaper``'s) entry point: :func:`main`, then
    the process ends with its exit code (:func:`exit_process`). After a reported Ctrl-C, SIGINT is
    ignored for the exit, so that a signal still pending (or a second Ctrl-C) cannot end the
    process by the signal instead of its exit code 130."""
    import signal

    try:
        rv = main()
    except KeyboardInterrupt:  # between the report and the return
        rv = 130
    if rv == 130:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    return exit_process(rv)


def exit_process(code: int) -> int:
    """End the process with ``code``, skipping the interpreter's teardown where nothing needs it.

    By the time a command returns, what it wrote is on disk (files atomically, a recording
    flushed and closed). What the interpreter's own exit would still do is tear down numba's LLVM
    and MuJoCo's GL context: ~0.3 s of the ~3.5 s of a cached ``teach --shape S`` (see
    docs/benchmarks.md). So the ``atexit`` handlers run (coverage, rerun), the standard streams and
    logging are flushed, and the process ends by ``os._exit``. Under a profiler or a tracer
    (``python -m cProfile``, a debugger), which report after the program, it returns ``code``
    for the normal exit instead."""
    if sys.getprofile() is not None or sys.gettrace() is not None:
        return code
    import atexit
    import logging
    import os

    atexit._run_exitfuncs()
    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe (`| head`) or stream: nothing left to say
            pass
    os._exit(code)


def _click_exception_modules() -> list:
    """The ``exceptions`` modules of click itself (if installed) and of the copy typer vendors."""
    mods = []
    try:
        import click.exceptions as ce

        mods.append(ce)
    except ImportError:  # a typer that vendors click needs no click installed
        pass
    try:
        from typer._click import exceptions as tce  # typer >= 0.20 vendors click
    except ImportError:  # pragma: no cover
        pass
    else:
        mods.append(tce)
    return mods


def _is_click_error(exc: BaseException) -> bool:
    """A click exception, from click itself or from the copy typer vendors."""
    return any(isinstance(exc, m.ClickException) for m in _click_exception_modules())


def _is_usage_error(exc: BaseException) -> bool:
    return any(isinstance(exc, m.UsageError) for m in _click_exception_modules())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(entry())
