"""Speed benchmarks of a lesson: the shape analysis of imagined paths, the mental simulation per
core, and where the time of a whole lesson goes.

* :func:`analysis_speed_benchmark`: the paper's 'S' (:func:`~shapeshaper.motor.bench.s_scenario`)
  imagined with 7500 samples (the PMP relaxing at every one, as the issue's figure is defined; the
  learner relaxes at every 4th, :data:`~shapeshaper.config.PMP_RELAX_EVERY`), each predicted path
  handed to the CT analysis as the rehearsal hands it over
  (:func:`~shapeshaper.learning.rehearsal.path_mm`: paper mm, at most 1000 points), and the
  7500-sample strokes of the labelled corpus ('dense'); ms of CPU per stroke, best of ``repeats``.
* :func:`lesson_stages_benchmark`: ``teach`` of one shape twice in a fresh home; the second lesson
  (calibration and long-term memory cached, as ``teach --shape S`` run again) timed per stage, with
  learning split into mental simulation, shape analysis and the rest (search, scoring, memory).

CPU times (``time.process_time``) are reported beside wall times: on a shared machine the wall time
of a single-threaded step is the CPU time plus waiting.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time

import numpy as np

from shapeshaper.motor.bench import best_cpu

__all__ = ["analysis_speed_benchmark", "lesson_stages_benchmark"]


def analysis_speed_benchmark(n_paths: int = 16, repeats: int = 7) -> dict:
    """ms of CPU per shape analysis of an imagined 7500-sample path and of a 7500-sample corpus
    stroke (best of ``repeats`` over ``n_paths`` paths), and the points the analysis received."""
    from shapeshaper import config, load_model
    from shapeshaper.ct import analyze
    from shapeshaper.ct.corpus import generate_corpus
    from shapeshaper.goal import PaperPlane
    from shapeshaper.learning.rehearsal import path_mm
    from shapeshaper.motor.bench import s_scenario
    from shapeshaper.motor.pmp import PmpConfig, imagine

    sc = s_scenario(load_model(), n_candidates=n_paths)
    sim = imagine(sc.body, sc.q_start, sc.p_cp_world, sc.params, n_samples=config.N_SAMPLES_S,
                  duration=sc.duration, store_joints=False, store_gains=False, pmp=PmpConfig(relax_every=1))
    plane = PaperPlane(point=np.array(sc.p_cp_world[0]), normal=np.array([0.0, 1.0, 0.0]))
    paths = [path_mm(plane, sim.p_tip_world[b]) for b in range(n_paths)]
    dense = [it for it in generate_corpus(n_per=1, seed=0, conditions=("dense",), hershey=False)
             if len(it.strokes) == 1]

    def imagined():
        for pth in paths:
            analyze([pth], y_up=True, units="mm")

    def corpus():
        for it in dense:
            analyze(it.strokes, y_up=it.y_up, units=it.units)

    imagined()  # compiled kernels loaded before timing
    return {
        "samples_per_path": int(sim.p_tip_world.shape[1]),
        "points_analysed": int(len(paths[0])),
        "imagined_path_ms": 1e3 * best_cpu(imagined, repeats) / len(paths),
        "dense_corpus_stroke_ms": 1e3 * best_cpu(corpus, repeats) / len(dense),
        "dense_corpus_strokes": len(dense),
    }


class _Timer:
    """Accumulates the wall and CPU time of the calls of a function it wraps."""

    def __init__(self, fn):
        self.fn = fn
        self.wall = 0.0
        self.cpu = 0.0
        self.calls = 0

    def __call__(self, *args, **kwargs):
        w, c = time.perf_counter(), time.process_time()
        try:
            return self.fn(*args, **kwargs)
        finally:
            self.wall += time.perf_counter() - w
            self.cpu += time.process_time() - c
            self.calls += 1


def lesson_stages_benchmark(shape: str = "S", seed: int = 0) -> dict:
    """Per stage of a lesson with calibration and memory cached: seconds and share of the whole.

    Runs ``teach(shape)`` in a fresh temporary home (calibrating and filling the memory), then
    again, timed. Learning is split by wrapping the rehearsal's mental simulation
    (:func:`~shapeshaper.motor.pmp.imagine`) and shape analysis (:func:`~shapeshaper.ct.analyze`)
    for the second lesson only.
    """
    import shapeshaper.learning.rehearsal as rehearsal
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.room import DrawingRoom

    home = tempfile.mkdtemp(prefix="shapeshaper-bench-")
    try:
        with DrawingRoom() as room:
            teach(shape, home=home, seed=seed, room=room)
            sim_t, ana_t = _Timer(rehearsal.imagine), _Timer(rehearsal.analyze)
            rehearsal.imagine, rehearsal.analyze = sim_t, ana_t
            try:
                w0 = time.perf_counter()
                s = teach(shape, home=home, seed=seed, room=room)
                wall = time.perf_counter() - w0
            finally:
                rehearsal.imagine, rehearsal.analyze = sim_t.fn, ana_t.fn
    finally:
        shutil.rmtree(home, ignore_errors=True)
    stages = {k.removesuffix("_s"): float(v) for k, v in s.timings.items()}
    learning = stages.get("learning", 0.0)
    stages["learning.mental_simulation"] = sim_t.wall
    stages["learning.shape_analysis"] = ana_t.wall
    stages["learning.rest"] = learning - sim_t.wall - ana_t.wall
    return {
        "shape": shape,
        "wall_s": wall,
        "mental_simulations": int(s.mental_simulations),
        "line_simulations": int(s.drawing.line_following_sims) if s.drawing is not None else 0,
        "analyses": ana_t.calls,
        "stages_s": stages,
        "share": {k: v / wall for k, v in stages.items()},
        "cpu_s": {"learning.mental_simulation": sim_t.cpu, "learning.shape_analysis": ana_t.cpu},
        "cores": os.cpu_count(),
    }
