"""The guarded move's per-check arithmetic, compiled (numba, ``cache=True``).

At every check of a guarded move (:func:`shapeshaper.lesson.touch._guarded_touch`) the free
approach's torque trend is fitted over a window of the travel and the tip force is estimated from
the deviation of the last sample: a few dozen small numpy calls each time, here one compiled call.
The same formulas as :func:`~shapeshaper.lesson.touch._trend` and
:func:`~shapeshaper.lesson.touch._force`; they decide only *when* to stop (the touch itself is
then fitted by those functions).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["check_force"]


@njit(cache=True)
def check_force(s, taus, J, upto, far, near, d, min_samples):
    """The estimated tip force (N) along ``d`` (3,) pushing back at sample ``upto``, after removing
    the straight line of the torques ``taus`` (k, n) in the travel ``s`` (k,) fitted over the
    samples ``0..upto`` whose travel lies strictly between ``s[upto] - far`` and ``s[upto] - near``
    (m); ``J`` (3, n) the arm's position Jacobian at ``upto``. NaN with fewer than
    ``min_samples`` samples in the window."""
    n = taus.shape[1]
    lo, hi = s[upto] - far, s[upto] - near
    cnt = 0
    sx = 0.0
    for i in range(upto + 1):
        if s[i] > lo and s[i] < hi:
            cnt += 1
            sx += s[i]
    if cnt < min_samples:
        return np.nan
    mx = sx / cnt
    my = np.zeros(n)
    for i in range(upto + 1):
        if s[i] > lo and s[i] < hi:
            for j in range(n):
                my[j] += taus[i, j]
    my /= cnt
    dxx = 0.0
    dxy = np.zeros(n)
    for i in range(upto + 1):
        if s[i] > lo and s[i] < hi:
            dx = s[i] - mx
            dxx += dx * dx
            for j in range(n):
                dxy[j] += dx * (taus[i, j] - my[j])
    # the deviation of the last sample from the line, then J^T F = -dev by least squares
    dev = np.empty(n)
    for j in range(n):
        slope = dxy[j] / dxx
        dev[j] = taus[upto, j] - (my[j] - slope * mx) - slope * s[upto]
    A = np.zeros((3, 3))
    b = np.zeros(3)
    for r in range(3):
        for j in range(n):
            b[r] -= J[r, j] * dev[j]
        for c in range(3):
            for j in range(n):
                A[r, c] += J[r, j] * J[c, j]
    F = np.linalg.solve(A, b)
    return -(F[0] * d[0] + F[1] * d[1] + F[2] * d[2])
