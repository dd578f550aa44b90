"""A labelled corpus of drawn shapes with critical points known from their construction, and the
benchmark of the analysis on it (precision and recall per CP type).

Not part of the analysis itself: ``shapeshaper bench`` and ``scripts/bench_ct.py`` use it, and the
tests. :mod:`~shapeshaper.ct.corpus.families` holds the canonical shapes, :mod:`~shapeshaper.ct.corpus.drawing`
draws them under each condition, :mod:`~shapeshaper.ct.corpus.hershey` adds Hershey glyphs with
hand-derived AVPs, :mod:`~shapeshaper.ct.corpus.bench` scores the analysis against the truth.
"""

from __future__ import annotations

from shapeshaper.ct.corpus.bench import DEFAULT_N_PER, MATCH_FRAC, corpus_benchmark, match_item
from shapeshaper.ct.corpus.drawing import CONDITIONS, CorpusItem, TruthCP, make_item, to_camera
from shapeshaper.ct.corpus.families import FAMILIES
from shapeshaper.ct.corpus.generate import generate_corpus
from shapeshaper.ct.corpus.hershey import GLYPH_AVPS, HERSHEY_FONT, glyph_strokes, hershey_items

__all__ = [
    "CONDITIONS",
    "CorpusItem",
    "TruthCP",
    "make_item",
    "to_camera",
    "FAMILIES",
    "generate_corpus",
    "GLYPH_AVPS",
    "HERSHEY_FONT",
    "glyph_strokes",
    "hershey_items",
    "DEFAULT_N_PER",
    "MATCH_FRAC",
    "corpus_benchmark",
    "match_item",
]
