import json

import numpy as np
import pytest

from shapeshaper.errors import CalibrationError, InvalidArgumentError
from shapeshaper.vision.calib_io import (
    CALIBRATION_VERSION,
    StereoCalibration,
    load_cached_calibration,
    load_calibration,
    save_calibration,
    values_fingerprint,
)


def calib(fp="abc"):
    return StereoCalibration(left=np.arange(11.0), right=np.arange(11.0) * 2 + 0.5, scene_fingerprint=fp,
                             n_points=40, reprojection_rms_px=(0.1, 0.2), meta={"seed": 0})


def test_roundtrip_exact(tmp_path):
    p = save_calibration(calib(), tmp_path / "sub" / "calib.json")
    c = load_calibration(p)
    assert np.array_equal(c.left, np.arange(11.0)) and np.array_equal(c.right, np.arange(11.0) * 2 + 0.5)
    assert c.scene_fingerprint == "abc" and c.n_points == 40 and c.reprojection_rms_px == (0.1, 0.2)
    obj = json.loads(p.read_text())
    assert obj["version"] == CALIBRATION_VERSION and len(obj["left"]) == 11 and "L9x" in obj["convention"]
    assert [f.name for f in p.parent.iterdir()] == ["calib.json"]  # no temporary left behind


def test_cache_valid_only_for_its_scene(tmp_path):
    p = tmp_path / "c.json"
    assert load_cached_calibration(p, "abc") is None
    save_calibration(calib("abc"), p)
    assert load_cached_calibration(p, "abc") is not None
    assert load_cached_calibration(p, "other") is None
    obj = json.loads(p.read_text())
    obj["version"] = 99
    p.write_text(json.dumps(obj))
    assert load_cached_calibration(p, "abc") is None
    with pytest.raises(CalibrationError, match="version"):
        load_calibration(p)


@pytest.mark.parametrize("text,match", [
    ("{", "not JSON"),
    ('{"format": "x"}', "not a shapeshaper"),
    ('{"format": "shapeshaper-stereo-calibration", "version": 1, "left": [1], "right": [], '
     '"scene_fingerprint": "a", "n_points": 3, "reprojection_rms_px": {"left": 0, "right": 0}}', "11 finite"),
])
def test_bad_files_refused(tmp_path, text, match):
    p = tmp_path / "c.json"
    p.write_text(text)
    with pytest.raises(CalibrationError, match=match):
        load_calibration(p)
    with pytest.raises(CalibrationError, match="no such"):
        load_calibration(tmp_path / "none.json")


def test_fingerprint_stable_and_sensitive():
    a = values_fingerprint("scene", np.array([1.0, 2.0]), 3)
    assert a == values_fingerprint("scene", np.array([1.0, 2.0]), 3)
    assert a != values_fingerprint("scene", np.array([1.0, 2.0 + 1e-12]), 3)
    assert a != values_fingerprint("scene", np.array([1.0, 2.0], dtype=np.float32), 3)
    with pytest.raises(InvalidArgumentError):
        StereoCalibration(left=np.zeros(10), right=np.zeros(11), scene_fingerprint="", n_points=0,
                          reprojection_rms_px=(0, 0))
