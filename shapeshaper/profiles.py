"""Movement profiles shared by the teacher's pen, the TBG and the execution's approach.

The minimum-jerk profile ``xi(s) = 6 s^5 - 15 s^4 + 10 s^3`` (Flash and Hogan 1985; the paper's
time base generator, Appendix B, Eq. B.1) maps normalised time ``s`` in [0, 1] to normalised
progress in [0, 1], with zero velocity and acceleration at both ends.
"""

from __future__ import annotations

import numpy as np

__all__ = ["minimum_jerk"]


def minimum_jerk(s) -> np.ndarray:
    """Minimum-jerk progress ``xi(s) = 6 s^5 - 15 s^4 + 10 s^3`` (1), ``s`` clipped to [0, 1]."""
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    return s**3 * (10.0 + s * (-15.0 + 6.0 * s))
