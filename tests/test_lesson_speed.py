"""The speed benchmarks of a lesson: shape analysis of imagined paths, the stages of a lesson."""

from __future__ import annotations

import json

import pytest

from shapeshaper import config
from shapeshaper.cli.bench import BENCHMARKS
from shapeshaper.lesson.speed import analysis_speed_benchmark, lesson_stages_benchmark


def test_analysis_speed_times_the_paths_the_rehearsal_analyses():
    r = analysis_speed_benchmark(n_paths=2, repeats=1)
    json.dumps(r)
    assert r["samples_per_path"] == config.N_SAMPLES_S
    # the rehearsal hands the analysis at most 1000 points of a 7500-sample path (path_mm)
    assert 900 <= r["points_analysed"] <= 1001
    assert r["imagined_path_ms"] > 0 and r["dense_corpus_stroke_ms"] > 0 and r["dense_corpus_strokes"] > 5
    assert "analysis_speed" in BENCHMARKS and "lesson_stages" in BENCHMARKS


@pytest.mark.slow
def test_lesson_stages_add_up_to_the_lesson():
    r = lesson_stages_benchmark("line")
    json.dumps(r)
    st = r["stages_s"]
    assert {"calibration", "demonstration", "observation", "learning", "drawing"} <= set(st)
    assert st["calibration"] < 0.5  # cached by the first lesson
    assert sum(st[k] for k in ("calibration", "demonstration", "observation", "learning", "drawing")) <= r["wall_s"]
    parts = st["learning.mental_simulation"] + st["learning.shape_analysis"] + st["learning.rest"]
    assert parts == pytest.approx(st["learning"])
    assert st["learning.mental_simulation"] > 0 and r["analyses"] > 0
    assert r["share"]["learning"] == pytest.approx(st["learning"] / r["wall_s"])
