"""``shapeshaper analyze FILE [--json] [--png OUT]``: the critical points (AVP) of a trace file."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from shapeshaper.errors import UserError

__all__ = ["register", "run_analyze"]


def run_analyze(file: Path, *, as_json: bool = False, png: Path | None = None) -> str:
    """Analyse a trace file; return what the command prints (and write the picture)."""
    from shapeshaper.ct import analyze
    from shapeshaper.inspect.avp_plot import save_avp_png
    from shapeshaper.shapes.trace_io import load_trace

    trace = load_trace(file)
    if png is not None:
        parent = png.parent if str(png.parent) else Path(".")
        if not parent.is_dir():
            raise UserError(f"--png {png}: folder {parent} does not exist")
    graph = analyze(trace.strokes, y_up=trace.units != "px", units=trace.units)
    if png is not None:
        save_avp_png(png, trace.strokes, graph)
    if as_json:
        return json.dumps(graph.to_dict())
    lines = [f"{file}: {len(trace.strokes)} stroke(s), {trace.units}, {len(graph)} critical points: {graph}"]
    for cp in graph.points:
        extra = f" {cp.orientation}" if cp.orientation else ""
        also = "".join(f" +s{s}#{i}" for s, i in cp.others)
        lines.append(f"  {cp.type:<2} stroke {cp.stroke} sample {cp.index:>5}  "
                     f"({cp.pos[0]:.1f}, {cp.pos[1]:.1f}){extra}{also}")
    return "\n".join(lines)


def register(app: typer.Typer) -> None:
    @app.command("analyze")
    def analyze_cmd(
        file: Path = typer.Argument(..., help="Trace file: {units: mm|px, rate_hz?, strokes: [[[x, y], ...], ...]}."),
        as_json: bool = typer.Option(False, "--json",
                                     help="Print the AVP graph as JSON (positions in the file's units)."),
        png: Path | None = typer.Option(None, "--png", help="Write a picture of the trace and its labelled CPs."),
    ) -> None:
        """Critical points of a drawn shape (its AVP), in temporal order."""
        typer.echo(run_analyze(file, as_json=as_json, png=png))
