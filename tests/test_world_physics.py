"""Physics of the drawing room: stable under noisy commands, actuators, sponge, determinism."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from shapeshaper.errors import SimulationError
from shapeshaper.world import layout, reach
from shapeshaper.world.room import DrawingRoom, check_warnings

STEP_TOL_RAD = 0.002
STEP_TIME_S = 0.5


def test_noisy_commands_around_home_raise_no_warning(room):
    """2 s of noisy position commands (0.05 rad, changed every step): no MuJoCo warning at all."""
    rng = np.random.default_rng(0)
    q0 = room.q_home
    for _ in range(int(2.0 / room.timestep)):
        room.command(q0 + rng.normal(0.0, 0.05, q0.shape))
        room.step(1)
    assert all(room.data.warning[k].number == 0 for k in range(len(room.data.warning)))
    check_warnings(room.data, strict=True)


@pytest.mark.parametrize("j", range(10))
def test_position_actuator_reaches_a_step(room, j):
    """A 0.1 rad step on one joint is reached within 2 mrad in 0.5 s, and held."""
    q = room.q_home
    room.command(q)
    room.step(100)
    step = 0.1 if q[j] + 0.1 < room.q_max[j] else -0.1
    q[j] += step
    room.command(q)
    room.step(int(STEP_TIME_S / room.timestep))
    assert abs(room.joint_readings()[j] - q[j]) < STEP_TOL_RAD
    room.step(100)
    assert abs(room.joint_readings()[j] - q[j]) < STEP_TOL_RAD


def test_a_command_is_one_target_per_driven_joint(room):
    """command takes one finite target per driven joint: a batch of them (drive's input) or a
    non-finite one is refused, not cut to its first row or sent to the actuators."""
    n = len(room.joint_names)
    before = room.data.ctrl.copy()
    with pytest.raises(ValueError):
        room.command(np.tile(room.q_home, (2, 1)))
    with pytest.raises(SimulationError, match="non-finite"):
        room.command(np.full(n, np.nan))
    np.testing.assert_array_equal(room.data.ctrl, before)


def test_divergence_is_reported_not_silently_reset(room):
    room.data.qvel[room.dof_adr[6]] = 1e12  # an absurd elbow velocity: MuJoCo flags BADQACC/BADQVEL
    with pytest.raises(SimulationError, match="diverged"):
        room.step(5)


def test_only_a_divergence_is_fatal_unless_strict():
    """A divergence warning (BADQACC) raises; another warning (INERTIA) raises only when strict;
    none raises nothing."""
    xml = "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>"
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    check_warnings(d, strict=True)
    d.warning[int(mujoco.mjtWarning.mjWARN_INERTIA)].number = 1
    check_warnings(d)
    with pytest.raises(SimulationError, match="mjWARN_INERTIA"):
        check_warnings(d, strict=True)
    d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 2
    with pytest.raises(SimulationError, match="mjWARN_BADQACC \\(2x\\)"):
        check_warnings(d)


def test_a_driven_sequence_is_the_same_as_commanding_each_step(room):
    """``drive`` plays targets exactly as ``command`` + ``step`` one at a time, calls its hook
    after every step, and reads the encoders and torques as ``joint_readings``/``joint_torques``."""
    rng = np.random.default_rng(3)
    q_cmds = room.q_home + rng.normal(0.0, 0.03, (40, len(room.q_home)))
    seen = []
    q_read, tau = room.drive(q_cmds, after_step=lambda d: seen.append(d.time), readings=True)
    state = room.data.qpos.copy(), room.data.qvel.copy(), room.data.time
    room.reset()
    ref_q, ref_tau = [], []
    for q in q_cmds:
        room.command(q)
        room.step(1)
        ref_q.append(room.joint_readings())
        ref_tau.append(room.joint_torques())
    assert len(seen) == 40 and seen[-1] == room.data.time
    np.testing.assert_array_equal(state[0], room.data.qpos)
    np.testing.assert_array_equal(state[1], room.data.qvel)
    np.testing.assert_array_equal(q_read, ref_q)
    np.testing.assert_array_equal(tau, ref_tau)
    assert room.drive(q_cmds[:2]) is None


def test_a_driven_sequence_that_diverges_or_is_not_finite_raises(room):
    bad = np.tile(room.q_home, (3, 1))
    bad[1, 3] = np.inf
    with pytest.raises(SimulationError, match="non-finite"):
        room.drive(bad)
    room.data.qvel[room.dof_adr[6]] = 1e12
    with pytest.raises(SimulationError, match="diverged"):
        room.drive(np.tile(room.q_home, (5, 1)))


def test_non_finite_command_is_refused(room):
    q = room.q_home
    q[3] = np.nan
    with pytest.raises(SimulationError):
        room.command(q)


def _press(room: DrawingRoom, depth_m: float, offset_xz_m=(0.0, 0.0)) -> tuple[int, float, float]:
    """Bring the tip ``depth_m`` beyond the paper at the area centre (plus ``offset_xz_m`` along
    world x and z); (contacts, force N, sponge m)."""
    target = layout.DRAWING_AREA_CENTER_WORLD + np.array([offset_xz_m[0], depth_m, offset_xz_m[1]])
    sol = reach.solve_tip_ik(room.model, target, q_init=room.q_home, axis_tolerance_rad=np.radians(15))
    assert sol.position_error_m < 1e-3
    for q in np.linspace(room.q_home, sol.q, 500):
        room.command(q)
        room.step(1)
    room.step(500)
    m, d = room.model, room.data
    pair = {m.geom("paper").id, m.geom("brush_tip_geom").id}
    n, force = 0, 0.0
    f = np.zeros(6)
    for i in range(d.ncon):
        if {d.contact[i].geom1, d.contact[i].geom2} == pair:
            mujoco.mj_contactForce(m, d, i, f)
            n += 1
            force += f[0]
    return n, force, float(d.joint("sponge").qpos[0])


def test_pressing_the_brush_compresses_the_sponge(room):
    """6 mm of commanded press at the area centre: a contact of 1.2 N compresses the sponge 2.1 mm
    and the bristles 2.6 mm (docs/world.md; measured 1.175 N, 2.098 mm, 2.617 mm: deterministic,
    the bounds are the rounding)."""
    n, force, sponge = _press(room, 0.006)
    assert n >= 1
    assert 1.15 <= force <= 1.25
    assert 0.00205 <= sponge <= 0.00215
    assert 0.00255 <= -room.data.joint("brush_bristle_slide").qpos[0] <= 0.00265


@pytest.mark.parametrize("offset", [(0.05, 0.0), (-0.05, 0.0), (0.0, 0.04), (0.0, -0.04)])
def test_press_across_the_drawing_area(room, offset):
    """The same press 4-5 cm off centre: 1.05-1.2 N, sponge 2.0-2.2 mm (docs/world.md; measured
    1.09-1.18 N and 2.01-2.16 mm at these four points), bristles 2.6-3.7 mm (measured 2.9-3.6)."""
    n, force, sponge = _press(room, 0.006, offset)
    assert n >= 1
    assert 1.05 <= force <= 1.2
    assert 0.0020 <= sponge <= 0.0022
    assert 0.0026 <= -room.data.joint("brush_bristle_slide").qpos[0] <= 0.0037


def test_brush_in_the_air_touches_nothing(room):
    room.step(200)
    m, d = room.model, room.data
    tip = m.geom("brush_tip_geom").id
    assert not any(tip in (d.contact[i].geom1, d.contact[i].geom2) for i in range(d.ncon))
    assert abs(d.joint("sponge").qpos[0]) < 1e-4


def test_same_commands_twice_give_identical_state_and_images():
    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, 0.05, (400, 10))
    runs = []
    for _ in range(2):
        with DrawingRoom() as room:
            for k in range(400):
                room.command(room.q_home + noise[k])
                room.step(1)
            room.set_pen(layout.DRAWING_AREA_CENTER_WORLD)
            runs.append((room.data.qpos.copy(), room.data.qvel.copy(), *room.render_pair()))
    for a, b in zip(*runs):
        np.testing.assert_array_equal(a, b)
