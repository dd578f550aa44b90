"""Ink dots in an eye's image: sub-pixel centres, matching to expected positions."""

from __future__ import annotations

import numpy as np
import pytest

from shapeshaper.errors import InvalidArgumentError
from shapeshaper.vision.dots import DotSpec, find_dots, match_dots


def _disc_image(centres, radius_px=1.8, size=(60, 80), supersample=16):
    """A white image with dark anti-aliased discs (coverage by supersampling), RGB uint8."""
    h, w = size
    ys, xs = np.mgrid[0:h * supersample, 0:w * supersample]
    u = (xs + 0.5) / supersample - 0.5
    v = (ys + 0.5) / supersample - 0.5
    dark = np.zeros((h * supersample, w * supersample))
    for cu, cv in centres:
        dark = np.maximum(dark, ((u - cu) ** 2 + (v - cv) ** 2 <= radius_px**2).astype(float))
    cover = dark.reshape(h, supersample, w, supersample).mean(axis=(1, 3))
    grey = np.round(240.0 - 200.0 * cover).astype(np.uint8)
    return np.repeat(grey[..., None], 3, axis=2), np.full((h, w, 3), 240, np.uint8)


def test_dot_centres_are_sub_pixel():
    centres = np.array([[10.3, 12.7], [40.55, 30.15], [65.8, 45.45]])
    img, blank = _disc_image(centres)
    found = find_dots(img, blank)
    assert len(found) == 3
    idx = match_dots(found, centres, 2.0)
    assert np.all(idx >= 0)
    assert np.max(np.linalg.norm(found[idx] - centres, axis=1)) < 0.05


def test_the_blank_sheet_has_no_dots():
    _, blank = _disc_image([])
    assert len(find_dots(blank, blank)) == 0


def test_large_blobs_are_not_dots():
    img, blank = _disc_image([[40.0, 30.0]], radius_px=12.0)
    assert len(find_dots(img, blank, DotSpec(max_area_px=200))) == 0


def test_matching_is_one_to_one_and_within_reach():
    found = np.array([[0.0, 0.0], [10.0, 0.0]])
    expected = np.array([[0.5, 0.0], [0.9, 0.0], [30.0, 0.0]])
    idx = match_dots(found, expected, 3.0)
    assert idx.tolist() == [0, -1, -1]  # the second expectation's nearest dot is nearer the first


def test_bad_spec_and_mismatched_images_are_refused():
    with pytest.raises(InvalidArgumentError):
        DotSpec(min_darkening=0.0)
    with pytest.raises(InvalidArgumentError):
        find_dots(np.zeros((10, 10, 3), np.uint8), np.zeros((12, 10, 3), np.uint8))
