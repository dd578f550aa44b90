"""Exception hierarchy.

Every error raised on purpose by shapeshaper derives from :class:`ShapeshaperError`.

- :class:`UserError` (and its subclasses) are raised by the readers of what a user gives (files,
  options, names): the user asked for something invalid.
- Library code raises *domain errors*, named for what failed: :class:`InvalidArgumentError`
  (an argument outside its domain; the message names the valid range), :class:`ShapeAnalysisError`,
  :class:`CalibrationError`, :class:`ModelError`, :class:`SimulationError`.

The CLI prints a :class:`UserError`, an :class:`InvalidArgumentError` or a
:class:`CalibrationError` on one line and exits with code 2, without a traceback; other
:class:`ShapeshaperError` exit with code 1.
"""

from __future__ import annotations

__all__ = [
    "ShapeshaperError",
    "UserError",
    "InvalidTraceError",
    "UnknownNameError",
    "InvalidArgumentError",
    "ShapeAnalysisError",
    "CalibrationError",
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


class InvalidArgumentError(ShapeshaperError, ValueError):
    """A library function was given an argument outside its domain (shape, range, finiteness).

    Also a :class:`ValueError`, so numeric callers may catch it as one. CLI exit code 2 when it
    stems from a user's option."""

    exit_code = 2


class ShapeAnalysisError(InvalidArgumentError):
    """Catastrophe-theory analysis cannot run on the given strokes (too few points, non-finite)."""


class CalibrationError(ShapeshaperError):
    """The stereo (DLT) calibration cannot be fitted or used (degenerate or too few points). CLI exit
    code 2: the babbling the user asked for (``--poses``) or the calibration file they gave is at fault."""

    exit_code = 2


class ModelError(ShapeshaperError):
    """The robot or scene model could not be built or loaded."""


class SimulationError(ShapeshaperError):
    """The physics simulation failed (e.g. diverged: MuJoCo's BADQACC warning)."""


class Interrupted(ShapeshaperError):
    """The user stopped a command (Ctrl-C); the message says what was kept. CLI exit code 130."""

    exit_code = 130
