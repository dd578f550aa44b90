"""Ink dots on a sheet, found in one eye's image: sub-pixel centres of dark blobs.

A dot is found by comparing the eye's view of the sheet with its view of the same blank sheet
(same pose of the eyes, the arm out of view): the darkening ``d = blank - image`` (grey levels,
0-255) is thresholded at ``min_darkening``, connected pixels form blobs, and each blob's centre is
the centroid of ``d`` over the blob grown by one pixel (the anti-aliased rim carries the dot's
edge, so the centre is not quantised to whole pixels). Pixel convention as in
:mod:`shapeshaper.vision.tracking`: pixel (column i, row j) has its centre at (u, v) = (i, j).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from shapeshaper.errors import InvalidArgumentError

__all__ = ["DotSpec", "find_dots", "match_dots"]


@dataclass(frozen=True)
class DotSpec:
    """What counts as an ink dot in an eye's image.

    Attributes:
        min_darkening: a pixel at least this much darker than on the blank sheet (grey levels)
            belongs to a dot.
        min_area_px: blobs of fewer pixels are noise.
        max_area_px: blobs of more pixels are not a dot (a stroke, the arm).
    """

    min_darkening: float = 25.0
    min_area_px: int = 2
    max_area_px: int = 200

    def __post_init__(self) -> None:
        if not (0.0 < self.min_darkening < 255.0):
            raise InvalidArgumentError(f"min_darkening must be in (0, 255) grey levels, got {self.min_darkening}")
        if not (1 <= self.min_area_px <= self.max_area_px):
            raise InvalidArgumentError(f"dot areas must satisfy 1 <= min <= max, got {self.min_area_px}, "
                                       f"{self.max_area_px}")


def _grey(image: np.ndarray) -> np.ndarray:
    img = np.asarray(image)
    if img.ndim == 3:
        img = cv2.cvtColor(np.ascontiguousarray(img[..., :3]), cv2.COLOR_RGB2GRAY)
    return img.astype(np.float32)


def find_dots(image: np.ndarray, blank: np.ndarray, spec: DotSpec = DotSpec()) -> np.ndarray:
    """Centres (N, 2) of the ink dots in ``image`` (RGB or grey) that ``blank`` (the same view of
    the clean sheet) does not have, px (u, v), in no particular order."""
    g_blank, g_image = _grey(blank), _grey(image)
    if g_blank.shape != g_image.shape:
        raise InvalidArgumentError(f"the image {g_image.shape} and the blank view {g_blank.shape} must have the "
                                   "same size")
    d = np.clip(g_blank - g_image, 0.0, None)
    mask = (d >= spec.min_darkening).astype(np.uint8)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    kernel = np.ones((3, 3), np.uint8)
    out = []
    for k in range(1, n):
        area = int(stats[k, cv2.CC_STAT_AREA])
        if not (spec.min_area_px <= area <= spec.max_area_px):
            continue
        blob = cv2.dilate((labels == k).astype(np.uint8), kernel) > 0
        w = np.where(blob, d, 0.0)
        vs, us = np.nonzero(blob)
        ws = w[vs, us]
        out.append((float(ws @ us / ws.sum()), float(ws @ vs / ws.sum())))
    return np.array(out, float).reshape(-1, 2)


def match_dots(found_uv: np.ndarray, expected_uv: np.ndarray, max_px: float) -> np.ndarray:
    """For each expected position (M, 2), px, the index of the one found dot nearest to it within
    ``max_px`` that is nearest to no other expected position, else -1: (M,) int."""
    found = np.asarray(found_uv, float).reshape(-1, 2)
    exp = np.asarray(expected_uv, float).reshape(-1, 2)
    out = np.full(len(exp), -1, int)
    if len(found) == 0:
        return out
    dist = np.linalg.norm(exp[:, None, :] - found[None, :, :], axis=2)
    nearest = np.argmin(dist, axis=1)
    for i, j in enumerate(nearest):
        if dist[i, j] <= max_px and np.argmin(dist[:, j]) == i:
            out[i] = int(j)
    return out
