"""The robot-time timing of a motor command set: how fast the brush tip goes.

The PMP's motor command set (:attr:`shapeshaper.motor.MentalSimulation.q`, e.g. 7500 x 10
samples) is a joint trajectory in mental time; execution plays it in robot time, one time per
sample.

:func:`sample_period` picks a uniform period so that the brush tip predicted by the internal model
moves at ``DRAW_SPEED_M_S`` (60 mm/s) on average: a 100 mm line takes ~1.7 s of robot time, the
benchmark 'S' (~100 mm tall, 256 mm of path) 4.3 s. A minimum-jerk profile peaks at 1.9x the mean
(~110 mm/s), which keeps the tracking error of the position servos to ~1 mm.

The PMP's command sets are not minimum-jerk: each TBG deadline ends in a steep step (one sample
moving the tip 20x the mean), so :func:`sample_times` (use it for PMP output) also stretches the
timing wherever the tip would exceed ``MAX_TIP_SPEED_M_S`` (80 mm/s) or a joint
``MAX_JOINT_SPEED_RAD_S``: the benchmark 'S' then takes ~6.3 s. A faster cap lets the servos'
velocity lead overshoot each deadline step (a small hook in the ink at every target).
"""

from __future__ import annotations

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.shapes.geometry import path_length, segment_lengths

__all__ = [
    "DRAW_SPEED_M_S",
    "MAX_TIP_SPEED_M_S",
    "MAX_JOINT_SPEED_RAD_S",
    "sample_period",
    "sample_times",
]

DRAW_SPEED_M_S = 0.06
"""Mean brush-tip speed of the time scaling (:func:`sample_period`), m/s."""
MAX_TIP_SPEED_M_S = 0.08
"""Brush-tip speed :func:`sample_times` slows the command set down to, m/s."""
MAX_JOINT_SPEED_RAD_S = 1.0
"""Joint speed :func:`sample_times` slows the command set down to, rad/s."""


def sample_period(p_tip_world: np.ndarray, *, speed_m_s: float = DRAW_SPEED_M_S,
                  min_duration_s: float = 0.5) -> float:
    """Robot seconds per command-set sample so that the planned tip moves at ``speed_m_s`` on average.

    Args:
        p_tip_world: (n, 3) tip path predicted by the internal model for the command set, m.
        speed_m_s: mean tip speed wanted, m/s.
        min_duration_s: the whole trajectory takes at least this long, s.

    Raises:
        InvalidArgumentError: fewer than 2 finite points, a speed not > 0.
    """
    p = np.asarray(p_tip_world, float).reshape(-1, 3)
    if len(p) < 2 or not np.all(np.isfinite(p)):
        raise InvalidArgumentError("the planned tip path needs >= 2 finite points")
    if not speed_m_s > 0:
        raise InvalidArgumentError(f"drawing speed must be > 0 m/s, got {speed_m_s}")
    return max(path_length(p) / speed_m_s, min_duration_s) / (len(p) - 1)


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

    Args:
        p_tip_world: (n, 3) tip path predicted by the internal model, m.
        q_traj: (n, 10) the joint trajectory, rad (None: the tip speed alone).

    Raises:
        InvalidArgumentError: see :func:`sample_period`; ``q_traj`` of another length.
    """
    dt0 = sample_period(p_tip_world, speed_m_s=speed_m_s, min_duration_s=min_duration_s)
    p = np.asarray(p_tip_world, float).reshape(-1, 3)
    need = segment_lengths(p) / max_speed_m_s
    if q_traj is not None:
        q = np.asarray(q_traj, float)
        if q.shape[0] != len(p):
            raise InvalidArgumentError(f"q_traj has {q.shape[0]} samples, the tip path {len(p)}")
        need = np.maximum(need, np.abs(np.diff(q, axis=0)).max(axis=1) / max_joint_speed_rad_s)
    dt = np.maximum(dt0, need)
    w = max(1, int(round(smooth_frac * len(dt))) | 1)
    if w > 1 and len(dt) > w:
        pad = np.pad(dt, w // 2, mode="edge")
        win = np.lib.stride_tricks.sliding_window_view(pad, w).max(axis=1)
        pad = np.pad(win, w // 2, mode="edge")
        dt = np.convolve(pad, np.ones(w) / w, mode="valid")
    return np.concatenate([[0.0], np.cumsum(dt)])
