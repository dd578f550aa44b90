"""``shapeshaper bench``: the project's benchmarks in one process, as a table or one JSON object."""

from __future__ import annotations

import importlib
import json
import math
from collections.abc import Callable

import typer

from shapeshaper.errors import UnknownNameError

__all__ = ["register", "BENCHMARKS", "run_benchmarks", "format_table"]

BENCHMARKS: dict[str, tuple[str, str]] = {
    "mental_simulation": ("shapeshaper.motor.bench", "mental_simulation_benchmark"),
    "render": ("shapeshaper.world.bench", "render_benchmark"),
    "execution": ("shapeshaper.lesson.bench", "execution_benchmark"),
    "shape_analysis": ("shapeshaper.ct.corpus.bench", "corpus_benchmark"),
    "perception": ("shapeshaper.lesson.bench", "perception_benchmark"),
    "analysis_speed": ("shapeshaper.lesson.speed", "analysis_speed_benchmark"),
    "lesson_stages": ("shapeshaper.lesson.speed", "lesson_stages_benchmark"),
}
"""Section name -> (module, function returning a JSON-able dict)."""


def _load(name: str) -> Callable[[], dict] | None:
    module, func = BENCHMARKS[name]
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name != module:
            raise
        return None
    return getattr(mod, func, None)


def run_benchmarks(only: str | None = None) -> dict:
    """Run every benchmark (or only ``only``); a benchmark not built yet reports ``unavailable``."""
    if only is not None and only not in BENCHMARKS:
        raise UnknownNameError("benchmark", only, tuple(BENCHMARKS))
    names = [only] if only else list(BENCHMARKS)
    out: dict = {}
    for name in names:
        fn = _load(name)
        out[name] = {"unavailable": f"{'.'.join(BENCHMARKS[name])} is not built"} if fn is None else fn()
    return out


def _rows(prefix: str, value, rows: list[tuple[str, str]]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _rows(f"{prefix}.{k}" if prefix else str(k), v, rows)
    elif isinstance(value, float):
        if value != 0 and math.isfinite(value) and (abs(value) >= 1e5 or abs(value) < 1e-2):
            rows.append((prefix, f"{value:.3g}"))
        else:
            rows.append((prefix, f"{value:.3f}"))
    else:
        rows.append((prefix, str(value)))


def format_table(results: dict) -> str:
    """A readable two-column table of the (nested) benchmark results."""
    rows: list[tuple[str, str]] = []
    _rows("", results, rows)
    width = max((len(k) for k, _ in rows), default=0)
    return "\n".join(f"{k.ljust(width)}  {v}" for k, v in rows)


def register(app: typer.Typer) -> None:
    @app.command("bench")
    def bench(
        json_out: bool = typer.Option(False, "--json", help="Print one JSON object instead of a table."),
        only: str | None = typer.Option(
            None, "--only", help=f"Run one benchmark: {', '.join(BENCHMARKS)}."
        ),
    ) -> None:
        """Run the benchmarks (mental simulation, rendering, shape analysis and its speed, perception,
        the stages of a lesson) and print their figures."""
        results = run_benchmarks(only)
        if json_out:
            typer.echo(json.dumps(results, indent=2, sort_keys=False))
        else:
            typer.echo(format_table(results))
