"""``shapeshaper shapes``: list the built-in demonstrations or a data set's (``--source``), or
preview a shape, text or file (at ``--size`` / ``--scale``: the size it will have on the paper)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from shapeshaper.errors import UserError

__all__ = ["register", "shape_summary"]


def _source_listing(source: str, as_json: bool) -> None:
    """``--source lasa|kanji``: the data set's names (kanji: the count and the first-grade kanji)."""
    from shapeshaper.shapes.datasets import KYOIKU_GRADE1, SOURCES, shapes_from_source

    names = shapes_from_source(source)
    src = source.lower()
    if as_json:
        out = {"source": src, "count": len(names), "shapes": names}
        if src == "kanji":
            out["kyoiku_grade1"] = [f"kanji:{c}" for c in KYOIKU_GRADE1]
        typer.echo(json.dumps(out, ensure_ascii=False))
        return
    if src == "lasa":
        typer.echo(f"LASA Handwriting Dataset: {len(names)} shapes, 7 human demonstrations each "
                   "(--shape lasa:NAME for the first, lasa:NAME/K for demonstration K)")
        for n in names:
            typer.echo(f"  {n}")
        return
    assert src in SOURCES
    typer.echo(f"KanjiVG: {len(names)} characters in the standard stroke order (--shape kanji:字, or by code "
               "point: kanji:5b57); the 80 of the first school grade:")
    for i in range(0, len(KYOIKU_GRADE1), 20):
        typer.echo("  " + " ".join(KYOIKU_GRADE1[i:i + 20]))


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
        shape: str | None = typer.Option(None, "--shape", help="Preview one shape by name (built-in, "
                                            "lasa:NAME[/K], kanji:字)."),
        text: str | None = typer.Option(None, "--text", help="Preview a text in a Hershey single-stroke font."),
        shape_file: Path | None = typer.Option(None, "--shape-file", help="Preview a trace (JSON) or SVG file."),
        source: str | None = typer.Option(None, "--source", help="List a data set's shapes: lasa or kanji "
                                             "(the [datasets] extra)."),
        scale: float | None = typer.Option(None, "--scale", help="With a shape: preview it at this scale."),
        size: float | None = typer.Option(None, "--size", help="With a shape: preview it with this longest "
                                             "side, mm."),
        as_json: bool = typer.Option(False, "--json", help="Print JSON instead of text."),
    ) -> None:
        """List the built-in demonstrations or a data set's, or preview a shape (strokes, points, size)."""
        from shapeshaper.shapes import check_scale_or_size, get_shape, list_shapes, shape_from_file, shape_from_text

        given = [o for o in (shape, text, shape_file) if o is not None]
        if len(given) > 1:
            raise UserError("give at most one of --shape, --text, --shape-file")
        scale, size = check_scale_or_size(scale, size)
        if source is not None:
            if given or scale is not None or size is not None:
                raise UserError("--source lists a data set: give it alone (preview one of its shapes with --shape)")
            _source_listing(source, as_json)
            return
        if not given and (scale is not None or size is not None):
            raise UserError("--scale / --size preview a shape: give --shape, --text or --shape-file too")
        if not given:
            items = list_shapes()
            if as_json:
                typer.echo(json.dumps({"shapes": [{"name": s.name, "description": s.description,
                                                    "n_strokes": s.n_strokes} for s in items]}))
                return
            width = max(len(s.name) for s in items)
            for s in items:
                typer.echo(f"{s.name:<{width}}  {s.description}")
            typer.echo("(or --text STRING for Hershey text, --shape-file FILE for a trace or SVG file, "
                       "--source lasa|kanji for real demonstrations)")
            return
        if shape is not None:
            sh = get_shape(shape)
        elif text is not None:
            sh = shape_from_text(text)
        else:
            assert shape_file is not None
            sh = shape_from_file(shape_file)
        info = shape_summary(sh)
        if scale is not None or size is not None:
            from shapeshaper.lesson.demonstration import drawing_area
            from shapeshaper.shapes import place

            pl = place(sh.trace, drawing_area(), scale, size_mm=size)
            info["on_paper"] = {"scale": pl.scale, "size_mm": [pl.scale * v for v in info["size_mm"]]}
            if size is not None:
                info["on_paper"]["requested_size_mm"] = size
            if pl.note:
                info["on_paper"]["note"] = pl.note
        if as_json:
            typer.echo(json.dumps(info))
            return
        typer.echo(f"{info['name']}: {info['description']}")
        w, h = info["size_mm"]
        typer.echo(f"  {info['n_strokes']} stroke(s), points {info['points_per_stroke']}, "
                   f"{w:.1f} x {h:.1f} mm ({info['units']}, y up)"
                   + (f", recorded at {info['rate_hz']:g} Hz" if info["rate_hz"] else ""))
        if "on_paper" in info:
            pw, ph = info["on_paper"]["size_mm"]
            typer.echo(f"  on the paper: {pw:.1f} x {ph:.1f} mm (scale {info['on_paper']['scale']:.4g})"
                       + (f"; {info['on_paper']['note']}" if info["on_paper"].get("note") else ""))
        if sh.avp:
            typer.echo("  intended AVP: " + " ".join(f"{t}({x:.0f},{y:.0f})" for t, (x, y) in sh.avp))
