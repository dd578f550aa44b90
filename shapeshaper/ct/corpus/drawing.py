"""How a canonical shape is drawn into a corpus item, and the item's types.

Each canonical shape goes through a random symmetry of the square (which maps bump orientations
exactly), a size (20-150 mm; see the conditions), a position, a pen-speed profile, a sampling rate
and a noise condition:

* ``clean``: 60 Hz, no noise.
* ``tremor``: 60 Hz, 0.2 mm rms hand tremor (6-12 Hz) plus 0.05 mm white noise, on shapes of
  40-150 mm.
* ``tremor_scaled``: tremor of 0.4 % of the size (0.2 mm on a 50 mm shape).
* ``camera``: the eye's view: 1 px ≈ 0.9-1.3 mm, image coordinates (v down) in a 320 x 240 image,
  30 fps, 0.2 mm tremor, then rounded to whole pixels (the paper's camera tracks).
* ``dense``: a predicted brush path: 7500 samples, no noise.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["Curve", "CONDITIONS", "TruthCP", "CorpusItem", "make_item", "to_camera"]

Curve = Callable[[np.ndarray], np.ndarray]
"""A stroke of a canonical shape: curve parameter u in [0, 1] -> ``(n, 2)`` points."""

CONDITIONS: tuple[str, ...] = ("clean", "tremor", "tremor_scaled", "camera", "dense")


@dataclass(frozen=True)
class TruthCP:
    """A ground-truth critical point: type, position (item units), stroke, bump orientation."""

    type: str
    pos: tuple[float, float]
    stroke: int
    orientation: str | None = None


@dataclass(frozen=True)
class CorpusItem:
    """One labelled drawing.

    Attributes:
        name: unique name (family, condition, number).
        family: the shape family (or ``hershey:<font>:<char>``).
        condition: one of :data:`CONDITIONS`.
        strokes: the drawing, tuple of ``(N, 2)`` arrays in ``units``.
        units: ``"mm"`` (y up) or ``"px"`` (v down).
        truth: the critical points known from the construction.
        size: the clean shape's size (bounding-box diagonal) in ``units``.
    """

    name: str
    family: str
    condition: str
    strokes: tuple[np.ndarray, ...]
    units: str
    truth: tuple[TruthCP, ...]
    size: float

    @property
    def y_up(self) -> bool:
        return self.units != "px"


_D4 = [np.array(m, float) for m in ([[1, 0], [0, 1]], [[0, -1], [1, 0]], [[-1, 0], [0, -1]], [[0, 1], [-1, 0]],
                                    [[1, 0], [0, -1]], [[-1, 0], [0, 1]], [[0, 1], [1, 0]], [[0, -1], [-1, 0]])]
_ODIR = {"Umax": (0, 1.0), "Umin": (0, -1.0), "Vmax": (1, 1.0), "Vmin": (1, -1.0)}


def _map_orientation(o: str | None, g: np.ndarray) -> str | None:
    if o is None:
        return None
    ax, sg = _ODIR[o]
    v = g @ (sg * np.eye(2)[ax])
    nax = int(np.argmax(np.abs(v)))
    return ("U" if nax == 0 else "V") + ("max" if v[nax] > 0 else "min")


def _speed_profile(rng, n: int) -> np.ndarray:
    """Curve parameter u(t) at n uniform times: the pen's uneven speed."""
    tau = np.linspace(0.0, 1.0, n)
    kind = rng.integers(4)
    if kind == 0:
        return tau
    if kind == 1:  # minimum jerk: slow start and end
        return 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    if kind == 2:  # speed varying about 3:1 along the stroke
        f = rng.uniform(1, 3)
        a = rng.uniform(0.3, 0.5)
        u = tau + a * np.sin(2 * math.pi * f * tau + rng.uniform(0, 2 * math.pi)) / (2 * math.pi * f)
        u -= u[0]
        return u / u[-1]
    # accelerating or decelerating
    g = rng.uniform(0.5, 2.0)
    return tau**g


def _tremor(rng, n: int, rate: float, rms: float) -> np.ndarray:
    if rms <= 0:
        return np.zeros((n, 2))
    t = np.arange(n) / rate
    out = np.zeros((n, 2))
    for ax in (0, 1):
        for _ in range(3):
            out[:, ax] += np.sin(2 * math.pi * rng.uniform(6, 12) * t + rng.uniform(0, 2 * math.pi))
    out *= rms / math.sqrt(1.5)  # 3 unit sines: rms sqrt(3/2) per axis
    out += rng.normal(0, rms / 4, size=(n, 2))
    return out


def to_camera(p_mm: np.ndarray, px_per_mm: float, centre_px: np.ndarray) -> np.ndarray:
    """Board mm (y up) to image pixels (v down) about ``centre_px``, unrounded."""
    p = np.asarray(p_mm, float)
    return np.column_stack((centre_px[0] + px_per_mm * p[..., 0], centre_px[1] - px_per_mm * p[..., 1]))


def make_item(
    name: str,
    family: str,
    strokes_fn: list[Curve],
    truth: list,
    condition: str,
    rng: np.random.Generator,
    *,
    symmetry: bool = True,
    size_mm: float | None = None,
) -> CorpusItem:
    """Draw a canonical shape under ``condition``: symmetry, size, position, speed, rate, noise."""
    g = _D4[int(rng.integers(8))] if symmetry else np.eye(2)
    dense = [f(np.linspace(0, 1, 2001)) @ g.T for f in strokes_fn]
    allp = np.concatenate(dense)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    diag0 = float(np.hypot(*(hi - lo)))
    if size_mm is None:
        # an absolute tremor of 0.2 mm is drawn on shapes of 40 mm and more; tremor relative to
        # the size is the tremor_scaled condition
        size_mm = (rng.uniform(40, 110) if condition == "camera"
                   else rng.uniform(40 if condition == "tremor" else 20, 150))
    k = size_mm / diag0
    centre0 = 0.5 * (lo + hi)
    offset = rng.uniform(-100, 100, size=2) if condition != "camera" else rng.uniform(-15, 15, size=2)

    def place(p):
        return (np.asarray(p, float) @ g.T - centre0) * k + offset

    rate = 30.0 if condition == "camera" else 60.0
    rms = {"clean": 0.0, "tremor": 0.2, "tremor_scaled": 0.004 * size_mm, "camera": 0.2, "dense": 0.0}[condition]
    out_strokes = []
    for f in strokes_fn:
        seglen = float(np.hypot(*np.diff(f(np.linspace(0, 1, 400)), axis=0).T).sum()) * k
        if condition == "dense":
            n = 7500
        else:
            speed = rng.uniform(40, 160)  # mean pen speed, mm/s
            n = max(int(round(seglen / speed * rate)), 0) + int(rng.integers(8, 15))
        u = _speed_profile(rng, n)
        pts = place(f(u)) + _tremor(rng, n, rate, rms)
        out_strokes.append(pts)
    units = "mm"
    tpos = [place(p) for _, _, p, _ in truth]
    size = size_mm
    if condition == "camera":
        pxmm = rng.uniform(0.9, 1.3)
        centre = np.array([159.5, 119.5])
        out_strokes = [np.round(to_camera(s, pxmm, centre)) for s in out_strokes]
        tpos = [to_camera(p[None], pxmm, centre)[0] for p in tpos]
        units = "px"
        size = size_mm * pxmm
    flip_v = condition == "camera"
    tr = []
    for (typ, st, _p, o), p in zip(truth, tpos):
        o2 = _map_orientation(o, g)
        if flip_v and o2 and o2[0] == "V":
            o2 = "Vmin" if o2 == "Vmax" else "Vmax"
        tr.append(TruthCP(typ, (float(p[0]), float(p[1])), int(st), o2))
    return CorpusItem(name, family, condition, tuple(out_strokes), units, tuple(tr), float(size))
