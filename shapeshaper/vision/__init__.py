"""The eyes: colour tracking of markers, DLT stereo calibration and reconstruction (Appendix A)."""

from shapeshaper.vision.calib_io import (
    StereoCalibration,
    load_cached_calibration,
    load_calibration,
    save_calibration,
    values_fingerprint,
)
from shapeshaper.vision.dlt import (
    DltFit,
    camera_center,
    dlt_from_pinhole,
    project,
    reconstruct,
    reconstruct_in_plane,
    reprojection_errors,
    solve_dlt,
)
from shapeshaper.vision.ink_view import InkViewConfig, SeenInk, see_ink, see_ink_views
from shapeshaper.vision.tracking import (
    BRUSH_MARKER,
    GREEN_PEN,
    RED_MARKER,
    ColorSpec,
    Detection,
    Track,
    TrackPiece,
    locate,
    segment,
    split_track,
    track,
)

__all__ = [
    "see_ink",
    "see_ink_views",
    "SeenInk",
    "InkViewConfig",
    "solve_dlt",
    "DltFit",
    "project",
    "reprojection_errors",
    "reconstruct",
    "reconstruct_in_plane",
    "dlt_from_pinhole",
    "camera_center",
    "StereoCalibration",
    "save_calibration",
    "load_calibration",
    "load_cached_calibration",
    "values_fingerprint",
    "ColorSpec",
    "GREEN_PEN",
    "RED_MARKER",
    "BRUSH_MARKER",
    "Detection",
    "Track",
    "TrackPiece",
    "locate",
    "segment",
    "track",
    "split_track",
]
