"""Catastrophe-theory analysis of a drawn shape: its critical points (Sect. 3, Figs. 3-5).

Input: strokes of 2-D points sampled uniformly in time (a camera track, a trace file, or a predicted
brush path). Output: a :class:`~shapeshaper.ct.graph.ShapeGraph`.

All lengths are fractions of the shape size (the diagonal of the bounding box of all strokes, see
:class:`~shapeshaper.ct.params.CTParams`); nothing is in pixels. The steps, one module each:

* :mod:`~shapeshaper.ct.dots`: **D**, a stroke whose extent is below ``dot_frac``;
* :mod:`~shapeshaper.ct.stroke`: every other stroke resampled in arc length and smoothed;
* :mod:`~shapeshaper.ct.curve`: each stroke's own **B** (:mod:`~shapeshaper.ct.extrema`),
  **C** (:mod:`~shapeshaper.ct.cusps`) and **W** (:mod:`~shapeshaper.ct.wiggles`);
* :mod:`~shapeshaper.ct.meetings`: where parts meet: **E**, **T**, **A**, **P**
  (:mod:`~shapeshaper.ct.ends`), **X**, **Co**, **S** (:mod:`~shapeshaper.ct.crossings`).
"""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.curve import stroke_cps
from shapeshaper.ct.dots import dot_cp, is_dot
from shapeshaper.ct.graph import CriticalPoint, ShapeGraph
from shapeshaper.ct.kernels import finite_bbox_kernel
from shapeshaper.ct.meetings import meetings
from shapeshaper.ct.params import DEFAULT_PARAMS, CTParams
from shapeshaper.ct.sizes import shape_size
from shapeshaper.ct.stroke import ResampledStroke, nearest_samples, resample_stroke
from shapeshaper.errors import ShapeAnalysisError

__all__ = ["analyze"]


def analyze(
    strokes,
    *,
    y_up: bool = True,
    units: str = "mm",
    params: CTParams | None = None,
) -> ShapeGraph:
    """Critical points of a drawing, in temporal order.

    Args:
        strokes: a sequence of ``(N_i, 2)`` arrays of points sampled uniformly in time (or anything
            with a ``.strokes`` attribute, e.g. a :class:`~shapeshaper.shapes.trace.Trace`, whose
            ``units`` are then used: ``"px"`` means image rows growing downwards).
        y_up: whether the second coordinate grows upwards (recorded in the graph; bump
            orientations are always stated in the input's own coordinates U, V).
        units: units of the points, recorded in the graph (any: tolerances scale with the shape).
        params: tolerances (fractions of the shape size); :data:`DEFAULT_PARAMS` if omitted.

    Returns:
        The shape's :class:`ShapeGraph`, positions in the input's units.

    Raises:
        ShapeAnalysisError: no strokes, an empty stroke, or a non-finite point.
    """
    if hasattr(strokes, "strokes"):
        units = getattr(strokes, "units", units)
        y_up = units != "px"
        strokes = strokes.strokes
    p = params or DEFAULT_PARAMS
    raws = [np.asarray(s, dtype=float).reshape(-1, 2) for s in strokes]
    if not raws or any(len(r) == 0 for r in raws):
        raise ShapeAnalysisError("analyze needs at least one stroke and at least one point per stroke")
    checked = [finite_bbox_kernel(np.ascontiguousarray(r)) for r in raws]
    if not all(finite for finite, _, _ in checked):
        raise ShapeAnalysisError("analyze: strokes contain non-finite points")
    boxes = [(lo, hi) for _, lo, hi in checked]
    size = shape_size(raws, boxes)
    cps: list[CriticalPoint] = []
    live: list[ResampledStroke] = []
    for k, raw in enumerate(raws):
        if is_dot(raw, size, p, boxes[k]):
            cps.append(dot_cp(k, raw))
            continue
        live.append(resample_stroke(k, raw, size, p, boxes[k]))
    for st in live:
        found = stroke_cps(st, size, p)
        # places on the unsmoothed path (the smoothing only decides where the CPs are)
        at = [st.cusp_tips[i] if typ == "C" else st.q0[i] for typ, i, _ in found]
        tipdirs = [st.cusp_dirs.get(i) if typ == "C" else None for typ, i, _ in found]
        samples = nearest_samples(st, [i for _, i, _ in found], at, tipdirs)
        for (typ, _, orient), pos, j in zip(found, at, samples):
            cps.append(CriticalPoint._trusted(typ, pos, st.k, j, orient))
    if live:
        cps.extend(meetings(live, size, p, cps))
    return ShapeGraph(tuple(cps), units=units, y_up=y_up, size=size, n_strokes=len(raws))
