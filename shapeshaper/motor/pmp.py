"""PMP internal body model and mental simulation (Sect. 4.2.2, Appendix C, Fig. 9).

The virtual trajectory (VTGS, Eq. 6, the master) pulls the brush tip of the internal body model
(torso + left arm + brush, the slave) at every step; both are gated by the same TBGs:

    F = Ke (x_virtual - x_tip)                                                       (Eq. C.1)
    tau = J^T F                                                                      (Eq. C.2)
    q_dot = gamma(t) A tau,  A = diag(A_T x 3, A_J x 7)                              (Eq. C.3)
    x_tip = fk(q)   (forward model; Eqs. C.4-C.5 integrated exactly by the kinematics)

with ``gamma`` the sum of the active TBG gains. Integration scheme (``h`` = integrated gain of the
step, see :mod:`~shapeshaper.motor.tbg`): linearly implicit Euler in the TBG's own time,

    (I + h A J^T Ke J) dq = h A J^T Ke e    <=>    dq = h A J^T Ke (I + h J A J^T Ke)^-1 e,

which for small ``h`` is the explicit PMP step and for large ``h`` tends to the ``A``-weighted
minimum-norm (deadbeat) step. It is unconditionally stable for the linearised chain (the explicit
Jacobian-transpose step diverges once ``h Ke A sigma_max^2 > 2``). The gain is bounded: ``h`` is
capped at ``gate_max`` on a deadline step (the true integrated gain is infinite there) and so
that ``h trace(J A J^T Ke) <= rel`` - a damping floor relative to the chain's own scale. ``rel``
adapts per candidate like a Levenberg-Marquardt trust region: halved (down to ``rel_gain_min``)
after a step that did not bring the tip closer to the target it aimed at (large residual, e.g. an
unreachable target, where undamped Gauss-Newton steps oscillate), grown by 10 % (up to
``rel_gain_max``) after one that did. So an unreachable target ends at the closest reachable point
(a stationary point of the Ke-weighted distance, as the continuous PMP flow) with bounded steps.
Joint limits: joints moving into the margin (``limit_margin`` x range) lose admittance (down to
``limit_weight_min``), a bounded repulsion pushes them back out, steps are capped at
``max_joint_step_rad`` and ``q`` is clamped to the limits.

Drawing-plane constraint: by default the critical points are tracked where they are given (the
learner gives them on the perceived paper plane, pressed along its normal). Asked for
(``plane_constraint=True`` with ``board_y_m``), the critical points' y is replaced by
``board_y_m + press_depth_m`` (an upright paper whose normal is -y, toward the robot), so the
virtual trajectory - and the tip that tracks it - stays pressed that depth into it; the virtual
start is the tip itself (a start off the plane relaxes onto it through ``Kyy``).

Units: m, rad, N/m (Ke), rad/s/Nm (A), mental time units (TBG times); ``Ke`` and the time scale
are ours (the paper leaves them to learning): ``Ke = PMP_KE_N_PER_M`` per axis.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.motor.chain import KinematicChain, chain_from_model

__all__ = ["PmpConfig", "BodyModel", "ShapingParams", "MentalSimulation", "imagine", "relaxed_samples", "time_grid"]


@dataclass(frozen=True)
class PmpConfig:
    """Numbers of the PMP relaxation and the drawing-plane constraint.

    Attributes:
        ke_n_per_m: diagonal Ke (x, y, z) of the virtual-trajectory spring on the tip, N/m.
        gate_max: cap of the integrated gain of one step (the deadline step's true value is inf).
        rel_gain_max: largest ``h trace(J A J^T Ke)`` of a step (relative gain bound).
        rel_gain_min: smallest value the adaptive relative gain bound may shrink to.
        limit_margin: fraction of each joint's range, near a limit, where the limit terms act.
        limit_weight_min: smallest admittance factor of a joint moving into its limit margin.
        limit_repulsion: rate (per unit integrated gain, step fraction <= 1 - exp(-rate)) of the
            push out of the margin.
        max_joint_step_rad: largest joint change of one sample, rad.
        relax_every: the PMP relaxes once every this many samples of the VTGS (>= 1); the
            simulation reports the tip, the virtual point and the joints at those samples.
        plane_constraint: put the critical points on the pressed upright drawing plane
            ``y = board_y_m + press_depth_m`` (default False: the critical points' own y is kept).
        board_y_m: the paper's front surface, y = board_y_m, m; required with
            ``plane_constraint`` (there is no default board: the caller says where its paper is).
        press_depth_m: depth of the tip past the paper surface, m.
    """

    ke_n_per_m: tuple[float, float, float] = (config.PMP_KE_N_PER_M,) * 3
    gate_max: float = 50.0
    rel_gain_max: float = 100.0
    rel_gain_min: float = 1.0
    limit_margin: float = 0.05
    limit_weight_min: float = 0.02
    limit_repulsion: float = 0.05
    max_joint_step_rad: float = 0.05
    relax_every: int = config.PMP_RELAX_EVERY
    plane_constraint: bool = False
    board_y_m: float | None = None
    press_depth_m: float = config.PRESS_DEPTH_M

    def __post_init__(self) -> None:
        if int(self.relax_every) != self.relax_every or self.relax_every < 1:
            raise InvalidArgumentError(f"relax_every must be an integer >= 1, got {self.relax_every}")
        if self.plane_constraint and (self.board_y_m is None or not np.isfinite(self.board_y_m)):
            raise InvalidArgumentError("plane_constraint needs board_y_m: the y of the paper's front surface, m")

    @property
    def plane_y_m(self) -> float:
        """y of the pressed drawing plane, m (NaN without ``board_y_m``)."""
        return float("nan") if self.board_y_m is None else self.board_y_m + self.press_depth_m


@dataclass(frozen=True, eq=False)
class BodyModel:
    """The internal body model: the kinematic chain, the joint admittances ``A`` (rad/s/Nm) and
    the body's name (``left``, ``right``, ``planar3``, ``file:<stem>``: who learns and draws)."""

    chain: KinematicChain
    admittance: np.ndarray
    name: str = "left"

    @classmethod
    def from_model(cls, model, site: str = "brush_tip") -> BodyModel:
        """The drawing body's chain read from ``model`` (the trunk and the arm holding the brush, or
        whichever body the model says draws: :func:`shapeshaper.world.bodies.body_info`), with the
        paper's admittances ``A_T`` for its trunk joints and ``A_J`` for the others."""
        from shapeshaper.world.bodies import body_info

        info = body_info(model)
        chain = chain_from_model(model, site=site, joints=info.joints)
        adm = np.array([config.A_TRUNK if n in info.trunk_joints else config.A_ARM for n in chain.joint_names])
        return cls(chain=chain, admittance=adm, name=info.name)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.chain.joint_names


@dataclass(frozen=True, eq=False)
class ShapingParams:
    """Stiffness and TBG timing of each critical point, for a batch of candidates.

    Attributes:
        stiffness: (B, n_cp, 3) diagonal (Kxx, Kyy, Kzz) per candidate and CP, >= 0.
        t_start: (B, n_cp) TBG activation times ``t_i``, mental time units.
        t_len: (B, n_cp) TBG durations ``T_i`` (> 0).
    """

    stiffness: np.ndarray
    t_start: np.ndarray
    t_len: np.ndarray

    @classmethod
    def of(cls, stiffness, t_start, t_len) -> ShapingParams:
        """Build from one candidate ((n_cp, 3), (n_cp,), (n_cp,)) or a batch (leading B)."""
        k = np.asarray(stiffness, dtype=float)
        t0 = np.asarray(t_start, dtype=float)
        tl = np.asarray(t_len, dtype=float)
        if k.ndim == 2:
            k, t0, tl = k[None], t0[None], tl[None]
        if k.ndim != 3 or k.shape[2] != 3:
            raise InvalidArgumentError(f"stiffness must be (n_cp, 3) or (B, n_cp, 3), got {k.shape}")
        if t0.shape != k.shape[:2] or tl.shape != k.shape[:2]:
            raise InvalidArgumentError(f"t_start and t_len must be {k.shape[:2]}, got {t0.shape} and {tl.shape}")
        if not (np.all(np.isfinite(k)) and np.all(np.isfinite(t0)) and np.all(np.isfinite(tl))):
            raise InvalidArgumentError("stiffness and TBG timing must be finite")
        if np.any(k < 0):
            raise InvalidArgumentError("stiffness must be >= 0")
        if np.any(tl <= 0):
            raise InvalidArgumentError("TBG durations T_i must be > 0")
        return cls(stiffness=k, t_start=t0, t_len=tl)

    @property
    def n_candidates(self) -> int:
        return self.stiffness.shape[0]

    @property
    def n_cp(self) -> int:
        return self.stiffness.shape[1]

    def candidate(self, i: int) -> ShapingParams:
        """The batch of one: candidate ``i``."""
        return ShapingParams(self.stiffness[i : i + 1], self.t_start[i : i + 1], self.t_len[i : i + 1])


@dataclass(frozen=True, eq=False)
class MentalSimulation:
    """What a batch of mental simulations predicts (leading axis B = candidates).

    Attributes:
        t: (n,) sample times, mental time units.
        p_virtual_world: (B, n, 3) virtual trajectory (VTGS output), m.
        p_tip_world: (B, n, 3) brush tip predicted by the forward model (input to the AMP), m.
        q: (B, n, nq) joint trajectory, rad (the motor command set), or None if not stored.
        tbg_gain: (B, n, n_cp) bounded discrete TBG gain of the step ending at each sample
            (``(1 - exp(-G)) / dt``, 1/time unit; sample 0 is 0), or None if not stored.
        q_final: (B, nq) last joint configuration, rad.
        joint_names: names of the ``q`` columns.
        plane_y_m: y of the pressed drawing plane (nan if unconstrained), m.
    """

    t: np.ndarray
    p_virtual_world: np.ndarray
    p_tip_world: np.ndarray
    q: np.ndarray | None
    tbg_gain: np.ndarray | None
    q_final: np.ndarray
    joint_names: tuple[str, ...] = field(default=())
    plane_y_m: float = float("nan")

    @property
    def n_candidates(self) -> int:
        return self.p_tip_world.shape[0]

    def tracking_rms_m(self) -> np.ndarray:
        """(B,) RMS distance between the predicted tip and the virtual trajectory, m."""
        d = np.linalg.norm(self.p_tip_world - self.p_virtual_world, axis=-1)
        return np.sqrt(np.mean(d * d, axis=-1))

    def normal_motion_m(self) -> np.ndarray:
        """(B,) peak-to-peak motion of the predicted tip along y (normal to the paper), m."""
        y = self.p_tip_world[..., 1]
        return y.max(axis=-1) - y.min(axis=-1)


def time_grid(n_samples: int, duration: float) -> np.ndarray:
    """``n_samples`` equally spaced sample times from 0 to ``duration`` (inclusive)."""
    if n_samples < 2:
        raise InvalidArgumentError(f"n_samples must be >= 2, got {n_samples}")
    if not (duration > 0 and np.isfinite(duration)):
        raise InvalidArgumentError(f"duration must be > 0, got {duration}")
    return np.linspace(0.0, float(duration), int(n_samples))


def relaxed_samples(n_samples: int, every: int) -> np.ndarray:
    """Indices of the samples (of ``n_samples``) at which the PMP relaxes: every ``every``-th,
    and the last."""
    idx = np.arange(0, n_samples, int(every), dtype=np.int64)
    if idx[-1] != n_samples - 1:
        idx = np.append(idx, n_samples - 1)
    return idx


def imagine(
    body: BodyModel,
    q0,
    p_cp_world,
    params: ShapingParams,
    *,
    n_samples: int = config.N_SAMPLES_S,
    duration: float | None = None,
    p_start_world=None,
    pmp: PmpConfig = PmpConfig(),
    store_joints: bool = True,
    store_gains: bool = True,
) -> MentalSimulation:
    """Mentally simulate a batch of candidate shaping parameter sets (VTGS + PMP together).

    Args:
        body: the internal body model.
        q0: start joint configuration (nq,) or one per candidate (B, nq), rad (clamped to limits).
        p_cp_world: critical points in the world, m: (n_cp, 3) shared, or (B, n_cp, 3).
        params: per candidate and CP stiffness and TBG timing.
        n_samples: samples of the VTGS (the paper's 'S': 7500); the outputs are at the samples where
            the PMP relaxes (every ``pmp.relax_every``-th, and the last).
        duration: mental time spanned (default: the latest TBG deadline of the batch).
        p_start_world: start of the virtual trajectory (default: the predicted tip at ``q0``).
        pmp: relaxation and plane-constraint numbers.
        store_joints, store_gains: keep the (B, n, nq) joint and (B, n, n_cp) gain trajectories.

    Each candidate is integrated independently (one-at-a-time calls give identical results).
    """
    from shapeshaper.motor.kernels import simulate_batch

    chain = body.chain
    nq = chain.n_joints
    nb, n_cp = params.n_candidates, params.n_cp
    q0 = np.asarray(q0, dtype=float)
    if q0.shape == (nq,):
        q0 = np.broadcast_to(q0, (nb, nq))
    if q0.shape != (nb, nq) or not np.all(np.isfinite(q0)):
        raise InvalidArgumentError(f"q0 must be finite, ({nq},) or ({nb}, {nq}); got {q0.shape}")
    q0 = np.ascontiguousarray(chain.clip(q0))
    p_cp = np.asarray(p_cp_world, dtype=float)
    if p_cp.shape == (n_cp, 3):
        p_cp = np.broadcast_to(p_cp, (nb, n_cp, 3))
    if p_cp.shape != (nb, n_cp, 3) or not np.all(np.isfinite(p_cp)):
        raise InvalidArgumentError(f"critical points must be finite, ({n_cp}, 3) or ({nb}, {n_cp}, 3); "
                                   f"got {p_cp.shape}")
    p_cp = np.array(p_cp, dtype=float)
    if pmp.plane_constraint:
        p_cp[..., 1] = pmp.plane_y_m
    if duration is None:
        duration = float(np.max(params.t_start + params.t_len))
    t = time_grid(n_samples, duration)
    if p_start_world is None:
        x0 = chain.fk(q0)
    else:
        x0 = np.asarray(p_start_world, dtype=float)
        x0 = np.broadcast_to(x0, (nb, 3)) if x0.shape == (3,) else x0
        if x0.shape != (nb, 3):
            raise InvalidArgumentError(f"p_start_world must be (3,) or ({nb}, 3), got {x0.shape}")
    x0 = np.ascontiguousarray(x0, dtype=float)

    out_index = relaxed_samples(t.size, pmp.relax_every)
    n = out_index.size
    tip = np.empty((nb, n, 3))
    virt = np.empty((nb, n, 3))
    q_out = np.empty((nb, n if store_joints else 1, nq))
    g_out = np.empty((nb, n if store_gains else 1, n_cp))
    q_fin = np.empty((nb, nq))
    simulate_batch(
        chain.rot, chain.pos, chain.jtype, chain.qindex, chain.qref, chain.site_pos,
        q0, x0, np.ascontiguousarray(p_cp), np.ascontiguousarray(params.stiffness),
        np.ascontiguousarray(params.t_start), np.ascontiguousarray(params.t_len), t, out_index,
        np.ascontiguousarray(body.admittance, dtype=float), chain.q_lower, chain.q_upper,
        np.asarray(pmp.ke_n_per_m, dtype=float), float(pmp.rel_gain_max), float(pmp.rel_gain_min),
        float(pmp.gate_max), float(pmp.limit_margin), float(pmp.limit_weight_min), float(pmp.limit_repulsion),
        float(pmp.max_joint_step_rad),
        bool(store_joints), bool(store_gains), tip, virt, q_out, g_out, q_fin,
    )  # fmt: skip
    return MentalSimulation(
        t=t[out_index],
        p_virtual_world=virt,
        p_tip_world=tip,
        q=q_out if store_joints else None,
        tbg_gain=g_out if store_gains else None,
        q_final=q_fin,
        joint_names=chain.joint_names,
        plane_y_m=pmp.plane_y_m if pmp.plane_constraint else float("nan"),
    )
