"""The drawing task: what the robot is shown, what it may do, what it sees and what it earns.

:class:`DrawTask` is a :class:`dm_control.rl.control.Task` over the drawing room's
:class:`dm_control.mujoco.Physics` (``room.physics``, named access). One episode:

1. **The lesson.** The teacher draws the shape in front of the robot's still eyes
   (:func:`~shapeshaper.lesson.observe.watch`: again with the arm out of view if its eyes
   lost the pen); the robot perceives it with its learned stereo calibration
   (:func:`~shapeshaper.lesson.observe.observe`): the AVPs and the Concrete Motor Goal (CMG). The
   teacher is deterministic, so the demonstration and its perception are computed once per task
   and shown again, identical, at every episode.
2. **The robot acts** from its home pose (optionally perturbed, ``start_noise_rad``, drawn from the
   task's random state: same seed, same episode) on a fresh sheet of paper. An action is either
   the 10 joint position targets (``control="joints"``) or a brush-tip displacement
   (``control="tip"``) turned into joint targets by the robot's internal model (below), plus a
   *done* flag (last entry, >= 0.5 ends the episode; ``done_action=False`` drops it).
3. **Observations**: the joint encoders, the brush tip from the robot's forward model (the
   kinematic chain of its own MJCF, never the simulator's site), the robot time, and by option the
   demonstration (its CMG critical points ``"avp"`` and/or both eyes' frames ``"demo_frames"``), the
   eyes' current images (``"eyes"``) and the ink raster of the paper (``"ink"``; simulator truth of
   the sheet, like reading the paper off a scanner).
4. **Reward.** Each step, the progress of the ink toward the demonstration: the increase of the
   coverage of the demonstration as placed on the paper (:func:`shapeshaper.metrics.coverage`,
   kept incrementally and equal to it), minus ``stray_weight`` times the length of new ink farther
   than ``stray_mm`` from it (relative to the demonstration's length). At the end, in addition,
   ``score_weight`` times the Eq. 7 score (:func:`shapeshaper.ct.score`) of the ink's critical
   points against the CMG (:func:`shapeshaper.lesson.draw.ink_score`, the score ``teach`` reports
   for a real drawing).

**Tip control** (``control="tip"``): the commanded joint targets ``q_c`` move by one step of the
PMP's admittance-weighted relaxation (Appendix C: ``q' = A J^T F``), solved so that the internal
model's tip moves by the requested displacement ``dx`` (damped least squares in the metric of
the admittances ``A``): ``dq = A J^T (J A J^T + lambda^2 I)^-1 dx``, ``J`` the 3 x 10 Jacobian of
the robot's own chain at ``q_c`` (:meth:`~shapeshaper.motor.KinematicChain.fk_jacobian`). The
base is the last command, not the encoders, so displacements accumulate without the servos'
steady lag.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np
from dm_control.rl import control
from dm_env import specs

from shapeshaper.ct import CP_TYPES
from shapeshaper.errors import UserError
from shapeshaper.goal import MotorGoal
from shapeshaper.linalg import damped_least_squares
from shapeshaper.metrics import distances_to_polylines, resample_polyline
from shapeshaper.shapes.geometry import path_length, segment_lengths
from shapeshaper.shapes.placement import check_scale_or_size

if TYPE_CHECKING:
    from shapeshaper.lesson.demonstration import Demonstration
    from shapeshaper.lesson.observe import Observation

__all__ = [
    "CONTROL_MODES",
    "OBSERVATION_OPTIONS",
    "EnvConfig",
    "InkProgress",
    "DrawTask",
]

CONTROL_MODES = ("joints", "tip")
"""Action modes: absolute joint position targets, or brush-tip displacements (m) per step."""
OBSERVATION_OPTIONS = ("avp", "demo_frames", "eyes", "ink")
"""Optional observations (joint angles, brush tip and time are always observed)."""


MAX_IMAGE_PX = 4096
"""The largest eye image or demonstration frame an observation may have, px per side."""
MAX_CPS = 1024
"""The most critical points the ``"avp"`` observation may have room for."""
_POSITIVE_BOUNDS = {
    "control_hz": (0.0, 500.0),  # at most the physics rate
    "time_limit_s": (0.0, 3600.0),
    "ink_mm_per_px": (0.0, 400.0),  # at most the paper's width
    "max_tip_step_m": (0.0, 1.0),
    "coverage_tol_mm": (0.0, 1000.0),
    "stray_mm": (0.0, 1000.0),
}
"""Settings that must be > their lower and <= their upper bound (units as the fields')."""
_NON_NEGATIVE_BOUNDS = {"tip_damping_m": 1.0, "start_noise_rad": math.pi, "stray_weight": 1e6, "score_weight": 1e6}
"""Settings that must be >= 0 and <= their bound."""


def _finite_real(v) -> bool:
    """A finite real number (not a bool; an int too large for a float is not finite)."""
    if not isinstance(v, (int, float, np.integer, np.floating)) or isinstance(v, bool):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


@dataclass(frozen=True)
class EnvConfig:
    """Settings of one drawing environment.

    Attributes:
        shape: a built-in shape name or a :class:`~shapeshaper.shapes.Shape`.
        scale: size factor of the demonstration on the paper (``None``: 1, or set by ``size_mm``).
        size_mm: instead of ``scale``: the longest side of the drawing on the paper, mm (both
            given: UserError); bounded as ``--size`` (:func:`~shapeshaper.shapes.placement.check_size`),
            scaled down to fit the drawing area when larger.
        seed: seed of the task's random state (start perturbation).
        observations: optional observations, from :data:`OBSERVATION_OPTIONS`.
        control: ``"joints"`` or ``"tip"`` (:data:`CONTROL_MODES`).
        control_hz: action rate, Hz; it must divide the physics rate (500 Hz: 100 Hz = 5 physics
            steps of 2 ms per action).
        time_limit_s: the episode ends (truncated) after this much robot time, s.
        image_size: (height, width) of the eye images and demonstration frames in the
            observations, px (None: the eyes' native 240 x 320; perception always uses native).
        ink_mm_per_px: resolution of the ``"ink"`` raster, mm per pixel (the paper is 400 x 300 mm;
            a multiple of the texture's 0.5 mm).
        max_cps: the ``"avp"`` observation has room for this many critical points.
        max_tip_step_m: bound of each tip-displacement component per action, m (``"tip"``).
        tip_damping_m: ``lambda`` of the tip control's damped least squares, m.
        start_noise_rad: half-width of a uniform perturbation of the arm joints' start pose, rad.
        coverage_tol_mm: a point of the demonstration is covered by ink within this distance, mm.
        stray_mm: ink farther than this from the demonstration is stray, mm.
        stray_weight: penalty per unit of stray ink length relative to the demonstration's length.
        score_weight: weight of the final Eq. 7 score.
        home: the robot's home folder (its cached calibration), see
            :func:`shapeshaper.home.resolve_home`.
        done_action: the action ends with the done flag (False: no flag, episodes end only at
            the time limit - e.g. for random exploration, which would otherwise signal done
            half the time).
        board_tilt_deg: the scene's board tilted about the world x axis, deg (positive: top edge
            away from the robot; at most 15 either way), :class:`~shapeshaper.world.scene.BoardPose`.
        board_offset_mm: the scene's board moved toward the robot (world -y), mm (at most 50
            either way).
        arm, body, tip: which body draws (:class:`~shapeshaper.world.bodies.BodyChoice`: the
            iCub's ``left`` or ``right`` arm, ``planar3``, or an MJCF file with its tip site).
    """

    shape: object = "line"
    scale: float | None = None
    size_mm: float | None = None
    seed: int | None = 0
    observations: tuple[str, ...] = ("avp",)
    control: str = "joints"
    control_hz: float = 100.0
    time_limit_s: float = 10.0
    image_size: tuple[int, int] | None = None
    ink_mm_per_px: float = 2.0
    max_cps: int = 32
    max_tip_step_m: float = 0.002
    tip_damping_m: float = 1e-3
    start_noise_rad: float = 0.0
    coverage_tol_mm: float = 3.0
    stray_mm: float = 10.0
    stray_weight: float = 0.5
    score_weight: float = 1.0
    home: object = None
    done_action: bool = True
    board_tilt_deg: float = 0.0
    board_offset_mm: float = 0.0
    arm: str = "left"
    body: str = "icub"
    tip: str | None = None

    @property
    def body_choice(self):
        """The :class:`~shapeshaper.world.bodies.BodyChoice` that draws."""
        from shapeshaper.world.bodies import BodyChoice

        return BodyChoice(arm=self.arm, body=self.body, tip=self.tip)

    @property
    def board(self):
        """The scene's :class:`~shapeshaper.world.scene.BoardPose`."""
        from shapeshaper.world.scene import BoardPose

        return BoardPose(self.board_tilt_deg, self.board_offset_mm)

    def __post_init__(self) -> None:
        obs = (self.observations,) if isinstance(self.observations, str) else tuple(self.observations)
        bad = [o for o in obs if o not in OBSERVATION_OPTIONS]
        if bad:
            raise UserError(f"unknown observation {bad[0]!r}: choose from {', '.join(OBSERVATION_OPTIONS)}")
        object.__setattr__(self, "observations", tuple(dict.fromkeys(obs)))
        if self.control not in CONTROL_MODES:
            raise UserError(f"unknown control {self.control!r}: choose from {', '.join(CONTROL_MODES)}")
        for name, (lo, hi) in _POSITIVE_BOUNDS.items():
            v = getattr(self, name)
            if not (_finite_real(v) and lo < v <= hi):
                raise UserError(f"{name} must be a number in ({lo:g}, {hi:g}], got {v!r}")
        for name, hi in _NON_NEGATIVE_BOUNDS.items():
            v = getattr(self, name)
            if not (_finite_real(v) and 0 <= v <= hi):
                raise UserError(f"{name} must be a number in [0, {hi:g}], got {v!r}")
        scale, size_mm = check_scale_or_size(self.scale, self.size_mm)
        object.__setattr__(self, "scale", 1.0 if scale is None and size_mm is None else scale)
        object.__setattr__(self, "size_mm", size_mm)
        if self.seed is not None and not (isinstance(self.seed, (int, np.integer)) and not isinstance(self.seed, bool)
                                          and 0 <= self.seed < 2**63):
            raise UserError(f"seed must be None or an integer in [0, 2**63), got {self.seed!r}")
        if self.image_size is not None:
            try:
                hw = tuple(int(v) for v in self.image_size)
            except (TypeError, ValueError, OverflowError):
                raise UserError(f"image_size must be (height, width) in px, got {self.image_size!r}") from None
            if len(hw) != 2 or min(hw) < 8 or max(hw) > MAX_IMAGE_PX:
                raise UserError(f"image_size must be (height, width) of 8 to {MAX_IMAGE_PX} px, "
                                f"got {self.image_size!r}")
            object.__setattr__(self, "image_size", hw)
        if not (isinstance(self.max_cps, (int, np.integer)) and 1 <= self.max_cps <= MAX_CPS):
            raise UserError(f"max_cps must be an integer in [1, {MAX_CPS}], got {self.max_cps!r}")
        from shapeshaper.world.scene import MAX_BOARD_OFFSET_MM, MAX_BOARD_TILT_DEG

        for name, bound in (("board_tilt_deg", MAX_BOARD_TILT_DEG), ("board_offset_mm", MAX_BOARD_OFFSET_MM)):
            v = getattr(self, name)
            if not (_finite_real(v) and -bound <= v <= bound):
                raise UserError(f"{name} must be a number in [{-bound:g}, {bound:g}], got {v!r}")
            object.__setattr__(self, name, float(v))


class InkProgress:
    """Coverage of a reference drawing by growing ink, kept incrementally (paper mm).

    ``coverage`` equals :func:`shapeshaper.metrics.coverage` ``(reference, ink, tol_mm)`` of the
    ink seen so far (same sampling of the reference, same distances), at the cost of only the new
    ink segments per update.
    """

    def __init__(self, reference_mm, tol_mm: float, stray_mm: float):
        self.reference = [np.asarray(s, float).reshape(-1, 2) for s in reference_mm]
        self.tol_mm = float(tol_mm)
        self.stray_mm = float(stray_mm)
        self._pts = np.concatenate([resample_polyline(s, self.tol_mm / 4.0) for s in self.reference])
        self.length_mm = float(sum(path_length(s) for s in self.reference))
        self.reset()

    def reset(self) -> None:
        self.covered = np.zeros(len(self._pts), bool)
        self.stray_length_mm = 0.0
        self._done: list[int] = []

    @property
    def coverage(self) -> float:
        return float(np.mean(self.covered))

    def update(self, strokes) -> tuple[float, float]:
        """Account for the ink ``strokes`` (all of them, growing); returns (coverage gained, new
        stray ink length in mm)."""
        before = self.coverage
        stray = 0.0
        while len(self._done) < len(strokes):
            self._done.append(0)
        for k, s in enumerate(strokes):
            n0 = self._done[k]
            if n0 >= len(s):
                continue
            piece = s[max(0, n0 - 1):]
            self.covered |= distances_to_polylines(self._pts, [piece]) <= self.tol_mm
            if len(piece) >= 2:
                seg = segment_lengths(piece)
                mid = 0.5 * (piece[1:] + piece[:-1])
                far = distances_to_polylines(mid, self.reference) > self.stray_mm
                stray += float(seg[far].sum())
            self._done[k] = len(s)
        self.stray_length_mm += stray
        return self.coverage - before, stray


@dataclass(frozen=True, eq=False)
class _Lesson:
    demo: Demonstration
    obs: Observation
    reference_mm: tuple[np.ndarray, ...]
    cp_type: np.ndarray
    cp_pos: np.ndarray
    frames_left: np.ndarray | None = None
    frames_right: np.ndarray | None = None


def _resize(img: np.ndarray, hw: tuple[int, int] | None) -> np.ndarray:
    if hw is None or img.shape[:2] == hw:
        return img
    return cv2.resize(img, (hw[1], hw[0]), interpolation=cv2.INTER_AREA)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


class DrawTask(control.Task):
    """The drawing task in one :class:`~shapeshaper.world.DrawingRoom` (see the module docstring).

    Args:
        room: the room (its physics is the environment's physics).
        cfg: the settings.
    """

    def __init__(self, room, cfg: EnvConfig = EnvConfig()):
        from shapeshaper.lesson.calibrate import get_calibration
        from shapeshaper.lesson.observe import watch
        from shapeshaper.lesson.teach import resolve_shape
        from shapeshaper.motor import BodyModel
        from shapeshaper.world.ink import Ink

        self.room = room
        self.cfg = cfg
        self.random = np.random.RandomState(cfg.seed)
        self.body = BodyModel.from_model(room.model)
        self.chain = self.body.chain
        self.shape = resolve_shape(cfg.shape)
        if room.board != cfg.board:
            raise UserError(f"the room's board ({room.board.label()}) is not the environment's ({cfg.board.label()})")
        if room.choice != cfg.body_choice:
            raise UserError(f"the room's body ({room.choice.name}) is not the environment's ({cfg.body_choice.name})")
        if room.body.name not in ("left", "right", "both"):  # a body that cannot reach the area: refused
            from shapeshaper.world.area_reach import check_area_reach

            check_area_reach(room.model)
        self.calibration, _ = get_calibration(cfg.home, room=room)
        room.reset()
        demo, obs = watch(room, self.shape, self.calibration, scale=cfg.scale, size_mm=cfg.size_mm)
        room.reset()
        self.ink = Ink(room.model)
        ref = tuple(self.ink.world_to_paper_mm(room.data, demo.placement.to_world(s))
                    for s in self.shape.trace.strokes)
        cps = obs.cmg.critical_points
        if len(cps) > cfg.max_cps:
            raise UserError(f"the demonstration of {self.shape.name!r} has {len(cps)} critical points; "
                            f"raise max_cps (now {cfg.max_cps})")
        cp_type = np.full(cfg.max_cps, -1, np.int32)
        cp_pos = np.zeros((cfg.max_cps, 3))
        for i, cp in enumerate(cps):
            cp_type[i] = CP_TYPES.index(cp.type)
            cp_pos[i] = cp.pos
        fl = fr = None
        if "demo_frames" in cfg.observations:
            fl = _frozen(np.stack([_resize(f, cfg.image_size) for f in demo.frames_left]))
            fr = _frozen(np.stack([_resize(f, cfg.image_size) for f in demo.frames_right]))
        self.lesson = _Lesson(demo, obs, ref, _frozen(cp_type), _frozen(cp_pos), fl, fr)
        self.progress = InkProgress(ref, cfg.coverage_tol_mm, cfg.stray_mm)
        # control
        self.control_period_s = 1.0 / float(cfg.control_hz)
        self.admittance = self.body.admittance.copy()
        self.q_cmd = room.joint_readings()
        self._done_flag = False
        self._last_action = np.zeros(self.action_spec(room.physics).shape)
        self.step_count = 0
        self._eye_hw = None
        if "eyes" in cfg.observations:
            self._eye_hw = cfg.image_size or (room.renderer.height, room.renderer.width)

    # -- what the robot was shown ---------------------------------------------------------------
    @property
    def demonstration(self):
        """The teacher's demonstration (frames of both eyes, placement on the paper)."""
        return self.lesson.demo

    @property
    def observation_of_demo(self):
        """What the robot perceived of it (AVPs, CMG)."""
        return self.lesson.obs

    @property
    def cmg(self) -> MotorGoal:
        """The Concrete Motor Goal of the demonstration."""
        return self.lesson.obs.cmg

    @property
    def reference_mm(self) -> tuple[np.ndarray, ...]:
        """The demonstration as placed on the paper, paper mm (the step reward's reference)."""
        return self.lesson.reference_mm

    # -- episode --------------------------------------------------------------------------------
    def initialize_episode(self, physics) -> None:
        """Home pose (perturbed by ``start_noise_rad`` if set), a fresh sheet of paper."""
        room = self._room_of(physics)
        room.reset()
        if self.cfg.start_noise_rad > 0:
            q = room.q_home
            arm = np.array([n not in room.body.trunk_joints for n in room.joint_names], dtype=bool)
            q[arm] += self.random.uniform(-self.cfg.start_noise_rad, self.cfg.start_noise_rad, size=int(arm.sum()))
            q = np.clip(q, np.maximum(room.q_min, room.ctrl_min), np.minimum(room.q_max, room.ctrl_max))
            room.data.qpos[room.qpos_adr] = q
            room.command(q)
            import mujoco

            mujoco.mj_forward(room.model, room.data)
        self.ink.clear()
        self.progress.reset()
        self.q_cmd = room.joint_readings()
        self._done_flag = False
        self.step_count = 0
        if "eyes" in self.cfg.observations:
            self.ink.upload(room.renderer)

    def before_step(self, action, physics) -> None:
        room = self._room_of(physics)
        a = np.asarray(action, float).reshape(-1)
        spec = self.action_spec(physics)
        if a.shape != spec.shape:
            raise UserError(f"the action must have shape {spec.shape}, got {np.shape(action)}")
        if not np.all(np.isfinite(a)):
            raise UserError("the action contains NaN or infinite values")
        a = np.clip(a, spec.minimum, spec.maximum)
        self._done_flag = bool(self.cfg.done_action and a[-1] >= 0.5)
        if self.cfg.control == "joints":
            self.q_cmd = a[:10].copy()
        else:
            self.q_cmd = self.tip_step(self.q_cmd, a[:3])
        room.command(self.q_cmd)

    def tip_step(self, q_cmd: np.ndarray, dx_world: np.ndarray) -> np.ndarray:
        """Joint targets moving the internal model's tip by ``dx_world`` (m) from ``q_cmd`` (rad):
        ``q + A J^T (J A J^T + lambda^2 I)^-1 dx``, clipped to the ctrl ranges."""
        _, J = self.chain.fk_jacobian(q_cmd)
        dq = damped_least_squares(J, np.asarray(dx_world, float), self.cfg.tip_damping_m ** 2, self.admittance)
        return np.clip(q_cmd + dq, self.room.ctrl_min, self.room.ctrl_max)

    def after_substep(self, physics) -> None:
        """Ink of the physics step just taken."""
        self.ink.on_step(self._room_of(physics).data)

    def after_step(self, physics) -> None:
        self.step_count += 1
        if "eyes" in self.cfg.observations and self.ink.paint():  # new ink: the eyes' copy of the paper
            self.ink.upload(self._room_of(physics).renderer)

    # -- specs ----------------------------------------------------------------------------------
    def action_spec(self, physics) -> specs.BoundedArray:
        if self.cfg.control == "joints":
            lo, hi = self.room.ctrl_min, self.room.ctrl_max
        else:
            d = float(self.cfg.max_tip_step_m)
            lo, hi = np.full(3, -d), np.full(3, d)
        if self.cfg.done_action:
            lo, hi = np.concatenate([lo, [0.0]]), np.concatenate([hi, [1.0]])
        return specs.BoundedArray(lo.shape, np.float64, lo, hi, name="action")

    def observation_spec(self, physics) -> dict:
        nq = len(self.room.joint_names)
        out = {
            "joint_angles": specs.Array((nq,), np.float64, "joint_angles"),
            "brush_tip": specs.Array((3,), np.float64, "brush_tip"),
            "time": specs.Array((1,), np.float64, "time"),
        }
        obs = self.cfg.observations
        if "avp" in obs:
            k = self.cfg.max_cps
            out["demo_cp_type"] = specs.BoundedArray((k,), np.int32, -1, len(CP_TYPES) - 1, "demo_cp_type")
            out["demo_cp_pos"] = specs.Array((k, 3), np.float64, "demo_cp_pos")
        if "demo_frames" in obs:
            assert self.lesson.frames_left is not None
            shp = self.lesson.frames_left.shape
            out["demo_left"] = specs.BoundedArray(shp, np.uint8, 0, 255, "demo_left")
            out["demo_right"] = specs.BoundedArray(shp, np.uint8, 0, 255, "demo_right")
        if "eyes" in obs:
            assert self._eye_hw is not None
            h, w = self._eye_hw
            out["left_eye"] = specs.BoundedArray((h, w, 3), np.uint8, 0, 255, "left_eye")
            out["right_eye"] = specs.BoundedArray((h, w, 3), np.uint8, 0, 255, "right_eye")
        if "ink" in obs:
            out["ink"] = specs.BoundedArray(self._ink_shape(), np.uint8, 0, 255, "ink")
        return out

    def _ink_shape(self) -> tuple[int, int]:
        f = self.cfg.ink_mm_per_px
        return (max(1, int(round(self.ink.paper_size_mm[1] / f))), max(1, int(round(self.ink.paper_size_mm[0] / f))))

    # -- observation, reward, termination -------------------------------------------------------
    def get_observation(self, physics) -> dict:
        room = self._room_of(physics)
        q = room.joint_readings()
        out = {
            "joint_angles": q,
            "brush_tip": np.asarray(self.chain.fk(q), float),
            "time": np.array([self.step_count * self.control_period_s]),
        }
        obs = self.cfg.observations
        if "avp" in obs:
            out["demo_cp_type"] = self.lesson.cp_type.copy()
            out["demo_cp_pos"] = self.lesson.cp_pos.copy()
        if "demo_frames" in obs:  # constant over the task: shared read-only arrays, not copied
            out["demo_left"] = self.lesson.frames_left
            out["demo_right"] = self.lesson.frames_right
        if "eyes" in obs:
            left, right = room.render_pair()
            out["left_eye"] = _resize(left, self._eye_hw)
            out["right_eye"] = _resize(right, self._eye_hw)
        if "ink" in obs:
            out["ink"] = self.ink_raster()
        return out

    def ink_raster(self) -> np.ndarray:
        """The ink on the paper, (H, W) uint8 (255 = full ink), row 0 at the paper's top edge, at
        ``ink_mm_per_px``."""
        from shapeshaper.world.ink import INK_RGB

        tex = self.ink.texture_image()[..., 0].astype(np.float32)
        alpha = np.clip((255.0 - tex) * (255.0 / (255.0 - INK_RGB[0])), 0, 255).astype(np.uint8)
        h, w = self._ink_shape()
        return cv2.resize(alpha, (w, h), interpolation=cv2.INTER_AREA)

    def get_reward(self, physics) -> float:
        """The ink's progress this step: coverage gained minus the stray-ink penalty."""
        gained, stray = self.progress.update(self.ink.all_strokes())
        return float(gained - self.cfg.stray_weight * stray / max(self.progress.length_mm, 1.0))

    def final_score(self) -> float:
        """Eq. 7 score of the ink against the CMG (:func:`shapeshaper.lesson.draw.ink_score`);
        closes the stroke being drawn (the drawing is over)."""
        from shapeshaper.lesson.draw import ink_score

        self.ink.finish()
        return ink_score(self.cmg, self.ink.strokes_world)

    def get_termination(self, physics):
        """0.0 (terminal) once the robot signalled done, else None."""
        return 0.0 if self._done_flag else None

    def _room_of(self, physics):
        if physics is not self.room.physics:
            raise UserError("this task runs in its own room's physics only")
        return self.room
