"""Exception hierarchy.

Every error raised on purpose by shapeshaper derives from :class:`ShapeshaperError`.
:class:`UserError` (and its subclasses) mean the user asked for something invalid: the CLI
prints its message on one line and exits with code 2, without a traceback.
"""

from __future__ import annotations

__all__ = [
    "ShapeshaperError",
    "UserError",
    "InvalidTraceError",
    "UnknownNameError",
    "ModelError",
    "SimulationError",
    "Interrupted",
]


class ShapeshaperError(Exception):
    """Base class of all shapeshaper errors."""


class UserError(ShapeshaperError):
    """Invalid input from the user (bad file, bad option value). CLI exit code 2."""

    exit_code = 2


class InvalidTraceError(UserError):
    """A trace (or SVG) file that cannot be read as strokes of 2-D points."""


class UnknownNameError(UserError):
    """A name that is not one of the valid choices; the message lists the closest ones."""

    def __init__(self, kind: str, name: str, choices: list[str] | tuple[str, ...]):
        import difflib

        close = difflib.get_close_matches(name, list(choices), n=3, cutoff=0.4)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        valid = ", ".join(sorted(choices))
        super().__init__(f"unknown {kind} {name!r}{hint} (valid: {valid})")
        self.name = name
        self.choices = tuple(choices)


class ModelError(ShapeshaperError):
    """The robot or scene model could not be built or loaded."""


class SimulationError(ShapeshaperError):
    """The physics simulation failed (e.g. diverged: MuJoCo's BADQACC warning)."""


class Interrupted(ShapeshaperError):
    """The user stopped a command (Ctrl-C); the message says what was kept. CLI exit code 130."""

    exit_code = 130
