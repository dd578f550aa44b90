"""The labelled corpus: deterministic, varied, and its ground truth checked against the curves."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.ct.corpus import CONDITIONS, FAMILIES, generate_corpus
from shapeshaper.ct.corpus.hershey import GLYPH_AVPS, glyph_strokes


@pytest.fixture(scope="module")
def corpus():
    return generate_corpus(n_per=2, seed=5)


def test_same_seed_same_corpus():
    a = generate_corpus(n_per=1, seed=11, hershey=False)
    b = generate_corpus(n_per=1, seed=11, hershey=False)
    assert [x.name for x in a] == [x.name for x in b]
    for x, y in zip(a, b):
        for s, t in zip(x.strokes, y.strokes):
            np.testing.assert_array_equal(s, t)


def test_every_type_family_condition_and_glyph_is_present(corpus):
    types = {c.type for it in corpus for c in it.truth}
    assert types == {"E", "B", "W", "D", "X", "C", "T", "S", "Co", "P", "A"}
    assert {it.condition for it in corpus} == set(CONDITIONS)
    assert {it.family for it in corpus if not it.family.startswith("hershey")} == set(FAMILIES)
    assert len(GLYPH_AVPS) >= 10
    assert {it.family.rsplit(":", 1)[1] for it in corpus if it.family.startswith("hershey")} == set(GLYPH_AVPS)


def test_sizes_rates_and_camera_quantisation(corpus):
    mm = [it.size for it in corpus if it.units == "mm"]
    assert min(mm) < 35 and max(mm) > 110
    for it in corpus:
        if it.condition == "camera":
            pts = np.concatenate(it.strokes)
            assert it.units == "px" and np.all(pts == np.round(pts))
            assert pts[:, 0].min() >= 0 and pts[:, 0].max() < 320 and pts[:, 1].min() >= 0 and pts[:, 1].max() < 240
        if it.condition == "dense":
            assert all(len(s) == 7500 for s in it.strokes)


def test_truth_lies_on_the_clean_drawing(corpus):
    """Every truth CP (but a dot's centre) lies on its clean stroke (independent of the detector)."""
    for it in corpus:
        if it.condition not in ("clean", "dense"):
            continue
        for c in it.truth:
            if c.type == "D":
                continue
            s = it.strokes[c.stroke] if c.type not in ("A", "T", "X", "S", "Co", "P") else np.concatenate(it.strokes)
            d = np.hypot(*(s - np.asarray(c.pos)).T).min()
            # dense sampling is exact; 60 Hz samples may skip past a point by half a step
            step = np.hypot(*np.diff(s, axis=0).T).max()
            assert d <= 0.6 * step + 0.01 * it.size, (it.name, c)


def test_truth_bumps_are_extrema_of_their_coordinate(corpus):
    for it in corpus:
        if it.condition != "dense":
            continue
        for c in it.truth:
            if c.type != "B":
                continue
            s = it.strokes[c.stroke]
            i = int(np.argmin(np.hypot(*(s - np.asarray(c.pos)).T)))
            ax = 0 if c.orientation[0] == "U" else 1
            sign = 1.0 if c.orientation.endswith("max") else -1.0
            window = sign * s[max(i - 60, 0) : i + 61, ax]  # +-60 of 7500 samples around it
            assert window.max() <= sign * s[i, ax] + 1e-4 * it.size, (it.name, c)
            assert 0 < i < len(s) - 1  # interior


def test_hershey_glyphs_load_and_avps_reference_real_strokes():
    for ch, avp in GLYPH_AVPS.items():
        strokes = glyph_strokes(ch)
        assert strokes and all(len(s) >= 2 for s in strokes)
        assert max(k for _, k, _, _ in avp) < len(strokes)
        for t, k, (x, y), _ in avp:
            if t == "E":  # a hand-listed end point is an end of its stroke
                ends = np.array([strokes[k][0], strokes[k][-1]])
                assert np.hypot(*(ends - [x, y]).T).min() < 1e-9, (ch, t, k)
