"""Replay a motor program (a joint trajectory and its timing) through the drawing environment.

:func:`replay` is a policy: it plays a joint trajectory with the controller of
:func:`shapeshaper.world.execute` (a minimum-jerk approach with a pen-down, the trajectory
linearly interpolated at the control ticks, the servo-lag feed-forward and the encoder integral,
then a hold), reading only the environment's ``joint_angles`` observation, and signals done on
the tick where ``execute`` would stop. Given the same start state it sends the same commands at
the same ticks as ``execute``, so the ink - and its Eq. 7 score - is the one ``execute`` leaves
(bit-identical on one machine and MuJoCo version; the tests allow 1e-9).

The reference schedule and the controller are ``execute``'s own (:func:`~shapeshaper.world.schedule.plan_schedule`,
:class:`~shapeshaper.world.servo.ServoController`): both are one algorithm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import UserError
from shapeshaper.world.schedule import plan_schedule, trajectory_times
from shapeshaper.world.servo import ServoCompensation, ServoController

__all__ = ["ReplayResult", "replay"]


@dataclass(frozen=True, eq=False)
class ReplayResult:
    """What a replay through the environment gave.

    Attributes:
        score: Eq. 7 score of the ink against the CMG (the episode's final score).
        total_reward: sum of the episode's rewards (progress + ``score_weight`` x score).
        coverage: fraction of the placed demonstration covered by ink at the end.
        n_steps: environment steps taken.
        ink_strokes: the ink, paper mm.
        q_read: (n_steps, 10) joint observations before each action, rad.
        actions: (n_steps, n_action) the actions sent.
    """

    score: float
    total_reward: float
    coverage: float
    n_steps: int
    ink_strokes: tuple[np.ndarray, ...]
    q_read: np.ndarray
    actions: np.ndarray


def replay(env, q_traj: np.ndarray, dt_traj, *, servo: ServoCompensation = ServoCompensation(),
           approach_s: float | None = None, approach_speed_rad_s: float = 0.6, pen_down_s: float = 0.4,
           pen_down_lift_m: float = 0.01, hold_s: float = 0.3, paper=None) -> ReplayResult:
    """Reset ``env`` and play the joint trajectory ``q_traj`` through it; returns the ink's score.

    Args:
        env: a :class:`~shapeshaper.env.DrawingEnv` with ``control="joints"`` (and the done flag).
        q_traj: (n, 10) joint trajectory (the motor command set), rad.
        dt_traj: robot seconds between samples, or (n,) increasing sample times, s.
        servo, approach_s, approach_speed_rad_s, pen_down_s, pen_down_lift_m, hold_s, paper: as
            :func:`shapeshaper.world.execute` (``paper``: e.g. ``env.task.cmg.plane``, the plane
            the robot perceived).

    Raises:
        UserError: a malformed trajectory, an environment in tip control, or a trajectory longer
            than the episode's time limit.
    """
    task = env.task
    if task.cfg.control != "joints" or not task.cfg.done_action:
        raise UserError("replay needs an environment with control='joints' and done_action=True")
    q_traj = np.asarray(q_traj, float)
    t_s = trajectory_times(q_traj, dt_traj, len(task.room.joint_names))
    model = env.physics.model.ptr
    h = env.control_timestep

    ts = env.reset()
    q_now = np.asarray(ts.observation["joint_angles"], float)
    sched = plan_schedule(model, q_now, q_traj, t_s, h, approach_s=approach_s,
                          approach_speed_rad_s=approach_speed_rad_s, pen_down_s=pen_down_s,
                          pen_down_lift_m=pen_down_lift_m, hold_s=hold_s, paper=paper)
    n_ticks = sched.n_ticks
    if n_ticks > env.step_limit:
        raise UserError(f"the trajectory needs {n_ticks * h:.2f} s of robot time (approach, drawing, hold); "
                        f"the episode's time limit is {task.cfg.time_limit_s:g} s")
    ctrl = ServoController(model, task.room.actuator_ids, task.room.ctrl_min, task.room.ctrl_max, sched, servo)
    total = 0.0
    reads, acts = [], []
    for k in range(n_ticks):
        q_read = np.asarray(ts.observation["joint_angles"], float)
        _, q_cmd = ctrl.command(k, q_read)
        action = np.concatenate([q_cmd, [1.0 if k == n_ticks - 1 else 0.0]])
        reads.append(q_read)
        acts.append(action)
        ts = env.step(action)
        total += float(ts.reward)
        if ts.last() and k < n_ticks - 1:  # pragma: no cover - the length was checked above
            raise UserError("the episode ended before the trajectory did")
    return ReplayResult(score=float(env.last_score), total_reward=total, coverage=task.progress.coverage,
                        n_steps=n_ticks, ink_strokes=tuple(np.asarray(s) for s in task.ink.all_strokes()),
                        q_read=np.asarray(reads), actions=np.asarray(acts))
