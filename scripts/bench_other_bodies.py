"""The other bodies' scenes: build time, the pen's press across the drawing area, a picture.

For ``planar3`` and ``tests/assets/arm6.xml`` (tip ``pen_tip``): the time to build and compile the
scene (best of 3), then at the area's centre and four points 80 x 60 mm off it the pen commanded
``config.PRESS_DEPTH_M`` past the paper (3 s of physics): the contact force (N), the sponge's
compression (mm) and the tip's error along the paper from the command (mm). Writes
``docs/img/other_bodies.png`` (each body at home and drawing, the left eye's view and the overview)
unless ``--no-picture``.

    MUJOCO_GL=egl python scripts/bench_other_bodies.py
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import mujoco
import numpy as np

from shapeshaper import config
from shapeshaper.world.area_reach import tip_ik
from shapeshaper.world.bodies import BodyChoice, body_info, body_spec

ROOT = Path(__file__).resolve().parents[1]
CHOICES = {"planar3": BodyChoice(body="planar3"),
           "arm6": BodyChoice(body=str(ROOT / "tests" / "assets" / "arm6.xml"), tip="pen_tip")}
OFFSETS_M = ((0.0, 0.0), (-0.08, 0.06), (0.08, 0.06), (-0.08, -0.06), (0.08, -0.06))


def _press(model: mujoco.MjModel) -> list[tuple[float, float, float]]:
    info = body_info(model)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    acts = [model.actuator(j).id for j in info.joints]
    adr = [model.joint(j).qposadr[0] for j in info.joints]
    site = model.site("drawing_area").id
    R, p_area = data.site_xmat[site].reshape(3, 3).copy(), data.site_xpos[site].copy()
    tip, paper = model.geom("brush_tip_geom").id, model.geom("paper").id
    rows = []
    for dx, dz in OFFSETS_M:
        p = p_area + R @ np.array([dx, 0.0, dz])
        for depth in (-0.01, config.PRESS_DEPTH_M):
            q, _ = tip_ik(model, p + depth * R[:, 1], info.joints, q_init=data.qpos[adr])
            data.ctrl[acts] = q
            mujoco.mj_step(model, data, nstep=1500)
        force, f = 0.0, np.zeros(6)
        for i in range(data.ncon):
            c = data.contact[i]
            if {int(c.geom1), int(c.geom2)} == {tip, paper}:
                mujoco.mj_contactForce(model, data, i, f)
                force += f[0]
        err = data.site("brush_tip").xpos - p
        along = np.linalg.norm(err - (err @ R[:, 1]) * R[:, 1])
        rows.append((force, 1000 * data.qpos[model.joint("sponge").qposadr[0]], 1000 * along))
    return rows


def _picture(path: Path) -> None:
    from PIL import Image

    rows = []
    for choice in CHOICES.values():
        model = body_spec(choice).compile()
        info = body_info(model)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        mujoco.mj_forward(model, data)
        images = []
        with mujoco.Renderer(model, 240, 320) as renderer:
            for pose in ("home", "drawing"):
                if pose == "drawing":
                    site = model.site("drawing_area").id
                    q, _ = tip_ik(model, data.site_xpos[site] + np.array([0.05, 0.003, 0.03]), info.joints)
                    data.qpos[[model.joint(j).qposadr[0] for j in info.joints]] = q
                    mujoco.mj_forward(model, data)
                for camera in ("left_eye", "overview"):
                    renderer.update_scene(data, camera=camera)
                    images.append(renderer.render())
        rows.append(np.concatenate(images, axis=1))
    Image.fromarray(np.concatenate(rows, axis=0)).save(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-picture", action="store_true")
    args = parser.parse_args()
    print("| body | build + compile (s) | contact force (N) | sponge (mm) | tip error along the paper (mm) |")
    print("|---|---|---|---|---|")
    for name, choice in CHOICES.items():
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            model = body_spec(choice).compile()
            times.append(time.perf_counter() - t0)
        rows = np.array(_press(model))
        lo, hi = rows.min(axis=0), rows.max(axis=0)
        print(f"| {name} | {min(times):.2f} | {lo[0]:.2f}–{hi[0]:.2f} | {lo[1]:.1f}–{hi[1]:.1f} | "
              f"{lo[2]:.2f}–{hi[2]:.2f} |")
    if not args.no_picture:
        path = ROOT / "docs" / "img" / "other_bodies.png"
        _picture(path)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
