"""The robot's joint controller: commands from its schedule and its joint encoders only.

    q_cmd(t_k) = q_ref(t_k + h/2) + (kv / kp) q_ref'(t_k + h/2) + Ki * sum_j (q_ref(t_j) - q_read(t_j)) h

(``h`` = control period). The velocity lead cancels the lag of a PD position servo
``tau = kp (q_cmd - q) - kv q'`` (the servo gains are the robot's own motor-board settings, read
from its actuators); evaluating the reference half a period ahead cancels the mean delay of
holding each command for a period; the encoder integral (anti-windup clamped) removes what is
left (joint friction, contact loads). No simulator truth is used.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.world.schedule import Schedule

__all__ = ["ServoCompensation", "ServoController"]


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
            raise InvalidArgumentError("servo compensation gains must be >= 0")


class ServoController:
    """The robot's joint controller: commands from the schedule and the encoders only.

    ``q_cmd = q_ref(t + h/2) + (kv/kp) q_ref'(t + h/2) + Ki * integral(q_ref - q_read)``, clipped
    to the actuators' ranges (the module docstring explains each term).

    Args:
        model: the drawing-room model (its actuators' gains are the servo gains).
        actuator_ids: (n,) the driven joints' position actuators.
        ctrl_min, ctrl_max: (n,) the actuators' command ranges, rad.
        schedule: the reference to follow.
        servo: the lag compensation.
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
        q_ref = sch.reference_at(t)
        q_ahead = sch.reference_at(t + lt)
        qd = (sch.reference_at(t + lt + 0.5 * h) - sch.reference_at(t + lt - 0.5 * h)) / h
        if self.servo.integral_per_s > 0.0:
            self.integ = np.clip(self.integ + self.servo.integral_per_s * h * (q_ref - q_read),
                                 -self.servo.integral_limit_rad, self.servo.integral_limit_rad)
        return q_ref, np.clip(q_ahead + self.lead_v * qd + self.integ, self.lo, self.hi)
