"""The drawing room as a :class:`dm_env.Environment` (dm_control style: a Physics and a Task).

:class:`DrawingEnv` runs the control loop of a :class:`~shapeshaper.env.task.DrawTask`: per
action, ``task.before_step`` (the command), then the physics stepped ``n_sub_steps`` times of
2 ms (5 at 100 Hz) with the ink recorded after every physics step (``task.after_substep``, as
:func:`shapeshaper.world.execute` does), then ``task.after_step``, the observation and the reward.
dm_control's own :class:`dm_control.rl.control.Environment` steps the physics in one call
(``physics.step(n)``), which leaves no place for the ink between physics steps; this loop is
otherwise the same.

The episode ends when the robot signals done (``discount = 0``, terminal) or at the time limit
(``discount = 1``, truncated); the last step's reward includes the Eq. 7 score of the ink.
"""

from __future__ import annotations

import dm_env
import numpy as np
from dm_env import specs

from shapeshaper.env.task import DrawTask, EnvConfig
from shapeshaper.errors import UserError

__all__ = ["DrawingEnv", "drawing_env"]


class DrawingEnv(dm_env.Environment):
    """A :class:`dm_env.Environment` over a drawing room and a :class:`DrawTask`.

    Args:
        room: the :class:`~shapeshaper.world.DrawingRoom` (closed by :meth:`close`).
        task: the task in that room.

    Attributes:
        n_sub_steps: physics steps per action.
        control_timestep: robot seconds per action, s.
        step_limit: actions per episode before truncation.
    """

    def __init__(self, room, task: DrawTask):
        self._room = room
        self._task = task
        dt = room.timestep
        sub = 1.0 / (task.cfg.control_hz * dt)
        self.n_sub_steps = int(round(sub))
        if self.n_sub_steps < 1 or abs(sub - self.n_sub_steps) > 1e-6:
            raise UserError(f"control rate {task.cfg.control_hz:g} Hz must divide the physics rate {1.0 / dt:g} Hz "
                            f"(e.g. {', '.join(f'{1.0 / (k * dt):g}' for k in (1, 2, 4, 5, 10))})")
        self.control_timestep = self.n_sub_steps * dt
        self.step_limit = max(1, int(np.floor(task.cfg.time_limit_s / self.control_timestep + 1e-9)))
        self._reset_next_step = True
        self.last_score: float | None = None

    # -- dm_control style access ----------------------------------------------------------------
    @property
    def physics(self):
        """The room's :class:`dm_control.mujoco.Physics` (named access)."""
        return self._room.physics

    @property
    def task(self) -> DrawTask:
        return self._task

    @property
    def room(self):
        return self._room

    # -- dm_env.Environment ---------------------------------------------------------------------
    def reset(self) -> dm_env.TimeStep:
        self._reset_next_step = False
        self.last_score = None
        self._task.initialize_episode(self.physics)
        return dm_env.restart(self._task.get_observation(self.physics))

    def step(self, action) -> dm_env.TimeStep:
        if self._reset_next_step:
            return self.reset()
        task, physics, room = self._task, self.physics, self._room
        task.before_step(action, physics)
        for _ in range(self.n_sub_steps):
            room.step(1)
            task.after_substep(physics)
        task.after_step(physics)
        reward = task.get_reward(physics)
        discount = task.get_termination(physics)
        if discount is None and task.step_count >= self.step_limit:
            discount = 1.0  # truncated at the time limit
        obs = task.get_observation(physics)
        if discount is None:
            return dm_env.transition(reward, obs)
        self.last_score = task.final_score()
        reward += task.cfg.score_weight * self.last_score
        self._reset_next_step = True
        return dm_env.TimeStep(dm_env.StepType.LAST, float(reward), float(discount), obs)

    def action_spec(self) -> specs.BoundedArray:
        return self._task.action_spec(self.physics)

    def observation_spec(self) -> dict:
        return self._task.observation_spec(self.physics)

    def reward_spec(self) -> specs.Array:
        return specs.Array((), np.float64, "reward")

    def close(self) -> None:
        self._room.close()


def drawing_env(shape="line", *, seed: int | None = 0, observations=("avp",), control: str = "joints",
                room=None, **options) -> DrawingEnv:
    """The drawing room as a :class:`dm_env.Environment`.

    Args:
        shape: a built-in shape name (``shapeshaper shapes`` lists them), a dataset shape
            (``lasa:NAME[/K]``, ``kanji:字``; the ``[datasets]`` extra) or a
            :class:`~shapeshaper.shapes.Shape`.
        seed: seed of the episodes' random state (same seed, same episodes).
        observations: optional observations, any of ``"avp"`` (the demonstration's CMG critical
            points), ``"demo_frames"`` (both eyes' frames of the demonstration), ``"eyes"`` (both
            eyes now), ``"ink"`` (the paper's ink raster).
        control: ``"joints"`` (10 joint position targets, rad, + done) or ``"tip"`` (brush-tip
            displacement, m, + done).
        room: a :class:`~shapeshaper.world.DrawingRoom` to use (default: a new one).
        **options: any other :class:`~shapeshaper.env.task.EnvConfig` field (``scale`` or
            ``size_mm``, ``time_limit_s``, ``image_size``, ``control_hz``, ``home``, ...).

    Raises:
        UserError: an unknown shape, observation, control mode or option.
    """
    from shapeshaper.world.room import DrawingRoom

    known = set(EnvConfig.__dataclass_fields__)
    bad = sorted(set(options) - known)
    if bad:
        raise UserError(f"unknown environment option {bad[0]!r}: choose from {', '.join(sorted(known))}")
    cfg = EnvConfig(shape=shape, seed=seed, observations=observations, control=control, **options)
    own = room is None
    room = DrawingRoom(board=cfg.board, body=cfg.body_choice) if own else room
    try:
        return DrawingEnv(room, DrawTask(room, cfg))
    except BaseException:
        if own:
            room.close()
        raise
