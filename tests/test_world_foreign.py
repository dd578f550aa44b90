"""Other bodies drawing in the room: the planar plotter and an arm from an MJCF file (world.foreign)."""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from arms import write_arm
from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.motor.chain import chain_from_model
from shapeshaper.world.area_reach import area_grid_world, check_area_reach, tip_ik
from shapeshaper.world.bodies import BodyChoice, body_info, load_body_model
from shapeshaper.world.foreign import (
    FILE_TIP_BALL_M,
    PLANAR3_JOINTS,
    TIP_STIFFNESS_N_PER_M,
    file_body_spec,
    planar3_spec,
)
from shapeshaper.world.model import load_model
from shapeshaper.world.render import true_camera
from shapeshaper.world.room import check_warnings
from shapeshaper.world.scene import BoardPose

ARM6 = Path(__file__).parent / "assets" / "arm6.xml"
BODIES = ("planar3", "arm6")


def _choice(name: str) -> BodyChoice:
    return BodyChoice(body="planar3") if name == "planar3" else BodyChoice(body=str(ARM6), tip="pen_tip")


@pytest.fixture(scope="module", params=BODIES)
def body_model(request):
    return load_body_model(_choice(request.param))


def _home(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    return data


def _tip_paper_force(model, data) -> tuple[int, float]:
    tip, paper = model.geom("brush_tip_geom").id, model.geom("paper").id
    n, force, f = 0, 0.0, np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        if {int(c.geom1), int(c.geom2)} == {tip, paper}:
            mujoco.mj_contactForce(model, data, i, f)
            n, force = n + 1, force + f[0]
    return n, force


def test_the_models_say_which_body_draws(body_model):
    info = body_info(body_model)
    assert not info.brush_axis and info.trunk_joints == ()
    if info.name == "planar3":
        assert info.joints == PLANAR3_JOINTS
    else:
        assert info.name == "file:arm6" and len(info.joints) == 6
        assert all(j.startswith("body_") for j in info.joints)
        assert body_model.nsensor == 0  # the file's sensors and motors are gone
    for name in info.joints:  # one position actuator per driven joint, named as it
        act, jnt = body_model.actuator(name), body_model.joint(name)
        assert body_model.actuator_trnid[act.id, 0] == jnt.id
        assert body_model.actuator_gainprm[act.id, 0] > 0
        np.testing.assert_allclose(body_model.actuator_ctrlrange[act.id], body_model.jnt_range[jnt.id])
    # the canonical names point at the new body, the iCub's brush is renamed
    tip_body = body_model.site_bodyid[body_model.site("brush_tip").id]
    assert body_model.geom_bodyid[body_model.geom("brush_tip_geom").id] == tip_body
    assert tip_body != body_model.site_bodyid[body_model.site("l_brush_tip").id]
    assert mujoco.mj_name2id(body_model, mujoco.mjtObj.mjOBJ_BODY, "brush") < 0
    assert body_model.geom("brush_tip_geom").contype[0] & body_model.geom("paper").conaffinity[0]


def test_each_scene_steps_with_noisy_controls_without_a_warning(body_model):
    data = _home(body_model)
    rng = np.random.default_rng(0)
    lo, hi = body_model.actuator_ctrlrange.T
    home_ctrl = data.ctrl.copy()
    for _ in range(50):
        data.ctrl[:] = np.clip(home_ctrl + rng.normal(0.0, 0.05, body_model.nu), lo, hi)
        mujoco.mj_step(body_model, data, nstep=10)
        check_warnings(data, strict=True)
    assert np.all(np.isfinite(data.qpos))


def test_home_holds_still_and_touches_nothing(body_model):
    data = _home(body_model)
    q0 = data.qpos.copy()
    mujoco.mj_step(body_model, data, nstep=500)
    check_warnings(data, strict=True)
    assert np.max(np.abs(data.qpos - q0)) < 2e-3
    assert data.ncon == 0


def test_the_eyes_are_the_default_rooms(body_model):
    default = load_model()
    d0, d1 = _home(default), _home(body_model)
    for eye in ("left_eye", "right_eye"):
        np.testing.assert_allclose(d1.cam(eye).xpos, d0.cam(eye).xpos, atol=1e-12)
        np.testing.assert_allclose(d1.cam(eye).xmat, d0.cam(eye).xmat, atol=1e-12)


def test_the_left_arm_is_parked_out_of_both_eyes_view(body_model):
    data = _home(body_model)
    mujoco.mj_camlight(body_model, data)
    points = [data.body(b).xpos for b in ("l_forearm", "l_wrist_1", "l_hand", "l_brush", "l_brush_bristles")]
    points.append(data.site("l_brush_tip").xpos)
    for eye in ("left_eye", "right_eye"):
        cam = true_camera(body_model, data, eye)
        for p in points:
            if cam.depth(p)[0] <= 0:
                continue  # behind the eye
            u, v = cam.project(p)[0]
            assert not (0 <= u < cam.width and 0 <= v < cam.height), (eye, p, u, v)


def _inside_convex(poly: np.ndarray, pt: np.ndarray) -> bool:
    def cross(a, b):
        return a[0] * b[1] - a[1] * b[0]

    cross = [cross(poly[(i + 1) % len(poly)] - poly[i], pt - poly[i]) for i in range(len(poly))]
    return bool(all(c > 0 for c in cross) or all(c < 0 for c in cross))


def test_the_plotter_at_home_hides_nothing_of_the_area():
    model = load_body_model(BodyChoice(body="planar3"))
    data = _home(model)
    mujoco.mj_camlight(model, data)
    site = model.site("drawing_area").id
    hx, hz = model.site_size[site][0], model.site_size[site][2]
    R = data.site_xmat[site].reshape(3, 3)
    corners = [data.site_xpos[site] + R @ np.array([sx * hx, 0.0, sz * hz])
               for sx, sz in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    joints = [data.body(f"planar3_{b}").xpos for b in ("link1", "link2", "link3", "pen")]
    joints.append(data.site("brush_tip").xpos)
    samples = [a + t * (b - a) for a, b in zip(joints[:-1], joints[1:]) for t in np.linspace(0, 1, 11)]
    for eye in ("left_eye", "right_eye"):
        cam = true_camera(model, data, eye)
        poly = cam.project(np.array(corners))
        for p in samples:
            assert not _inside_convex(poly, cam.project(p)[0]), (eye, p)


@pytest.mark.parametrize("seed", range(4))
def test_the_chain_matches_mujoco(body_model, seed):
    info = body_info(body_model)
    chain = chain_from_model(body_model, site="brush_tip", joints=info.joints)
    rng = np.random.default_rng(seed)
    q = rng.uniform(chain.q_lower, chain.q_upper)
    data = _home(body_model)
    data.qpos[chain.qpos_adr] = q
    mujoco.mj_kinematics(body_model, data)
    mujoco.mj_comPos(body_model, data)
    np.testing.assert_allclose(chain.fk(q), data.site("brush_tip").xpos, atol=1e-10)
    jac = np.zeros((3, body_model.nv))
    mujoco.mj_jacSite(body_model, data, jac, None, body_model.site("brush_tip").id)
    np.testing.assert_allclose(chain.jacobian(q), jac[:, chain.dof_adr], atol=1e-9)
    h = 1e-6
    fd = np.column_stack([(chain.fk(q + h * e) - chain.fk(q - h * e)) / (2 * h) for e in np.eye(len(q))])
    np.testing.assert_allclose(chain.jacobian(q), fd, atol=1e-7)


def test_the_area_grid_is_reachable(body_model):
    check_area_reach(body_model)
    info = body_info(body_model)
    points, _ = area_grid_world(body_model, config.PRESS_DEPTH_M)
    check = mujoco.MjData(body_model)
    adr = [body_model.joint(j).qposadr[0] for j in info.joints]
    for p in points:  # the solutions, checked by MuJoCo's own kinematics
        q, _ = tip_ik(body_model, p, info.joints)
        check.qpos[:] = body_model.key_qpos[0]
        check.qpos[adr] = q
        mujoco.mj_kinematics(body_model, check)
        assert np.linalg.norm(check.site("brush_tip").xpos - p) < 1e-3
        lo, hi = body_model.jnt_range[[body_model.joint(j).id for j in info.joints]].T
        assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)


def test_the_plotter_covers_the_area_with_a_margin():
    model = load_body_model(BodyChoice(body="planar3"))
    site = model.site("drawing_area").id
    hx, hz = model.site_size[site][0], model.site_size[site][2]
    data = _home(model)
    R = data.site_xmat[site].reshape(3, 3)
    for sx in (-1, 1):
        for sz in (-1, 1):
            for depth in (config.PRESS_DEPTH_M, -0.01):
                p = data.site_xpos[site] + R @ np.array([sx * (hx + 0.03), depth, sz * (hz + 0.03)])
                assert tip_ik(model, p, PLANAR3_JOINTS)[1] < 1e-4


@pytest.mark.parametrize("board", [BoardPose(tilt_deg=15.0, offset_mm=50.0),
                                   BoardPose(tilt_deg=-15.0, offset_mm=-50.0)])
def test_a_moved_board_carries_its_bodies(board):
    for spec in (planar3_spec(board), file_body_spec(ARM6, "pen_tip", board)):
        model = spec.compile()
        check_area_reach(model)
        data = _home(model)
        assert data.ncon == 0


@pytest.mark.parametrize("name", BODIES)
def test_the_pen_presses_into_and_lifts_off_the_paper(name):
    model = load_body_model(_choice(name))
    info = body_info(model)
    data = _home(model)
    acts = [model.actuator(j).id for j in info.joints]
    adr = [model.joint(j).qposadr[0] for j in info.joints]
    site = model.site("drawing_area").id
    R, p_area = data.site_xmat[site].reshape(3, 3).copy(), data.site_xpos[site].copy()  # the paper at rest
    for offset in ((0.0, 0.0), (-0.08, 0.06), (0.08, -0.06)):
        centre = p_area + R @ np.array([offset[0], 0.0, offset[1]])
        for depth, touching in ((-0.01, False), (config.PRESS_DEPTH_M, True)):
            q, err = tip_ik(model, centre + depth * R[:, 1], info.joints, q_init=data.qpos[adr])
            assert err < 1e-4
            data.ctrl[acts] = q
            mujoco.mj_step(model, data, nstep=1500)
            check_warnings(data, strict=True)
            n, force = _tip_paper_force(model, data)
            if touching:
                assert n >= 1 and 0.3 < force < 2.5, (name, offset, n, force)
                sponge = data.qpos[model.joint("sponge").qposadr[0]]
                assert 0.5e-3 < sponge < 5e-3
            else:
                assert n == 0
            assert data.ncon == n  # nothing but the inking ball touches anything


@pytest.mark.parametrize("seed", [0, 1])
def test_the_ink_falls_under_the_tip_site_at_any_tilt(seed):
    """A file arm's ball is centred on its tip site (any posture); the plotter's pen, normal to
    the paper by its mechanism, has the site on its ball's surface along the pen."""
    rng = np.random.default_rng(seed)
    for name in BODIES:
        model = load_body_model(_choice(name))
        info = body_info(model)
        data = _home(model)
        adr = [model.joint(j).qposadr[0] for j in info.joints]
        lo, hi = model.jnt_range[[model.joint(j).id for j in info.joints]].T
        site, ball = model.site("brush_tip").id, model.geom("brush_tip_geom").id
        for _ in range(5):
            data.qpos[adr] = rng.uniform(lo, hi)
            mujoco.mj_kinematics(model, data)
            gap = data.site_xpos[site] - data.geom_xpos[ball]
            if name == "arm6":
                assert model.geom_size[ball, 0] == FILE_TIP_BALL_M
                np.testing.assert_allclose(gap, 0.0, atol=1e-12)
            else:
                z = data.site_xmat[site].reshape(3, 3)[:, 2]
                np.testing.assert_allclose(gap, model.geom_size[ball, 0] * z, atol=1e-12)


def test_a_file_arms_joint_damping_is_compensated_by_the_servo():
    """arm6's joints are damped (0.5 N m s/rad in its file): that damping is the drive's, so the
    servo's velocity lead (kv / kp) cancels it and a joint follows a ramp without lag."""
    model = load_body_model(_choice("arm6"))
    name = "body_forearm_roll"  # the softest drive with a lever on the tip
    j, a = model.joint(name), model.actuator(name)
    assert model.dof_damping[j.dofadr[0]] == 0.0
    kp, kv = _kp(model, name), -float(model.actuator_biasprm[a.id, 2])
    assert kv > 0.5
    lead = kv / kp  # the servo's velocity lead, s (world.servo)
    data = _home(model)
    q0, rate = float(data.qpos[j.qposadr[0]]), 0.5  # rad, rad/s
    for k in range(500):  # 1 s
        t = k * model.opt.timestep
        data.ctrl[a.id] = q0 + rate * t + lead * rate
        mujoco.mj_step(model, data)
    check_warnings(data, strict=True)
    lag = q0 + rate * 500 * model.opt.timestep - data.qpos[j.qposadr[0]]
    assert abs(lag) < 2e-4  # the file's damping uncompensated would leave 0.5 / kp x 0.5 rad/s
    assert 0.5 / kp * rate > 10 * abs(lag)


# -- refusals -----------------------------------------------------------------------------------

def _arm(tmp_path, name="arm.xml", **kw):
    return write_arm(tmp_path / name, **kw)


def _refused(path, tip="tip") -> str:
    with pytest.raises(UserError) as err:
        file_body_spec(path, tip)
    message = str(err.value)
    assert "\n" not in message and message
    return message


def test_a_good_three_joint_arm_is_accepted(tmp_path):
    model = file_body_spec(_arm(tmp_path), "tip").compile()
    assert body_info(model).joints == ("body_j1", "body_j2", "body_j3")
    check_area_reach(model)


def test_an_unreadable_file_is_refused(tmp_path):
    bad = tmp_path / "garbage.xml"
    bad.write_bytes(b"\x00\xff not xml at all <<<")
    assert "not a readable MJCF" in _refused(bad)
    other = tmp_path / "other.xml"
    other.write_text("<html><body>hello</body></html>")
    assert "not a readable MJCF" in _refused(other)


def test_a_missing_tip_site_is_refused_naming_the_sites():
    message = _refused(ARM6, "nib")
    assert "'nib'" in message and "pen_tip" in message and "flange" in message


def test_a_chain_without_a_driven_joint_is_refused(tmp_path):
    path = _arm(tmp_path, world='<site name="fixed_tip" pos="0 0.2 0.3"/>')
    assert "no hinge or slide" in _refused(path, "fixed_tip")


@pytest.mark.parametrize("kind", ["ball", "free"])
def test_a_ball_or_free_joint_on_the_chain_is_refused(tmp_path, kind):
    assert f"{kind} joint" in _refused(_arm(tmp_path, j1=f'type="{kind}"'))


def test_a_joint_without_a_range_is_refused(tmp_path):
    assert "has no range" in _refused(_arm(tmp_path, j1='axis="0 0 1"'))


def test_a_missing_mesh_is_refused(tmp_path):
    path = _arm(tmp_path, assets='<asset><mesh name="m" file="nowhere/missing.stl"/></asset>',
                geom='type="mesh" mesh="m"')
    assert "missing.stl not found" in _refused(path)


def test_a_mesh_beside_the_file_is_found(tmp_path):
    # a tetrahedron as binary STL, in a mesh folder beside the file
    tri = np.array([[[0, 0, 0], [0.02, 0, 0], [0, 0.02, 0]], [[0, 0, 0], [0, 0.02, 0], [0, 0, 0.02]],
                    [[0, 0, 0], [0, 0, 0.02], [0.02, 0, 0]], [[0.02, 0, 0], [0, 0, 0.02], [0, 0.02, 0]]], np.float32)
    records = b"".join(np.zeros(3, np.float32).tobytes() + t.tobytes() + b"\0\0" for t in tri)
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tet.stl").write_bytes(b"\0" * 80 + np.uint32(len(tri)).tobytes() + records)
    path = _arm(tmp_path, assets='<compiler meshdir="meshes"/><asset><mesh name="m" file="tet.stl"/></asset>',
                world='<geom type="mesh" mesh="m"/>')
    model = file_body_spec(path, "tip").compile()
    assert model.nmesh == 1 + load_model().nmesh


def test_an_arm_too_short_for_the_area_is_refused(tmp_path):
    message = _refused(_arm(tmp_path, l3="0.02"))
    assert "cannot reach its drawing area" in message and "corner" in message


def test_the_refusal_reaches_the_body_loader(tmp_path):
    path = _arm(tmp_path, j1='type="ball"')
    with pytest.raises(UserError):
        load_body_model(BodyChoice(body=str(path), tip="tip"))


def test_building_is_deterministic():
    a, b = file_body_spec(ARM6, "pen_tip").compile(), file_body_spec(ARM6, "pen_tip").compile()
    np.testing.assert_array_equal(a.key_qpos, b.key_qpos)
    np.testing.assert_array_equal(a.actuator_gainprm, b.actuator_gainprm)


def test_a_gantry_of_slides_is_driven(tmp_path):
    path = tmp_path / "gantry.xml"
    path.write_text("""<mujoco><worldbody>
      <body name="carriage" pos="0 0.1 0.28"><joint name="x" type="slide" axis="1 0 0" range="-0.2 0.2"/>
        <geom type="box" size="0.02 0.02 0.02"/>
        <body name="lift"><joint name="z" type="slide" axis="0 0 1" range="-0.2 0.2"/>
          <geom type="box" size="0.01 0.01 0.01"/>
          <body name="pen"><joint name="y" type="slide" axis="0 1 0" range="-0.1 0.1"/>
            <geom type="capsule" fromto="0 0 0 0 0.04 0" size="0.004"/>
            <site name="tip" pos="0 0.05 0" zaxis="0 1 0"/>
          </body></body></body></worldbody></mujoco>""")
    model = file_body_spec(path, "tip").compile()
    info = body_info(model)
    assert info.joints == ("body_x", "body_z", "body_y")
    for name in info.joints:
        assert _kp(model, name) == pytest.approx(TIP_STIFFNESS_N_PER_M)
    data = _home(model)
    mujoco.mj_step(model, data, nstep=500)
    check_warnings(data, strict=True)
    assert data.ncon == 0


def _kp(model, name: str) -> float:
    return float(model.actuator_gainprm[model.actuator(name).id, 0])
