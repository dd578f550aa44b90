"""``shapeshaper compare DEMO DRAWING [--json]``: the robot's judgement of a drawing against a
demonstration (and Eq. 7 beside it), both files in one mm frame."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from shapeshaper.errors import UserError

__all__ = ["register", "run_compare"]


def _strokes_mm(path: Path, what: str) -> list:
    from shapeshaper.shapes.registry import shape_from_file

    trace = shape_from_file(path).trace
    if trace.units != "mm":
        raise UserError(f"{path}: the {what} is in {trace.units!r}; compare needs both drawings in mm")
    return list(trace.strokes)


def run_compare(demo: Path, drawing: Path, *, as_json: bool = False) -> str:
    """Judge ``drawing`` against ``demo`` (trace JSON or SVG files, mm); return what the command
    prints: ``eq7``, ``judgement`` and the per-CP matches."""
    from shapeshaper.learning.judgement import judge_drawings

    j = judge_drawings(_strokes_mm(demo, "demonstration"), _strokes_mm(drawing, "drawing"))
    if as_json:
        return json.dumps({"eq7": j.eq7, "judgement": j.value, "matches": [m.to_json() for m in j.matches]})
    worst = "-" if j.worst_mm == float("inf") else f"{j.worst_mm:.2f}"
    mean = "-" if j.mean_mm == float("inf") else f"{j.mean_mm:.2f}"
    lines = [f"eq7 {j.eq7:.3f}  judgement {j.value:.3f} (structure {j.cp_agreement:.3f}, line {j.line_agreement:.3f}; "
             f"worst {worst} mm, mean {mean} mm)"]
    for m in j.matches:
        t = "-" if m.template is None else f"{m.template.type}({m.template.role})"
        c = "-" if m.candidate is None else f"{m.candidate.type}({m.candidate.role})"
        d = (f"{float(((m.template.pos - m.candidate.pos) ** 2).sum() ** 0.5):6.2f} mm"
             if m.template is not None and m.candidate is not None else "         ")
        lines.append(f"  stroke {m.stroke}: {t:<10} {c:<10} {d}  cost {m.cost:g}")
    return "\n".join(lines)


def register(app: typer.Typer) -> None:
    @app.command("compare")
    def compare_cmd(
        demo: Path = typer.Argument(..., help="The demonstration: a trace (JSON, mm) or SVG file."),
        drawing: Path = typer.Argument(..., help="The drawing to judge, in the same mm frame."),
        as_json: bool = typer.Option(False, "--json", help="Print {eq7, judgement, matches} as JSON."),
    ) -> None:
        """Judge a drawing against a demonstration: Eq. 7 and the robot's judgement (line and structure)."""
        typer.echo(run_compare(demo, drawing, as_json=as_json))
