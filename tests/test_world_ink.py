"""Ink from brush-paper contacts: paper coordinates, threshold, strokes, each sheet's own texture,
the eyes, PNG."""

from __future__ import annotations

import cv2
import mujoco
import numpy as np
import pytest

from shapeshaper.world import layout, reach
from shapeshaper.world.ink import INK_RGB, Ink, InkConfig

# where the presses land, relative to the drawing-area centre (x right, z up), m
TARGET_XZ = np.array([0.03, -0.02])


def _move(room, q, n_steps, ink=None):
    q0 = room.joint_readings()
    for w in np.linspace(0.0, 1.0, n_steps):
        room.command(q0 + w * (q - q0))
        room.step(1)
        if ink is not None:
            ink.on_step(room.data)


def _ik(room, depth_m, xz=TARGET_XZ):
    c = layout.DRAWING_AREA_CENTER_WORLD
    target = c + np.array([xz[0], depth_m, xz[1]])
    sol = reach.solve_tip_ik(room.model, target, q_init=room.q_home, axis_tolerance_rad=np.radians(15))
    assert sol.position_error_m < 1e-3
    return sol.q


def _press(room, ink, depth_m, hold_steps=300):
    _move(room, _ik(room, depth_m), 400, ink)
    for _ in range(hold_steps):
        room.step(1)
        ink.on_step(room.data)


def test_a_press_leaves_ink_at_the_target_in_paper_coordinates(room):
    """A press 5 mm into the paper at a known target: the ink lies within 2 mm of the target
    (paper mm; the tip site is on the brush axis, the ink where the bristle ball touches), within
    0.2 mm of where the simulator's bristle ball touches the moved sheet, at ~1 N."""
    ink = Ink(room.model)
    _press(room, ink, 0.005)
    ink.finish()
    settled = np.concatenate(ink.strokes)[-100:]  # the brush at rest on the paper
    want = 1000.0 * TARGET_XZ  # the drawing-area centre is the sheet's centre
    assert np.linalg.norm(settled.mean(axis=0) - want) < 2.0
    assert np.ptp(settled, axis=0).max() < 0.3
    # independent truth: the ball (radius r) centre is r behind the tip site along the brush
    # axis, and it touches the paper r further along the paper's normal (+y)
    m, d = room.model, room.data
    r = float(m.geom("brush_tip_geom").size[0])
    centre = d.geom("brush_tip_geom").xpos
    touch_world = centre + np.array([0.0, r, 0.0])
    touch_mm = ink.world_to_paper_mm(d, touch_world)
    assert np.linalg.norm(settled[-1] - touch_mm) < 0.2
    # the sheet moved back on the sponge, and the paper frame follows it
    assert float(d.joint("sponge").qpos[0]) > 5e-4
    rest = 1000.0 * (touch_world[[0, 2]] - layout.DRAWING_AREA_CENTER_WORLD[[0, 2]])
    assert np.allclose(touch_mm, rest, atol=1e-3)  # the sponge slides along y only
    f = np.concatenate(ink.strokes_force)[-100:]
    assert 0.5 < f.mean() < 2.0
    back = ink.paper_mm_to_world(d, settled)
    assert np.allclose(back[:, [0, 2]], np.concatenate(ink.strokes_world)[-100:][:, [0, 2]], atol=1e-6)


def test_no_contact_no_ink(room):
    """The tip held 1 cm in front of the paper: no contact, no ink, texture untouched."""
    ink = Ink(room.model)
    before = ink.texture_image()
    _press(room, ink, -0.01)
    ink.finish()
    assert ink.strokes == [] and ink.n_points == 0
    assert ink.paint() == 0
    assert np.array_equal(ink.texture_image(), before)


def test_threshold_is_respected(room):
    """Every recorded point has a force above the threshold; a threshold above the press force
    records nothing for the same press."""
    ink = Ink(room.model, InkConfig(force_threshold_n=0.05))
    _press(room, ink, 0.005)
    ink.finish()
    f_max = max(float(f.max()) for f in ink.strokes_force)
    assert all(np.all(f > 0.05) for f in ink.strokes_force)
    room.reset()
    strict = Ink(room.model, InkConfig(force_threshold_n=f_max + 0.5))
    _press(room, strict, 0.005)
    strict.finish()
    assert strict.n_points == 0


def test_lifting_the_brush_starts_a_new_stroke(room):
    """Press, lift 1 cm, press elsewhere: two strokes, each where its press was."""
    ink = Ink(room.model)
    _press(room, ink, 0.005, hold_steps=100)
    _move(room, _ik(room, -0.01), 200, ink)
    _move(room, _ik(room, 0.005, xz=(-0.03, 0.02)), 300, ink)
    for _ in range(100):
        room.step(1)
        ink.on_step(room.data)
    ink.finish()
    assert len(ink.strokes) == 2
    assert np.linalg.norm(ink.strokes[0][-1] - 1000 * TARGET_XZ) < 1.5
    assert np.linalg.norm(ink.strokes[1][-1] - np.array([-30.0, 20.0])) < 1.5


def test_texture_changes_where_the_ink_is_and_the_eyes_see_it(room):
    """Painting darkens the texels around the ink (brush width) and nothing far away; after the
    upload the left eye's image changes where the true camera projects the ink, and not elsewhere."""
    ink = Ink(room.model)
    _press(room, ink, 0.005)
    ink.finish()
    room.reset()  # the arm back home; the ink stays on the paper
    left0 = room.render_pair()[0]
    tex0 = ink._blank[..., :3]
    tex = ink.texture_image()
    col, row = ink.paper_mm_to_texel(ink.strokes[0][-1])[0]
    dark = np.abs(tex.astype(int) - tex0.astype(int)).sum(-1) > 100
    rr, cc = np.nonzero(dark)
    assert dark[int(round(row)), int(round(col))]
    # darkened texels all within the brush radius (+1 texel of edge) of an ink point
    centres = ink.paper_mm_to_texel(np.concatenate(ink.strokes))
    d = np.min(np.hypot(cc[:, None] - centres[None, :, 0], rr[:, None] - centres[None, :, 1]), axis=1)
    assert d.max() * ink.mm_per_texel[0] < ink.cfg.brush_width_mm / 2 + 0.5
    assert np.allclose(tex[int(round(row)), int(round(col))], INK_RGB, atol=30)
    # before upload the eyes do not see it; after upload they do, at the projected ink point
    assert np.array_equal(room.render_pair()[0], left0)
    ink.upload(room.renderer)
    left1 = room.render_pair()[0]
    changed = np.abs(left1.astype(int) - left0.astype(int)).sum(-1) > 60
    p_world = ink.paper_mm_to_world(room.data, ink.strokes[0][-1:])
    u, v = room.true_camera("left_eye").project(p_world)[0]
    assert changed[int(round(v)), int(round(u))]
    vv, uu = np.nonzero(changed)
    assert np.max(np.hypot(uu - u, vv - v)) < 8.0  # a ~4 mm dot is a few pixels across


def test_clear_restores_a_blank_sheet(room):
    ink = Ink(room.model)
    _press(room, ink, 0.005, hold_steps=50)
    ink.finish()
    assert ink.paint() > 0
    ink.clear()
    assert ink.n_points == 0
    assert np.array_equal(ink.texture_image(), ink._blank[..., :3])


def test_save_png_writes_the_paper(room, tmp_path):
    ink = Ink(room.model)
    _press(room, ink, 0.005, hold_steps=50)
    ink.finish()
    path = ink.save_png(tmp_path / "sub" / "paper.png")
    img = cv2.imread(str(path))
    assert img.shape == (ink.height_tx, ink.width_tx, 3)
    assert np.array_equal(img[..., ::-1], ink.texture_image())
    assert list(tmp_path.joinpath("sub").iterdir()) == [path]  # no temp file left


def test_each_room_paints_its_own_paper():
    """Two rooms from load_model do not share texture memory."""
    from shapeshaper.world.room import DrawingRoom

    a, b = DrawingRoom(), DrawingRoom()
    ia, ib = Ink(a.model), Ink(b.model)
    ia._cur = [(0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)]
    ia.finish()
    assert ia.paint() > 0
    assert np.array_equal(ib.texture_image(), ib._blank[..., :3])


def _model_texture(ink):
    """The model's copy of the paper texture (what renderers upload), RGB."""
    m = ink.model
    adr, n = int(m.tex_adr[ink.tex_id]), ink.width_tx * ink.height_tx * ink.nchannel
    return m.tex_data[adr:adr + n].reshape(ink.height_tx, ink.width_tx, ink.nchannel)[..., :3]


def test_each_sheet_owns_its_texture_and_the_board_shows_the_one_put_there(room):
    """Two sheets of one room: a new sheet neither blanks the other nor the board; the model's
    texture and the eyes' view are of the sheet put on the board last."""
    x = np.linspace(-30.0, 30.0, 61)
    a = Ink(room.model)
    a.add_stroke(np.column_stack([x, np.full_like(x, 20.0)]))
    a.upload(room.renderer)
    left_a = room.render_pair()[0]
    tex_a = a.texture_image()
    b = Ink(room.model)
    assert np.array_equal(b.texture_image(), b._blank[..., :3])  # a fresh sheet
    assert np.array_equal(a.texture_image(), tex_a) and np.array_equal(_model_texture(a), tex_a)
    b.add_stroke(np.column_stack([x, np.full_like(x, -20.0)]))
    assert b.paint() > 0 and np.array_equal(_model_texture(a), tex_a)  # painted on b, not on the board
    b.upload(room.renderer)
    assert np.array_equal(_model_texture(b), b.texture_image()) and np.array_equal(a.texture_image(), tex_a)
    dark_a = tex_a.astype(int).sum(-1) < 3 * 128
    dark_b = b.texture_image().astype(int).sum(-1) < 3 * 128
    assert dark_a.sum() > 0 and dark_b.sum() > 0 and not (dark_a & dark_b).any()
    left_b = room.render_pair()[0]
    assert not np.array_equal(left_b, left_a)
    a.to_model()  # the model's texture alone does not reach the eyes' GL context
    assert np.array_equal(room.render_pair()[0], left_b)
    a.upload(room.renderer)
    assert np.array_equal(room.render_pair()[0], left_a)


@pytest.mark.parametrize("bad", [dict(force_threshold_n=-1.0), dict(brush_width_mm=0.0), dict(break_steps=-1)])
def test_bad_config_is_refused(bad):
    from shapeshaper.errors import InvalidArgumentError

    with pytest.raises(InvalidArgumentError):
        InkConfig(**bad)


def test_contact_point_is_on_the_paper_surface(room):
    """The contact point's depth in the paper frame is the front surface (within the penetration)."""
    ink = Ink(room.model)
    _press(room, ink, 0.005, hold_steps=50)
    _, p = ink.contact(room.data)
    assert p is not None
    g = room.model.geom("paper").id
    local = (p - room.data.geom_xpos[g]) @ room.data.geom_xmat[g].reshape(3, 3)
    assert abs(local[1] + room.model.geom_size[g][1]) < 2e-4
    assert mujoco.mj_name2id(room.model, mujoco.mjtObj.mjOBJ_TEXTURE, "paper_ink") == ink.tex_id
