"""The labelled corpus: every family under every condition, and the Hershey glyphs."""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.corpus.drawing import CONDITIONS, CorpusItem, make_item
from shapeshaper.ct.corpus.families import FAMILIES
from shapeshaper.ct.corpus.hershey import hershey_items

__all__ = ["generate_corpus"]


def generate_corpus(n_per: int = 4, seed: int = 0, conditions: tuple[str, ...] = CONDITIONS,
                    hershey: bool = True) -> list[CorpusItem]:
    """The labelled corpus: ``n_per`` drawings of every family under every condition, plus the
    Hershey glyphs under every condition. Same seed, same corpus."""
    rng = np.random.default_rng(seed)
    items: list[CorpusItem] = []
    for fam, fn in FAMILIES.items():
        for cond in conditions:
            for i in range(n_per):
                strokes, truth = fn(rng)
                items.append(make_item(f"{fam}-{cond}-{i}", fam, strokes, truth, cond, rng))
    if hershey:
        items.extend(hershey_items(rng, conditions))
    return items
