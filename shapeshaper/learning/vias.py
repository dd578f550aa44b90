"""Beyond the paper: interior via points where the perceived line needs more than one bend between
two critical points.

Between two consecutive targets the VTGS draws one *bend*: the ratio of the field's stiffnesses
(Kxx / Kzz, Eq. 6) makes the virtual point converge sooner along one axis than the other, so the
path bows one way (Fig. 12). The teacher's line need not: the long diagonal of an ``S`` runs
through an inflection between its two bumps, and a deep arc between two bumps is more than one
power-law bend can follow. Eq. 7 does not mind (it scores the critical points only), but the
drawing then cuts across the teacher's line by several millimetres.

:func:`find_via_points` reads the perceived stroke (as the robot's eyes reconstructed it, on the
perceived paper) between each pair of consecutive CPs, as signed offsets from their chord:

* where the line crosses from one side of the chord to the other, each side bowing out by at least
  ``cross_frac`` of the chord (and ``cross_min_mm``), a via point goes at the crossing - the line's
  inflection - and each half is examined again;
* a piece that bows one way only, by at least ``deep_frac`` of its chord (and ``deep_min_mm``),
  gets one via point at its farthest point from the chord.

A via point is one more target of the virtual trajectory: one more TBG and field (one gene,
:mod:`~shapeshaper.learning.encoding`) pulling the path through it, inserted before the CP whose
segment it lies on. It is *motor* knowledge only: the stroke is still scored by Eq. 7 on its
critical points alone, the AVP keeps no trace of it, and long-term memory keeps the critical
points' genes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.goal import PaperPlane

__all__ = ["ViaConfig", "ViaPoints", "find_via_points"]


@dataclass(frozen=True)
class ViaConfig:
    """Where via points go (lengths are fractions of the chord between two CPs, and at least mm).

    Attributes:
        enabled: look for via points at all (False: one bend per segment, as in the paper).
        cross_frac, cross_min_mm: how far the line must bow out on *both* sides of the chord for
            an inflection via point.
        deep_frac, deep_min_mm: how far a one-sided bow must go for a via point at its apex.
        smooth_samples: Gaussian smoothing (standard deviation, in samples of the perceived
            stroke) of the line before its offsets are read: the track's pixel steps and the
            pen's tremor are not bends.
        min_samples: a piece of the line shorter than this many samples is not split.
        max_depth: how many times a piece may be split again (inflections first).
        split_bows: the two halves of a one-sided bow are examined again as well (more via points
            along a rounded corner; used when the robot judges a drawing through the first via
            points still off the line).
    """

    enabled: bool = True
    cross_frac: float = 0.06
    cross_min_mm: float = 1.0
    deep_frac: float = 0.09
    deep_min_mm: float = 1.5
    smooth_samples: float = 1.5
    min_samples: int = 7
    max_depth: int = 2
    split_bows: bool = False

    def __post_init__(self) -> None:
        if min(self.cross_frac, self.cross_min_mm, self.deep_frac, self.deep_min_mm, self.smooth_samples) < 0:
            raise InvalidArgumentError("via point fractions, lengths and smoothing must be >= 0")
        if self.min_samples < 3 or self.max_depth < 0:
            raise InvalidArgumentError(f"via points need min_samples >= 3 and max_depth >= 0 "
                            f"(got {self.min_samples}, {self.max_depth})")


@dataclass(frozen=True, eq=False)
class ViaPoints:
    """The via points of one stroke, in drawing order.

    Attributes:
        before_cp: (n,) for each via point, the CP (index in the stroke's template, >= 1) whose
            segment it lies on: it is reached after CP ``before_cp - 1`` and before ``before_cp``.
        sample: (n,) index of each via point in the perceived stroke.
        p_world: (n, 3) the via points on the perceived paper (the smoothed line), world m.
        time_frac: (n,) when the teacher passed each via point, as a fraction of the time from
            the CP before it to the CP after it (the perceived stroke is sampled uniformly in time).
    """

    before_cp: np.ndarray
    sample: np.ndarray
    p_world: np.ndarray
    time_frac: np.ndarray

    def __len__(self) -> int:
        return len(self.before_cp)

    @staticmethod
    def none() -> ViaPoints:
        return ViaPoints(np.zeros(0, int), np.zeros(0, int), np.zeros((0, 3)), np.zeros(0))

    def via_rows(self) -> np.ndarray:
        """Rows of the via points among the motor targets (CP targets and via points in order)."""
        return np.asarray(self.before_cp, int) - 1 + np.arange(len(self))

    def cp_rows(self, n_targets: int) -> np.ndarray:
        """Rows of the ``n_targets`` CP targets among the motor targets."""
        return np.setdiff1d(np.arange(n_targets + len(self)), self.via_rows())

    def motor_targets(self, p_cp_targets: np.ndarray, offset_world: np.ndarray | float = 0.0) -> np.ndarray:
        """The CP targets (n_targets, 3) with the via points (moved by ``offset_world``, e.g. the
        press depth along the paper's normal) inserted in drawing order, m."""
        out = list(np.asarray(p_cp_targets, dtype=float))
        for r, p in zip(self.via_rows(), np.asarray(self.p_world) + offset_world):
            out.insert(int(r), p)
        return np.array(out).reshape(-1, 3)

    def split_genes(self, genes: np.ndarray, box) -> np.ndarray:
        """Motor genes from the CP targets' genes (n_targets, 4), a start for fine-tuning: the
        pieces of a segment cut by via points take its CP's gene, their durations in proportion
        to the teacher's time on each piece (a segment of ``p`` pieces spans ``p`` times its
        CP's duration, so the pieces' mean stays near the CP's; clipped into the box)."""
        g = np.asarray(genes, dtype=float)
        n = len(g)
        if not len(self):
            return g.copy()
        out = []
        for j in range(1, n + 1):
            mine = np.flatnonzero(np.asarray(self.before_cp) == j)
            if not len(mine):
                out.append(g[j - 1].copy())
                continue
            pieces = len(mine) + 1
            rows = np.tile(g[j - 1], (pieces, 1))
            frac = np.diff(np.concatenate([[0.0], np.asarray(self.time_frac)[mine], [1.0]]))
            rows[:, 3] = g[j - 1, 3] * pieces * frac
            out.extend(rows)
        return box.clip(np.array(out))

    def to_json(self, plane: PaperPlane | None = None) -> list[dict]:
        """``[{"before_cp", "mm"}]``: each via point's CP and, given the perceived ``plane``, its
        position on the paper, mm."""
        out: list[dict] = [{"before_cp": int(c)} for c in self.before_cp]
        if plane is not None and len(self):
            for d, p in zip(out, plane.to_mm(self.p_world)):
                d["mm"] = [round(float(x), 2) for x in p]
        return out


def _smoothed(p: np.ndarray, sigma: float) -> np.ndarray:
    if sigma <= 0 or len(p) < 3:
        return p.copy()
    r = int(np.ceil(3 * sigma))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    pad = np.pad(p, ((r, r), (0, 0)), mode="edge")
    out = np.column_stack([np.convolve(pad[:, d], k, mode="valid") for d in range(p.shape[1])])
    out[0], out[-1] = p[0], p[-1]  # the CPs stay where they are
    return out


def _lobes(off: np.ndarray) -> list[tuple[int, int, float, int]]:
    """Runs of one sign of the offsets: (first, last, signed peak, index of the peak)."""
    out = []
    i = 0
    sign = np.sign(off)
    while i < len(off):
        k = i
        while k + 1 < len(off) and sign[k + 1] == sign[i]:
            k += 1
        j = i + int(np.argmax(np.abs(off[i: k + 1])))
        out.append((i, k, float(off[j]), j))
        i = k + 1
    return out


def _split(line: np.ndarray, a: int, z: int, cfg: ViaConfig, depth: int) -> list[int]:
    """Via samples inside line[a..z] (indices into ``line``)."""
    if z - a + 1 < cfg.min_samples or depth > cfg.max_depth:
        return []
    seg = line[a: z + 1]
    chord = seg[-1] - seg[0]
    length = float(np.hypot(*chord))
    if length < 1e-9:
        return []
    normal = np.array([-chord[1], chord[0]]) / length
    off = (seg - seg[0]) @ normal
    thr = max(cfg.cross_min_mm, cfg.cross_frac * length)
    big = [lb for lb in _lobes(off) if abs(lb[2]) >= thr]
    edge = cfg.min_samples // 2
    for l1, l2 in zip(big[:-1], big[1:]):
        m = a + l2[0]  # the first sample on the other side: the crossing
        if np.sign(l1[2]) != np.sign(l2[2]) and a + edge <= m <= z - edge:
            return _split(line, a, m, cfg, depth + 1) + [m] + _split(line, m, z, cfg, depth + 1)
    if big:
        apex = max(big, key=lambda lb: abs(lb[2]))
        m = a + apex[3]
        if abs(apex[2]) >= max(cfg.deep_min_mm, cfg.deep_frac * length) and a + edge <= m <= z - edge:
            if cfg.split_bows:
                return _split(line, a, m, cfg, depth + 1) + [m] + _split(line, m, z, cfg, depth + 1)
            return [m]
    return []


def find_via_points(goal, cfg: ViaConfig = ViaConfig()) -> ViaPoints:
    """The via points of a stroke's goal (:class:`~shapeshaper.learning.rehearsal.StrokeGoal`),
    read from its perceived stroke between consecutive CPs (see the module docstring)."""
    pts = goal.template.points
    if not cfg.enabled or len(pts) < 2:
        return ViaPoints.none()
    plane = goal.plane
    line = _smoothed(plane.to_mm(goal.p_demo_world), cfg.smooth_samples)
    before, samples, frac = [], [], []
    for j in range(1, len(pts)):
        a, z = int(pts[j - 1].index), int(pts[j].index)
        if not (0 <= a < z < len(line)):  # a closed stroke's wrap or a dot: leave it be
            continue
        for m in _split(line, a, z, cfg, 0):
            before.append(j)
            samples.append(m)
            frac.append((m - a) / (z - a))
    if not samples:
        return ViaPoints.none()
    idx = np.asarray(samples, int)
    p_world = plane.point + (line[idx] / 1000.0) @ plane.basis()  # the smoothed line, on the paper
    return ViaPoints(np.asarray(before, int), idx, p_world, np.asarray(frac))
