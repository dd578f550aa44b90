"""Benchmark of the mental simulation, side by side in one run.

Three ways of turning the same virtual trajectory into a brush-tip path, on the drawing room model:
the batched numba simulator (:func:`~shapeshaper.motor.pmp.imagine`), the straightforward reference
that calls MuJoCo's kinematics and ``mj_jacSite`` every step from Python
(:func:`~shapeshaper.motor.reference.imagine_reference`), and mink's differential IK (FrameTask on
the brush tip, daqp) tracking the virtual trajectory. The task is the paper's 'S' (6 critical
points: 2 E + 4 B, 7500 samples) in the drawing area, started from a posture reached (by the PMP)
from the ``home`` keyframe onto the first critical point.
"""

from __future__ import annotations

import os
import platform
import time
from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.motor.pmp import BodyModel, ShapingParams, imagine

__all__ = ["SScenario", "s_scenario", "mink_track", "mental_simulation_benchmark", "best_time", "best_cpu"]

# The paper's 'S' (2 E + 4 B) as offsets (x, z) from the drawing area's centre, m.
_S_OFFSETS_XZ = np.array(
    [[0.03, 0.045], [0.0, 0.05], [-0.03, 0.025], [0.03, -0.025], [0.0, -0.05], [-0.03, -0.045]]
)


@dataclass(frozen=True, eq=False)
class SScenario:
    """An 'S' to draw: body, start posture (tip on the first CP), CPs and a candidate population."""

    body: BodyModel
    q_start: np.ndarray
    p_cp_world: np.ndarray
    params: ShapingParams
    duration: float


def s_scenario(model, n_candidates: int = 256, seed: int = 0) -> SScenario:
    """Build the benchmark's 'S' on ``model`` (needs site ``drawing_area``, keyframe ``home``)."""
    import mujoco

    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_kinematics(model, data)
    body = BodyModel.from_model(model)
    q_home = body.chain.q_from_qpos(data.qpos)
    site = model.site("drawing_area").id
    c = data.site_xpos[site].copy()
    R = data.site_xmat[site].reshape(3, 3)  # the sheet's axes: x right, y into the board, z up
    # on the paper, pressed PRESS_DEPTH_M into it along its normal
    cps = c + config.PRESS_DEPTH_M * R[:, 1] + _S_OFFSETS_XZ[:, :1] * R[:, 0] + _S_OFFSETS_XZ[:, 1:] * R[:, 2]
    reach = imagine(body, q_home, cps[:1], ShapingParams.of([[2.0, 2.0, 2.0]], [0.0], [1.0]), n_samples=2000)
    rng = np.random.default_rng(seed)
    n_cp = len(cps)
    k = np.ones((n_candidates, n_cp, 3))
    k[:, :, 0] = rng.uniform(1.0, 9.0, (n_candidates, n_cp))
    k[:, :, 2] = rng.uniform(1.0, 9.0, (n_candidates, n_cp))
    t0 = np.r_[0.0, 0.1 + 0.3 * np.arange(n_cp - 1)][None] + rng.uniform(0.0, 0.05, (n_candidates, n_cp))
    tl = np.tile(np.r_[0.1, np.full(n_cp - 1, 0.5)], (n_candidates, 1))
    params = ShapingParams.of(k, t0, tl)
    return SScenario(body, reach.q_final[0], cps, params, float(np.max(t0 + tl)))


def _via_points_figures(sc: SScenario, repeats: int, n_targets: int = 14, n_candidates: int = 32,
                        seed: int = 1) -> dict:
    """Samples per second of a line-following batch: ``n_candidates`` strokes of ``n_targets``
    motor targets (CP targets and via points in turn, 1,500 samples per CP target) along a curve
    over the drawing area, each TBG starting up to 0.9 of its segment before the previous deadline
    (two or three fields pulling at once)."""

    rng = np.random.default_rng(seed)
    ang = np.linspace(0.0, 3.0 * np.pi, n_targets)
    p0 = np.asarray(sc.p_cp_world, float)[0]
    p_cp = p0 + np.column_stack([0.04 * np.cos(ang) - 0.04, np.zeros(n_targets), 0.03 * np.sin(ang)])
    k = np.ones((n_candidates, n_targets, 3))
    k[:, :, 0] = rng.uniform(1.0, 9.0, (n_candidates, n_targets))
    k[:, :, 2] = rng.uniform(1.0, 9.0, (n_candidates, n_targets))
    deadline = np.tile(np.arange(1.0, n_targets + 1.0), (n_candidates, 1))
    t0 = np.maximum(deadline - 1.0 - rng.uniform(0.0, 0.9, (n_candidates, n_targets)), 0.0)
    params = ShapingParams.of(k, t0, deadline - t0)
    n_samples = 1500 * (n_targets // 2) + 1

    def batch():
        return imagine(sc.body, sc.q_start, p_cp, params, n_samples=n_samples, duration=float(n_targets),
                       store_joints=False, store_gains=False)

    batch()
    wall = best_time(batch, repeats)
    cpu = best_cpu_one_thread(batch, repeats)
    total = n_candidates * n_samples
    return {"n_targets": n_targets, "n_candidates": n_candidates, "n_samples": n_samples,
            "samples_per_s": total / wall, "ns_per_sample_one_core": cpu / total * 1e9}


def mink_track(model, body: BodyModel, q0, p_virtual_world, dt: float, damping: float = 1e-6):
    """Track a virtual trajectory with mink's differential IK (FrameTask on the tip, daqp).

    Only the driven joints move (the others are frozen with a DofFreezingTask constraint); joint
    limits through ConfigurationLimit. Returns (tip path (n, 3), seconds per step).
    """
    import mink

    chain = body.chain
    qpos = model.qpos0.copy()
    qpos[chain.qpos_adr] = q0
    cfg = mink.Configuration(model, qpos)
    task = mink.FrameTask(chain.site_name, "site", position_cost=1.0, orientation_cost=0.0)
    frozen = [i for i in range(model.nv) if i not in set(chain.dof_adr.tolist())]
    constraints = [mink.DofFreezingTask(model, dof_indices=frozen)] if frozen else []
    limits = [mink.ConfigurationLimit(model)]
    sid = model.site(chain.site_name).id
    n = len(p_virtual_world)
    tip = np.empty((n, 3))
    tip[0] = cfg.data.site_xpos[sid]
    t_start = time.perf_counter()
    for k in range(1, n):
        task.set_target(mink.SE3.from_translation(np.asarray(p_virtual_world[k])))
        v = mink.solve_ik(cfg, [task], dt, "daqp", damping=damping, limits=limits, constraints=constraints)
        cfg.integrate_inplace(v, dt)
        tip[k] = cfg.data.site_xpos[sid]
    per_step = (time.perf_counter() - t_start) / max(n - 1, 1)
    return tip, per_step


def best_time(fn, repeats: int, clock=time.perf_counter) -> float:
    """Best time of ``repeats`` calls by ``clock`` (wall: ``time.perf_counter``), s."""
    best = np.inf
    for _ in range(repeats):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return best


def best_cpu(fn, repeats: int) -> float:
    """Best CPU time (``time.process_time``, all threads) of ``repeats`` calls, s."""
    return best_time(fn, repeats, time.process_time)


def best_cpu_one_thread(fn, repeats: int) -> float:
    """:func:`best_cpu` with numba's kernels on one thread: what one core does."""
    import numba

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        return best_cpu(fn, repeats)
    finally:
        numba.set_num_threads(threads)


def _rms_mm(a, b) -> float:
    d = np.linalg.norm(np.asarray(a) - np.asarray(b), axis=-1)
    return float(np.sqrt(np.mean(d * d)) * 1e3)


def mental_simulation_benchmark(
    n_candidates: int = 256,
    n_samples: int = config.N_SAMPLES_S,
    repeats: int = 3,
    with_mink: bool = True,
) -> dict:
    """Measure the mental simulation against the MuJoCo-per-step reference and mink.

    Returns a JSON-able dict: ``samples_per_s`` (batched, candidates x samples per second of wall
    time, all cores), ``samples_per_cpu_s_one_core`` / ``ns_per_sample_one_core`` (the batch on one
    thread, per second of CPU: what one core does, whatever else shares the machine),
    ``single_candidate_ms``, ``reference_ms``, ``baseline_ratio`` (reference time / ours, one
    candidate), tracking and normal-motion figures (mm), and ``mink`` {speed, tracking error}.
    """
    import numba

    from shapeshaper import load_model
    from shapeshaper.motor.reference import imagine_reference

    model = load_model()
    t_compile = time.perf_counter()
    sc = s_scenario(model, n_candidates=n_candidates)
    compile_s = time.perf_counter() - t_compile
    body, p = sc.body, sc.params
    one = p.candidate(0)

    def single():
        return imagine(body, sc.q_start, sc.p_cp_world, one, n_samples=n_samples, duration=sc.duration)

    def batch():
        return imagine(
            body, sc.q_start, sc.p_cp_world, p, n_samples=n_samples, duration=sc.duration,
            store_joints=False, store_gains=False,
        )  # fmt: skip

    single()
    single_s = best_time(single, max(repeats, 5))
    batch_s = best_time(batch, repeats)
    one_core_cpu_s = best_cpu_one_thread(batch, repeats)
    res_b = batch()
    res_1 = single()

    t_ref = time.perf_counter()
    _, ref_v, ref_p, ref_q = imagine_reference(
        model, body, sc.q_start, sc.p_cp_world, one, n_samples=n_samples, duration=sc.duration
    )
    reference_s = time.perf_counter() - t_ref

    out = {
        "machine": {
            "cpu": platform.processor() or platform.machine(),
            "cores": os.cpu_count(),
            "numba_threads": numba.get_num_threads(),
            "python": platform.python_version(),
        },
        "n_candidates": n_candidates,
        "n_samples": n_samples,
        "n_critical_points": int(p.n_cp),
        "setup_s": compile_s,
        "batch_s": batch_s,
        "samples_per_s": n_candidates * n_samples / batch_s,
        "samples_per_cpu_s_one_core": n_candidates * n_samples / one_core_cpu_s,
        "ns_per_sample_one_core": one_core_cpu_s / (n_candidates * n_samples) * 1e9,
        "single_candidate_ms": single_s * 1e3,
        "reference_ms": reference_s * 1e3,
        "baseline_ratio": reference_s / single_s,
        "baseline_ratio_batched": (n_candidates * n_samples / batch_s) / (n_samples / reference_s),
        "reference_max_diff_mm": float(np.abs(ref_p - res_1.p_tip_world[0]).max() * 1e3),
        "tracking_rms_mm_median": float(np.median(res_b.tracking_rms_m()) * 1e3),
        "tracking_rms_mm_max": float(np.max(res_b.tracking_rms_m()) * 1e3),
        "normal_motion_mm_max": float(np.max(res_b.normal_motion_m()) * 1e3),
        "joint_trajectory_shape": list(res_1.q.shape[1:]),
    }
    out["via_points"] = _via_points_figures(sc, repeats)
    if with_mink:
        dt = float(res_1.t[1] - res_1.t[0])
        tip, per_step = mink_track(model, body, sc.q_start, res_1.p_virtual_world[0], dt)
        out["mink"] = {
            "step_us": per_step * 1e6,
            "candidate_ms": per_step * (n_samples - 1) * 1e3,
            "samples_per_s": 1.0 / per_step,
            "tracking_rms_mm": _rms_mm(tip, res_1.p_virtual_world[0]),
            "normal_motion_mm": float((tip[:, 1].max() - tip[:, 1].min()) * 1e3),
            "ours_tracking_rms_mm": float(res_1.tracking_rms_m()[0] * 1e3),
            "ours_speedup": per_step * (n_samples - 1) / single_s,
        }
    return out
