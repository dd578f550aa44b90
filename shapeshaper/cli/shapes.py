"""``shapeshaper shapes``: list the built-in demonstrations, or preview a shape, text or file."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from shapeshaper.errors import UserError

__all__ = ["register", "shape_summary"]


def shape_summary(shape) -> dict:
    """A JSON-able summary of a shape: strokes, point counts, bounding box (mm), intended AVP."""
    tr = shape.trace
    lo, hi = tr.bbox()
    out = {
        "name": shape.name,
        "description": shape.description,
        "source": shape.source,
        "units": tr.units,
        "rate_hz": tr.rate_hz,
        "n_strokes": len(tr.strokes),
        "points_per_stroke": [int(len(s)) for s in tr.strokes],
        "bbox_mm": {"min": [float(lo[0]), float(lo[1])], "max": [float(hi[0]), float(hi[1])]},
        "size_mm": [float(hi[0] - lo[0]), float(hi[1] - lo[1])],
    }
    if shape.avp:
        out["intended_avp"] = [{"type": t, "pos_mm": [round(float(x), 2), round(float(y), 2)]}
                               for t, (x, y) in shape.avp]
    return out


def register(app: typer.Typer) -> None:
    @app.command("shapes")
    def shapes(
        shape: str | None = typer.Option(None, "--shape", help="Preview one built-in shape by name."),
        text: str | None = typer.Option(None, "--text", help="Preview a text in a Hershey single-stroke font."),
        shape_file: Path | None = typer.Option(None, "--shape-file", help="Preview a trace (JSON) or SVG file."),
        as_json: bool = typer.Option(False, "--json", help="Print JSON instead of text."),
    ) -> None:
        """List the built-in demonstrations, or preview a shape (strokes, points, size)."""
        from shapeshaper.shapes import get_shape, list_shapes, shape_from_file, shape_from_text

        given = [o for o in (shape, text, shape_file) if o is not None]
        if len(given) > 1:
            raise UserError("give at most one of --shape, --text, --shape-file")
        if not given:
            items = list_shapes()
            if as_json:
                typer.echo(json.dumps({"shapes": [{"name": s.name, "description": s.description,
                                                    "n_strokes": s.n_strokes} for s in items]}))
                return
            width = max(len(s.name) for s in items)
            for s in items:
                typer.echo(f"{s.name:<{width}}  {s.description}")
            typer.echo("(or --text STRING for Hershey text, --shape-file FILE for a trace or SVG file)")
            return
        if shape is not None:
            sh = get_shape(shape)
        elif text is not None:
            sh = shape_from_text(text)
        else:
            assert shape_file is not None
            sh = shape_from_file(shape_file)
        info = shape_summary(sh)
        if as_json:
            typer.echo(json.dumps(info))
            return
        typer.echo(f"{info['name']}: {info['description']}")
        w, h = info["size_mm"]
        typer.echo(f"  {info['n_strokes']} stroke(s), points {info['points_per_stroke']}, "
                   f"{w:.1f} x {h:.1f} mm ({info['units']}, y up)"
                   + (f", recorded at {info['rate_hz']:g} Hz" if info["rate_hz"] else ""))
        if sh.avp:
            typer.echo("  intended AVP: " + " ".join(f"{t}({x:.0f},{y:.0f})" for t, (x, y) in sh.avp))
