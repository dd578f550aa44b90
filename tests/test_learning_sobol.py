"""The search's Sobol' points (shapeshaper.learning.sobol) against scipy.stats.qmc.Sobol: the same
points, bit for bit, and the same use of the caller's generator."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import qmc

from shapeshaper.learning.sobol import scrambled_sobol


def _scipy(d: int, m: int, rng: np.random.Generator) -> np.ndarray:
    return qmc.Sobol(d, scramble=True, seed=rng).random_base2(m)


@pytest.mark.parametrize("d, m, seed", [(1, 0, 0), (1, 5, 1), (2, 5, 2), (5, 5, 3), (7, 6, 4), (12, 3, 5),
                                        (3, 12, 6), (30, 5, 7), (40, 8, 8)])
def test_the_points_are_scipys_bit_for_bit(d, m, seed):
    a = _scipy(d, m, np.random.default_rng(seed))
    b = scrambled_sobol(d, m, np.random.default_rng(seed))
    assert b.shape == (1 << m, d) and b.dtype == np.float64
    assert np.array_equal(a, b)


def test_successive_maps_from_one_generator_are_scipys_and_leave_its_stream_alone():
    r1, r2 = np.random.default_rng(11), np.random.default_rng(11)
    for d, m in [(4, 5), (4, 5), (6, 2), (3, 12)]:  # each map spawns a new child generator
        assert np.array_equal(_scipy(d, m, r1), scrambled_sobol(d, m, r2))
    assert np.array_equal(r1.random(8), r2.random(8))
    fresh = np.random.default_rng(11)
    scrambled_sobol(4, 5, fresh)
    assert np.array_equal(fresh.random(8), np.random.default_rng(11).random(8))


def test_a_map_is_a_digital_net_one_point_per_cell():
    pts = scrambled_sobol(2, 6, np.random.default_rng(3))
    assert np.all((pts >= 0.0) & (pts < 1.0))
    for k in range(7):  # every elementary interval of volume 2^-6 holds one point
        cells = (np.floor(pts[:, 0] * 2 ** k).astype(int), np.floor(pts[:, 1] * 2 ** (6 - k)).astype(int))
        assert len(set(zip(*cells))) == 64
