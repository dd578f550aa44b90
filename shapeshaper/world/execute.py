"""Execution: the robot drives its 10 joints through a motor command set, for real, in the room.

The PMP's motor command set (:attr:`shapeshaper.motor.MentalSimulation.q`, e.g. 7500 x 10 samples)
is a joint trajectory in mental time. :func:`execute` plays it in robot time: sample ``k`` is due
at ``k * dt_traj`` seconds (or at ``dt_traj[k]`` when sample times are given), and the trajectory
is linearly interpolated at the control ticks.

**Time scaling.** :func:`sample_period` picks ``dt_traj`` so that the brush tip predicted by the
internal model moves at ``DRAW_SPEED_M_S`` (60 mm/s) on average: a 100 mm line takes ~1.7 s of
robot time, the benchmark 'S' (~100 mm tall, 256 mm of path) 4.3 s. A minimum-jerk profile peaks
at 1.9x the mean (~110 mm/s), which keeps the tracking error of the position servos to ~1 mm. The
PMP's command sets are not minimum-jerk: each TBG deadline ends in a steep step (one sample
moving the tip 20x the mean), so :func:`sample_times` (use it for PMP output) also stretches the
timing wherever the tip would exceed ``MAX_TIP_SPEED_M_S`` (80 mm/s) or a joint
``MAX_JOINT_SPEED_RAD_S``: the benchmark 'S' then takes ~6.3 s. At 120 mm/s it took 5.3 s and
the servos' velocity lead overshot each deadline step: a small hook in the ink at every target
(the ink 1.7 mm Fréchet from the plan, 1.4 mm at 80 mm/s; a 140 mm 'S' read an extra W).

**Control rate.** Commands are streamed at ``control_hz`` = 100 Hz by default and held between
ticks, as iCub's ``positionDirect`` mode streams set-points over YARP at ~100 Hz to motor boards
that close the position loop at 1 kHz. Here the motor boards are MuJoCo's position actuators,
evaluated at every physics step (2 ms, 500 Hz). 100 Hz is what the real robot's interface
sustains; the hold costs a half period of delay (5 ms), which the controller compensates by
sending the reference due half a period later. Any rate that divides the physics rate is accepted
(100-500 Hz: 5, 4, 2 or 1 physics steps per tick).

**The controller** uses only its command set and its joint encoders (no simulator truth):

    q_cmd(t_k) = q_ref(t_k + h/2) + (kv / kp) q_ref'(t_k + h/2) + Ki * sum_j (q_ref(t_j) - q_read(t_j)) h

(``h`` = control period). The velocity lead cancels the lag of a PD position servo
``tau = kp (q_cmd - q) - kv q'`` (the servo gains are the robot's own motor-board settings, read
from its actuators); the encoder integral (anti-windup clamped) removes what is left (joint
friction, contact loads). Each physics step is checked for divergence
(:meth:`DrawingRoom.step` raises :class:`~shapeshaper.errors.SimulationError`) and, if an
:class:`~shapeshaper.world.ink.Ink` is given, leaves ink (every physics step, not every tick).

Recorded per control tick (:class:`Execution`): time, reference, command, joint readings, and
for evaluation only the simulator's brush tip and the brush-paper contact force.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from shapeshaper.errors import SimulationError, UserError

__all__ = [
    "DEFAULT_CONTROL_HZ",
    "DRAW_SPEED_M_S",
    "ServoCompensation",
    "ServoController",
    "Schedule",
    "plan_schedule",
    "trajectory_times",
    "Execution",
    "execute",
    "sample_period",
    "sample_times",
    "lifted_pose",
    "MAX_TIP_SPEED_M_S",
    "MAX_JOINT_SPEED_RAD_S",
    "PHASE_APPROACH",
    "PHASE_DRAW",
    "PHASE_HOLD",
]

DEFAULT_CONTROL_HZ = 100.0
"""Rate at which joint commands are streamed to the servos, Hz (iCub's positionDirect rate)."""
DRAW_SPEED_M_S = 0.06
"""Mean brush-tip speed of the time scaling (:func:`sample_period`), m/s."""
MAX_TIP_SPEED_M_S = 0.08
"""Brush-tip speed :func:`sample_times` slows the command set down to, m/s."""
MAX_JOINT_SPEED_RAD_S = 1.0
"""Joint speed :func:`sample_times` slows the command set down to, rad/s."""
PHASE_APPROACH, PHASE_DRAW, PHASE_HOLD = 0, 1, 2
"""Phases of an execution: moving to the first sample, playing the trajectory, holding the last."""


@dataclass(frozen=True)
class ServoCompensation:
    """The controller's correction of the position servos' lag (encoders and commands only).

    Attributes:
        velocity_lead: add ``(kv / kp) q_ref'`` (the PD servo's steady lag) to the command.
        hold_lead: evaluate the reference half a control period ahead (the hold's mean delay).
        integral_per_s: gain of the encoder-error integral, 1/s (0 disables it).
        integral_limit_rad: clamp of the integral correction per joint, rad (anti-windup).
    """

    velocity_lead: bool = True
    hold_lead: bool = True
    integral_per_s: float = 5.0
    integral_limit_rad: float = 0.03

    def __post_init__(self) -> None:
        if not (self.integral_per_s >= 0.0 and self.integral_limit_rad >= 0.0):
            raise UserError("servo compensation gains must be >= 0")


@dataclass(frozen=True, eq=False)
class Execution:
    """What happened while a motor command set was executed (per control tick).

    Attributes:
        t: (K,) tick times from the start of the execution, s (robot time).
        phase: (K,) ``PHASE_APPROACH`` / ``PHASE_DRAW`` / ``PHASE_HOLD``.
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


def sample_period(p_tip_world: np.ndarray, *, speed_m_s: float = DRAW_SPEED_M_S,
                  min_duration_s: float = 0.5) -> float:
    """Robot seconds per command-set sample so that the planned tip moves at ``speed_m_s`` on average.

    Args:
        p_tip_world: (n, 3) tip path predicted by the internal model for the command set, m.
        speed_m_s: mean tip speed wanted, m/s.
        min_duration_s: the whole trajectory takes at least this long, s.
    """
    p = np.asarray(p_tip_world, float).reshape(-1, 3)
    if len(p) < 2 or not np.all(np.isfinite(p)):
        raise UserError("the planned tip path needs >= 2 finite points")
    if not speed_m_s > 0:
        raise UserError(f"drawing speed must be > 0 m/s, got {speed_m_s}")
    length = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
    return max(length / speed_m_s, min_duration_s) / (len(p) - 1)


def sample_times(p_tip_world: np.ndarray, q_traj: np.ndarray | None = None, *,
                 speed_m_s: float = DRAW_SPEED_M_S, max_speed_m_s: float = MAX_TIP_SPEED_M_S,
                 max_joint_speed_rad_s: float = MAX_JOINT_SPEED_RAD_S, min_duration_s: float = 0.5,
                 smooth_frac: float = 0.01) -> np.ndarray:
    """Robot time (n,) of each command-set sample, s: uniform at :func:`sample_period`, slowed down
    wherever the planned tip would exceed ``max_speed_m_s`` (or a joint ``max_joint_speed_rad_s``).

    The PMP's TBG gates end with steep deadline steps (a sample moving the tip 20x the mean): a
    uniform time scaling would ask the arm for ~1 m/s there. The path is kept, only its timing
    is stretched; the stretch is spread (max filter, then moving average, over ``smooth_frac`` of
    the samples) so the speed changes smoothly.
    """
    dt0 = sample_period(p_tip_world, speed_m_s=speed_m_s, min_duration_s=min_duration_s)
    p = np.asarray(p_tip_world, float).reshape(-1, 3)
    need = np.linalg.norm(np.diff(p, axis=0), axis=1) / max_speed_m_s
    if q_traj is not None:
        q = np.asarray(q_traj, float)
        if q.shape[0] != len(p):
            raise UserError(f"q_traj has {q.shape[0]} samples, the tip path {len(p)}")
        need = np.maximum(need, np.abs(np.diff(q, axis=0)).max(axis=1) / max_joint_speed_rad_s)
    dt = np.maximum(dt0, need)
    w = max(1, int(round(smooth_frac * len(dt))) | 1)
    if w > 1 and len(dt) > w:
        pad = np.pad(dt, w // 2, mode="edge")
        win = np.lib.stride_tricks.sliding_window_view(pad, w).max(axis=1)
        pad = np.pad(win, w // 2, mode="edge")
        dt = np.convolve(pad, np.ones(w) / w, mode="valid")
    return np.concatenate([[0.0], np.cumsum(dt)])


def lifted_pose(model: mujoco.MjModel, q: np.ndarray, lift_m: float = 0.01) -> np.ndarray:
    """Driven joint angles (10,) with the brush tip ``lift_m`` nearer the robot (-y, off the paper)
    than at ``q``, trunk unchanged (damped least squares on the robot's own kinematics), rad."""
    from shapeshaper import config
    from shapeshaper.world import reach

    q = np.asarray(q, float).reshape(len(config.DRIVEN_JOINTS))
    data = mujoco.MjData(model)
    data.qpos[:] = model.key_qpos[model.key("home").id]
    jids = [model.joint(n).id for n in config.DRIVEN_JOINTS]
    data.qpos[[model.jnt_qposadr[j] for j in jids]] = q
    mujoco.mj_kinematics(model, data)
    target = data.site("brush_tip").xpos - np.array([0.0, float(lift_m), 0.0])
    sol = reach.solve_tip_ik(model, target, axis_world=None, q_init=q, trunk_weight=0.0, posture_gain=0.0)
    out = sol.q.copy()
    out[:3] = q[:3]
    return out


def _tip_y(model: mujoco.MjModel, q: np.ndarray) -> float:
    from shapeshaper import config

    data = mujoco.MjData(model)
    data.qpos[:] = model.key_qpos[model.key("home").id]
    jids = [model.joint(n).id for n in config.DRIVEN_JOINTS]
    data.qpos[[model.jnt_qposadr[j] for j in jids]] = q
    mujoco.mj_kinematics(model, data)
    return float(data.site("brush_tip").xpos[1])


def _interp(t_s: np.ndarray, q: np.ndarray, t: float) -> np.ndarray:
    """Linear interpolation of the (n, nq) samples ``q`` at times ``t_s``, held outside."""
    if t <= t_s[0]:
        return q[0].copy()
    if t >= t_s[-1]:
        return q[-1].copy()
    k = int(np.searchsorted(t_s, t, side="right")) - 1
    w = (t - t_s[k]) / (t_s[k + 1] - t_s[k])
    return (1.0 - w) * q[k] + w * q[k + 1]


def _min_jerk(q0: np.ndarray, q1: np.ndarray, duration: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    s = np.linspace(0.0, 1.0, n)
    w = 10 * s**3 - 15 * s**4 + 6 * s**5
    return s * duration, q0 + w[:, None] * (q1 - q0)


def trajectory_times(q_traj: np.ndarray, dt_traj: float | np.ndarray, nq: int) -> np.ndarray:
    """Validated sample times (n,) of a joint trajectory, from 0, s (``dt_traj``: a period or times).

    Raises:
        UserError: a malformed trajectory or timing.
    """
    q_traj = np.asarray(q_traj, float)
    if q_traj.ndim != 2 or q_traj.shape[1] != nq or len(q_traj) < 2:
        raise UserError(f"the joint trajectory must be (n >= 2, {nq}), got {q_traj.shape}")
    if not np.all(np.isfinite(q_traj)):
        raise UserError("the joint trajectory contains NaN or infinite values")
    dt_arr = np.asarray(dt_traj, float)
    if dt_arr.ndim == 0:
        if not (dt_arr > 0 and np.isfinite(dt_arr)):
            raise UserError(f"dt_traj must be > 0 s, got {float(dt_arr)}")
        return np.arange(len(q_traj)) * float(dt_arr)
    t_s = dt_arr.reshape(-1) - dt_arr.reshape(-1)[0]
    if len(t_s) != len(q_traj) or not np.all(np.diff(t_s) > 0):
        raise UserError(f"sample times must be {len(q_traj)} increasing values")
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
        t = k * self.h
        if t < self.t0_draw - 1e-12:
            return PHASE_APPROACH
        return PHASE_DRAW if t <= self.t_end_draw + 1e-12 else PHASE_HOLD


def plan_schedule(model: mujoco.MjModel, q_now: np.ndarray, q_traj: np.ndarray, t_s: np.ndarray, h: float, *,
                  approach_s: float | None = None, approach_speed_rad_s: float = 0.6, pen_down_s: float = 0.4,
                  pen_down_lift_m: float = 0.01, hold_s: float = 0.3) -> Schedule:
    """The reference of an execution from the joint readings ``q_now`` (see :func:`execute`)."""
    from shapeshaper import config

    q_now = np.asarray(q_now, float)
    auto = approach_s is None
    dist = float(np.max(np.abs(q_traj[0] - q_now)))
    if auto:
        approach_s = 0.0 if dist < 2e-3 else max(0.2, 1.875 * dist / approach_speed_rad_s)
    t_parts, q_parts = [], []
    t0_draw = 0.0
    if approach_s > 0.0:
        waypoints = [q_now]
        durations = []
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
    t_end_draw = t0_draw + float(t_s[-1])
    n_ticks = int(np.ceil((t_end_draw + max(hold_s, 0.0)) / h - 1e-9)) + 1
    return Schedule(np.concatenate(t_parts), np.concatenate(q_parts), t0_draw, t_end_draw, n_ticks, h)


class ServoController:
    """The robot's joint controller: commands from the schedule and the encoders only.

    ``q_cmd = q_ref(t + h/2) + (kv/kp) q_ref'(t + h/2) + Ki * integral(q_ref - q_read)``, clipped
    to the actuators' ranges (the module docstring explains each term). The servo gains are the
    robot's own motor-board settings, read from its actuators.
    """

    def __init__(self, model: mujoco.MjModel, actuator_ids, ctrl_min, ctrl_max, schedule: Schedule,
                 servo: ServoCompensation = ServoCompensation()):
        ids = np.asarray(actuator_ids)
        kp = model.actuator_gainprm[ids, 0]
        kv = -model.actuator_biasprm[ids, 2]
        self.schedule = schedule
        self.servo = servo
        self.lead_v = kv / kp if servo.velocity_lead else np.zeros(len(ids))
        self.lead_t = 0.5 * schedule.h if servo.hold_lead else 0.0
        self.lo, self.hi = np.asarray(ctrl_min, float), np.asarray(ctrl_max, float)
        self.integ = np.zeros(len(ids))

    def command(self, k: int, q_read: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(reference, command) at tick ``k`` given the joint readings, rad."""
        sch, h, lt = self.schedule, self.schedule.h, self.lead_t
        t = k * h
        q_ref = _interp(sch.t, sch.q, t)
        q_ahead = _interp(sch.t, sch.q, t + lt)
        qd = (_interp(sch.t, sch.q, t + lt + 0.5 * h) - _interp(sch.t, sch.q, t + lt - 0.5 * h)) / h
        if self.servo.integral_per_s > 0.0:
            self.integ = np.clip(self.integ + self.servo.integral_per_s * h * (q_ref - q_read),
                                 -self.servo.integral_limit_rad, self.servo.integral_limit_rad)
        return q_ref, np.clip(q_ahead + self.lead_v * qd + self.integ, self.lo, self.hi)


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
) -> Execution:
    """Drive the room's 10 position actuators through the joint trajectory ``q_traj``.

    Args:
        room: a :class:`~shapeshaper.world.DrawingRoom` (its state is advanced, not reset).
        q_traj: (n, 10) joint trajectory (the motor command set), rad, columns in
            ``config.DRIVEN_JOINTS`` order.
        dt_traj: robot seconds between samples (scalar; see :func:`sample_period`) or (n,)
            increasing sample times, s.
        control_hz: command rate, Hz; must divide the physics rate.
        on_step: called as ``on_step(room)`` after every physics step.
        ink: an :class:`~shapeshaper.world.ink.Ink` fed after every physics step (then finished).
        servo: the lag compensation.
        approach_s: duration of the minimum-jerk move from the current joint readings to
            ``q_traj[0]`` (None: from the distance, at a peak speed ``approach_speed_rad_s``;
            no move when already there).
        pen_down_s, pen_down_lift_m: when the first sample has the tip on the paper (by the
            robot's own kinematics), the approach goes to a pose ``pen_down_lift_m`` above it
            and comes down in ``pen_down_s`` - a pen-down, instead of landing on the way.
        hold_s: the last sample is held this long at the end, s.

    Raises:
        UserError: malformed trajectory or timing. SimulationError: the physics diverged.
    """
    q_traj = np.asarray(q_traj, float)
    nq = len(room.joint_names)
    t_s = trajectory_times(q_traj, dt_traj, nq)
    dt = room.timestep
    if not (control_hz > 0 and np.isfinite(control_hz)):
        raise UserError(f"control rate must be > 0 Hz, got {control_hz}")
    sub_f = 1.0 / (control_hz * dt)
    n_sub = int(round(sub_f))
    if n_sub < 1 or abs(sub_f - n_sub) > 1e-6:
        raise UserError(f"control rate {control_hz:g} Hz must divide the physics rate {1.0 / dt:g} Hz "
                        f"(e.g. {', '.join(f'{1.0 / (k * dt):g}' for k in (1, 2, 4, 5, 10))})")
    h = n_sub * dt
    sched = plan_schedule(room.model, room.joint_readings(), q_traj, t_s, h, approach_s=approach_s,
                          approach_speed_rad_s=approach_speed_rad_s, pen_down_s=pen_down_s,
                          pen_down_lift_m=pen_down_lift_m, hold_s=hold_s)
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
    for k in range(n_ticks):
        q_read = room.joint_readings()
        q_ref, q_cmd = ctrl.command(k, q_read)
        T[k] = k * h
        phase[k] = sched.phase(k)
        Q_ref[k], Q_cmd[k], Q_read[k] = q_ref, q_cmd, q_read
        P_tip[k] = d.site_xpos[tip_site]
        room.command(q_cmd)
        fmax = 0.0
        for _ in range(n_sub):
            room.step(1)
            f = probe.on_step(d)
            if f > fmax:
                fmax = f
            if on_step is not None:
                on_step(room)
        F[k] = fmax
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
        from shapeshaper.world.ink import brush_paper_contact

        self._fn = brush_paper_contact
        self.model = model
        self._tip = model.geom("brush_tip_geom").id
        self._paper = model.geom("paper").id
        self._f6 = np.zeros(6)

    def on_step(self, data: mujoco.MjData) -> float:
        return self._fn(self.model, data, self._tip, self._paper, self._f6)[0]
