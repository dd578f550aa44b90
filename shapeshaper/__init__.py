"""shapeshaper: a simulated iCub that learns to draw shapes by watching a teacher.

Reproduces Mohan et al., "Teaching a humanoid robot to draw 'Shapes'" (Autonomous Robots, 2011)
in MuJoCo. See the README for the architecture; each subpackage is one stage of the loop.
"""

from __future__ import annotations

import os as _os

# Headless rendering: MuJoCo reads MUJOCO_GL when it is first imported, so this must run first.
if "MUJOCO_GL" not in _os.environ and not _os.environ.get("DISPLAY"):
    _os.environ["MUJOCO_GL"] = "egl"
if _os.environ.get("MUJOCO_GL") == "egl":
    _os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from shapeshaper.errors import (  # noqa: E402
    InvalidTraceError,
    ModelError,
    ShapeshaperError,
    SimulationError,
    UnknownNameError,
    UserError,
)

__version__ = "0.1.0"


_LAZY = {
    "load_model": ("shapeshaper.world.model", "load_model"),
    "DrawingRoom": ("shapeshaper.world.room", "DrawingRoom"),
    "get_shape": ("shapeshaper.shapes", "get_shape"),
    "analyze": ("shapeshaper.ct", "analyze"),
    "score": ("shapeshaper.ct", "score"),
    "calibrate": ("shapeshaper.lesson.calibrate", "calibrate"),
    "observe": ("shapeshaper.lesson.observe", "observe"),
    "record_demonstration": ("shapeshaper.lesson.demonstration", "record_demonstration"),
    "teach": ("shapeshaper.lesson.teach", "teach"),
    "BodyChoice": ("shapeshaper.world.bodies", "BodyChoice"),
    "drawing_env": ("shapeshaper.env", "drawing_env"),
}
"""The public API, imported on first use: importing the package (e.g. for the CLI or the pure-numpy
shape analysis) does not load MuJoCo until the drawing room is asked for."""


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'shapeshaper' has no attribute {name!r}")


__all__ = [
    *_LAZY,
    "ShapeshaperError",
    "UserError",
    "InvalidTraceError",
    "UnknownNameError",
    "ModelError",
    "SimulationError",
    "__version__",
]
