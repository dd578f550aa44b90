"""Execution: the robot drives its joints through a motor command set, for real, in the room.

:func:`execute` plays a joint trajectory in robot time (its sample times from
:mod:`~shapeshaper.world.tip_timing`) along the reference of :mod:`~shapeshaper.world.schedule`
(approach, trajectory, hold), commanded by the :class:`~shapeshaper.world.servo.ServoController`
(its joint encoders and commands only, no simulator truth).

**Control rate.** Commands are streamed at ``control_hz`` = 100 Hz by default and held between
ticks, as iCub's ``positionDirect`` mode streams set-points over YARP at ~100 Hz to motor boards
that close the position loop at 1 kHz. Here the motor boards are MuJoCo's position actuators,
evaluated at every physics step (2 ms, 500 Hz). 100 Hz is what the real robot's interface
sustains; the hold costs a half period of delay (5 ms), which the controller compensates by
sending the reference due half a period later. Any rate that divides the physics rate is accepted
(100-500 Hz: 5, 4, 2 or 1 physics steps per tick).

Each tick's physics steps are checked for divergence (:meth:`DrawingRoom.drive` raises
:class:`~shapeshaper.errors.SimulationError`) and, if an :class:`~shapeshaper.world.ink.Ink` is
given, leave ink (every physics step, not every tick).

Recorded per control tick (:class:`Execution`): time, reference, command, joint readings, and
for evaluation only the simulator's brush tip and the brush-paper contact force.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from shapeshaper.errors import InvalidArgumentError, SimulationError
from shapeshaper.world.ink import brush_paper_contact
from shapeshaper.world.schedule import PHASE_DRAW, plan_schedule, trajectory_times
from shapeshaper.world.servo import ServoCompensation, ServoController

__all__ = ["DEFAULT_CONTROL_HZ", "Execution", "execute"]

DEFAULT_CONTROL_HZ = 100.0
"""Rate at which joint commands are streamed to the servos, Hz (iCub's positionDirect rate)."""


@dataclass(frozen=True, eq=False)
class Execution:
    """What happened while a motor command set was executed (per control tick).

    Attributes:
        t: (K,) tick times from the start of the execution, s (robot time).
        phase: (K,) ``PHASE_APPROACH`` / ``PHASE_DRAW`` / ``PHASE_HOLD`` (:mod:`~shapeshaper.world.schedule`).
        q_ref: (K, 10) the interpolated command set (the reference) at the tick, rad.
        q_cmd: (K, 10) command sent at the tick (after compensation and clipping), rad.
        q_read: (K, 10) joint readings at the tick, before its command, rad.
        p_tip_world: (K, 3) the simulator's brush tip at the tick, m (evaluation only).
        contact_force_n: (K,) largest brush-paper normal force over the tick's physics steps, N
            (evaluation only).
        control_hz: command rate, Hz.
        physics_dt: physics timestep, s.
        wall_s: wall-clock time of the execution, s.
        t_draw: (n,) robot time of each command-set sample, from the start of the execution, s.
    """

    t: np.ndarray
    phase: np.ndarray
    q_ref: np.ndarray
    q_cmd: np.ndarray
    q_read: np.ndarray
    p_tip_world: np.ndarray
    contact_force_n: np.ndarray
    control_hz: float
    physics_dt: float
    wall_s: float
    t_draw: np.ndarray

    @property
    def duration_s(self) -> float:
        """Robot time executed, s."""
        return float(len(self.t) / self.control_hz)

    @property
    def wall_per_robot_s(self) -> float:
        """Wall-clock seconds per second of robot motion."""
        return self.wall_s / max(self.duration_s, 1e-12)

    def drawing(self) -> np.ndarray:
        """Boolean mask (K,) of the ticks that play the trajectory."""
        return self.phase == PHASE_DRAW

    def joint_error_rad(self) -> np.ndarray:
        """(K, 10) reference minus joint readings, rad."""
        return self.q_ref - self.q_read


def execute(
    room,
    q_traj: np.ndarray,
    dt_traj: float | np.ndarray,
    *,
    control_hz: float = DEFAULT_CONTROL_HZ,
    on_step: Callable | None = None,
    ink=None,
    servo: ServoCompensation = ServoCompensation(),
    approach_s: float | None = None,
    approach_speed_rad_s: float = 0.6,
    pen_down_s: float = 0.4,
    pen_down_lift_m: float = 0.01,
    hold_s: float = 0.3,
    paper=None,
) -> Execution:
    """Drive the room's position actuators of the driven joints through the joint trajectory ``q_traj``.

    Args:
        room: a :class:`~shapeshaper.world.DrawingRoom` (its state is advanced, not reset).
        q_traj: (n, 10) joint trajectory (the motor command set), rad, columns in
            ``config.DRIVEN_JOINTS`` order.
        dt_traj: robot seconds between samples (scalar; see
            :func:`~shapeshaper.world.tip_timing.sample_period`) or (n,) increasing sample times
            (:func:`~shapeshaper.world.tip_timing.sample_times`), s.
        control_hz: command rate, Hz; must divide the physics rate.
        on_step: called as ``on_step(room)`` after every physics step.
        ink: an :class:`~shapeshaper.world.ink.Ink` fed after every physics step (then finished).
        servo: the lag compensation.
        approach_s: duration of the minimum-jerk move from the current joint readings to
            ``q_traj[0]`` (None: from the distance, at a peak speed ``approach_speed_rad_s``;
            no move when already there).
        pen_down_s, pen_down_lift_m: when the first sample has the tip on the paper (by the
            robot's own kinematics and ``paper``), the approach goes to a pose
            ``pen_down_lift_m`` off it and comes down in ``pen_down_s`` - a pen-down, instead of
            landing on the way.
        hold_s: the last sample is held this long at the end, s.
        paper: the paper plane as the robot perceived it (a :class:`~shapeshaper.goal.PaperPlane`,
            the CMG's); None: unknown, then every first sample gets a pen-down along the robot's
            forward axis (:mod:`~shapeshaper.world.schedule`).

    Raises:
        InvalidArgumentError: malformed trajectory or timing. SimulationError: the physics diverged.
    """
    q_traj = np.asarray(q_traj, float)
    nq = len(room.joint_names)
    t_s = trajectory_times(q_traj, dt_traj, nq)
    dt = room.timestep
    if not (control_hz > 0 and np.isfinite(control_hz)):
        raise InvalidArgumentError(f"control rate must be > 0 Hz, got {control_hz}")
    sub_f = 1.0 / (control_hz * dt)
    n_sub = int(round(sub_f))
    if n_sub < 1 or abs(sub_f - n_sub) > 1e-6:
        raise InvalidArgumentError(f"control rate {control_hz:g} Hz must divide the physics rate {1.0 / dt:g} Hz "
                        f"(e.g. {', '.join(f'{1.0 / (k * dt):g}' for k in (1, 2, 4, 5, 10))})")
    h = n_sub * dt
    sched = plan_schedule(room.model, room.joint_readings(), q_traj, t_s, h, approach_s=approach_s,
                          approach_speed_rad_s=approach_speed_rad_s, pen_down_s=pen_down_s,
                          pen_down_lift_m=pen_down_lift_m, hold_s=hold_s, paper=paper)
    ctrl = ServoController(room.model, room.actuator_ids, room.ctrl_min, room.ctrl_max, sched, servo)
    n_ticks, t0_draw = sched.n_ticks, sched.t0_draw

    T = np.empty(n_ticks)
    phase = np.empty(n_ticks, np.int8)
    Q_ref, Q_cmd, Q_read = (np.empty((n_ticks, nq)) for _ in range(3))
    P_tip = np.empty((n_ticks, 3))
    F = np.zeros(n_ticks)
    m, d = room.model, room.data
    tip_site = m.site("brush_tip").id
    probe = ink if ink is not None else _ForceProbe(m)
    wall0 = time.perf_counter()
    fmax = [0.0]

    def after_step(data) -> None:  # the tick's largest contact force, and the caller's hook
        f = probe.on_step(data)
        if f > fmax[0]:
            fmax[0] = f
        if on_step is not None:
            on_step(room)

    for k in range(n_ticks):
        q_read = room.joint_readings()
        q_ref, q_cmd = ctrl.command(k, q_read)
        T[k] = k * h
        phase[k] = sched.phase(k)
        Q_ref[k], Q_cmd[k], Q_read[k] = q_ref, q_cmd, q_read
        P_tip[k] = d.site_xpos[tip_site]
        fmax[0] = 0.0
        room.drive(np.broadcast_to(q_cmd, (n_sub, nq)), after_step=after_step)  # the command held over the tick
        F[k] = fmax[0]
    if ink is not None:
        ink.finish()
    if not np.all(np.isfinite(d.qpos)):  # pragma: no cover - room.step raises first
        raise SimulationError("non-finite state after execution")
    return Execution(
        t=T, phase=phase, q_ref=Q_ref, q_cmd=Q_cmd, q_read=Q_read, p_tip_world=P_tip, contact_force_n=F,
        control_hz=float(control_hz), physics_dt=float(dt), wall_s=time.perf_counter() - wall0,
        t_draw=t0_draw + t_s,
    )


class _ForceProbe:
    """Brush-paper normal force without recording ink."""

    def __init__(self, model: mujoco.MjModel):
        self._fn = brush_paper_contact
        self.model = model
        self._tip = model.geom("brush_tip_geom").id
        self._paper = model.geom("paper").id
        self._f6 = np.zeros(6)

    def on_step(self, data: mujoco.MjData) -> float:
        return self._fn(self.model, data, self._tip, self._paper, self._f6)[0]
