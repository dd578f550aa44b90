"""Boolean masks over samples (frames, path samples): their runs of True.

Ground floor: numpy only, so every stage may use it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["runs"]


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """The ``[start, stop)`` index ranges of the runs of True in a boolean array, in order."""
    m = np.asarray(mask, dtype=bool).astype(np.int8)
    d = np.diff(np.concatenate([[0], m, [0]]))
    return list(zip(np.nonzero(d == 1)[0].tolist(), np.nonzero(d == -1)[0].tolist()))
