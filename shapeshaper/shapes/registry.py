"""Finding a shape by name, text or file: the user-facing look-ups of the teacher's repertoire."""

from __future__ import annotations

import os
from pathlib import Path

from shapeshaper.errors import InvalidTraceError, UnknownNameError
from shapeshaper.shapes.library import BUILTIN_NAMES, Shape, builtin, builtin_shapes

__all__ = ["get_shape", "list_shapes", "shape_from_text", "shape_from_file", "choose_shape"]


def get_shape(name: str) -> Shape:
    """The built-in shape ``name``, a dataset shape ``lasa:NAME[/K]`` / ``kanji:字``
    (:mod:`shapeshaper.shapes.datasets`, the optional extra ``[datasets]``), or a symmetric
    drawing for two hands ``pair:NAME`` (:mod:`shapeshaper.shapes.pairs`).

    Raises:
        UnknownNameError: not a built-in name (the message lists the closest ones), or an unknown
            dataset name.
        UserError: a dataset name without the extra installed (the message names the install command).
    """
    from shapeshaper.shapes.datasets import dataset_shape, is_dataset_name
    from shapeshaper.shapes.pairs import is_pair_name, pair_shape

    if is_dataset_name(name):
        return dataset_shape(name)
    if is_pair_name(name):
        return pair_shape(name)
    if name not in BUILTIN_NAMES:
        raise UnknownNameError("shape", name, BUILTIN_NAMES)
    return builtin(name)


def list_shapes() -> tuple[Shape, ...]:
    """The built-in shapes, primitives first (``shapeshaper shapes`` lists them)."""
    return builtin_shapes()


def shape_from_text(text: str, *, font: str | None = None, height_mm: float = 25.0) -> Shape:
    """A shape writing ``text`` in a Hershey single-stroke font (mm, capitals ``height_mm``)."""
    from shapeshaper.shapes.hershey import DEFAULT_FONT, text_trace

    tr = text_trace(text, font=font or DEFAULT_FONT, height_mm=height_mm)
    return Shape(name=text, description=f"the text {text!r} ({font or DEFAULT_FONT})", trace=tr, source="text")


def shape_from_file(path: str | os.PathLike) -> Shape:
    """A shape from a trace file (JSON, the format of ``shapeshaper analyze``) or an SVG file
    (``.svg``; its paths become strokes).

    Raises:
        InvalidTraceError: unreadable or invalid file, or a trace not in mm.
    """
    p = Path(path)
    if p.suffix.lower() == ".svg":
        from shapeshaper.shapes.svg import load_svg

        tr = load_svg(p)
        kind = "SVG drawing"
    else:
        from shapeshaper.shapes.trace_io import load_trace

        tr = load_trace(p)
        kind = "trace file"
        if tr.units != "mm":
            raise InvalidTraceError(f"{p}: a demonstration needs a trace in mm, this one is in {tr.units!r}")
    return Shape(name=tr.name or p.stem, description=f"{kind} {p.name}", trace=tr, source="file")


def choose_shape(shape: str | None = None, text: str | None = None,
                 shape_file: str | os.PathLike | None = None) -> Shape:
    """The shape named by exactly one of a built-in or dataset name (:func:`get_shape`), a text,
    or a file (the CLI's ``--shape`` / ``--text`` / ``--shape-file``).

    Raises:
        UserError: none or several given, or the one given is invalid.
    """
    from shapeshaper.errors import UserError

    given = [o for o in (shape, text, shape_file) if o is not None]
    if len(given) != 1:
        raise UserError("give exactly one of --shape NAME, --text STRING, --shape-file FILE")
    if shape is not None:
        return get_shape(shape)
    if text is not None:
        if not text.strip():
            raise UserError("--text is empty")
        return shape_from_text(text)
    assert shape_file is not None
    return shape_from_file(shape_file)
