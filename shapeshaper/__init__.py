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


def __getattr__(name: str):
    # Lazy: importing the package (e.g. for the CLI or the pure-numpy shape analysis) does not
    # load MuJoCo until the drawing room is asked for.
    if name == "load_model":
        from shapeshaper.world.model import load_model

        return load_model
    raise AttributeError(f"module 'shapeshaper' has no attribute {name!r}")

__all__ = [
    "load_model",
    "ShapeshaperError",
    "UserError",
    "InvalidTraceError",
    "UnknownNameError",
    "ModelError",
    "SimulationError",
    "__version__",
]
