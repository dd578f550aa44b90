"""Catastrophe-theory shape analysis: critical points, the AVP/AMP graph and the score (Eq. 7).

numpy, with its passes over the samples compiled by numba (:mod:`shapeshaper.ct.kernels`); imports
nothing of shapeshaper but :mod:`shapeshaper.config` and :mod:`shapeshaper.errors`.
It perceives the teacher's shape (AVP) and the robot's own predicted path (AMP) alike.
:func:`analyze` strings the steps together (see :mod:`shapeshaper.ct.analysis`); the labelled test
corpus and its benchmark are the subpackage :mod:`shapeshaper.ct.corpus`.
"""

from __future__ import annotations

from shapeshaper.ct.analysis import analyze
from shapeshaper.ct.graph import CP_TYPES, ORIENTATIONS, STABLE_TYPES, VALENCE, CriticalPoint, Edge, ShapeGraph
from shapeshaper.ct.params import DEFAULT_PARAMS, CTParams
from shapeshaper.ct.score import ScoreDetail, score, score_detail
from shapeshaper.ct.sizes import shape_size

__all__ = [
    "analyze",
    "shape_size",
    "CP_TYPES",
    "ORIENTATIONS",
    "STABLE_TYPES",
    "VALENCE",
    "CriticalPoint",
    "Edge",
    "ShapeGraph",
    "CTParams",
    "DEFAULT_PARAMS",
    "score",
    "score_detail",
    "ScoreDetail",
]
