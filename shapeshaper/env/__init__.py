"""The drawing room as an environment: dm_env and Gymnasium interfaces with ink-based rewards.

``drawing_env(...)`` returns a :class:`dm_env.Environment` (dm_control style: ``env.physics``
with named access, ``env.task`` with ``initialize_episode`` / ``get_observation`` /
``get_reward``). The same environment is ``shapeshaper/Draw-v0`` in Gymnasium (optional
dependency): :func:`register_gym` registers it; it is also registered on import of this package
when gymnasium is already imported, so ``gymnasium.make("shapeshaper.env:shapeshaper/Draw-v0")``
works. Importing this package never imports gymnasium.
"""

from __future__ import annotations

import sys

from shapeshaper.env.dm import DrawingEnv, drawing_env
from shapeshaper.env.replay import ReplayResult, replay
from shapeshaper.env.task import CONTROL_MODES, OBSERVATION_OPTIONS, DrawTask, EnvConfig, InkProgress

__all__ = [
    "GYM_ID",
    "drawing_env",
    "DrawingEnv",
    "DrawTask",
    "EnvConfig",
    "InkProgress",
    "CONTROL_MODES",
    "OBSERVATION_OPTIONS",
    "replay",
    "ReplayResult",
    "register_gym",
]

GYM_ID = "shapeshaper/Draw-v0"
"""Gymnasium id of the drawing environment."""


def register_gym() -> str:
    """Register :data:`GYM_ID` with gymnasium (idempotent); returns the id.

    Raises:
        UserError: gymnasium is not installed.
    """
    try:
        import gymnasium
    except ImportError as e:  # pragma: no cover - depends on the install
        from shapeshaper.errors import UserError

        raise UserError("the Gymnasium interface needs gymnasium: pip install 'shapeshaper[gym]'") from e
    if GYM_ID not in gymnasium.registry:
        gymnasium.register(id=GYM_ID, entry_point="shapeshaper.env.gym:DrawEnv")
    return GYM_ID


if "gymnasium" in sys.modules:  # registered for gymnasium.make("shapeshaper.env:shapeshaper/Draw-v0")
    register_gym()
