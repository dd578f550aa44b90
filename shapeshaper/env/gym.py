"""The drawing environment as a :class:`gymnasium.Env` (``shapeshaper/Draw-v0``).

Needs the optional ``gymnasium`` package. :class:`DrawEnv` wraps :class:`~shapeshaper.env.DrawingEnv`
(the same room, teacher, task and scoring): a ``Dict`` observation space of ``Box`` es mirroring
the dm_env specs, a ``Box`` action space (joint targets or tip displacement, then the done flag),
``terminated`` when the robot signals done, ``truncated`` at the time limit, and
``render_mode="rgb_array"`` rendering the room's ``overview`` camera (ink included).
``info`` carries the ink's coverage of the demonstration and, at the end, the Eq. 7 ``score``.
"""

from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
from dm_env import specs
from gymnasium import spaces

from shapeshaper.env.dm import DrawingEnv, drawing_env

__all__ = ["DrawEnv", "space_from_spec", "RENDER_SIZE"]

RENDER_SIZE = (240, 320)
"""(height, width) of the ``rgb_array`` frames, px."""


def space_from_spec(spec) -> spaces.Space:
    """A gymnasium space equal to a dm_env spec (a dict of specs becomes a ``Dict``)."""
    if isinstance(spec, dict):
        return spaces.Dict({k: space_from_spec(v) for k, v in spec.items()})
    dtype = np.dtype(spec.dtype)
    if isinstance(spec, specs.BoundedArray):
        lo = np.broadcast_to(spec.minimum, spec.shape).astype(dtype)
        hi = np.broadcast_to(spec.maximum, spec.shape).astype(dtype)
        return spaces.Box(lo, hi, shape=spec.shape, dtype=dtype)
    if np.issubdtype(dtype, np.integer):
        info = np.iinfo(dtype)
        return spaces.Box(info.min, info.max, shape=spec.shape, dtype=dtype)
    return spaces.Box(-np.inf, np.inf, shape=spec.shape, dtype=dtype)


class DrawEnv(gymnasium.Env):
    """Gymnasium interface of the drawing room (see the module docstring).

    Args:
        render_mode: ``None`` or ``"rgb_array"``.
        **kwargs: passed to :func:`~shapeshaper.env.drawing_env` (``shape``, ``seed``,
            ``observations``, ``control``, ``time_limit_s``, ...).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, render_mode: str | None = None, **kwargs):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            from shapeshaper.errors import UserError

            raise UserError(f"unknown render mode {render_mode!r}: choose from rgb_array")
        self.render_mode = render_mode
        self.dm_env: DrawingEnv = drawing_env(**kwargs)
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dm_env.control_timestep))}
        self.action_space = space_from_spec(self.dm_env.action_spec())
        self.observation_space = space_from_spec(self.dm_env.observation_spec())
        self._renderer: mujoco.Renderer | None = None
        self._seed0 = kwargs.get("seed", 0)

    @property
    def task(self):
        return self.dm_env.task

    @property
    def physics(self):
        return self.dm_env.physics

    def _info(self, last: bool = False) -> dict:
        info = {"coverage": self.task.progress.coverage, "stray_ink_mm": self.task.progress.stray_length_mm}
        if last:
            assert self.dm_env.last_score is not None
            info["score"] = float(self.dm_env.last_score)
        return info

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.task.random = np.random.RandomState(seed)
        ts = self.dm_env.reset()
        return ts.observation, self._info()

    def step(self, action):
        ts = self.dm_env.step(np.asarray(action, float))
        last = ts.last()
        terminated = bool(last and ts.discount == 0.0)
        truncated = bool(last and not terminated)
        return ts.observation, float(ts.reward), terminated, truncated, self._info(last)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        room = self.dm_env.room
        if self._renderer is None:
            self._renderer = mujoco.Renderer(room.model, height=RENDER_SIZE[0], width=RENDER_SIZE[1])
            self._option = mujoco.MjvOption()
        r = self._renderer
        ink = self.task.ink
        ink.to_model()  # the task's sheet on the board
        r._gl_context.make_current()
        mujoco.mjr_uploadTexture(room.model, r._mjr_context, ink.tex_id)
        r.update_scene(room.data, camera="overview", scene_option=self._option)
        return r.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        self.dm_env.close()
