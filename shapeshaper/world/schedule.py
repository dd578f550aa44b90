"""The reference an execution follows, tick by tick: approach, trajectory, hold.

Sample ``k`` of a joint trajectory is due at ``k * dt_traj`` seconds (or at ``dt_traj[k]`` when
sample times are given, e.g. by :func:`~shapeshaper.world.tip_timing.sample_times`); the
reference is the trajectory linearly interpolated at the control ticks
(:meth:`Schedule.reference_at`). Before it, a minimum-jerk approach from the joint readings to
the first sample, with a pen-down when that sample has the tip on the paper; after it, the last
sample held.

The paper is the robot's perceived one (a :class:`~shapeshaper.goal.PaperPlane`: the CMG's
plane): the first sample is on it when the robot's own kinematics put the tip within
``pen_down_lift_m`` of it (or past it), and the pen comes down along its normal. Without a
perceived plane the robot cannot tell, and comes down onto every first sample along its forward
axis (its prior of a board in front of it; a cautious pen-down: a first sample in the air costs a
1 cm detour).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.goal import PaperPlane
from shapeshaper.profiles import minimum_jerk
from shapeshaper.world.reach import lifted_pose, tip_position

__all__ = [
    "PHASE_APPROACH",
    "PHASE_DRAW",
    "PHASE_HOLD",
    "Schedule",
    "plan_schedule",
    "trajectory_times",
]

PHASE_APPROACH, PHASE_DRAW, PHASE_HOLD = 0, 1, 2
"""Phases of an execution: moving to the first sample, playing the trajectory, holding the last."""


def trajectory_times(q_traj: np.ndarray, dt_traj: float | np.ndarray, nq: int) -> np.ndarray:
    """Validated sample times (n,) of a joint trajectory, from 0, s (``dt_traj``: a period or times).

    Raises:
        InvalidArgumentError: a malformed trajectory or timing.
    """
    q_traj = np.asarray(q_traj, float)
    if q_traj.ndim != 2 or q_traj.shape[1] != nq or len(q_traj) < 2:
        raise InvalidArgumentError(f"the joint trajectory must be (n >= 2, {nq}), got {q_traj.shape}")
    if not np.all(np.isfinite(q_traj)):
        raise InvalidArgumentError("the joint trajectory contains NaN or infinite values")
    dt_arr = np.asarray(dt_traj, float)
    if dt_arr.ndim == 0:
        if not (dt_arr > 0 and np.isfinite(dt_arr)):
            raise InvalidArgumentError(f"dt_traj must be > 0 s, got {float(dt_arr)}")
        return np.arange(len(q_traj)) * float(dt_arr)
    t_s = dt_arr.reshape(-1) - dt_arr.reshape(-1)[0]
    if len(t_s) != len(q_traj) or not np.all(np.diff(t_s) > 0):
        raise InvalidArgumentError(f"sample times must be {len(q_traj)} increasing values")
    return t_s


@dataclass(frozen=True, eq=False)
class Schedule:
    """The reference an execution follows, tick by tick.

    Attributes:
        t, q: (m,) times from the start of the execution, s, and (m, 10) joint reference, rad:
            the minimum-jerk approach (with a pen-down when the first sample is on the paper),
            then the trajectory.
        t0_draw, t_end_draw: when the trajectory starts and ends, s.
        n_ticks: control ticks of the whole execution (approach, trajectory, hold).
        h: control period, s.
    """

    t: np.ndarray
    q: np.ndarray
    t0_draw: float
    t_end_draw: float
    n_ticks: int
    h: float

    def phase(self, k: int) -> int:
        """``PHASE_APPROACH`` / ``PHASE_DRAW`` / ``PHASE_HOLD`` of control tick ``k``."""
        t = k * self.h
        if t < self.t0_draw - 1e-12:
            return PHASE_APPROACH
        return PHASE_DRAW if t <= self.t_end_draw + 1e-12 else PHASE_HOLD

    def reference_at(self, t: float) -> np.ndarray:
        """The joint reference (n,) at time ``t`` from the start, rad: linear between the
        samples, the first / last sample held outside."""
        t_s, q = self.t, self.q
        if t <= t_s[0]:
            return q[0].copy()
        if t >= t_s[-1]:
            return q[-1].copy()
        k = int(np.searchsorted(t_s, t, side="right")) - 1
        w = (t - t_s[k]) / (t_s[k + 1] - t_s[k])
        return (1.0 - w) * q[k] + w * q[k + 1]


def _approach_move(q0: np.ndarray, q1: np.ndarray, duration: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` samples of the minimum-jerk move from ``q0`` to ``q1`` in ``duration`` s: (t (n,), q (n, 10))."""
    s = np.linspace(0.0, 1.0, n)
    return s * duration, q0 + minimum_jerk(s)[:, None] * (q1 - q0)


def _starts_on_paper(model: mujoco.MjModel, q0: np.ndarray, paper: PaperPlane | None, lift_m: float) -> bool:
    """The first sample has the tip within ``lift_m`` of the perceived paper (or past it); True
    when no paper is known (module docstring)."""
    if paper is None:
        return True
    return float(paper.distance(tip_position(model, q0))[0]) > -lift_m


def plan_schedule(model: mujoco.MjModel, q_now: np.ndarray, q_traj: np.ndarray, t_s: np.ndarray, h: float, *,
                  approach_s: float | None = None, approach_speed_rad_s: float = 0.6, pen_down_s: float = 0.4,
                  pen_down_lift_m: float = 0.01, hold_s: float = 0.3, paper: PaperPlane | None = None) -> Schedule:
    """The reference of an execution from the joint readings ``q_now`` (see
    :func:`~shapeshaper.world.execute.execute` for the arguments)."""
    q_now = np.asarray(q_now, float)
    auto = approach_s is None
    dist = float(np.max(np.abs(q_traj[0] - q_now)))
    if auto:
        approach_s = 0.0 if dist < 2e-3 else max(0.2, 1.875 * dist / approach_speed_rad_s)
    assert approach_s is not None
    t_parts, q_parts = [], []
    t0_draw = 0.0
    if approach_s > 0.0:
        waypoints = [q_now]
        durations = []
        if pen_down_lift_m > 0 and _starts_on_paper(model, q_traj[0], paper, pen_down_lift_m):
            q_up = lifted_pose(model, q_traj[0], pen_down_lift_m, None if paper is None else paper.normal)
            waypoints.append(q_up)
            d_up = float(np.max(np.abs(q_up - q_now)))
            durations.append(max(0.2, 1.875 * d_up / approach_speed_rad_s) if auto else approach_s)
            durations.append(pen_down_s)
        else:
            durations.append(approach_s)
        waypoints.append(q_traj[0])
        for qa0, qa1, dur in zip(waypoints[:-1], waypoints[1:], durations):
            n_app = max(2, int(np.ceil(dur / h)) + 1)
            ta, qa = _approach_move(qa0, qa1, dur, n_app)
            t_parts.append(t0_draw + ta[:-1])
            q_parts.append(qa[:-1])
            t0_draw += float(dur)
    t_parts.append(t0_draw + t_s)
    q_parts.append(q_traj)
    t_end_draw = t0_draw + float(t_s[-1])
    n_ticks = int(np.ceil((t_end_draw + max(hold_s, 0.0)) / h - 1e-9)) + 1
    return Schedule(np.concatenate(t_parts), np.concatenate(q_parts), t0_draw, t_end_draw, n_ticks, h)
