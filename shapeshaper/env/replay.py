"""Replay a motor program (a joint trajectory and its timing) through the drawing environment.

:func:`replay` is a policy: it plays a joint trajectory with the controller of
:func:`shapeshaper.world.execute` (a minimum-jerk approach with a pen-down, the trajectory
linearly interpolated at the control ticks, the servo-lag feed-forward and the encoder integral,
then a hold), reading only the environment's ``joint_angles`` observation, and signals done on
the tick where ``execute`` would stop. Given the same start state it sends the same commands at
the same ticks as ``execute``, so the ink - and its Eq. 7 score - is the one ``execute`` leaves
(bit-identical on one machine and MuJoCo version; the tests allow 1e-9).

The reference schedule is built with ``execute``'s own helpers so that both stay one algorithm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.world.execute import ServoCompensation, _interp, _min_jerk, _tip_y, lifted_pose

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


def _sample_times(q_traj: np.ndarray, dt_traj) -> np.ndarray:
    dt_arr = np.asarray(dt_traj, float)
    if dt_arr.ndim == 0:
        if not (dt_arr > 0 and np.isfinite(dt_arr)):
            raise UserError(f"dt_traj must be > 0 s, got {float(dt_arr)}")
        return np.arange(len(q_traj)) * float(dt_arr)
    t_s = dt_arr.reshape(-1) - dt_arr.reshape(-1)[0]
    if len(t_s) != len(q_traj) or not np.all(np.diff(t_s) > 0):
        raise UserError(f"sample times must be {len(q_traj)} increasing values")
    return t_s


def replay(env, q_traj: np.ndarray, dt_traj, *, servo: ServoCompensation = ServoCompensation(),
           approach_s: float | None = None, approach_speed_rad_s: float = 0.6, pen_down_s: float = 0.4,
           pen_down_lift_m: float = 0.01, hold_s: float = 0.3) -> ReplayResult:
    """Reset ``env`` and play the joint trajectory ``q_traj`` through it; returns the ink's score.

    Args:
        env: a :class:`~shapeshaper.env.DrawingEnv` with ``control="joints"`` (and the done flag).
        q_traj: (n, 10) joint trajectory (the motor command set), rad.
        dt_traj: robot seconds between samples, or (n,) increasing sample times, s.
        servo, approach_s, approach_speed_rad_s, pen_down_s, pen_down_lift_m, hold_s: as
            :func:`shapeshaper.world.execute`.

    Raises:
        UserError: a malformed trajectory, an environment in tip control, or a trajectory longer
            than the episode's time limit.
    """
    task = env.task
    if task.cfg.control != "joints" or not task.cfg.done_action:
        raise UserError("replay needs an environment with control='joints' and done_action=True")
    q_traj = np.asarray(q_traj, float)
    nq = len(config.DRIVEN_JOINTS)
    if q_traj.ndim != 2 or q_traj.shape[1] != nq or len(q_traj) < 2:
        raise UserError(f"the joint trajectory must be (n >= 2, {nq}), got {q_traj.shape}")
    if not np.all(np.isfinite(q_traj)):
        raise UserError("the joint trajectory contains NaN or infinite values")
    t_s = _sample_times(q_traj, dt_traj)
    model = env.physics.model.ptr
    h = env.control_timestep

    ts = env.reset()
    q_now = np.asarray(ts.observation["joint_angles"], float)
    # the reference: approach (with a pen-down when the first sample is on the paper), trajectory
    auto = approach_s is None
    dist = float(np.max(np.abs(q_traj[0] - q_now)))
    if auto:
        approach_s = 0.0 if dist < 2e-3 else max(0.2, 1.875 * dist / approach_speed_rad_s)
    t_parts, q_parts = [], []
    t0_draw = 0.0
    if approach_s > 0.0:
        waypoints, durations = [q_now], []
        if pen_down_lift_m > 0 and _tip_y(model, q_traj[0]) > config.BOARD_Y_M - pen_down_lift_m:
            q_up = lifted_pose(model, q_traj[0], pen_down_lift_m)
            waypoints.append(q_up)
            d_up = float(np.max(np.abs(q_up - q_now)))
            durations.append(max(0.2, 1.875 * d_up / approach_speed_rad_s) if auto else approach_s)
            durations.append(pen_down_s)
        else:
            durations.append(approach_s)
        waypoints.append(q_traj[0])
        for qa0, qa1, dur in zip(waypoints[:-1], waypoints[1:], durations):
            n_app = max(2, int(np.ceil(dur / h)) + 1)
            ta, qa = _min_jerk(qa0, qa1, dur, n_app)
            t_parts.append(t0_draw + ta[:-1])
            q_parts.append(qa[:-1])
            t0_draw += float(dur)
    t_parts.append(t0_draw + t_s)
    q_parts.append(q_traj)
    t_all, q_all = np.concatenate(t_parts), np.concatenate(q_parts)
    t_end_draw = t0_draw + float(t_s[-1])
    n_ticks = int(np.ceil((t_end_draw + max(hold_s, 0.0)) / h - 1e-9)) + 1
    if n_ticks > env.step_limit:
        raise UserError(f"the trajectory needs {n_ticks * h:.2f} s of robot time (approach, drawing, hold); "
                        f"the episode's time limit is {task.cfg.time_limit_s:g} s")

    ids = task.room.actuator_ids
    kp = model.actuator_gainprm[ids, 0]
    kv = -model.actuator_biasprm[ids, 2]
    lead_v = kv / kp if servo.velocity_lead else np.zeros(nq)
    lead_t = 0.5 * h if servo.hold_lead else 0.0
    lo, hi = task.room.ctrl_min, task.room.ctrl_max
    integ = np.zeros(nq)
    total = 0.0
    reads, acts = [], []
    for k in range(n_ticks):
        t = k * h
        q_read = np.asarray(ts.observation["joint_angles"], float)
        q_ref = _interp(t_all, q_all, t)
        q_ahead = _interp(t_all, q_all, t + lead_t)
        qd = (_interp(t_all, q_all, t + lead_t + 0.5 * h) - _interp(t_all, q_all, t + lead_t - 0.5 * h)) / h
        if servo.integral_per_s > 0.0:
            integ = np.clip(integ + servo.integral_per_s * h * (q_ref - q_read),
                            -servo.integral_limit_rad, servo.integral_limit_rad)
        q_cmd = np.clip(q_ahead + lead_v * qd + integ, lo, hi)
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
