"""Benchmarks of a lesson's stages: perception (calibration by babbling, a demonstration, the CMG
vs the truth) and the real drawing's speed (wall-clock seconds per second of robot motion)."""

from __future__ import annotations

import time

import numpy as np

__all__ = ["perception_benchmark", "execution_benchmark"]


def perception_benchmark(shapes: tuple[str, ...] | None = None) -> dict:
    """Calibrate from babbling, watch every built-in shape, and compare the CMG with where the
    teacher drew (simulator truth: the CPs of the placed trace).

    Returns the calibration's reprojection RMS, the time of calibration + one ~70-frame
    demonstration (recorded and processed), and per shape the CMG's types and its RMS error in
    the paper plane and in 3-D (where the types match the truth's).
    """
    from shapeshaper.ct import analyze
    from shapeshaper.lesson.calibrate import BabbleConfig, babble
    from shapeshaper.lesson.demonstration import record_demonstration
    from shapeshaper.lesson.observe import observe
    from shapeshaper.shapes import get_shape, list_shapes
    from shapeshaper.world.room import DrawingRoom

    names = shapes or tuple(s.name for s in list_shapes())
    out: dict = {"shapes": {}}
    with DrawingRoom() as room:
        room.render_pair()  # GL context up before timing
        t0 = time.perf_counter()
        res = babble(room, BabbleConfig())
        t_cal = time.perf_counter() - t0
        demo = record_demonstration(room, get_shape("bump-up"))
        observe(demo, res.calibration)
        t_total = time.perf_counter() - t0
        out["calibration"] = {
            "seconds": t_cal,
            "reprojection_rms_px": {"left": res.calibration.reprojection_rms_px[0],
                                    "right": res.calibration.reprojection_rms_px[1]},
            "points": res.calibration.n_points,
            **res.eval,
        }
        out["calibration_plus_demo_s"] = t_total
        out["demo_frames"] = demo.n_frames
        sq_plane, sq_full, n_cp, agree = [], [], 0, 0
        for name in names:
            shape = get_shape(name)
            demo = record_demonstration(room, shape)
            obs = observe(demo, res.calibration)
            truth = analyze([demo.placement.to_world(s)[:, [0, 2]] * 1000.0 for s in shape.trace.strokes])
            row = {"frames": demo.n_frames, "cmg": "".join(obs.cmg.types), "truth": "".join(truth.types),
                   "eyes_agree": obs.eyes_agree, "observe_s": obs.seconds}
            agree += obs.eyes_agree
            if obs.cmg.types == truth.types:
                p = obs.cmg.positions_world
                t = np.array([[cp.pos[0] / 1000.0, demo.placement.y_paper_m, cp.pos[1] / 1000.0]
                              for cp in truth.points])
                d2 = np.sum((p - t) ** 2, axis=1)
                d2p = np.sum((p - t)[:, [0, 2]] ** 2, axis=1)
                row["in_plane_rms_mm"] = float(1000 * np.sqrt(d2p.mean()))
                row["rms_3d_mm"] = float(1000 * np.sqrt(d2.mean()))
                sq_plane.extend(d2p)
                sq_full.extend(d2)
                n_cp += len(p)
            out["shapes"][name] = row
    out["cmg_types_match"] = f"{sum(r['cmg'] == r['truth'] for r in out['shapes'].values())}/{len(names)}"
    out["eyes_agree"] = f"{agree}/{len(names)}"
    out["cmg_in_plane_rms_mm"] = float(1000 * np.sqrt(np.mean(sq_plane))) if sq_plane else float("nan")
    out["cmg_3d_rms_mm"] = float(1000 * np.sqrt(np.mean(sq_full))) if sq_full else float("nan")
    out["cmg_points"] = n_cp
    return out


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
