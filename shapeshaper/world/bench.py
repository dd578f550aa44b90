"""Benchmarks of the room: stereo pairs rendered per second at 320x240 (headless), and the real
drawing's speed (wall-clock seconds per second of robot motion)."""

from __future__ import annotations

import time

import numpy as np

__all__ = ["render_benchmark", "execution_benchmark"]


def render_benchmark(n_pairs: int = 400, warmup: int = 20) -> dict:
    """Render ``n_pairs`` stereo pairs of the drawing room while the arm moves; return figures.

    The arm pose changes every frame (as in a demonstration or a drawing), so nothing is cached
    between frames. Returns ``{"stereo_pairs_per_s", "ms_per_pair", "pairs", "faces", "size"}``.
    """
    from shapeshaper.world.room import DrawingRoom

    with DrawingRoom() as room:
        rng = np.random.default_rng(0)
        q0 = room.q_home
        poses = q0 + rng.normal(0.0, 0.05, size=(n_pairs + warmup, len(q0)))
        for q in poses[:warmup]:
            room.data.qpos[room.qpos_adr] = q
            room.render_pair()
        t0 = time.perf_counter()
        import mujoco

        for q in poses[warmup:]:
            room.data.qpos[room.qpos_adr] = q
            mujoco.mj_kinematics(room.model, room.data)
            room.render_pair()
        dt = time.perf_counter() - t0
        faces = int(room.model.mesh_facenum.sum())
        size = [room.renderer.width, room.renderer.height]
    return {
        "stereo_pairs_per_s": n_pairs / dt,
        "ms_per_pair": 1000.0 * dt / n_pairs,
        "pairs": n_pairs,
        "faces": faces,
        "size": size,
    }


def execution_benchmark() -> dict:
    """Execute the mental-simulation benchmark's 'S' (7500 x 10 samples, time-scaled for the
    brush) in the room, with ink; return ``{"robot_s", "wall_s", "wall_per_robot_s",
    "physics_steps"}`` (``wall_per_robot_s`` < 1: faster than real time)."""
    from shapeshaper.motor import imagine
    from shapeshaper.motor.bench import s_scenario
    from shapeshaper.world.execute import execute
    from shapeshaper.world.ink import Ink
    from shapeshaper.world.room import DrawingRoom
    from shapeshaper.world.tip_timing import sample_times

    with DrawingRoom() as room:
        sc = s_scenario(room.model, n_candidates=1)
        sim = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params.candidate(0), duration=sc.duration)
        assert sim.q is not None
        q, p = sim.q[0], sim.p_tip_world[0]
        ex = execute(room, q, sample_times(p, q), ink=Ink(room.model))
        steps = int(round(ex.duration_s / ex.physics_dt))
    return {"robot_s": float(ex.duration_s), "wall_s": float(ex.wall_s),
            "wall_per_robot_s": float(ex.wall_per_robot_s), "physics_steps": steps}
