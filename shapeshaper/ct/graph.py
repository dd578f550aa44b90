"""Critical points and the AVP/AMP graph (Sect. 3, Figs. 3-5).

A :class:`ShapeGraph` is the abstract program of a shape: its critical points (CPs) in the temporal
order in which the pen first reaches them, joined by the stroke order. It is the same object for
the teacher's shape (AVP, from the eyes) and for the robot's own predicted path (AMP).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from shapeshaper.errors import ShapeAnalysisError

__all__ = [
    "CP_TYPES",
    "STABLE_TYPES",
    "VALENCE",
    "ORIENTATIONS",
    "CriticalPoint",
    "Edge",
    "ShapeGraph",
]

CP_TYPES: tuple[str, ...] = ("E", "B", "W", "D", "X", "C", "T", "S", "Co", "P", "A")
"""The critical point types of Chakravarthy and Kompella (2003), as used by the paper (Fig. 3-4).
The twelfth, I (interior), is every other point of a stroke and is never listed."""

STABLE_TYPES: frozenset[str] = frozenset({"E", "B", "X"})
"""Types that survive small perturbations (Sect. 3); the others are unstable."""

VALENCE: dict[str, int | None] = {
    "E": 1, "B": 2, "W": 2, "D": 0, "X": 4, "C": 2, "T": 3, "S": 6, "Co": None, "P": 4, "A": 2,
}
"""Number of lines leaving a small circle around the CP (Sect. 3); the paper gives none for Co."""

ORIENTATIONS: tuple[str, ...] = ("Umax", "Umin", "Vmax", "Vmin")
"""Orientation of a bump: which coordinate of the input (U = first, V = second) is extremal there
and whether it is a maximum or a minimum. The paper's four bumps (Eq. 2)."""


@dataclass(frozen=True)
class CriticalPoint:
    """One critical point.

    Attributes:
        type: one of :data:`CP_TYPES`.
        pos: position, a 2-vector in the units of the analysed input.
        stroke: index of the stroke on which the pen first reaches the CP.
        index: sample index in that stroke (of the input samples, not of any resampling).
        orientation: for ``B``, one of :data:`ORIENTATIONS`; ``None`` otherwise.
        others: further visits ``(stroke, index)`` of the same CP by the pen, later in time:
            the second branch of an X, Co or P, the other two of an S, the interior point under a T,
            the other end point of an A.
    """

    type: str
    pos: np.ndarray
    stroke: int
    index: int
    orientation: str | None = None
    others: tuple[tuple[int, int], ...] = ()

    def __post_init__(self) -> None:
        if self.type not in CP_TYPES:
            raise ShapeAnalysisError(f"unknown critical point type {self.type!r} (valid: {', '.join(CP_TYPES)})")
        if self.orientation is not None and self.orientation not in ORIENTATIONS:
            raise ShapeAnalysisError(f"unknown orientation {self.orientation!r} (valid: {', '.join(ORIENTATIONS)})")
        pos = np.array(self.pos, dtype=float)
        if pos.shape != (2,):
            pos = pos.reshape(2)
        pos.setflags(write=False)
        object.__setattr__(self, "pos", pos)
        object.__setattr__(self, "stroke", int(self.stroke))
        object.__setattr__(self, "index", int(self.index))
        others = self.others
        if type(others) is not tuple or others:
            object.__setattr__(self, "others", tuple((int(a), int(b)) for a, b in others))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CriticalPoint):
            return NotImplemented
        return (
            self.type == other.type
            and np.array_equal(self.pos, other.pos)
            and (self.stroke, self.index, self.orientation, self.others)
            == (other.stroke, other.index, other.orientation, other.others)
        )

    def __hash__(self) -> int:
        return hash((self.type, self.stroke, self.index, self.orientation, self.others, self.pos.tobytes()))

    @classmethod
    def _trusted(cls, type: str, pos: np.ndarray, stroke: int, index: int, orientation: str | None = None,
                others: tuple[tuple[int, int], ...] = ()) -> CriticalPoint:
        """The CP the constructor would make, for the analysis' own, already valid values: ``type``
        in :data:`CP_TYPES`, ``orientation`` in :data:`ORIENTATIONS` or ``None``, ``pos`` a float
        array of 2 values (copied), ``stroke`` and ``index`` Python ints, ``others`` a tuple of
        pairs of Python ints. Nothing is checked (1.3 us against the constructor's 3.4 us)."""
        cp = object.__new__(cls)
        pos = pos.copy()
        pos.setflags(write=False)
        cp.__dict__.update(type=type, pos=pos, stroke=stroke, index=index, orientation=orientation, others=others)
        return cp

    @property
    def visits(self) -> tuple[tuple[int, int], ...]:
        """All visits ``(stroke, index)`` of the pen to this CP, first one first."""
        return ((self.stroke, self.index),) + self.others

    def to_dict(self) -> dict:
        d: dict = {"type": self.type, "stroke": self.stroke, "index": self.index,
                   "pos": [float(self.pos[0]), float(self.pos[1])]}
        if self.orientation is not None:
            d["orientation"] = self.orientation
        if self.others:
            d["others"] = [list(v) for v in self.others]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> CriticalPoint:
        return cls(
            type=d["type"],
            pos=d["pos"],
            stroke=d["stroke"],
            index=d["index"],
            orientation=d.get("orientation"),
            others=tuple(tuple(v) for v in d.get("others", ())),
        )


@dataclass(frozen=True)
class Edge:
    """A step of the pen between two CPs: ``kind`` is ``"stroke"`` (drawn) or ``"pen"`` (pen up)."""

    src: int
    dst: int
    kind: str = "stroke"


_ENDS = frozenset(("E", "A", "T", "D"))


def _edge(src: int, dst: int, kind: str) -> Edge:
    """``Edge(src, dst, kind)`` without the frozen dataclass' attribute guard (its values as given)."""
    e = object.__new__(Edge)
    e.__dict__.update(src=src, dst=dst, kind=kind)
    return e


def _visit_keys(points) -> list[list[tuple[int, int, int]]]:
    """Sort key of every visit ``j`` of every point ``i``, ``keys[i][j]``: (stroke, sample, rank);
    an end point sorts before an interior CP at the same first sample and after one at the same
    last sample."""
    last: dict[int, int] = {}
    for cp in points:
        k, idx = cp.stroke, cp.index
        if k not in last or idx > last[k]:
            last[k] = idx
        for k, idx in cp.others:
            if k not in last or idx > last[k]:
                last[k] = idx
    keys = []
    for cp in points:
        vs = ((cp.stroke, cp.index),) + cp.others if cp.others else ((cp.stroke, cp.index),)
        if cp.type in _ENDS:
            keys.append([(k, idx, -1 if idx == 0 else (1 if idx == last[k] else 0)) for k, idx in vs])
        else:
            keys.append([(k, idx, 0) for k, idx in vs])
    return keys


def _edges_from_visits(keys: list[list[tuple[int, int, int]]]) -> tuple[Edge, ...]:
    """The pen's steps between consecutive visits of the points (``keys``: their
    :func:`_visit_keys`, in the points' order)."""
    # (key, point) of every visit; a visit's stroke is its key's first value
    visits = sorted((key, i) for i, ks in enumerate(keys) for key in ks)
    return tuple(_edge(i0, i1, "stroke" if v0[0] == v1[0] else "pen")
                 for (v0, i0), (v1, i1) in zip(visits, visits[1:]))


@dataclass(frozen=True)
class ShapeGraph:
    """The AVP (or AMP) of a shape: CPs in temporal order (nodes) and the pen's path between them (edges).

    Attributes:
        points: the CPs, ordered by their first visit ``(stroke, index)``.
        units: units of the positions, ``"mm"`` or ``"px"`` (or anything the caller used).
        y_up: whether the second coordinate grows upwards (mm on paper) or downwards (image rows).
        size: the shape's size (diagonal of its bounding box) in ``units``; tolerances scale with it.
        n_strokes: number of strokes analysed.
        edges: consecutive visits of the pen, ``"stroke"`` inside a stroke, ``"pen"`` across a
            pen-up. Derived from the visits when not given. An X has 4 edge ends, an E one.
    """

    points: tuple[CriticalPoint, ...]
    units: str = "mm"
    y_up: bool = True
    size: float = 0.0
    n_strokes: int = 0
    edges: tuple[Edge, ...] = field(default=None)  # type: ignore[arg-type]  # None: derived in __post_init__

    def __post_init__(self) -> None:
        keys = _visit_keys(self.points)
        order = sorted(range(len(self.points)), key=lambda i: (keys[i][0], i))
        pts = tuple([self.points[i] for i in order])
        object.__setattr__(self, "points", pts)
        if self.edges is None:
            object.__setattr__(self, "edges", _edges_from_visits([keys[i] for i in order]))

    def __len__(self) -> int:
        return len(self.points)

    @property
    def types(self) -> tuple[str, ...]:
        """The CP types in temporal order, e.g. ``('E', 'B', 'E')``."""
        return tuple(cp.type for cp in self.points)

    @property
    def positions(self) -> np.ndarray:
        """``(n, 2)`` positions in :attr:`units`."""
        return np.array([cp.pos for cp in self.points], dtype=float).reshape(-1, 2)

    @property
    def points_mm(self) -> np.ndarray:
        """``(n, 2)`` positions in mm (only for a graph in mm; convert a pixel one with :meth:`scaled`)."""
        if self.units != "mm":
            raise ShapeAnalysisError(f"this graph is in {self.units!r}, not mm: "
                                     "convert it with .scaled(mm_per_unit, 'mm')")
        return self.positions

    def degree(self, i: int, *, pen: bool = False) -> int:
        """Number of drawn edge ends at node ``i`` (its valence in the drawing, e.g. 4 for an X
        crossed by two strokes); with ``pen``, pen-up edges count too."""
        return sum((e.src == i) + (e.dst == i) for e in self.edges if pen or e.kind == "stroke")

    def scaled(self, factor: float, units: str, *, flip_y: bool = False) -> ShapeGraph:
        """The same graph with positions multiplied by ``factor`` (and the second axis negated if
        ``flip_y``, e.g. image rows to y up), labelled ``units``. Bump orientations follow the flip."""
        flip = {"Vmax": "Vmin", "Vmin": "Vmax"}
        pts = []
        for cp in self.points:
            p = cp.pos * factor
            o = cp.orientation
            if flip_y:
                p = np.array([p[0], -p[1]])
                o = flip.get(o, o) if o else o
            if factor < 0 and o:
                o = {"Umax": "Umin", "Umin": "Umax", "Vmax": "Vmin", "Vmin": "Vmax"}[o]
            pts.append(CriticalPoint(cp.type, p, cp.stroke, cp.index, o, cp.others))
        return ShapeGraph(tuple(pts), units, self.y_up != flip_y, self.size * abs(factor), self.n_strokes, self.edges)

    def with_positions(self, positions: np.ndarray, units: str) -> ShapeGraph:
        """The same graph with new positions (e.g. triangulated CPs of the CMG), labelled ``units``."""
        positions = np.asarray(positions, dtype=float).reshape(len(self.points), 2)
        pts = tuple(
            CriticalPoint(cp.type, p, cp.stroke, cp.index, cp.orientation, cp.others)
            for cp, p in zip(self.points, positions)
        )
        size = float(np.hypot(*(positions.max(axis=0) - positions.min(axis=0)))) if len(positions) else 0.0
        return ShapeGraph(pts, units, self.y_up, size, self.n_strokes, self.edges)

    def to_dict(self) -> dict:
        return {
            "units": self.units,
            "y_up": self.y_up,
            "size": float(self.size),
            "n_strokes": self.n_strokes,
            "critical_points": [cp.to_dict() for cp in self.points],
            "edges": [[e.src, e.dst, e.kind] for e in self.edges],
        }

    @classmethod
    def from_dict(cls, d: dict) -> ShapeGraph:
        pts = tuple(CriticalPoint.from_dict(c) for c in d["critical_points"])
        edges = tuple(Edge(int(a), int(b), str(k)) for a, b, k in d["edges"]) if "edges" in d else None
        return cls(pts, d.get("units", "mm"), bool(d.get("y_up", True)), float(d.get("size", 0.0)),
                   int(d.get("n_strokes", 0)), edges)  # type: ignore[arg-type]  # None: derived from the visits

    def to_json(self, indent: int | None = None) -> str:
        """The graph as JSON text (inverse: :meth:`from_json`)."""
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_json(cls, text: str) -> ShapeGraph:
        return cls.from_dict(json.loads(text))

    def __str__(self) -> str:
        return "-".join(self.types)
