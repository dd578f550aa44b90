"""Touching a calibration sheet: 2-D/3-D pairs on the paper itself, for the eyes' DLT.

Babbling (Appendix A) shows the eyes the brush's marker in free space, never nearer than a few
centimetres to the paper, so a DLT learned from it alone is extrapolated where the drawing is.
Beyond the paper, the robot also touches a calibration sheet with its brush at points it chooses
over its drawing area, and the eyes find the ink dots:

1. **Where to touch**: a grid over the drawing area (``grid`` points, ``area_frac`` of its half
   sizes), reached in the robot's own body frame. The robot does not know where the paper is: it
   hovers ``hover_back_m`` behind its home pose's depth (the brush ~4.5 cm short of the paper)
   and moves forward along its own y axis (a guarded move, ``approach_speed_m_s``), at most
   ``max_travel_m``.
2. **Feeling the touch**: from its joint torques (the iCub's arms estimate them from their
   force/torque sensors; here the position actuators' efforts) and the Jacobian of its internal
   body model it estimates the force on the brush tip, ``F = -(J^T)^+ (tau - tau_free)``, where
   ``tau_free`` is the torque trend of the free approach (a line in the travel, fitted over the
   12 mm before the touch). At ``stop_force_n`` it stops, holds ``hold_s`` (the ink dot forms) and
   backs off.
3. **Where the paper was**: the sponge and the bristles give way linearly, so the force grows
   linearly with the travel after the touch; the line through the samples between
   ``fit_force_n`` is extrapolated to zero force, the travel at which the bristle ball met the
   paper at rest (where the eyes see the dot afterwards). The 3-D point is that ball's point
   facing the approach (the ball's centre plus its radius along the approach), from the body
   model's brush-tip and marker sites.
4. **Seeing the dots**: with all dots made, the arm goes out of view
   (:func:`~shapeshaper.world.poses.look_pose`); each eye's view of the sheet is compared with its
   view of the blank sheet from the same place (:func:`~shapeshaper.vision.dots.find_dots`) and
   each dot matched to where the babbling DLT expects it.

The sheet is then replaced by a blank one: no trace of the calibration on any lesson's paper.
The simulator's truth is used by nothing here (the tests and the calibration's ``eval`` compare
against it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.lesson.touch_kernels import check_force

__all__ = ["TouchConfig", "TouchResult", "felt_plane", "touch_sheet"]


@dataclass(frozen=True)
class TouchConfig:
    """How the robot touches its calibration sheet.

    Attributes:
        grid: touch points along x and along z over the drawing area.
        area_frac: the grid spans this fraction of the drawing area's half sizes.
        approach_speed_m_s: speed of the guarded move toward the paper, m/s.
        max_travel_m: the guarded move gives up after this much travel, m.
        hover_back_m: the guarded moves start this far behind the home pose's brush depth (toward
            the robot), m: the paper may be nearer than the home pose expects (a board moved or
            tilted toward the robot), and the free approach needs ~16 mm before the touch.
        stop_force_n: estimated tip force at which the move stops, N.
        fit_force_n: (low, high) force band of the samples whose line gives the touch, N.
        hold_s: time held at ``stop_force_n`` (the ink dot forms), s.
        move_s: duration of the moves between hover points, s.
        match_px: a dot is matched to the babbling DLT's expectation within this distance, px.
        weight: each touch pair counts this many times in the DLT fit (babbling pairs once).
        stiffness_tolerance: a touch whose felt stiffness (force over travel) differs from the
            sheet's median by more than this fraction is dropped.
    """

    grid: tuple[int, int] = (5, 4)
    area_frac: float = 0.85
    approach_speed_m_s: float = 0.02
    max_travel_m: float = 0.08
    hover_back_m: float = 0.015
    stop_force_n: float = 0.6
    fit_force_n: tuple[float, float] = (0.1, 0.5)
    hold_s: float = 0.15
    move_s: float = 0.4
    match_px: float = 6.0
    weight: int = 3
    stiffness_tolerance: float = 0.35

    def __post_init__(self) -> None:
        if not (1 <= self.grid[0] <= 20 and 1 <= self.grid[1] <= 20):
            raise InvalidArgumentError(f"the touch grid must be 1..20 points each way, got {self.grid}")
        if not (0.0 < self.area_frac <= 1.0):
            raise InvalidArgumentError(f"area_frac must be in (0, 1], got {self.area_frac}")
        if not (0.0 < self.approach_speed_m_s <= 0.1 and 0.0 < self.max_travel_m <= 0.15
                and 0.0 <= self.hover_back_m <= 0.05):
            raise InvalidArgumentError("the guarded move needs 0 < speed <= 0.1 m/s, 0 < travel <= 0.15 m and "
                                       "0 <= hover_back <= 0.05 m")
        lo, hi = self.fit_force_n
        if not (0.0 < lo < hi <= self.stop_force_n):
            raise InvalidArgumentError(f"need 0 < fit_force_n low < high <= stop_force_n, got {self.fit_force_n}")
        if self.weight < 1:
            raise InvalidArgumentError(f"weight must be >= 1, got {self.weight}")


@dataclass(frozen=True)
class TouchResult:
    """The pairs a touched sheet gives.

    Attributes:
        p_contact_world: (N, 3) where the body model says the brush met the paper, m.
        uv_left, uv_right: (N, 2) the dots' centres in each eye, px.
        n_touched: guarded moves that felt the paper (of ``n_targets``); the pairs are those whose
            dot both eyes found and whose touch felt like the others.
        n_targets: touch points tried.
        stiffness_n_m: per touch, the slope of force over travel after the touch, N/m.
        paper_point_world, paper_normal_world: the plane through the touches (least squares), m;
            the normal points away from the robot. NaN with fewer than 3 touches.
        plane_rms_mm: the touches' distances from that plane, RMS, mm.
    """

    p_contact_world: np.ndarray
    uv_left: np.ndarray
    uv_right: np.ndarray
    n_touched: int
    n_targets: int
    stiffness_n_m: np.ndarray
    paper_point_world: np.ndarray
    paper_normal_world: np.ndarray
    plane_rms_mm: float


def felt_plane(p_world: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The plane through touched points (N, 3), m: (point, unit normal toward +y, RMS distance mm)."""
    p = np.asarray(p_world, float).reshape(-1, 3)
    if len(p) < 3:
        nan = np.full(3, np.nan)
        return nan, nan, float("nan")
    c = p.mean(axis=0)
    _, _, vt = np.linalg.svd(p - c, full_matrices=False)
    n = vt[2] if vt[2][1] >= 0 else -vt[2]
    return c, n, float(1000.0 * np.sqrt(np.mean(((p - c) @ n) ** 2)))


def _targets(cfg: TouchConfig, center_world: np.ndarray, half_m: np.ndarray) -> np.ndarray:
    gx, gz = np.meshgrid(np.linspace(-1.0, 1.0, cfg.grid[0]) if cfg.grid[0] > 1 else np.zeros(1),
                         np.linspace(1.0, -1.0, cfg.grid[1]) if cfg.grid[1] > 1 else np.zeros(1))
    gx[1::2] = gx[1::2, ::-1]  # a boustrophedon: short moves between neighbours
    return np.column_stack([center_world[0] + cfg.area_frac * half_m[0] * gx.ravel(),
                            center_world[2] + cfg.area_frac * half_m[1] * gz.ravel()])


class _Arm:
    """The arm as the robot drives it: commands, encoders, joint torques, internal body model."""

    def __init__(self, room, tip_chain, marker_chain, sheet):
        self.room = room
        self.sheet = sheet
        self.tip = tip_chain
        self.marker = marker_chain
        self.q_cmd = room.joint_readings()
        # the trunk holds the head (and the eyes) still
        self.free = np.array([n not in room.body.trunk_joints for n in room.joint_names])
        self.arm = np.flatnonzero(self.free)

    def ik(self, p_world: np.ndarray, q0: np.ndarray, iterations: int = 200) -> np.ndarray:
        q = self.tip.track(q0, np.tile(np.asarray(p_world, float), (iterations, 1)), free=self.free, tol_m=1e-7,
                           q_min=self.room.q_min, q_max=self.room.q_max)
        return q[-1] if len(q) else np.array(q0, float)

    def toward(self, q0: np.ndarray, p_cmd_world: np.ndarray) -> np.ndarray:
        """Commands (k, n) moving the tip along ``p_cmd_world`` (k, 3): one IK step per point."""
        return self.tip.track(q0, p_cmd_world, free=self.free, q_min=self.room.q_min, q_max=self.room.q_max)

    def move(self, q_to: np.ndarray, seconds: float) -> None:
        from shapeshaper.profiles import minimum_jerk

        n = max(1, int(round(seconds / self.room.timestep)))
        q_from = self.q_cmd.copy()
        w = minimum_jerk(np.linspace(0.0, 1.0, n + 1)[1:])
        self.drive(q_from + w[:, None] * (q_to - q_from))

    def drive(self, q_cmds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Play the commands (k, n), one physics step each, the sheet recording; the joint readings
        and torques (k, n) after each step."""
        q_cmds = np.asarray(q_cmds, float)
        out = self.room.drive(q_cmds, after_step=self.sheet.on_step, readings=True)
        self.q_cmd = q_cmds[-1].copy()
        return out

    def torques(self) -> np.ndarray:
        return self.room.joint_torques()


def _contact_point(arm: _Arm, q: np.ndarray, direction: np.ndarray, radius_m: float) -> np.ndarray:
    """The bristle ball's point facing ``direction`` at ``q``: its centre (the tip site moved back
    by the radius along the brush axis) plus the radius along ``direction``, m."""
    p_tip, p_marker = arm.tip.fk(q), arm.marker.fk(q)
    axis = (p_tip - p_marker) / np.linalg.norm(p_tip - p_marker)
    return p_tip - radius_m * axis + radius_m * direction


def _force(J_arm: np.ndarray, tau_dev: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Tip force along ``d`` pushing back (N) from joint torque deviations ``tau_dev`` (N, n) and
    the arm's position Jacobians ``J_arm`` (N, 3, n): least squares ``J^T F = -tau_dev``."""
    J = np.asarray(J_arm, float).reshape(-1, 3, np.shape(J_arm)[-1])
    rhs = -(J @ np.asarray(tau_dev, float).reshape(len(J), -1, 1))  # the normal equations J J^T F = -J tau
    F = np.linalg.solve(J @ np.swapaxes(J, 1, 2), rhs)
    return -(F.reshape(-1, 3) @ d)


def _trend(s: np.ndarray, taus: np.ndarray, sel: np.ndarray) -> np.ndarray:
    """Coefficients (2, n) of the torque's straight line in the travel over the samples ``sel``."""
    x, y = s[sel], taus[sel]
    dx = x - x.mean()
    slope = (dx @ (y - y.mean(axis=0))) / (dx @ dx)
    return np.vstack([y.mean(axis=0) - slope * x.mean(), slope])


FREE_WINDOW_M = (0.014, 0.004)
"""The free approach's torque trend is fitted over the travel from 14 mm to 4 mm before the
current sample: the touch, felt at ``stop_force_n`` after ~3 mm of pressing, lies after it."""


def _trend_before(s: np.ndarray, taus: np.ndarray, upto: int) -> np.ndarray | None:
    far, near = FREE_WINDOW_M
    sel = (s > s[upto] - far) & (s < s[upto] - near)
    sel[upto + 1:] = False
    return _trend(s, taus, sel) if sel.sum() >= 10 else None


def _guarded_touch(arm: _Arm, q_hover: np.ndarray, p_hover: np.ndarray, cfg: TouchConfig,
                   radius_m: float) -> tuple[np.ndarray, float] | None:
    """Move forward from the hover point until the paper is felt; (contact point, stiffness) or None."""
    d = np.array([0.0, 1.0, 0.0])  # forward, in the robot's own frame
    dt = arm.room.timestep
    step_m = cfg.approach_speed_m_s * dt
    n_max = int(round(cfg.max_travel_m / step_m))
    q = q_hover.copy()
    n_arm = len(arm.arm)
    # what the arm felt at each step, kept in arrays the trend is fitted on as they fill
    travel = np.empty(n_max)
    taus = np.empty((n_max, n_arm))
    Js = np.empty((n_max, 3, n_arm))
    qs = np.empty((n_max, len(q)))
    stop = None
    k = 0
    # the commands depend on the planned line only (one IK step per point from the previous
    # command), so they are planned 100 steps ahead
    plan, plan_from = np.empty((0, len(q))), 0
    while k < n_max:
        # the force is checked at every 5th step (0, 5, 10, ...): each batch of steps ends on one
        m = min(n_max - k, 1 if k == 0 else 5)
        if k + m > plan_from + len(plan):
            plan_to = min(n_max, k + 100)
            plan = arm.toward(q, p_hover + np.outer(np.arange(k + 1, plan_to + 1) * step_m, d))
            plan_from = k
        q_cmds = plan[k - plan_from: k - plan_from + m]
        q = q_cmds[-1]
        q_read, tau = arm.drive(q_cmds)
        p_read, J_read = arm.tip.fk_jacobian(q_read)
        travel[k: k + m] = (p_read - p_hover) @ d
        taus[k: k + m] = tau[:, arm.arm]
        Js[k: k + m] = J_read[:, :, arm.arm]
        qs[k: k + m] = q_read
        k += m
        last = k - 1
        if last % 5 == 0 and travel[last] > FREE_WINDOW_M[0] + 0.002:
            # NaN (no trend yet) never stops
            if check_force(travel, taus, Js[last], last, *FREE_WINDOW_M, d, 10) >= cfg.stop_force_n:
                stop = last
                break
    n_hold = int(round(cfg.hold_s / dt)) if stop is not None else 0
    if n_hold:
        arm.drive(np.tile(q, (n_hold, 1)))
    arm.move(q_hover, cfg.move_s)
    if stop is None:
        return None
    s, T, JJ = travel[: stop + 1], taus[: stop + 1], Js[: stop + 1]
    coef = _trend_before(s, T, stop)
    assert coef is not None
    f = _force(JJ[: stop + 1], T[: stop + 1] - coef[0] - np.outer(s[: stop + 1], coef[1]), d)
    lo, hi = cfg.fit_force_n
    below = np.flatnonzero(f < lo)
    first = int(below[-1]) + 1 if len(below) else 0
    band = np.arange(first, stop + 1)
    band = band[f[band] <= hi]
    if len(band) < 3:
        return None
    k_n_m, f0 = np.polyfit(s[band], f[band], 1)
    if k_n_m <= 0.0:
        return None
    s0 = -f0 / k_n_m
    i = int(np.clip(np.searchsorted(s, s0), 1, len(s) - 1))
    w = float(np.clip((s0 - s[i - 1]) / max(s[i] - s[i - 1], 1e-12), 0.0, 1.0))
    q0 = (1.0 - w) * qs[i - 1] + w * qs[i]
    return _contact_point(arm, q0, d, radius_m), float(k_n_m)


def _consistent(stiffness_n_m: np.ndarray, cfg: TouchConfig) -> np.ndarray:
    """Touches whose felt stiffness is within ``cfg.stiffness_tolerance`` of the sheet's median."""
    k = np.asarray(stiffness_n_m, float)
    return np.abs(k - np.median(k)) <= cfg.stiffness_tolerance * np.median(k)


def touch_sheet(room, tip_chain, marker_chain, L_left: np.ndarray, L_right: np.ndarray,
                cfg: TouchConfig = TouchConfig()) -> TouchResult:
    """Touch a fresh calibration sheet in ``room`` at a grid over the drawing area and find the dots.

    ``L_left``, ``L_right``: the babbling DLTs (to tell which dot is which). The room's paper is
    blank again afterwards and the arm back at home.
    """
    from shapeshaper.vision.dlt import project
    from shapeshaper.vision.dots import find_dots, match_dots
    from shapeshaper.world.ink import Ink
    from shapeshaper.world.poses import look_pose

    room.reset(fresh_paper=True)
    sheet = Ink(room.model)  # the calibration sheet
    radius_m = float(room.model.geom("brush_tip_geom").size[0])
    arm = _Arm(room, tip_chain, marker_chain, sheet)
    q_home = room.q_home
    q_look = look_pose(room.model)
    arm.move(q_look, 2 * cfg.move_s)
    arm.room.step(int(round(0.1 / room.timestep)))
    sheet.upload(room.renderer)
    blank = room.render_pair()
    y_hover = float(tip_chain.fk(q_home)[1]) - cfg.hover_back_m
    arm.move(q_home, 2 * cfg.move_s)
    area = room.body  # where this body draws: the robot's set-up knowledge, not the board's true pose
    targets = _targets(cfg, np.array(area.area_center_world), np.array(area.area_half_m))
    points, stiff = [], []
    q = q_home
    for x, z in targets:
        p_hover = np.array([x, y_hover, z])
        q = arm.ik(p_hover, q)
        arm.move(q, cfg.move_s)
        got = _guarded_touch(arm, q, p_hover, cfg, radius_m)
        if got is not None:
            points.append(got[0])
            stiff.append(got[1])
    arm.move(q_home, cfg.move_s)
    arm.move(q_look, 2 * cfg.move_s)
    arm.room.step(int(round(0.1 / room.timestep)))
    sheet.upload(room.renderer)
    seen = room.render_pair()
    P = np.array(points, float).reshape(-1, 3)
    uv = []
    for L, img, ref in ((L_left, seen[0], blank[0]), (L_right, seen[1], blank[1])):
        found = find_dots(img, ref)
        idx = match_dots(found, project(L, P), cfg.match_px) if len(P) else np.zeros(0, int)
        uv.append((found, idx))
    ok = (uv[0][1] >= 0) & (uv[1][1] >= 0)  # the dot seen by both eyes
    # every touch of one sheet feels the same sponge: a touch that felt it much softer or stiffer
    # than the others was not a clean press along the approach (the brush slid, or the torque
    # estimate was off), and its point is not trusted
    k = np.array(stiff, float)
    if len(k):
        ok &= _consistent(k, cfg)
    room.reset(fresh_paper=True)
    # the felt plane: every touch that felt like the others (the eyes need not have seen its dot)
    c, n, rms = felt_plane(P[_consistent(k, cfg)] if len(k) else P)
    return TouchResult(P[ok], uv[0][0][uv[0][1][ok]], uv[1][0][uv[1][1][ok]], len(P), len(targets),
                       k[ok], c, n, rms)
