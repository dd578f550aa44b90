"""Multi-resolution search: reaches the target on a known landscape, deterministic per seed, counts."""

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning.search import SearchConfig, multires_search


def _peak(x):  # a narrow peak at (0.3, -0.2, 0.7): score 1 at the peak, ~0 far away
    c = np.array([0.3, -0.2, 0.7])
    return np.exp(-np.sum((x - c) ** 2, axis=1) / 0.02)


def test_reaches_target_and_counts_evaluations():
    calls = []

    def ev(x):
        calls.append(len(x))
        return _peak(x)

    res = multires_search(ev, -np.ones(3), np.ones(3), cfg=SearchConfig(s_tg=0.95, s_min=0.3, seed=1))
    assert res.reached and res.best_score >= 0.95
    assert res.n_sims == sum(calls)
    assert np.allclose(res.best, [0.3, -0.2, 0.7], atol=0.2)
    assert res.levels[0].kind == "coarse"


def test_same_seed_same_result_other_seed_differs():
    a = multires_search(_peak, -np.ones(3), np.ones(3), cfg=SearchConfig(s_tg=0.95, s_min=0.3, seed=3))
    b = multires_search(_peak, -np.ones(3), np.ones(3), cfg=SearchConfig(s_tg=0.95, s_min=0.3, seed=3))
    c = multires_search(_peak, -np.ones(3), np.ones(3), cfg=SearchConfig(s_tg=0.95, s_min=0.3, seed=4))
    assert np.array_equal(a.best, b.best) and a.n_sims == b.n_sims
    assert not np.array_equal(a.best, c.best)


def test_good_start_needs_one_simulation():
    res = multires_search(_peak, -np.ones(3), np.ones(3), start=[0.3, -0.2, 0.7],
                          cfg=SearchConfig(s_tg=0.95, s_min=0.3))
    assert res.n_sims == 1 and res.first_score == pytest.approx(1.0)


def test_budget_is_respected():
    res = multires_search(lambda x: np.zeros(len(x)), -np.ones(2), np.ones(2), cfg=SearchConfig(max_sims=50))
    assert res.n_sims == 50 and not res.reached


def test_bad_config():
    with pytest.raises(InvalidArgumentError):
        SearchConfig(s_min=0.9, s_tg=0.8)


def test_the_default_stiffness_box_is_the_papers():
    """Kxx/Kzz from 1/9 to 9 (Fig. 12), centred on equal stiffness with Kyy (docs/learning.md)."""
    from shapeshaper.learning.encoding import DEFAULT_BOX, NORMAL_STIFFNESS

    lo, hi = np.exp(DEFAULT_BOX.lo[:2]), np.exp(DEFAULT_BOX.hi[:2])
    assert hi[0] / lo[1] == pytest.approx(9.0) and lo[0] / hi[1] == pytest.approx(1 / 9)
    assert np.exp(DEFAULT_BOX.neutral(1)[0, :2]) == pytest.approx([NORMAL_STIFFNESS] * 2)
