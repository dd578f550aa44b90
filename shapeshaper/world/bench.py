"""Benchmark of the room: stereo pairs rendered per second at 320x240 (headless)."""

from __future__ import annotations

import time

import numpy as np

__all__ = ["render_benchmark"]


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
