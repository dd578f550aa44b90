#!/usr/bin/env python
"""Print the bimanual room's layout figures: each area's centre and size, where it falls in each
eye's image (margin to the border), the eyes' resolution on it (mm per pixel along the paper's
x and z at its centre), and its reach over a grid (tip error, brush angle from the paper normal).

The same figures for the default room's single area are printed for comparison.
Run from the repository root: ``python scripts/bimanual_layout.py``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")
import mujoco  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from import_icub import ik_over_body_joints  # noqa: E402

from shapeshaper.world import bimanual, reach  # noqa: E402
from shapeshaper.world.model import load_model  # noqa: E402
from shapeshaper.world.render import EYES, true_camera  # noqa: E402

GRID = (5, 4)
"""Reach grid over an area: points along x, along z (edges included)."""
CONE_DEG = 25.0
"""The IK's free cone around the paper normal, deg."""


def area_figures(model: mujoco.MjModel, label: str) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    c = data.site("drawing_area").xpos.copy()
    h = model.site("drawing_area").size
    print(f"{label}: area centre ({c[0]:+.3f}, {c[1]:.3f}, {c[2]:+.3f}) m, "
          f"{2000 * h[0]:.0f} x {2000 * h[2]:.0f} mm")
    for eye in EYES:
        cam = true_camera(model, data, eye)
        corners = np.array([c + [sx * h[0], 0.0, sz * h[2]] for sx in (-1, 1) for sz in (-1, 1)])
        uv = cam.project(corners)
        margin = min(uv[:, 0].min() + 0.5, cam.width - 0.5 - uv[:, 0].max(),
                     uv[:, 1].min() + 0.5, cam.height - 0.5 - uv[:, 1].max())
        mm_x = 1.0 / np.linalg.norm(cam.project(c + [1e-3, 0, 0]) - cam.project(c))
        mm_z = 1.0 / np.linalg.norm(cam.project(c + [0, 0, 1e-3]) - cam.project(c))
        print(f"  {eye}: u {uv[:, 0].min():.0f}..{uv[:, 0].max():.0f}, "
              f"v {uv[:, 1].min():.0f}..{uv[:, 1].max():.0f} px, margin {margin:.1f} px; "
              f"{mm_x:.2f} mm/px along x, {mm_z:.2f} mm/px along z")
    err, ang = [], []
    with ik_over_body_joints():
        for dz in np.linspace(-h[2], h[2], GRID[1]):
            for dx in np.linspace(-h[0], h[0], GRID[0]):
                res = reach.solve_tip_ik(model, c + [dx, 0.0, dz], axis_world=(0.0, 1.0, 0.0),
                                         axis_tolerance_rad=np.radians(CONE_DEG), iterations=400)
                err.append(res.position_error_m)
                ang.append(np.degrees(res.axis_angle_rad))
    print(f"  reach over {GRID[0]}x{GRID[1]} grid: tip error <= {1000 * max(err):.2f} mm, "
          f"brush <= {max(ang):.1f} deg from the normal (free cone {CONE_DEG:g} deg)")


def main() -> None:
    area_figures(load_model(), "default room, left arm")
    for side in bimanual.SIDES:
        area_figures(bimanual.arm_spec(side).compile(), f"bimanual room, {side} arm")


if __name__ == "__main__":
    main()
