"""The ``shapeshaper`` command line.

Each subcommand lives in its own module of this package and registers itself on :data:`app`
through a ``register(app)`` function; :data:`COMMAND_MODULES` lists them in help order.
A :class:`~shapeshaper.errors.UserError` anywhere below exits with code 2 and one line.
"""

from __future__ import annotations

import importlib
import sys

import typer

from shapeshaper.errors import UserError

__all__ = ["app", "main", "COMMAND_MODULES"]

COMMAND_MODULES: tuple[str, ...] = ("shapes", "render", "analyze", "calibrate", "demo", "teach", "bench")

app = typer.Typer(
    name="shapeshaper",
    help="A simulated iCub that learns to draw shapes by watching a teacher.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _root() -> None:
    """A simulated iCub that learns to draw shapes by watching a teacher (Mohan et al. 2011)."""


for _name in COMMAND_MODULES:
    try:
        _module = importlib.import_module(f"{__name__}.{_name}")
    except ModuleNotFoundError as exc:  # a command whose module is not written yet
        if exc.name != f"{__name__}.{_name}":
            raise
        continue
    _module.register(app)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the process exit code (0 ok, 2 user error)."""
    try:
        app(args=argv, standalone_mode=False)
    except UserError as exc:
        print(f"shapeshaper: error: {exc}", file=sys.stderr)
        return 2
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        print("shapeshaper: aborted", file=sys.stderr)
        return 130
    except Exception as exc:  # click usage errors
        import click

        if isinstance(exc, click.exceptions.UsageError):
            print(f"shapeshaper: error: {exc.format_message()}", file=sys.stderr)
            return 2
        if isinstance(exc, click.exceptions.ClickException):
            print(f"shapeshaper: error: {exc.format_message()}", file=sys.stderr)
            return exc.exit_code
        raise
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
