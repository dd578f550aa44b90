"""The teacher's repertoire: built-in shapes, Hershey text, trace and SVG files, real data sets
(LASA, KanjiVG), placement on the paper and the teacher's human-like timing."""

from shapeshaper.shapes.library import BUILTIN_NAMES, CP_TYPES, Shape
from shapeshaper.shapes.placement import (
    DrawingArea,
    Placement,
    check_scale,
    check_scale_or_size,
    check_size,
    place,
    scale_for_size,
)
from shapeshaper.shapes.registry import choose_shape, get_shape, list_shapes, shape_from_file, shape_from_text
from shapeshaper.shapes.timing import PenTimeline, TeacherTiming, demonstrate
from shapeshaper.shapes.trace import Trace

__all__ = [
    "Trace",
    "Shape",
    "BUILTIN_NAMES",
    "CP_TYPES",
    "get_shape",
    "list_shapes",
    "shape_from_text",
    "shape_from_file",
    "choose_shape",
    "DrawingArea",
    "Placement",
    "place",
    "check_scale",
    "check_size",
    "check_scale_or_size",
    "scale_for_size",
    "TeacherTiming",
    "PenTimeline",
    "demonstrate",
]
