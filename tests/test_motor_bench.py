"""The mental-simulation benchmark and the ``shapeshaper bench`` command."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapeshaper.cli import main
from shapeshaper.cli.bench import BENCHMARKS, format_table, run_benchmarks
from shapeshaper.motor.bench import mental_simulation_benchmark

KEYS = {"samples_per_s", "samples_per_cpu_s_one_core", "ns_per_sample_one_core",
        "single_candidate_ms", "baseline_ratio", "reference_ms", "tracking_rms_mm_max",
        "normal_motion_mm_max", "mink"}  # fmt: skip


def test_small_benchmark_reports_all_three_side_by_side():
    r = mental_simulation_benchmark(n_candidates=4, n_samples=1500, repeats=1)
    assert KEYS <= set(r)
    assert r["n_candidates"] == 4 and r["n_samples"] == 1500
    assert r["samples_per_s"] > 0 and r["single_candidate_ms"] > 0
    assert r["samples_per_cpu_s_one_core"] == pytest.approx(1e9 / r["ns_per_sample_one_core"])
    assert r["baseline_ratio"] > 5  # compiled chain vs MuJoCo + numpy per step from Python
    assert r["reference_max_diff_mm"] < 1e-3  # the reference computes the same thing
    assert r["tracking_rms_mm_max"] < 1.0 and r["normal_motion_mm_max"] < 2.0
    mink = r["mink"]
    assert {"step_us", "samples_per_s", "tracking_rms_mm", "normal_motion_mm"} <= set(mink)
    assert np.isfinite(mink["tracking_rms_mm"]) and mink["tracking_rms_mm"] < 5.0
    json.dumps(r)  # JSON-able


def test_unknown_benchmark_exits_2_with_choices(capsys):
    assert main(["bench", "--only", "mental_simulatoin"]) == 2
    err = capsys.readouterr().err
    assert "mental_simulation" in err and err.count("\n") == 1


def test_a_benchmark_not_built_is_reported_not_fatal(monkeypatch):
    monkeypatch.setitem(BENCHMARKS, "render", ("shapeshaper.world.no_such_bench", "render_benchmark"))
    out = run_benchmarks("render")
    assert "unavailable" in out["render"]


def test_table_flattens_nested_sections():
    text = format_table({"mental_simulation": {"samples_per_s": 3.5e6, "mink": {"step_us": 90.0}}})
    assert "mental_simulation.samples_per_s" in text and "3.5e+06" in text
    assert "mental_simulation.mink.step_us" in text


@pytest.mark.slow
def test_bench_json_cli_prints_one_object(capsys):
    assert main(["bench", "--json", "--only", "mental_simulation"]) == 0
    out = json.loads(capsys.readouterr().out)
    ms = out["mental_simulation"]
    assert KEYS <= set(ms) and ms["n_samples"] == 7500 and ms["n_candidates"] == 256
