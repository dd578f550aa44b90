"""One stroke made ready for the analysis: resampled uniformly in arc length and smoothed.

Every stroke is resampled uniformly in arc length (which removes the pen's uneven speed and makes a
7500-sample brush path a couple of hundred points) and smoothed along the arc with a Gaussian of
``smooth_frac`` of the shape size (at least ``smooth_spacing`` input sample steps, for sparse camera
tracks). Samples at which the pen rests collapse to one arc position, mapped back to the middle
sample. Lengths are in the input's units unless a name says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shapeshaper.ct.kernels import (
    arc_kernel,
    cusp_sample_kernel,
    gauss_columns_kernel,
    gauss_exponent_kernel,
    median_kernel,
    middle_of_least_kernel,
    nearest_sample_kernel,
    nearest_samples_kernel,
    normalise_kernel,
    smooth_columns_kernel,
    smooth_odd_reflect_kernel,
    window_speed_mins_kernel,
)
from shapeshaper.ct.params import CTParams

__all__ = [
    "ResampledStroke",
    "PenSpeed",
    "gauss_kernel",
    "SPEED_WEIGHTS",
    "compiled_gauss_radius",
    "smooth_odd_reflect",
    "gauss_smooth",
    "relative_speed",
    "resample_stroke",
    "nearest_sample",
    "nearest_samples",
]


def gauss_kernel(sigma_pts: float) -> np.ndarray:
    """Normalised Gaussian weights of standard deviation ``sigma_pts`` samples, over +-3 sigma."""
    r = int(math.ceil(3.0 * sigma_pts))
    if 2 * r + 1 > 128:
        x = np.arange(-r, r + 1, dtype=float)
        w = np.exp(-0.5 * (x / sigma_pts) ** 2)
        return w / w.sum()
    return normalise_kernel(np.exp(gauss_exponent_kernel(r, float(sigma_pts))))


SPEED_WEIGHTS = gauss_kernel(0.7)
SPEED_WEIGHTS.setflags(write=False)
"""The weights that smooth the pen's path in time before its speed is read (0.7 samples)."""


def compiled_gauss_radius(sigma_pts: float, n: int) -> int:
    """The radius (samples) of :func:`gauss_smooth`'s Gaussian of ``sigma_pts`` samples over ``n``
    points when its compiled path applies (at least 0.3 samples and 3 points, at most 128 taps,
    a radius shorter than the curve), else -1."""
    if sigma_pts < 0.3 or n < 3:
        return -1
    r = int(math.ceil(3.0 * sigma_pts))
    return r if 2 * r + 1 <= 128 and r < n else -1


def smooth_odd_reflect(f: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Convolve ``f`` with ``w``, padding by an odd reflection about both ends (keeps end points
    and end slopes)."""
    r = len(w) // 2
    n = len(f)
    if n < 2:
        return f.copy()
    if r >= n:  # reflect repeatedly for very short inputs
        pad = np.pad(f, r, mode="reflect", reflect_type="odd")
        return np.convolve(pad, w, mode="valid")
    return smooth_odd_reflect_kernel(np.ascontiguousarray(f, dtype=float), w)


def gauss_smooth(q: np.ndarray, sigma_pts: float) -> np.ndarray:
    """``(n, 2)`` points smoothed along their index by a Gaussian of ``sigma_pts`` samples
    (unchanged below 0.3 samples or for fewer than 3 points)."""
    if sigma_pts < 0.3 or len(q) < 3:
        return q
    r = compiled_gauss_radius(sigma_pts, len(q))
    if r >= 0:  # gauss_kernel's weights, normalised in the smoothing kernel
        e = np.exp(gauss_exponent_kernel(r, float(sigma_pts)))
        return gauss_columns_kernel(np.ascontiguousarray(q, dtype=float), e)
    w = gauss_kernel(sigma_pts)
    if len(w) // 2 < len(q):
        return smooth_columns_kernel(np.ascontiguousarray(q, dtype=float), w)
    return np.column_stack((smooth_odd_reflect(q[:, 0], w), smooth_odd_reflect(q[:, 1], w)))


def relative_speed(raw: np.ndarray, median_step: float | None = None) -> np.ndarray:
    """Pen speed at every input sample: path per sample, lightly smoothed in time (a displacement
    would shrink at corners), over ``median_step`` (default: the median of these speeds); unitless."""
    n = len(raw)
    if n < 3:
        return np.ones(n)
    x, y = smooth_odd_reflect(raw[:, 0], SPEED_WEIGHTS), smooth_odd_reflect(raw[:, 1], SPEED_WEIGHTS)
    step = np.hypot(np.diff(x), np.diff(y))
    v = np.empty(n)
    v[1:-1] = 0.5 * (step[1:] + step[:-1])
    v[0], v[-1] = step[0], step[-1]
    med = float(median_kernel(v[:: max(1, n // 256)])) if median_step is None else median_step
    return v / med if med > 0 else np.ones(n)


class PenSpeed:
    """Relative pen speed at the input samples, computed only where it is asked for: the path per
    sample (lightly smoothed in time) over the median step of the whole stroke (unitless)."""

    def __init__(self, raw: np.ndarray, median_step: float):
        self.raw = raw
        self.med = median_step

    def window_mins(self, a0s, a1s) -> list[float]:
        """:meth:`window_min` for many windows, computing the speed once over all of them."""
        return self.window_mins_array(np.asarray(a0s, dtype=np.int64), np.asarray(a1s, dtype=np.int64)).tolist()

    def window_mins_array(self, a0v: np.ndarray, a1v: np.ndarray) -> np.ndarray:
        """:meth:`window_mins` of int64 arrays of window starts and ends, as an array."""
        n = len(self.raw)
        if not len(a0v):
            return np.empty(0)
        if self.med > 0 and n >= 3:
            ok, mins = window_speed_mins_kernel(self.raw, SPEED_WEIGHTS, float(self.med), a0v, a1v)
            if ok:
                return mins
        if self.med <= 0 or n < 3 or bool((a0v >= a1v).any()):
            return np.array([self.window_min(int(a0), int(a1)) for a0, a1 in zip(a0v, a1v)], dtype=float)
        b0, b1 = max(int(a0v.min()) - 4, 0), min(int(a1v.max()) + 4, n)
        v = relative_speed(self.raw[b0:b1], self.med)
        out = []
        for a0, a1 in zip(a0v.tolist(), a1v.tolist()):
            win = v[a0 - b0 : a1 - b0]
            out.append(float(win.min()) if win.size else math.inf)
        return np.array(out, dtype=float)

    def window_min(self, a0: int, a1: int) -> float:
        """Slowest relative speed over input samples ``a0 .. a1 - 1`` (wrapping if a0 >= a1)."""
        n = len(self.raw)
        if self.med <= 0 or n < 3:
            return math.inf
        if a0 >= a1:  # across the join of a closed stroke
            return min(self.window_min(a0, n), self.window_min(0, a1))
        b0, b1 = max(a0 - 4, 0), min(a1 + 4, n)
        v = relative_speed(self.raw[b0:b1], self.med)
        win = v[a0 - b0 : a1 - b0]
        return float(win.min()) if win.size else math.inf


@dataclass
class ResampledStroke:
    """One stroke after resampling.

    Attributes:
        k: the stroke's number in the drawing.
        raw: the input samples, ``(N, 2)``, input units.
        s: arc position of each resampled point (input units), uniformly spaced.
        q0: the resampled points, unsmoothed; ``q``: the same smoothed by ``sigma``.
        idx: input sample index (fractional) of each resampled point.
        length: arc length of the stroke, input units.
        sigma: smoothing scale of ``q``, input units.
        spacing: median distance between consecutive input samples, input units.
        speed: relative pen speed at the input samples.
        cusps: resampled indices of the stroke's cusp tips (set by the curve analysis).
        cusp_tips: resampled index -> tip position (on the lightly smoothed path), input units.
        cusp_dirs: resampled index -> direction the tip points to (or ``None``).
        box: the bounding box of ``raw`` (lower, upper corner), if known.
    """

    k: int
    raw: np.ndarray
    s: np.ndarray
    q0: np.ndarray
    q: np.ndarray
    idx: np.ndarray
    length: float
    sigma: float
    spacing: float
    speed: PenSpeed
    cusps: list = field(default_factory=list)
    cusp_tips: dict = field(default_factory=dict)
    cusp_dirs: dict = field(default_factory=dict)
    box: tuple[np.ndarray, np.ndarray] | None = None


def resample_stroke(k: int, raw: np.ndarray, size: float, p: CTParams,
                    box: tuple[np.ndarray, np.ndarray] | None = None) -> ResampledStroke:
    """Uniform arc-length resampling (``size / p.resolution`` apart, at least 9 points) and
    smoothing of stroke ``k``; ``size`` is the shape size in the input's units; ``box``: the
    stroke's bounding box, if known (kept on the stroke)."""
    # runs of samples at one position: map the collapsed arc point to the run's middle sample; the
    # median step of a subsample is plenty
    (s, idx), q0, total, spacing = arc_kernel(np.ascontiguousarray(raw[:, 0]), np.ascontiguousarray(raw[:, 1]),
                                            1e-9 * size, size / p.resolution)
    total, spacing = float(total), float(spacing)
    sigma = max(p.smooth_frac * size, p.smooth_spacing * spacing)
    hh = float(s[1] - s[0]) if total > 0 else 1.0
    q = gauss_smooth(q0, sigma / hh if total > 0 else 0.0)
    return ResampledStroke(k, raw, s, q0, q, idx, total, sigma, spacing, PenSpeed(raw, spacing), box=box)


_NO_TIP = (0.0, 0.0)
"""The tip direction of a point that is not a cusp's tip, for :func:`nearest_samples`."""


def nearest_samples(st: ResampledStroke, ii: list[int], pos: list[np.ndarray],
                    tipdirs: list[np.ndarray | None]) -> list[int]:
    """:func:`nearest_sample` of every resampled point ``ii[r]`` at ``pos[r]`` (tip direction
    ``tipdirs[r]`` or ``None``), in one kernel call."""
    if not ii:
        return []
    tips = np.array([_NO_TIP if t is None else t for t in tipdirs], dtype=float).reshape(-1, 2)
    js = nearest_samples_kernel(st.raw, st.idx, np.array(ii, dtype=np.int64),
                                np.array(pos, dtype=float).reshape(-1, 2), tips).tolist()
    # a tip too close to call (or without samples) is left to nearest_sample's numpy
    return [j if j >= 0 else nearest_sample(st, i, x, t) for j, i, x, t in zip(js, ii, pos, tipdirs)]


def nearest_sample(st: ResampledStroke, i: int, pos: np.ndarray, tipdir: np.ndarray | None = None) -> int:
    """Input sample nearest to ``pos`` around resampled point ``i`` (middle one of a resting run);
    for a cusp, the sample farthest along the direction ``tipdir`` its tip points to."""
    if tipdir is None or not tipdir.any():
        return int(nearest_sample_kernel(st.raw, st.idx, i, float(pos[0]), float(pos[1])))
    j = int(cusp_sample_kernel(st.raw, st.idx, i, float(tipdir[0]), float(tipdir[1])))
    if j >= 0:
        return j
    m = len(st.idx)
    a0 = int(math.floor(st.idx[max(i - 2, 0)]))
    a1 = int(math.ceil(st.idx[min(i + 2, m - 1)])) + 1
    seg = st.raw[a0:a1]
    if len(seg) == 0:
        return int(round(st.idx[i]))
    return a0 + int(middle_of_least_kernel(-(seg @ tipdir)))
