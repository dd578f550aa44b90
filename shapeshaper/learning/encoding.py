"""The shaping parameters the robot explores, as a search vector (Sect. 4.2.1, 4.2.3).

Each target critical point ``j`` of a stroke (every CP after the stroke's start) has four
explored numbers, the *gene* ``(log Kxx, log Kzz, lead, dur)``:

* ``Kxx``, ``Kzz``: the in-plane diagonal stiffness of its field (Eq. 6); only their ratio and the
  overlap with the neighbours' fields shape the curve (Fig. 12). ``Kyy`` (normal to the paper) is
  not explored: it is held at :data:`NORMAL_STIFFNESS` and keeps the virtual point pressed on the paper.
* ``dur``: the relative length of its segment: its TBG deadline is ``d_j = d_{j-1} + dur_j``
  (``d_0 = 0``, the start), the whole stroke then rescaled to one time unit per target.
* ``lead``: how early, in segment units, its TBG starts before the previous deadline:
  ``t_j = d_{j-1} - lead_j`` and ``T_j = d_j - t_j`` (the first target starts at 0; its lead
  is unused). Overlapping windows blend the fields.

So the timing ``(t_j, T_j)`` of Eq. 6's TBGs follows from ``(lead, dur)`` and every TBG still ends
exactly on its CP (the terminal attractor, Appendix B).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.motor.pmp import ShapingParams

__all__ = ["GENE_SIZE", "GENE_NAMES", "NORMAL_STIFFNESS", "ParamBox", "DEFAULT_BOX", "to_shaping_params",
           "gene_to_dict", "gene_from_dict", "total_duration"]

GENE_SIZE = 4
GENE_NAMES = ("log_kxx", "log_kzz", "lead", "dur")
NORMAL_STIFFNESS = 3.0
"""``Kyy`` of Eq. 6, the stiffness along the paper's normal (not explored): keeps the virtual
point on the paper."""


@dataclass(frozen=True)
class ParamBox:
    """Bounds of the explored gene (the coarse map spans them).

    Attributes:
        k_min, k_max: stiffness range of Kxx and Kzz (explored in log); Kxx/Kzz ratios from
            ``k_min / k_max`` to ``k_max / k_min``: by default 1/9 to 9, the paper's range
            (Fig. 12), centred on ``NORMAL_STIFFNESS`` (equal stiffness: a straight segment).
        lead_max: largest lead of a TBG before the previous deadline, segment units.
        dur_min, dur_max: range of a segment's duration, time units.
    """

    k_min: float = 1.0
    k_max: float = 9.0
    lead_max: float = 0.9
    dur_min: float = 0.7
    dur_max: float = 1.4

    def __post_init__(self) -> None:
        if not (0 < self.k_min < self.k_max):
            raise InvalidArgumentError(f"stiffness range must satisfy 0 < k_min < k_max "
                                       f"(got {self.k_min}, {self.k_max})")
        if not (0 <= self.lead_max < 1.5):
            raise InvalidArgumentError(f"lead_max must be in [0, 1.5) (got {self.lead_max})")
        if not (0 < self.dur_min <= self.dur_max):
            raise InvalidArgumentError(f"segment durations must satisfy 0 < dur_min <= dur_max "
                                       f"(got {self.dur_min}, {self.dur_max})")

    @property
    def lo(self) -> np.ndarray:
        """(4,) lower bounds of a gene."""
        return np.array([np.log(self.k_min), np.log(self.k_min), 0.0, self.dur_min])

    @property
    def hi(self) -> np.ndarray:
        """(4,) upper bounds of a gene."""
        return np.array([np.log(self.k_max), np.log(self.k_max), self.lead_max, self.dur_max])

    def clip(self, genes: np.ndarray) -> np.ndarray:
        """Genes (..., 4) clipped into the box."""
        return np.clip(genes, self.lo, self.hi)

    def neutral(self, n_targets: int) -> np.ndarray:
        """(n_targets, 4) the centre of the box (equal stiffness: straight segments)."""
        return np.tile(0.5 * (self.lo + self.hi), (n_targets, 1))

    def clip_stroke(self, genes: np.ndarray) -> np.ndarray:
        """A whole stroke's genes (n_targets, 4) clipped into the box, the first target's lead set
        to 0 (the first TBG starts at the stroke's start: its lead is unused); a new array."""
        g = np.clip(genes, self.lo, self.hi)
        g[0, 2] = 0.0
        return g

    def search_bounds(self, n_targets: int, *, from_stroke_start: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """The search box of ``n_targets`` consecutive genes: (lo, hi), each (n_targets, 4).

        ``from_stroke_start``: the first of them is the stroke's first target, whose lead is
        unused and pinned to 0 (``lo == hi``: the search keeps it fixed).
        """
        lo = np.tile(self.lo, (n_targets, 1))
        hi = np.tile(self.hi, (n_targets, 1))
        if from_stroke_start:
            lo[0, 2] = hi[0, 2] = 0.0
        return lo, hi


DEFAULT_BOX = ParamBox()


def to_shaping_params(genes: np.ndarray, total: float | None = None) -> ShapingParams:
    """Genes (B, n_targets, 4) -> :class:`ShapingParams` (stiffness, t_start, t_len) of Eq. 6.

    ``total``: rescale each candidate's timing so that its last deadline is ``total`` time units.
    Eq. 6 and the PMP relaxation are invariant to a uniform scaling of time (the TBG gains scale
    inversely), so this changes only the pace, not the path; it lets a batch of candidates share
    one time grid (a batch is simulated over one grid), each then sampled exactly as it would be
    alone."""
    g = np.asarray(genes, dtype=float)
    if g.ndim == 2:
        g = g[None]
    if g.ndim != 3 or g.shape[2] != GENE_SIZE:
        raise InvalidArgumentError(f"genes must be (B, n_targets, {GENE_SIZE}), got {g.shape}")
    nb, n, _ = g.shape
    k = np.empty((nb, n, 3))
    k[:, :, 0] = np.exp(g[:, :, 0])
    k[:, :, 1] = NORMAL_STIFFNESS
    k[:, :, 2] = np.exp(g[:, :, 1])
    dur = g[:, :, 3]
    deadline = np.cumsum(dur, axis=1)
    prev = np.concatenate([np.zeros((nb, 1)), deadline[:, :-1]], axis=1)
    lead = g[:, :, 2] * dur  # lead is in units of the target's own segment
    lead[:, 0] = 0.0
    t_start = np.maximum(prev - lead, 0.0)
    if total is not None:
        f = float(total) / deadline[:, -1:]
        t_start, deadline = t_start * f, deadline * f
    return ShapingParams.of(k, t_start, deadline - t_start)


def total_duration(genes: np.ndarray) -> np.ndarray:
    """(B,) mental time spanned by genes (B, n_targets, 4): the last deadline."""
    return np.sum(np.asarray(genes)[..., 3], axis=-1)


def gene_to_dict(gene) -> dict:
    """One gene as the JSON-able physical parameters {kxx, kzz, lead, dur}."""
    g = np.asarray(gene, dtype=float)
    return {"kxx": float(np.exp(g[0])), "kzz": float(np.exp(g[1])), "lead": float(g[2]), "dur": float(g[3])}


def gene_from_dict(d: dict) -> np.ndarray:
    """Inverse of :func:`gene_to_dict`."""
    return np.array([np.log(float(d["kxx"])), np.log(float(d["kzz"])), float(d["lead"]), float(d["dur"])])
