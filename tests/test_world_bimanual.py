"""The bimanual drawing room: both arms free, one drawing area each, the right arm as a drawing body.

Truths used: MuJoCo's own Jacobian and kinematics, finite differences, the official URDF (an
independent forward kinematics, tests/test_world_model.py), the mirror plane x = 0, and the
default scene's compiled model as it was before the bimanual robot existed.
"""

from __future__ import annotations

import contextlib
import hashlib

import mujoco
import numpy as np
import pytest

from shapeshaper import config
from shapeshaper.motor.chain import chain_from_model
from shapeshaper.world import bimanual, reach
from shapeshaper.world.bodies import BodyChoice, body_info, body_spec
from shapeshaper.world.model import joint_addresses, load_model, robot_path, scene_path
from shapeshaper.world.render import EYES, true_camera
from shapeshaper.world.room import check_warnings
from shapeshaper.world.scene import BoardPose
from test_world_model import assert_joint_frame_is_the_urdfs, urdf  # noqa: F401  (a fixture)

RIGHT_CHAIN = config.TRUNK_JOINTS + config.RIGHT_ARM_JOINTS
MIRROR = np.diag([-1.0, 1.0, 1.0])
"""The robot's mid-plane x = 0 as a reflection of the world."""
EYE_MARGIN_PX = 15.0
"""Both areas lie this far inside both eyes' images (measured: 19 px)."""


@pytest.fixture(scope="module")
def right():
    return bimanual.right_arm_spec().compile()


@pytest.fixture(scope="module")
def left():
    return bimanual.left_arm_bimanual_spec().compile()


def _at_key(model: mujoco.MjModel, key: str = "home") -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(key).id)
    mujoco.mj_forward(model, data)
    return data


@contextlib.contextmanager
def _ik_over_body_joints(monkeypatch):
    """``reach.solve_tip_ik`` over the joints the model names as its body's (as the import script)."""
    with monkeypatch.context() as patch:
        patch.setattr(reach, "joint_addresses",
                      lambda m, joints=None: joint_addresses(m, body_info(m).joints if joints is None else joints),
                      raising=False)  # a no-op where reach already reads the body's joints
        yield


def test_right_arm_is_the_canonical_drawing_body(right):
    info = body_info(right)
    assert info.name == "right" and info.joints == RIGHT_CHAIN
    assert info.trunk_joints == config.TRUNK_JOINTS and info.brush_axis
    for kind, names in bimanual.BRUSH_ITEMS.items():
        for name in names:
            assert getattr(right, kind)(name).id >= 0  # canonical: the right brush
            assert getattr(right, kind)("l_" + name).id >= 0  # the left one keeps its prefix
            with pytest.raises(KeyError):
                getattr(right, kind)("r_" + name)
    assert right.body(right.site("brush_tip").bodyid[0]).name == "brush_bristles"
    assert right.body(right.body("brush").parentid[0]).name == "r_hand"
    assert right.site("drawing_area").id >= 0 and right.site("drawing_area_left").id >= 0
    assert {right.key(k).name for k in range(right.nkey)} == {"home", "home_both", "home_left"}
    # every joint of the chain is actuated, through the URDF's names
    actuated = {right.joint(right.actuator_trnid[a, 0]).name for a in range(right.nu)}
    assert set(RIGHT_CHAIN) <= actuated and set(config.ARM_JOINTS) <= actuated
    # the body choice builds it
    assert body_info(body_spec(BodyChoice(arm="right")).compile()).name == "right"


def test_left_arm_of_the_bimanual_room(left):
    info = body_info(left)
    assert info.name == "left-bimanual" and info.joints == config.DRIVEN_JOINTS
    assert left.body(left.body("brush").parentid[0]).name == "l_hand"
    assert left.site("drawing_area_right").id >= 0 and left.site("r_brush_tip").id >= 0


def test_scene_steps_under_noisy_commands_without_any_warning(right):
    """1 s of noisy position commands (0.05 rad on every actuator, changed every step): not one
    MuJoCo warning."""
    data = _at_key(right)
    rng = np.random.default_rng(0)
    ctrl0 = right.key("home").ctrl.copy()
    lo, hi = right.actuator_ctrlrange.T
    for _ in range(500):
        data.ctrl[:] = np.clip(ctrl0 + rng.normal(0.0, 0.05, right.nu), lo, hi)
        mujoco.mj_step(right, data)
    assert all(data.warning[k].number == 0 for k in range(len(data.warning)))
    check_warnings(data, strict=True)
    assert np.all(np.isfinite(data.qpos))


def test_right_chain_matches_mujoco_and_finite_differences(right):
    chain = chain_from_model(right, site="brush_tip", joints=RIGHT_CHAIN)
    assert chain.joint_names == RIGHT_CHAIN
    assert "brush_bristle_slide" in chain.passive_joint_names
    data = mujoco.MjData(right)
    sid = right.site("brush_tip").id
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(10):
        q = rng.uniform(chain.q_lower, chain.q_upper)
        data.qpos[:] = right.qpos0
        data.qpos[chain.qpos_adr] = q
        mujoco.mj_kinematics(right, data)
        mujoco.mj_comPos(right, data)
        jac = np.zeros((3, right.nv))
        mujoco.mj_jacSite(right, data, jac, None, sid)
        p, j_chain = chain.fk_jacobian(q)
        np.testing.assert_allclose(p, data.site_xpos[sid], atol=1e-12)
        np.testing.assert_allclose(j_chain, jac[:, chain.dof_adr], atol=1e-12)
        fd = np.zeros((3, q.size))
        for k in range(q.size):
            for sign in (1.0, -1.0):
                data.qpos[chain.qpos_adr] = q
                data.qpos[chain.qpos_adr[k]] += sign * h
                mujoco.mj_kinematics(right, data)
                fd[:, k] += sign * data.site_xpos[sid] / (2 * h)
        np.testing.assert_allclose(j_chain, fd, atol=5e-9)


@pytest.mark.parametrize("name", config.RIGHT_ARM_JOINTS)
def test_right_arm_joints_match_the_urdf(right, urdf, name):  # noqa: F811  (the fixture)
    """At the zero pose each right-arm joint's axis, anchor and limits are the official URDF's."""
    assert_joint_frame_is_the_urdfs(right, urdf, name)


def test_areas_mirror_each_other_on_the_paper(right):
    data = _at_key(right)
    p_right, p_left = data.site("drawing_area").xpos, data.site("drawing_area_left").xpos
    np.testing.assert_allclose(p_left, MIRROR @ p_right, atol=1e-9)
    np.testing.assert_allclose(right.site("drawing_area").size, right.site("drawing_area_left").size)
    paper = right.geom("paper")
    assert data.geom("paper").xpos[1] - paper.size[1] == pytest.approx(config.BOARD_Y_M, abs=1e-6)
    assert p_right[1] == pytest.approx(config.BOARD_Y_M, abs=1e-6)
    half = right.site("drawing_area").size
    assert p_right[0] - half[0] > 0.0  # the areas do not overlap
    # the paper covers both, and its texture keeps 0.5 mm per texel
    face = right.geom("paper_face")
    assert face.size[0] >= p_right[0] + half[0]
    assert face.size[2] >= abs(p_right[2] - data.geom("paper_face").xpos[2]) + half[2]
    tex = right.texture("paper_ink")
    assert 2 * face.size[0] / tex.width[0] == pytest.approx(5e-4)
    assert 2 * face.size[2] / tex.height[0] == pytest.approx(5e-4)


def test_brushes_mirror_each_other_at_home(right):
    """At ``home_both`` the brushes are mirror images (the URDF's arms mirror within 0.3 mm), each
    tip 3 cm in front of its area's centre, brush within 15 deg of the paper normal."""
    data = _at_key(right, "home_both")
    np.testing.assert_allclose(data.site("l_brush_tip").xpos, MIRROR @ data.site("brush_tip").xpos, atol=1e-3)
    np.testing.assert_allclose(data.site("l_brush_marker").xpos, MIRROR @ data.site("brush_marker").xpos, atol=1e-3)
    for prefix, area in (("", "drawing_area"), ("l_", "drawing_area_left")):
        front = data.site(area).xpos - np.array([0.0, 0.03, 0.0])
        np.testing.assert_allclose(data.site(prefix + "brush_tip").xpos, front, atol=5e-4)
        axis = data.body(prefix + "brush").xmat.reshape(3, 3)[:, 2]
        assert np.degrees(np.arccos(axis[1])) <= 15.5
    # the drawing arm's home is the same, the other arm parked
    home = _at_key(right)
    np.testing.assert_allclose(home.site("brush_tip").xpos, data.site("brush_tip").xpos, atol=1e-12)
    assert home.site("l_brush_tip").xpos[0] < -0.3


@pytest.mark.parametrize("which", ["right", "left"])
def test_area_reachable_with_the_brush_near_the_normal(right, left, which, monkeypatch):
    """Every point of a 5 x 4 grid over the arm's area: tip within 1 mm, brush within 30 deg of the
    paper normal (the IK's free cone is 25 deg; measured: 0.07 mm, 25.1 deg at worst)."""
    model = right if which == "right" else left
    chain = body_info(model).joints
    data = _at_key(model)
    centre, half = data.site("drawing_area").xpos.copy(), model.site("drawing_area").size
    worst_err, worst_deg = 0.0, 0.0
    with _ik_over_body_joints(monkeypatch):
        for dz in np.linspace(-half[2], half[2], 4):
            for dx in np.linspace(-half[0], half[0], 5):
                target = centre + [dx, 0.0, dz]
                res = reach.solve_tip_ik(model, target, axis_world=(0.0, 1.0, 0.0),
                                         axis_tolerance_rad=np.radians(25.0), iterations=400)
                # the arm's own joints did it (the other arm stays parked)
                data.qpos[joint_addresses(model, chain).qpos_adr] = res.q
                mujoco.mj_kinematics(model, data)
                axis = data.body("brush").xmat.reshape(3, 3)[:, 2]
                worst_err = max(worst_err, float(np.linalg.norm(data.site("brush_tip").xpos - target)))
                worst_deg = max(worst_deg, float(np.degrees(np.arccos(axis[1]))))
    assert worst_err < 1e-3
    assert worst_deg < 30.0


@pytest.mark.parametrize("which", ["right", "left"])
def test_both_areas_inside_both_eyes(right, left, which):
    model = right if which == "right" else left
    data = _at_key(model)
    for eye in EYES:
        cam = true_camera(model, data, eye)
        for area in ("drawing_area", "drawing_area_left" if which == "right" else "drawing_area_right"):
            c, h = data.site(area).xpos, model.site(area).size
            corners = np.array([c + [sx * h[0], 0.0, sz * h[2]] for sx in (-1, 1) for sz in (-1, 1)])
            assert np.all(cam.depth(corners) > 0)
            uv = cam.project(corners)  # a rectangle's image is its corners' convex hull
            assert uv[:, 0].min() > -0.5 + EYE_MARGIN_PX and uv[:, 0].max() < cam.width - 0.5 - EYE_MARGIN_PX
            assert uv[:, 1].min() > -0.5 + EYE_MARGIN_PX and uv[:, 1].max() < cam.height - 0.5 - EYE_MARGIN_PX


def test_parked_arm_not_in_the_eyes_view(right):
    """At ``home`` no pixel of either eye shows the parked left arm or its brush."""
    data = _at_key(right)
    parked = [g for g in range(right.ngeom) if right.body(right.geom_bodyid[g]).name.startswith("l_")]
    drawing = [g for g in range(right.ngeom) if right.body(right.geom_bodyid[g]).name in ("r_hand", "brush")]
    option = mujoco.MjvOption()
    option.geomgroup[:] = [1, 1, 1, 0, 0, 0]  # what the eyes draw
    with mujoco.Renderer(right, config.EYE_HEIGHT_PX, config.EYE_WIDTH_PX) as renderer:
        renderer.enable_segmentation_rendering()
        for eye in EYES:
            renderer.update_scene(data, camera=eye, scene_option=option)
            seg = renderer.render()
            ids = seg[..., 0][seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM]
            assert not np.isin(ids, parked).any()
            assert np.isin(ids, drawing).sum() > 500  # the segmentation does see the drawing hand


def test_board_pose_moves_the_bimanual_board():
    board = BoardPose(tilt_deg=10.0, offset_mm=20.0)
    model = bimanual.right_arm_spec(board).compile()
    nominal = _at_key(bimanual.right_arm_spec().compile())
    data = _at_key(model)
    for site in ("drawing_area", "drawing_area_left"):
        np.testing.assert_allclose(data.site(site).xpos, board.transform(nominal.site(site).xpos), atol=1e-9)


DEFAULT_NQ, DEFAULT_NU, DEFAULT_NBODY = 12, 10, 29
DEFAULT_BODY_POSE_SHA = "68aa53ff59ea06b7"
DEFAULT_FILE_SHA = {"drawing_room.xml": "db07c82550cc7b81", "icub_upper_body.xml": "0484b822e42aa0ae"}


def test_default_scene_unchanged():
    """The left arm's room is the one its lessons were tuned in: its files byte for byte, and its
    compiled bodies' poses (values of 2026-12-18, before the bimanual robot)."""
    model = load_model()
    assert (model.nq, model.nu, model.nbody) == (DEFAULT_NQ, DEFAULT_NU, DEFAULT_NBODY)
    h = hashlib.sha256()
    for a in (model.body_pos, model.body_quat):
        h.update((np.round(a, 8) + 0.0).tobytes())
    assert h.hexdigest()[:16] == DEFAULT_BODY_POSE_SHA
    for path in (scene_path(), robot_path()):
        assert hashlib.sha256(path.read_bytes()).hexdigest()[:16] == DEFAULT_FILE_SHA[path.name]
    assert robot_path(bimanual.SCENE_BIMANUAL).name == "icub_bimanual.xml"


def test_right_arm_choice_names_the_bimanual_scene_and_its_files():
    from shapeshaper.world.model import model_files_fingerprint

    assert BodyChoice(arm="right").scene == bimanual.SCENE_BIMANUAL
    assert model_files_fingerprint(bimanual.SCENE_BIMANUAL) != model_files_fingerprint()


def test_bodies_the_eyes_do_not_draw_are_never_in_their_view(right):
    """The visual geoms in group 3 (besides the head the eyes sit in: trunk, shoulders, upper
    arms) are culled from the eyes' renders: no vertex of theirs enters either eye's image over 40
    random poses of both arms around ``home_both`` (±0.35 rad, as tests/test_world_render.py)."""
    model = right
    data = _at_key(model, "home_both")
    head = {model.body(n).id for n in ("head", "neck_1", "neck_2")}
    culled = [g for g in range(model.ngeom) if model.geom_group[g] == 3
              and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and model.geom_bodyid[g] not in head]
    assert {model.body(model.geom_bodyid[g]).name for g in culled} >= {"l_upper_arm", "r_upper_arm", "chest"}
    arms = joint_addresses(model, config.ARM_JOINTS + config.RIGHT_ARM_JOINTS)
    lo, hi = model.jnt_range[arms.ids].T
    q_home = data.qpos[arms.qpos_adr].copy()
    cams = [true_camera(model, data, e) for e in EYES]  # the trunk stays: the eyes do not move
    rng = np.random.default_rng(0)
    for _ in range(40):
        data.qpos[arms.qpos_adr] = np.clip(q_home + rng.uniform(-0.35, 0.35, q_home.size), lo, hi)
        mujoco.mj_kinematics(model, data)
        for g in culled:
            mid = model.geom_dataid[g]
            a, n = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
            v = model.mesh_vert[a:a + n] @ data.geom_xmat[g].reshape(3, 3).T + data.geom_xpos[g]
            for cam in cams:
                front = cam.depth(v) > 0.01
                if not front.any():
                    continue
                uv = cam.project(v[front])
                inside = ((uv[:, 0] > -0.5) & (uv[:, 0] < cam.width - 0.5)
                          & (uv[:, 1] > -0.5) & (uv[:, 1] < cam.height - 0.5))
                assert not inside.any(), model.body(model.geom_bodyid[g]).name


def test_right_brush_inks_the_paper_through_its_compliant_tip(right, monkeypatch):
    """Commanded 3 mm into the paper at the area's centre, the right brush's tip geom touches the
    paper, its bristles give, and the sponge takes the rest (no warning)."""
    data = _at_key(right)
    target = data.site("drawing_area").xpos + [0.0, config.PRESS_DEPTH_M, 0.0]
    with _ik_over_body_joints(monkeypatch):
        res = reach.solve_tip_ik(right, target, axis_world=(0.0, 1.0, 0.0), axis_tolerance_rad=np.radians(15.0))
    assert res.position_error_m < 1e-4
    ctrl = right.key("home").ctrl.copy()
    names = [right.actuator(a).name for a in range(right.nu)]
    for j, v in zip(RIGHT_CHAIN, res.q):
        ctrl[names.index(j)] = v
    data.ctrl[:] = ctrl
    for _ in range(750):
        mujoco.mj_step(right, data)
    check_warnings(data, strict=True)
    tip, paper = right.geom("brush_tip_geom").id, right.geom("paper").id
    touching = [c for c in data.contact[:data.ncon] if {int(c.geom1), int(c.geom2)} == {tip, paper}]
    assert touching
    assert data.joint("brush_bristle_slide").qpos[0] < -2e-4  # the bristles gave (m)
    assert data.joint("sponge").qpos[0] > 0.0  # and the sponge
    assert data.joint("l_brush_bristle_slide").qpos[0] == pytest.approx(0.0, abs=1e-4)  # the parked brush: free
