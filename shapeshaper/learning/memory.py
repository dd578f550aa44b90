"""Long-term motor memory: AVP sub-shapes -> stiffness and timing (Sect. 5, after Fig. 16).

What the robot learned is kept in ``memory.json`` under its home folder and reused as the
starting point of any new shape that contains learned sub-shapes. Two kinds of association:

* ``"cp"`` - one target critical point in its local context: the types (and bump orientations)
  of the previous CP, the CP itself and the next CP (none after a stroke's end), their positions
  relative to the CP scaled to unit size (the *normalised geometry*), and the gene that pulled
  the virtual trajectory onto it (Kxx, Kzz, lead, dur; :mod:`~shapeshaper.learning.encoding`);
* ``"stroke"`` - a whole stroke: its AVP (types, orientations, normalised geometry) and the genes
  of all its targets; and, when line following took it through via points, the followed line
  (:class:`LineMemory`: where the via points were, as time fractions between CPs, the genes of
  every motor target, and how near the perceived line it came), so that the same stroke seen again
  is drawn as it was followed instead of followed again.

Matching is up to the symmetries that keep a diagonal stiffness diagonal: the eight reflections
and axis swaps of the paper plane (x -> -x, z -> -z, x <-> z). A swap exchanges Kxx and Kzz and
U and V in the orientations; a reflection flips max and min. So a learned 'bump up' (a maximum of
V) also seeds a 'bump left' (a minimum of U) with its stiffness ratio swapped. The VTGS curves
depend on the stiffness ratios and timing only, not on the scale (Fig. 12), so the geometry is
compared after normalising the size.

File format (versioned): ``{"format": "shapeshaper-motor-memory", "version": 1, "n_writes",
"entries": [...]}``. Written atomically (temporary file, fsync, rename: a crash leaves the old
memory or the new, never half of one), under an exclusive ``fcntl`` lock on ``memory.json.lock``
so concurrent lessons merge their knowledge instead of overwriting each other's. A missing file
is an empty memory; an unreadable one is refused with a clear error (never silently replaced).
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shapeshaper.atomic import write_json
from shapeshaper.errors import InvalidArgumentError, UserError
from shapeshaper.home import resolve_home
from shapeshaper.learning.encoding import gene_from_dict, gene_to_dict

__all__ = ["MEMORY_FILE", "MEMORY_FORMAT", "MEMORY_VERSION", "Symmetry", "SYMMETRIES", "LineMemory", "MemoryEntry",
           "Recall", "LongTermMemory", "cp_context", "stroke_key"]

MEMORY_FILE = "memory.json"
MEMORY_FORMAT = "shapeshaper-motor-memory"
MEMORY_VERSION = 1
MAX_ENTRIES = 4000
SAME_GEOMETRY = 0.05
"""Two entries of the same types closer than this (normalised geometry) are the same association."""
MISMATCH_COST = 0.5
"""Cost of a neighbour CP of another type when recalling a ``cp`` association."""
MAX_RECALL_COST = 1.5
"""Recall nothing beyond this cost (types mismatch + geometry distance)."""


@dataclass(frozen=True)
class Symmetry:
    """A reflection / axis swap of the paper plane: ``swap`` x and z first, then multiply by ``sign``."""

    swap: bool
    sign: tuple[float, float]

    def points(self, p: np.ndarray) -> np.ndarray:
        p = np.asarray(p, dtype=float).reshape(-1, 2)
        if self.swap:
            p = p[:, ::-1]
        return p * np.asarray(self.sign)

    def orientation(self, o: str | None) -> str | None:
        if o is None:
            return None
        axis, kind = o[0], o[1:]
        if self.swap:
            axis = "V" if axis == "U" else "U"
        if self.sign[0 if axis == "U" else 1] < 0:
            kind = "min" if kind == "max" else "max"
        return axis + kind

    def gene(self, gene: np.ndarray) -> np.ndarray:
        """A gene learned in one frame, as it acts in the transformed frame (Kxx <-> Kzz on a swap)."""
        g = np.array(gene, dtype=float)
        if self.swap:
            g[..., [0, 1]] = g[..., [1, 0]]
        return g


SYMMETRIES: tuple[Symmetry, ...] = tuple(Symmetry(sw, (sx, sz)) for sw in (False, True)
                                         for sx in (1.0, -1.0) for sz in (1.0, -1.0))


def _normalise(p: np.ndarray, origin: np.ndarray) -> np.ndarray:
    d = np.asarray(p, dtype=float).reshape(-1, 2) - origin
    s = float(np.max(np.linalg.norm(d, axis=1))) if len(d) else 0.0
    return d / s if s > 0 else d


def cp_context(template, j: int) -> tuple[tuple, tuple, np.ndarray]:
    """(types, orientations, normalised geometry) of CP ``j`` of a stroke's template and its
    neighbours (previous, itself, next or None)."""
    pts = template.points
    idx = [j - 1, j] + ([j + 1] if j + 1 < len(pts) else [])
    types = tuple(pts[i].type for i in idx) + ((None,) if len(idx) == 2 else ())
    orients = tuple(pts[i].orientation for i in idx) + ((None,) if len(idx) == 2 else ())
    geom = _normalise(np.array([pts[i].pos for i in idx]), np.asarray(pts[j].pos))
    return types, orients, geom


def stroke_key(template) -> tuple[tuple, tuple, np.ndarray]:
    """(types, orientations, normalised geometry about the start) of a whole stroke."""
    pts = template.points
    pos = np.array([cp.pos for cp in pts]).reshape(-1, 2)
    return tuple(cp.type for cp in pts), tuple(cp.orientation for cp in pts), _normalise(pos, pos[0])


@dataclass(frozen=True, eq=False)
class LineMemory:
    """How a stroke's line was followed (:mod:`~shapeshaper.learning.line_following`).

    Attributes:
        before_cp: for each via point, the CP (index in the stroke's template, >= 1) whose
            segment it lay on (:class:`~shapeshaper.learning.vias.ViaPoints`).
        time_frac: (n,) when the teacher passed each via point, as a fraction of the time between
            the CPs around it.
        genes: (n_targets + n, 4) genes of every motor target (CP targets and via points in
            drawing order).
        error_mm: the followed path's error from the perceived line (mean + weighted largest), mm.
        score: its Eq. 7 score; judgement: the robot's judgement of it (NaN if not judged).
    """

    before_cp: tuple[int, ...]
    time_frac: np.ndarray
    genes: np.ndarray
    error_mm: float
    score: float
    judgement: float = float("nan")

    def mapped(self, g: Symmetry) -> LineMemory:
        """The same line as it acts in a frame transformed by ``g`` (times and CPs do not change)."""
        return LineMemory(self.before_cp, self.time_frac, g.gene(self.genes), self.error_mm, self.score,
                          self.judgement)

    def to_json(self) -> dict:
        return {"before_cp": list(self.before_cp), "time_frac": np.round(self.time_frac, 6).tolist(),
                "genes": [gene_to_dict(g) for g in self.genes], "error_mm": round(float(self.error_mm), 6),
                "score": float(self.score), "judgement": None if np.isnan(self.judgement) else float(self.judgement)}

    @classmethod
    def from_json(cls, d: dict, n_targets: int) -> LineMemory:
        before = tuple(int(c) for c in d["before_cp"])
        frac = np.array(d["time_frac"], dtype=float).reshape(-1)
        genes = np.array([gene_from_dict(g) for g in d["genes"]], dtype=float).reshape(-1, 4)
        judged = d.get("judgement")
        out = cls(before, frac, genes, float(d["error_mm"]), float(d["score"]),
                  float("nan") if judged is None else float(judged))
        if (len(frac) != len(before) or len(genes) != n_targets + len(before) or not np.all(np.isfinite(genes))
                or not np.all(np.isfinite(frac)) or not all(1 <= c <= n_targets for c in before)):
            raise InvalidArgumentError("inconsistent line of a stroke entry")
        return out


@dataclass(frozen=True, eq=False)
class MemoryEntry:
    """One association: kind (``cp`` or ``stroke``), types, orientations, normalised geometry,
    genes (1 for a ``cp``, one per target for a ``stroke``), the score the stroke reached, the
    shape it was learned on, a write counter (recency) and the body that learned it (``left``,
    ``right``, ``planar3``, ``file:<stem>``: provenance only; the genes shape the virtual
    trajectory in the paper plane, which any body can follow); a ``stroke`` may keep its followed
    ``line`` (:class:`LineMemory`).

    ``score`` is the learned stroke's Eq. 7 score, or its judgement
    (:mod:`~shapeshaper.learning.judgement`) where that is higher; the search's path tie-break is
    not in it (``StrokeLearning.path_penalty``)."""

    kind: str
    types: tuple
    orientations: tuple
    geometry: np.ndarray
    genes: np.ndarray
    score: float
    shape: str = ""
    stamp: int = 0
    body: str = "left"
    line: LineMemory | None = None

    def to_json(self) -> dict:
        out = {"kind": self.kind, "types": list(self.types), "orientations": list(self.orientations),
               "geometry": np.round(self.geometry, 6).tolist(), "genes": [gene_to_dict(g) for g in self.genes],
               "score": float(self.score), "shape": self.shape, "stamp": int(self.stamp), "body": self.body}
        if self.line is not None:
            out["line"] = self.line.to_json()
        return out

    def stamped(self, stamp: int) -> MemoryEntry:
        """The same association with write counter ``stamp``."""
        return MemoryEntry(self.kind, self.types, self.orientations, self.geometry, self.genes, self.score,
                           self.shape, stamp, self.body, self.line)

    @classmethod
    def from_json(cls, d: dict) -> MemoryEntry:
        kind = d["kind"]
        if kind not in ("cp", "stroke"):
            raise InvalidArgumentError(f"unknown entry kind {kind!r}")
        types, orients = tuple(d["types"]), tuple(d["orientations"])
        geom = np.array(d["geometry"], dtype=float).reshape(-1, 2)
        genes = np.array([gene_from_dict(g) for g in d["genes"]], dtype=float).reshape(-1, 4)
        if len(types) != len(orients) or not np.all(np.isfinite(geom)) or not np.all(np.isfinite(genes)):
            raise InvalidArgumentError("inconsistent entry")
        line = None
        if d.get("line") is not None:
            if kind != "stroke":
                raise InvalidArgumentError("only a stroke entry keeps a line")
            line = LineMemory.from_json(d["line"], len(genes))
        return cls(kind, types, orients, geom, genes, float(d["score"]), str(d.get("shape", "")),
                   int(d.get("stamp", 0)), str(d.get("body", "left")), line)


@dataclass(frozen=True, eq=False)
class Recall:
    """A recalled association, mapped into the query's frame: genes, cost of the match, the entry,
    and the stroke's followed line (mapped too), if it kept one."""

    genes: np.ndarray
    cost: float
    entry: MemoryEntry
    line: LineMemory | None = None


def _geom_cost(a: np.ndarray, b: np.ndarray) -> float:
    if a.shape != b.shape:
        return np.inf
    return float(np.mean(np.linalg.norm(a - b, axis=1)))


class LongTermMemory:
    """The robot's long-term motor memory, loaded from (and saved to) a home folder.

    ``LongTermMemory.open(home)`` loads ``memory.json`` (empty if missing); :meth:`recall_cp` and
    :meth:`recall_stroke` look associations up; :meth:`learn` stores new ones (merging under a
    lock with whatever other processes wrote meanwhile) and writes the file atomically.
    A memory with ``path=None`` lives only in RAM.
    """

    def __init__(self, path: Path | None = None, entries: list[MemoryEntry] | None = None, n_writes: int = 0):
        self.path = path
        self.entries: list[MemoryEntry] = list(entries or [])
        self.n_writes = n_writes

    # -- file ---------------------------------------------------------------------------------
    @classmethod
    def open(cls, home=None) -> LongTermMemory:
        path = resolve_home(home) / MEMORY_FILE
        with cls._lock(path, exclusive=False):
            entries, n = cls._read(path)
        return cls(path, entries, n)

    @classmethod
    def update(cls, home, change) -> LongTermMemory:
        """Replace the memory of ``home`` with ``change(current memory)`` (a :class:`LongTermMemory`
        in RAM), read and written under the exclusive lock in one atomic write; returns it."""
        path = resolve_home(home) / MEMORY_FILE
        with cls._lock(path, exclusive=True):
            entries, n = cls._read(path)
            new = change(cls(None, entries, n))
            write_json(path, new.to_json())
        return cls(path, list(new.entries), new.n_writes)

    @staticmethod
    @contextlib.contextmanager
    def _lock(path: Path, *, exclusive: bool):
        lock = path.with_name(path.name + ".lock")
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise UserError(f"cannot lock long-term memory {path}: {exc.strerror}") from exc
        try:
            fcntl.flock(fd, fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH)
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)

    @staticmethod
    def _read(path: Path) -> tuple[list[MemoryEntry], int]:
        if not path.exists():
            return [], 0
        try:
            obj = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise UserError(f"long-term memory {path} is unreadable ({exc.__class__.__name__}): "
                            "move it away to start with an empty memory") from exc
        if not isinstance(obj, dict) or obj.get("format") != MEMORY_FORMAT:
            raise UserError(f"{path} is not a shapeshaper long-term memory (format {MEMORY_FORMAT!r} expected)")
        version = obj.get("version")
        if version != MEMORY_VERSION:
            raise UserError(f"long-term memory {path} has version {version!r}; this shapeshaper reads version "
                            f"{MEMORY_VERSION}: move it away to start with an empty memory")
        try:
            entries = [MemoryEntry.from_json(e) for e in obj["entries"]]
            n = int(obj.get("n_writes", 0))
        except (KeyError, TypeError, ValueError) as exc:
            raise UserError(f"long-term memory {path} is corrupt (bad entry: {exc}): "
                            "move it away to start with an empty memory") from exc
        return entries, n

    def to_json(self) -> dict:
        return {"format": MEMORY_FORMAT, "version": MEMORY_VERSION, "n_writes": self.n_writes,
                "entries": [e.to_json() for e in self.entries]}

    # -- recall -------------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.entries)

    def recall_stroke(self, template) -> Recall | None:
        """The genes of a learned stroke with the same AVP (up to the plane's symmetries) and a
        similar normalised geometry, or None."""
        types, orients, geom = stroke_key(template)
        best = None
        for e in self.entries:
            if e.kind != "stroke" or e.types != types or len(e.genes) != len(types) - 1:
                continue
            for g in SYMMETRIES:
                if tuple(g.orientation(o) for o in orients) != e.orientations:
                    continue
                cost = _geom_cost(g.points(geom), e.geometry)
                if cost <= 0.15 and (best is None or (cost, -e.score) < (best.cost, -best.entry.score)):
                    best = Recall(g.gene(e.genes), cost, e, None if e.line is None else e.line.mapped(g))
        return best

    def recall_cp(self, template, j: int) -> Recall | None:
        """The gene for target CP ``j`` of a stroke from the closest learned CP context with the
        same type and orientation (up to symmetry), or None beyond :data:`MAX_RECALL_COST`."""
        types, orients, geom = cp_context(template, j)
        best = None
        for e in self.entries:
            if e.kind != "cp" or e.types[1] != types[1]:
                continue
            for g in SYMMETRIES:
                go = tuple(g.orientation(o) for o in orients)
                if go[1] != e.orientations[1]:
                    continue
                cost = 0.0
                for k in (0, 2):
                    if (types[k], go[k]) != (e.types[k], e.orientations[k]):
                        cost += MISMATCH_COST
                gp = g.points(geom)
                if (types[2] is None) == (e.types[2] is None):
                    cost += _geom_cost(gp, e.geometry)
                else:
                    cost += _geom_cost(gp[:2], e.geometry[:2])
                if cost <= MAX_RECALL_COST and (best is None or (cost, -e.score) < (best.cost, -best.entry.score)):
                    best = Recall(g.gene(e.genes), cost, e)
        return best

    # -- learn --------------------------------------------------------------------------------
    def learn(self, template, genes: np.ndarray, score: float, shape: str = "", body: str = "left",
              line: LineMemory | None = None) -> int:
        """Store what a learned stroke taught (``body``: the body that learned it; ``line``: how its
        line was followed through via points): one ``stroke`` association and one ``cp``
        association per target. Saved at once (if the memory has a file). Returns the number of
        associations added or improved."""
        return self.merge(self.associations(template, genes, score, shape, body, line))

    @staticmethod
    def associations(template, genes: np.ndarray, score: float, shape: str = "",
                     body: str = "left", line: LineMemory | None = None) -> list[MemoryEntry]:
        """The ``stroke`` and ``cp`` associations a learned stroke yields (not stored)."""
        genes = np.asarray(genes, dtype=float).reshape(-1, 4)
        types, orients, geom = stroke_key(template)
        new = [MemoryEntry("stroke", types, orients, geom, genes, score, shape, body=body, line=line)]
        for j in range(1, len(template.points)):
            t, o, gm = cp_context(template, j)
            new.append(MemoryEntry("cp", t, o, gm, genes[j - 1: j], score, shape, body=body))
        return new

    def merge(self, new: list[MemoryEntry]) -> int:
        """Merge entries into the memory (a better score replaces a same association); saved
        under an exclusive lock after re-reading the file (other lessons may have written)."""
        if self.path is None:
            changed, self.entries = _merge(self.entries, new, self.n_writes + 1)
            self.n_writes += 1
            return changed
        with self._lock(self.path, exclusive=True):
            current, n = self._read(self.path)
            changed, merged = _merge(current, new, n + 1)
            self.entries, self.n_writes = merged, n + 1
            write_json(self.path, self.to_json())
        return changed


def _merge(entries: list[MemoryEntry], new: list[MemoryEntry], stamp: int) -> tuple[int, list[MemoryEntry]]:
    out = list(entries)
    changed = 0
    for e in new:
        e = e.stamped(stamp)
        same = [i for i, o in enumerate(out) if o.kind == e.kind and o.types == e.types
                and o.orientations == e.orientations and _geom_cost(o.geometry, e.geometry) < SAME_GEOMETRY
                and len(o.genes) == len(e.genes)]
        if same:
            i = same[0]
            if e.score >= out[i].score:
                out[i] = e
                changed += 1
        else:
            out.append(e)
            changed += 1
    if len(out) > MAX_ENTRIES:  # forget the weakest, oldest first
        out = sorted(out, key=lambda x: (x.score, x.stamp), reverse=True)[:MAX_ENTRIES]
    return changed, out
