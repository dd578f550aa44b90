"""Stereo calibration files: versioned JSON, written atomically, with a scene fingerprint.

The file::

    {"format": "shapeshaper-stereo-calibration", "version": 1,
     "convention": "u = (L1x+L2y+L3z+L4)/(L9x+L10y+L11z+1), v = (L5x+...+L8)/(...); x, y, z in m, world frame; ...",
     "left": [L1, ..., L11], "right": [L1, ..., L11],
     "scene_fingerprint": "<hex>", "n_points": N,
     "reprojection_rms_px": {"left": .., "right": ..},
     "meta": {...}}

A cache is valid while its ``scene_fingerprint`` equals the current scene's
(:func:`values_fingerprint` hashes whatever values the caller says define the scene: e.g. the
model files' fingerprint and the babbling settings) and its version is this module's.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shapeshaper.atomic import write_text
from shapeshaper.errors import CalibrationError, InvalidArgumentError

__all__ = [
    "StereoCalibration",
    "CALIBRATION_FORMAT",
    "CALIBRATION_VERSION",
    "CONVENTION",
    "save_calibration",
    "load_calibration",
    "load_cached_calibration",
    "values_fingerprint",
]

CALIBRATION_FORMAT = "shapeshaper-stereo-calibration"
CALIBRATION_VERSION = 1
CONVENTION = ("u = (L1x+L2y+L3z+L4)/(L9x+L10y+L11z+1), v = (L5x+L6y+L7z+L8)/(L9x+L10y+L11z+1); "
              "x, y, z in m in the world frame; pixel (column i, row j) has its centre at (u, v) = (i, j), v down")


@dataclass(frozen=True)
class StereoCalibration:
    """The DLT parameters of both eyes and where they came from.

    Attributes:
        left, right: (11,) DLT parameters of each eye (convention :data:`CONVENTION`).
        scene_fingerprint: identifies the scene the calibration belongs to.
        n_points: calibration points used.
        reprojection_rms_px: (left, right) RMS reprojection error over them, px.
        meta: anything else worth keeping (JSON-able; e.g. the seed, evaluation errors).
    """

    left: np.ndarray
    right: np.ndarray
    scene_fingerprint: str
    n_points: int
    reprojection_rms_px: tuple[float, float]
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        for side in ("left", "right"):
            arr = np.asarray(getattr(self, side), dtype=float).reshape(-1)
            if arr.shape != (11,) or not np.all(np.isfinite(arr)):
                raise InvalidArgumentError(f"calibration: {side!r} must be 11 finite numbers")
            object.__setattr__(self, side, arr)

    def to_dict(self) -> dict:
        return {
            "format": CALIBRATION_FORMAT,
            "version": CALIBRATION_VERSION,
            "convention": CONVENTION,
            "left": [float(x) for x in self.left],
            "right": [float(x) for x in self.right],
            "scene_fingerprint": self.scene_fingerprint,
            "n_points": int(self.n_points),
            "reprojection_rms_px": {"left": float(self.reprojection_rms_px[0]),
                                    "right": float(self.reprojection_rms_px[1])},
            "meta": self.meta,
        }


def values_fingerprint(*parts: Any) -> str:
    """A short hex digest of ``parts`` (str, bytes, numbers, numpy arrays, lists of these):
    equal parts give equal fingerprints on every run."""
    h = hashlib.sha256()
    for p in parts:
        if isinstance(p, np.ndarray):
            a = np.ascontiguousarray(p)
            h.update(f"nd{a.dtype.str}{a.shape}".encode())
            h.update(a.tobytes())
        elif isinstance(p, bytes):
            h.update(b"b" + p)
        elif isinstance(p, (list, tuple)):
            h.update(b"[" + values_fingerprint(*p).encode() + b"]")
        else:
            h.update(f"{type(p).__name__}:{p!r}".encode())
        h.update(b"\x00")
    return h.hexdigest()[:32]


def save_calibration(calib: StereoCalibration, path: str | os.PathLike) -> Path:
    """Write ``calib`` to ``path`` atomically (temporary file + ``os.replace``); makes parents."""
    return write_text(path, json.dumps(calib.to_dict(), indent=1, allow_nan=False) + "\n")


def _params(obj: dict, key: str, where: str) -> list[float]:
    v = obj.get(key)
    if (not isinstance(v, list) or len(v) != 11
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)):
        raise CalibrationError(f"{where}: {key!r} must be a list of 11 finite numbers")
    return [float(x) for x in v]


def load_calibration(path: str | os.PathLike) -> StereoCalibration:
    """Read a calibration file.

    Raises:
        CalibrationError: missing, unreadable, not JSON, wrong format or version, malformed fields.
    """
    p = Path(path)
    try:
        obj = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CalibrationError(f"{p}: no such calibration file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CalibrationError(f"{p}: cannot read calibration ({exc})") from None
    except json.JSONDecodeError as exc:
        raise CalibrationError(f"{p}: not a calibration file (not JSON: {exc.msg} at line {exc.lineno})") from None
    if not isinstance(obj, dict) or obj.get("format") != CALIBRATION_FORMAT:
        raise CalibrationError(f"{p}: not a shapeshaper stereo calibration file")
    if obj.get("version") != CALIBRATION_VERSION:
        raise CalibrationError(f"{p}: calibration version {obj.get('version')!r} is not {CALIBRATION_VERSION}; "
                               "recalibrate")
    rms = obj.get("reprojection_rms_px", {})
    try:
        rms_t = (float(rms["left"]), float(rms["right"]))
    except (KeyError, TypeError, ValueError):
        raise CalibrationError(f"{p}: 'reprojection_rms_px' must have numbers 'left' and 'right'") from None
    fp = obj.get("scene_fingerprint")
    n = obj.get("n_points")
    if not isinstance(fp, str) or not isinstance(n, int):
        raise CalibrationError(f"{p}: 'scene_fingerprint' (string) and 'n_points' (integer) are required")
    meta = obj.get("meta", {})
    return StereoCalibration(left=np.array(_params(obj, "left", str(p))), right=np.array(_params(obj, "right", str(p))),
                             scene_fingerprint=fp, n_points=n, reprojection_rms_px=rms_t,
                             meta=meta if isinstance(meta, dict) else {})


def load_cached_calibration(path: str | os.PathLike, fingerprint: str) -> StereoCalibration | None:
    """The calibration at ``path`` if it exists, is readable, of this version and belongs to the
    scene ``fingerprint``; ``None`` otherwise (the caller recalibrates and overwrites it)."""
    if not Path(path).is_file():
        return None
    try:
        calib = load_calibration(path)
    except CalibrationError:
        return None
    return calib if calib.scene_fingerprint == fingerprint else None
