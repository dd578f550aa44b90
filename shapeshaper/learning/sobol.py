"""Scrambled Sobol' points for the search's coarse maps, without importing :mod:`scipy.stats`.

Importing ``scipy.stats`` (for ``scipy.stats.qmc.Sobol``) takes 0.55-0.8 s on the benchmark VM,
more than learning a primitive from scratch; every lesson that draws a map paid it. This module
gives the same points and the same random draws as
``scipy.stats.qmc.Sobol(d, scramble=True, rng=rng).random_base2(m)``, bit for bit
(``tests/test_learning_sobol.py`` compares them), so searches are unchanged:

* **direction numbers**: Joe and Kuo's (2008) primitive polynomials and initial direction numbers,
  read from the table scipy ships (``scipy/stats/_sobol_direction_numbers.npz``, a numpy file),
  extended to 30 bits by the Bratley-Fox recurrence;
* **scrambling** (Owen's linear matrix scramble plus a digital shift): each dimension's direction
  numbers, as bit vectors most significant bit first, are multiplied (mod 2) by a random
  lower-triangular binary matrix with a unit diagonal, and the points are XOR-shifted by a random
  30-bit word; both are drawn from a generator spawned from the caller's (``rng.spawn``), so the
  caller's own stream is not drawn from;
* **points** in Gray-code order, the first one being the shift itself, scaled by 2^-30.

Where that table is not found (another scipy layout), :func:`scrambled_sobol` uses
``scipy.stats.qmc``.
"""

from __future__ import annotations

import importlib.util
import os
from functools import lru_cache

import numpy as np

__all__ = ["SOBOL_BITS", "scrambled_sobol"]

SOBOL_BITS = 30
"""Bits of every coordinate (scipy's default): points are multiples of 2^-30 in [0, 1)."""


def _table_path() -> str | None:
    spec = importlib.util.find_spec("scipy")
    if spec is None or spec.origin is None:
        return None
    path = os.path.join(os.path.dirname(spec.origin), "stats", "_sobol_direction_numbers.npz")
    return path if os.path.isfile(path) else None


@lru_cache(maxsize=1)
def _table() -> tuple[np.ndarray, np.ndarray] | None:
    """(primitive polynomials (D,), initial direction numbers (D, 18)), or None if not found."""
    path = _table_path()
    if path is None:
        return None
    with np.load(path) as z:
        return np.asarray(z["poly"], np.int64), np.asarray(z["vinit"], np.int64)


@lru_cache(maxsize=32)
def _direction_numbers(d: int) -> np.ndarray:
    """(d, SOBOL_BITS) uint64 direction numbers ``v[j, k] = m_k << (bits - 1 - k)`` of the first
    ``d`` dimensions (dimension 0: every ``m_k`` = 1)."""
    table = _table()
    assert table is not None
    poly, vinit = table
    bits = SOBOL_BITS
    v = np.zeros((d, bits), np.uint64)
    for j in range(d):
        if j == 0:
            m = [1] * bits
        else:
            p = int(poly[j])
            s = p.bit_length() - 1  # the polynomial's degree
            m = [int(x) for x in vinit[j, :s]]
            for k in range(s, bits):  # m_k = 2 a_1 m_{k-1} ^ ... ^ 2^(s-1) a_(s-1) m_{k-s+1} ^ 2^s m_{k-s} ^ m_{k-s}
                new = m[k - s] ^ (m[k - s] << s)
                for i in range(1, s):
                    if (p >> (s - i)) & 1:
                        new ^= m[k - i] << i
                m.append(new)
        v[j] = [m[k] << (bits - 1 - k) for k in range(bits)]
    v.setflags(write=False)
    return v


def _scramble(v: np.ndarray, ltm: np.ndarray) -> np.ndarray:
    """Direction numbers ``v`` (d, bits) times the lower-triangular bit matrices ``ltm``
    (d, bits, bits; their diagonal taken as 1), mod 2, bits most significant first."""
    bits = v.shape[1]
    lower = ltm.astype(np.int64)
    diag = np.arange(bits)
    lower[:, diag, diag] = 1
    shifts = (bits - 1 - diag).astype(np.uint64)
    b = ((v[:, :, None] >> shifts[None, None, :]) & np.uint64(1)).astype(np.int64)  # b[j, k, bit]
    nb = np.einsum("jpb,jkb->jkp", lower, b) % 2
    return (nb.astype(np.uint64) << shifts[None, None, :]).sum(axis=2)


def scrambled_sobol(d: int, m: int, rng: np.random.Generator) -> np.ndarray:
    """The first ``2**m`` points (2**m, d) of a scrambled Sobol' sequence in [0, 1)^d, seeded by
    a generator spawned from ``rng`` (those of ``scipy.stats.qmc.Sobol(d, scramble=True,
    rng=rng).random_base2(m)``)."""
    d, m = int(d), int(m)
    table = _table()
    if table is None or d > len(table[0]):
        from scipy.stats import qmc

        return qmc.Sobol(d, scramble=True, seed=rng).random_base2(m)
    bits = SOBOL_BITS
    child = rng.spawn(1)[0]
    shift_bits = child.integers(2, size=(d, bits), dtype=np.uint32)
    shift = np.dot(shift_bits, 2 ** np.arange(bits, dtype=np.uint32)).astype(np.uint64)
    ltm = np.tril(child.integers(2, size=(d, bits, bits), dtype=np.uint32))
    v = _scramble(_direction_numbers(d), ltm) if d else np.zeros((0, bits), np.uint64)
    n = 1 << m
    # point i (i >= 1) = point i - 1 XOR the direction number at the lowest set bit of i
    i = np.arange(1, n, dtype=np.int64)
    low = np.zeros(n - 1, np.int64)
    rest = i.copy()
    while np.any((rest & 1) == 0):
        even = (rest & 1) == 0
        low[even] += 1
        rest[even] >>= 1
    steps = v[:, low].T  # (n - 1, d)
    words = np.vstack([shift[None, :], shift[None, :] ^ np.bitwise_xor.accumulate(steps, axis=0)]) if n > 1 \
        else shift[None, :]
    return words.astype(np.float64) * (1.0 / (1 << bits))
