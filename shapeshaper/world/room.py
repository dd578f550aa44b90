"""The drawing room as one object: physics with named access, the eyes, the teacher's pen.

:class:`DrawingRoom` wraps a :class:`dm_control.mujoco.Physics` of the scene (named access:
``room.physics.named.data.qpos["l_elbow"]``) and adds what the loop needs: the robot's joint
readings and position commands on its driven joints (the drawing body's, ``room.body``), checked
stepping (a diverging simulation raises instead of silently resetting), the stereo renderer, and
the teacher's pen.

Simulator ground truth (``p_tip_world_true``, ``true_camera``) is for evaluation and tests; the
learner uses only joint readings, its commands and the eyes' images.
"""

from __future__ import annotations

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco

from shapeshaper.errors import SimulationError
from shapeshaper.world.bodies import BodyChoice, body_info, load_body_model
from shapeshaper.world.model import joint_addresses
from shapeshaper.world.render import EyeCamera, StereoRenderer, true_camera
from shapeshaper.world.scene import BoardPose

__all__ = ["DrawingRoom", "check_warnings"]

_FATAL_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADCTRL,
)
_FATAL_INDEX = [int(w) for w in _FATAL_WARNINGS]


def _as_slice(index: np.ndarray) -> slice | np.ndarray:
    """``index`` (int array) as the slice it equals when its entries run on by one, else itself."""
    index = np.asarray(index)
    if len(index) and np.array_equal(index, np.arange(index[0], index[0] + len(index))):
        return slice(int(index[0]), int(index[0]) + len(index))
    return index


def check_warnings(data: mujoco.MjData, *, strict: bool = False) -> None:
    """Raise :class:`SimulationError` if MuJoCo flagged a divergence (or, if ``strict``, any warning).

    MuJoCo resets a diverging simulation to qpos0 and only counts a warning; this turns it into
    an error so that it is reported, never silently absorbed.
    """
    numbers = data.warning.number
    kinds = range(len(numbers)) if strict else _FATAL_INDEX
    if not numbers[kinds].any():
        return
    for k in kinds:
        n = data.warning[k].number
        if n:
            name = mujoco.mjtWarning(k).name
            raise SimulationError(f"MuJoCo warning {name} ({n}x) at t = {data.time:.3f} s: the simulation diverged")


class DrawingRoom:
    """The scene, ready to step and render.

    Args:
        model: a compiled drawing-room model (default: the room with ``body`` drawing and the
            board at ``board``, :func:`~shapeshaper.world.bodies.load_body_model`).
        board: where the board stands (:class:`~shapeshaper.world.scene.BoardPose`); with a
            ``model``, say the pose it was built with (it names the scene, e.g. for the
            calibration cache).
        body: which body draws (:class:`~shapeshaper.world.bodies.BodyChoice`); with a ``model``,
            say the one it was built with. The model itself says which joints it drives
            (``room.body``, a :class:`~shapeshaper.world.bodies.BodyInfo`).
    """

    def __init__(self, model: mujoco.MjModel | None = None, *, board: BoardPose = BoardPose(),
                 body: BodyChoice = BodyChoice()):
        self.board = board
        self.choice = body
        model = load_body_model(body, board) if model is None else model
        self.physics = dm_mujoco.Physics.from_model(dm_mujoco.wrapper.MjModel(model))
        self.model: mujoco.MjModel = self.physics.model.ptr
        self.data: mujoco.MjData = self.physics.data.ptr
        self.body = body_info(self.model)
        adr = joint_addresses(self.model, self.body.joints)
        jids = adr.ids
        self.joint_names = self.body.joints
        self.qpos_adr = adr.qpos_adr
        self.dof_adr = adr.dof_adr
        self.actuator_ids = np.array([self.model.actuator(n).id for n in self.joint_names])
        self.q_min = self.model.jnt_range[jids, 0].copy()
        self.q_max = self.model.jnt_range[jids, 1].copy()
        # the same indices as slices where they run on one by one (the iCub's do): a step's
        # command and readings then cost a view, not a gather
        self._ctrl_at = _as_slice(self.actuator_ids)
        self._qpos_at = _as_slice(self.qpos_adr)
        self.ctrl_min = self.model.actuator_ctrlrange[self.actuator_ids, 0].copy()
        self.ctrl_max = self.model.actuator_ctrlrange[self.actuator_ids, 1].copy()
        self._pen_mocap = self.model.body_mocapid[self.model.body("teacher_pen").id]
        self._pen_rest = self.model.body("teacher_pen").pos.copy()
        self._renderer: StereoRenderer | None = None
        self._tex_blank = self.model.tex_data.copy()  # the paper as it came: no ink
        self.reset()

    # -- state ----------------------------------------------------------------------------------
    def reset(self, keyframe: str = "home", *, fresh_paper: bool = False) -> None:
        """Reset the full state (warm-start included) to a keyframe.

        ``fresh_paper``: also put a blank sheet on the board (the paper's texture as it came, in
        the model and in the eyes' renderer), so that an earlier drawing's ink is gone.
        """
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key(keyframe).id)
        if fresh_paper and not np.array_equal(self.model.tex_data, self._tex_blank):
            self.model.tex_data[:] = self._tex_blank
            if self._renderer is not None:
                for tex_id in range(self.model.ntex):
                    self._renderer.upload_texture(tex_id)
        self.data.mocap_pos[self._pen_mocap] = self._pen_rest
        mujoco.mj_forward(self.model, self.data)

    def hold(self, q: np.ndarray) -> None:
        """Put the driven joints at ``q`` (n,), rad, and command them there, without running the
        physics (the robot holding a posture while the teacher draws); bodies, eyes and lights
        are placed anew (the pen's :meth:`set_pen` moves bodies only)."""
        q = np.asarray(q, float).reshape(len(self.joint_names))
        self.data.qpos[self.qpos_adr] = q
        self.data.ctrl[self.actuator_ids] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)

    @property
    def q_home(self) -> np.ndarray:
        """Driven joint angles of the ``home`` keyframe (n,), rad."""
        return self.model.key_qpos[self.model.key("home").id][self.qpos_adr].copy()

    def joint_readings(self) -> np.ndarray:
        """The robot's joint encoders: driven joint angles (n,), rad."""
        return self.data.qpos[self.qpos_adr].copy()

    def joint_torques(self) -> np.ndarray:
        """The driven joints' torques (n,), N m: what the arm's joint torque sensing reads (the
        iCub estimates them from its arms' force/torque sensors; here the actuators' efforts)."""
        return self.data.actuator_force[self.actuator_ids].copy()

    def command(self, q_target: np.ndarray) -> None:
        """Position targets for the n driven joints (clipped to the actuators' ctrl range), rad."""
        self.data.ctrl[self.actuator_ids] = self._targets(np.asarray(q_target, float).reshape(len(self.joint_names)))[0]

    def _targets(self, q_targets: np.ndarray) -> np.ndarray:
        """(k, n) position targets, finite, clipped to the actuators' ctrl range."""
        q = np.asarray(q_targets, float).reshape(-1, len(self.joint_names))
        if not np.all(np.isfinite(q)):
            raise SimulationError("non-finite joint command")
        return np.clip(q, self.ctrl_min, self.ctrl_max)

    def step(self, n: int = 1) -> None:
        """Advance the physics ``n`` steps; raise :class:`SimulationError` if it diverges."""
        mujoco.mj_step(self.model, self.data, nstep=int(n))
        check_warnings(self.data)

    def drive(self, q_targets: np.ndarray, *, after_step=None, readings: bool = False):
        """Play a sequence of position targets, one physics step each.

        Args:
            q_targets: (k, n) targets for the n driven joints, rad (clipped to the actuators'
                ctrl range, as :meth:`command`).
            after_step: called with ``data`` after every step (e.g. a sheet's ink recording).
            readings: also return what the joints read after each step.

        Returns:
            None, or with ``readings`` the (k, n) joint angles (rad) and (k, n) joint torques
            (N m) after each step (:meth:`joint_readings`, :meth:`joint_torques`).

        Raises:
            SimulationError: a non-finite target, or the physics diverged during the sequence
                (checked once, after its last step: MuJoCo's warning counters keep counting).
        """
        q = self._targets(q_targets)
        k = len(q)
        q_read = np.empty((k if readings else 0, len(self.joint_names)))
        tau = np.empty_like(q_read)
        model, data, ids, adr = self.model, self.data, self._ctrl_at, self._qpos_at
        ctrl, qpos, force = data.ctrl, data.qpos, data.actuator_force  # views of data's own buffers
        step = mujoco.mj_step
        for i in range(k):
            ctrl[ids] = q[i]
            step(model, data)
            if after_step is not None:
                after_step(data)
            if readings:
                q_read[i] = qpos[adr]
                tau[i] = force[ids]
        check_warnings(self.data)
        return (q_read, tau) if readings else None

    @property
    def timestep(self) -> float:
        """Physics timestep, s."""
        return float(self.model.opt.timestep)

    # -- ground truth (evaluation only) ----------------------------------------------------------
    def p_tip_world_true(self) -> np.ndarray:
        """The simulator's brush-tip position, m (evaluation and tests only)."""
        return self.data.site("brush_tip").xpos.copy()

    def true_camera(self, eye: str) -> EyeCamera:
        """The simulator's eye camera as a pinhole model (evaluation and tests only)."""
        mujoco.mj_camlight(self.model, self.data)
        return true_camera(self.model, self.data, eye)

    # -- the teacher ----------------------------------------------------------------------------
    def set_pen(self, p_tip_world: np.ndarray | None) -> None:
        """Place the teacher's pen tip at a world point (None: back to its rest place)."""
        p = self._pen_rest if p_tip_world is None else np.asarray(p_tip_world, float)
        self.data.mocap_pos[self._pen_mocap] = p
        mujoco.mj_kinematics(self.model, self.data)

    # -- the eyes -------------------------------------------------------------------------------
    @property
    def renderer(self) -> StereoRenderer:
        if self._renderer is None:
            self._renderer = StereoRenderer(self.model)
        return self._renderer

    def render_pair(self) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) RGB images (240, 320, 3) of the current state."""
        return self.renderer.render_pair(self.data)

    def close(self) -> None:
        """Release the OpenGL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> DrawingRoom:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
