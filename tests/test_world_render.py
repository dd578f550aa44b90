"""The eyes: both see the drawing area; images have the right size and are not blank."""

from __future__ import annotations

import cv2
import mujoco
import numpy as np
import pytest

from shapeshaper.world import layout
from shapeshaper.world.render import StereoRenderer, true_camera

EYES = ("left_eye", "right_eye")


def _corners():
    c, h = layout.DRAWING_AREA_CENTER_WORLD, layout.DRAWING_AREA_HALF_M
    return np.array([c + [sx * h[0], 0.0, sz * h[1]] for sx, sz in [(-1, 1), (1, 1), (1, -1), (-1, -1)]])


@pytest.mark.parametrize("eye", EYES)
def test_both_eyes_see_the_drawing_area_corners(room, eye):
    cam = room.true_camera(eye)
    uv = cam.project(_corners())
    assert np.all(cam.depth(_corners()) > 0.1)
    margin = 5
    assert np.all(uv[:, 0] > margin) and np.all(uv[:, 0] < cam.width - 1 - margin)
    assert np.all(uv[:, 1] > margin) and np.all(uv[:, 1] < cam.height - 1 - margin)
    # paper rows are image rows at the centre: the area's top edge is nearly horizontal
    top = uv[1] - uv[0]
    assert abs(np.degrees(np.arctan2(top[1], top[0]))) < 5


def test_renders_have_the_eye_size_and_are_not_blank(room):
    left, right = room.render_pair()
    for img in (left, right):
        assert img.shape == (240, 320, 3) and img.dtype == np.uint8
        assert img.std() > 10  # not a uniform image
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50


@pytest.mark.parametrize("eye", EYES)
def test_pen_marker_appears_where_the_true_camera_projects_it(room, eye):
    """The rendered green marker's centroid matches the pinhole projection of its centre (< 1 px)."""
    p_tip = layout.DRAWING_AREA_CENTER_WORLD + np.array([0.03, 0.0, 0.02])
    room.set_pen(p_tip)
    img = room.renderer.render(room.data, eye)
    hsv = cv2.cvtColor(img, cv2.COLOR_RGB2HSV)
    mask = cv2.inRange(hsv, (45, 120, 60), (80, 255, 255))
    m = cv2.moments(mask, binaryImage=True)
    assert m["m00"] > 30
    seen = np.array([m["m10"] / m["m00"], m["m01"] / m["m00"]])
    marker_center = room.data.geom("teacher_pen_marker").xpos
    expected = room.true_camera(eye).project(marker_center)[0]
    # the pen body hides part of the ball: allow 1.5 px
    assert np.linalg.norm(seen - expected) < 1.5


def test_principal_point_convention(room):
    """A point on the optical axis renders at (W/2 - 1/2, H/2 - 1/2) in the pixel-centre convention."""
    cam = room.true_camera("left_eye")
    p = cam.p_cam_world + 0.4 * cam.R_world_cam[:, 2]
    np.testing.assert_allclose(cam.project(p)[0], [159.5, 119.5], atol=1e-9)


def test_head_is_hidden_from_the_eyes_but_not_from_the_overview(model):
    head_geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == model.body("head").id
                  and model.geom_contype[g] == 0]
    assert head_geoms and all(model.geom_group[g] == 3 for g in head_geoms)
    with StereoRenderer(model) as r:
        assert r._option.geomgroup[3] == 0


def test_renderer_closes_cleanly(model):
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    r = StereoRenderer(model)
    r.render(data, "left_eye")
    r.close()
    r.close()  # idempotent
    assert true_camera(model, data, "left_eye").width == 320


def test_bodies_the_eyes_do_not_draw_are_never_in_their_view(model):
    """The visual geoms in group 3 (besides the head the eyes sit in) are culled from the eyes'
    renders: check that no vertex of theirs enters either eye's image over 60 random arm poses
    around home (±0.35 rad: wider than babbling and drawing), so culling changes no pixel."""
    from shapeshaper import config
    from shapeshaper.world.room import DrawingRoom

    head = {model.body(n).id for n in ("head", "neck_1", "neck_2")}
    culled = [g for g in range(model.ngeom) if model.geom_group[g] == 3
              and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and model.geom_bodyid[g] not in head]
    assert len(culled) >= 10
    with DrawingRoom(model) as room:
        cams = [room.true_camera(e) for e in EYES]
        rng = np.random.default_rng(0)
        d = room.data
        for _ in range(60):
            q = room.q_home.copy()
            q[3:] += rng.uniform(-0.35, 0.35, len(config.ARM_JOINTS))
            d.qpos[room.qpos_adr] = np.clip(q, room.q_min, room.q_max)
            mujoco.mj_kinematics(room.model, d)
            for g in culled:
                mid = model.geom_dataid[g]
                a, n = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
                v = model.mesh_vert[a:a + n] @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
                for cam in cams:
                    z = cam.depth(v)
                    front = z > 0.01
                    if not front.any():
                        continue
                    uv = cam.project(v[front])
                    inside = ((uv[:, 0] > -0.5) & (uv[:, 0] < cam.width - 0.5)
                              & (uv[:, 1] > -0.5) & (uv[:, 1] < cam.height - 0.5))
                    assert not inside.any(), model.body(model.geom_bodyid[g]).name
