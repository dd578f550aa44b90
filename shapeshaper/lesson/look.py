"""Looking at its own drawing, from home or leaning in closer (beyond the paper).

After drawing, the robot lifts the brush and moves its arm out of the eyes' view
(:func:`shapeshaper.world.poses.look_pose`). From there it reads its ink either

* from the home posture alone (``LookConfig(closer=False)``), where the eyes were calibrated
  (:func:`shapeshaper.vision.see_ink`, with its plane sweep), or
* **closer** (the default): the head rides on the trunk, so the robot leans and turns its trunk
  (``torso_pitch``, ``torso_roll``, ``torso_yaw``, its position actuators; and the neck in the
  scene variant whose neck moves, :mod:`shapeshaper.world.neck`) toward the drawing.

The closer posture is chosen with the robot's own knowledge only: the region of the paper its
drawing occupies (the plan's pen-down path and the perceived demonstration, grown by a margin for
the line's width), the paper plane it felt, its eyes' learned DLTs for the paper and the forward
kinematics of its own head chain. At a posture, each eye's DLT is the home one carried along the
head's rigid motion (:func:`shapeshaper.vision.gaze.dlt_at_gaze`), after a refit as a
square-pixel, skew-free pinhole over the volume it was learned in
(:func:`shapeshaper.vision.gaze.square_pixel_dlt`: a DLT's two extra parameters absorb errors
that cancel at home and not at another gaze). The posture kept has the worse eye resolving the
most at the region's centre (the smallest geometric mean of mm per pixel along the paper's x and
z), every point of the region inside both images (``margin_px`` to spare) and the head's
collision geoms at least ``clearance_m`` from the paper (:func:`choose_gaze`: a grid, then a
pattern search). The arm keeps its look posture relative to the chest, which carries the eyes too,
so it stays out of their view at every trunk posture.

The home view is taken on the way; at the closer posture the encoders give the head's pose and
the eyes' DLTs there; the four images are read together on the felt paper
(:func:`shapeshaper.vision.ink_view.see_ink_views`, each weighted by its pixels per mm^2 of
paper; ``fuse_home=False``: the closer pair alone), and the trunk returns home.

Bodies other than the left arm (the right arm, both arms, other bodies) look from home.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper.errors import UserError
from shapeshaper.goal import PaperPlane

__all__ = ["LookConfig", "Gaze", "LookResult", "choose_gaze", "drawing_region", "look_at_drawing",
           "DEFAULT_LOOK", "set_default_look", "start_hint_mm"]


@dataclass(frozen=True)
class LookConfig:
    """How the robot looks at its drawing.

    Attributes:
        closer: lean the trunk in toward the drawing (False: the single home view).
        margin_px: the drawing's region must lie this far inside both images, px.
        region_margin_mm: the region is the drawing's bounding box on the paper grown by this, mm
            (the line's width and how far the ink may stray from the plan).
        clearance_m: the head's collision geoms stay at least this far from the paper, m.
        grid: points per trunk joint of the coarse search.
        move_s: duration of the trunk's move to the gaze and back, s.
        hold_s: the gaze is held this long before the eyes look (the trunk settles), s.
        depth_search_mm: the plane sweep's half-range for the closer view
            (:class:`~shapeshaper.vision.InkViewConfig`), mm; 0: the two eyes' ink is fused on the
            felt paper itself. Seen from above at a lean, a sweep's offset along the paper's normal
            moves the ink along the steep rays, ~2 mm up or down the sheet per mm of offset.
        fuse_home: read the ink from both postures' four images together (the home view taken
            on the way, :func:`shapeshaper.vision.ink_view.see_ink_views`), each weighted by its
            pixels per mm^2 on the paper; False: from the closer gaze's two images alone.
    """

    closer: bool = True
    margin_px: float = 8.0
    region_margin_mm: float = 10.0
    clearance_m: float = 0.03
    grid: int = 9
    move_s: float = 1.0
    hold_s: float = 0.3
    depth_search_mm: float = 0.0
    fuse_home: bool = True

    def __post_init__(self) -> None:
        if not (self.margin_px >= 0 and self.region_margin_mm >= 0 and self.clearance_m >= 0):
            raise UserError("look margins and clearance must be >= 0")
        if self.grid < 2 or not (self.move_s > 0 and self.hold_s >= 0):
            raise UserError("look grid must be >= 2 and the move's duration > 0")


DEFAULT_LOOK = LookConfig()
"""The look a lesson uses when it is not given one (:func:`set_default_look`)."""


def set_default_look(cfg: LookConfig) -> None:
    """Make ``cfg`` the look of every later lesson that is not given one (benchmarks compare the
    home view with the closer one through it)."""
    global DEFAULT_LOOK
    if not isinstance(cfg, LookConfig):
        raise UserError("set_default_look takes a LookConfig")
    DEFAULT_LOOK = cfg


@dataclass(frozen=True)
class Gaze:
    """A posture of the eyes and what they resolve there.

    Attributes:
        trunk: the trunk's joint angles (torso pitch, roll, yaw), rad.
        L_left, L_right: the eyes' DLTs at this posture (11,).
        resolution_mm_px: per eye (left, right), mm per pixel along the paper's x and z at the
            region's centre.
        home: whether this is the home posture (where the eyes were calibrated).
        neck: the neck's joint angles from its home bend (pitch, roll, yaw), rad; None: the
            neck does not move (the default robot).
    """

    trunk: np.ndarray
    L_left: np.ndarray
    L_right: np.ndarray
    resolution_mm_px: tuple[tuple[float, float], tuple[float, float]]
    home: bool = False
    neck: np.ndarray | None = None

    def to_json(self) -> dict:
        return {"trunk_rad": [float(v) for v in self.trunk], "home": self.home,
                "neck_rad": None if self.neck is None else [float(v) for v in self.neck],
                "mm_per_px": {"left": {"x": self.resolution_mm_px[0][0], "z": self.resolution_mm_px[0][1]},
                              "right": {"x": self.resolution_mm_px[1][0], "z": self.resolution_mm_px[1][1]}}}


@dataclass(frozen=True, eq=False)
class LookResult:
    """What one look gave: the seen ink, the images, the gaze it was seen from."""

    seen: object
    left: np.ndarray
    right: np.ndarray
    gaze: Gaze


def drawing_region(plane: PaperPlane, strokes_world, margin_mm: float) -> np.ndarray:
    """A 3 x 3 grid of points (9, 3) on ``plane`` spanning the bounding box (in the plane's
    in-plane axes) of the points of ``strokes_world`` grown by ``margin_mm``, world m."""
    pts = np.vstack([np.asarray(s, float).reshape(-1, 3) for s in strokes_world if len(s)])
    mm = plane.to_mm(pts)
    lo, hi = mm.min(axis=0) - margin_mm, mm.max(axis=0) + margin_mm
    e1, e2 = plane.basis()
    out = [plane.point + (a * e1 + b * e2) / 1000.0
           for a in np.linspace(lo[0], hi[0], 3) for b in np.linspace(lo[1], hi[1], 3)]
    return np.array(out)


def _score_gaze(model, q_look, x, L_home, T_home, plane, region, size, cfg: LookConfig):
    """(worse eye's mm/px geometric mean, DLTs, resolutions) of a posture ``x`` (the trunk's 3
    angles, then the neck's 3 when it moves), or None when the region leaves a view or the head
    comes too near the paper."""
    from shapeshaper.vision.gaze import dlts_at_gaze, in_view, resolution_on_plane
    from shapeshaper.world.gaze import head_clearance, head_pose_world, with_trunk

    q = with_trunk(model, q_look, x[:3])
    neck = x[3:] if len(x) > 3 else None
    if head_clearance(model, q, plane.point, plane.normal, neck) < cfg.clearance_m:
        return None
    T = head_pose_world(model, q, neck)
    Ls = dlts_at_gaze(L_home, T_home, T)
    if not all(in_view(L, region, size[0], size[1], cfg.margin_px).all() for L in Ls):
        return None
    centre = region[len(region) // 2]
    res = [resolution_on_plane(L, plane, centre) for L in Ls]
    return max(float(np.sqrt(r[0] * r[1])) for r in res), Ls, res


def choose_gaze(model, L_left, L_right, plane: PaperPlane, region_world: np.ndarray, q_look: np.ndarray,
                size: tuple[int, int], cfg: LookConfig = LookConfig()) -> Gaze:
    """The posture (trunk, and neck when it moves) from which both eyes see ``region_world``
    (N, 3) best (module docstring), with the arm at ``q_look``; the home posture when none is
    better. ``size``: image (width, height), px.

    Search: a grid over the joints' ranges (trunk only: ``cfg.grid`` points per joint; with the
    neck: that grid with the neck at its home bend, and ``cfg.grid - 3`` points over the trunk's
    pitch and yaw and the neck's pitch and yaw, the rolls at home), then a pattern search over
    every joint from the best (steps halved 5 times)."""
    from shapeshaper.world.bodies import body_info
    from shapeshaper.world.gaze import head_pose_world, trunk_index
    from shapeshaper.world.model import joint_addresses
    from shapeshaper.world.neck import NECK_JOINTS, has_neck

    ti = trunk_index(model)
    q_home = model.key_qpos[model.key("home").id]
    adr = joint_addresses(model, body_info(model).joints)
    q_home_driven = q_home[adr.qpos_adr]
    ids = list(adr.ids[ti])
    neck = has_neck(model)
    if neck:
        ids += [model.joint(n).id for n in NECK_JOINTS]
    lo, hi = model.jnt_range[ids, 0], model.jnt_range[ids, 1]
    T_home = head_pose_world(model, q_home_driven)
    L_home = (np.asarray(L_left, float), np.asarray(L_right, float))
    x_home = np.concatenate([q_home_driven[ti], np.zeros(3) if neck else np.zeros(0)])

    def evaluate(x):
        return _score_gaze(model, q_look, x, L_home, T_home, plane, region_world, size, cfg)

    best = evaluate(x_home)
    best_x, is_home = x_home.copy(), True
    if neck:  # trunk pitch, trunk yaw, neck pitch, neck yaw; the rolls at home
        free = [0, 2, 3, 5]
        n = max(2, cfg.grid - 3)
    else:
        free = list(range(len(ids)))
        n = cfg.grid
    grids = [[np.linspace(lo[j], hi[j], n) if j in free else np.array([x_home[j]]) for j in range(len(ids))]]
    if neck:  # and the trunk alone, the neck at its home bend
        grids.append([np.linspace(lo[j], hi[j], cfg.grid) if j < 3 else np.array([0.0]) for j in range(len(ids))])
    for axes in grids:
        for x in np.array(np.meshgrid(*axes, indexing="ij")).reshape(len(ids), -1).T:
            r = evaluate(x)
            if r is not None and (best is None or r[0] < best[0]):
                best, best_x, is_home = r, x.copy(), False
    step = (hi - lo) / (n - 1) / 2.0
    for _ in range(5):  # pattern search: a step along each joint either way while it improves
        improved = True
        while improved and best is not None:
            improved = False
            for j in range(len(ids)):
                for sgn in (-1.0, 1.0):
                    x = best_x.copy()
                    x[j] = np.clip(x[j] + sgn * step[j], lo[j], hi[j])
                    r = evaluate(x)
                    if r is not None and r[0] < best[0] - 1e-9:
                        best, best_x, is_home, improved = r, x, False, True
        step = step / 2.0
    if best is None:  # the region is not in view even from home: look from home all the same
        from shapeshaper.vision.gaze import resolution_on_plane

        res = [resolution_on_plane(L, plane, region_world[len(region_world) // 2]) for L in L_home]
        return Gaze(x_home[:3].copy(), L_home[0], L_home[1], (res[0], res[1]), home=True)
    _, Ls, res = best
    return Gaze(best_x[:3], Ls[0], Ls[1], (res[0], res[1]), home=is_home,
                neck=best_x[3:].copy() if neck else None)


def _is_dlt(L) -> bool:
    try:
        a = np.asarray(L, float)
    except (TypeError, ValueError):
        return False
    return a.shape == (11,) and bool(np.all(np.isfinite(a)))


def start_hint_mm(paper: PaperPlane, origin_world, cmg, program=None) -> tuple[float, float] | None:
    """Where the robot began its drawing, in the mm frame of an ink view centred at
    ``origin_world`` on ``paper``: its motor program's first pen-down point (what its internal
    model planned), else the start of the perceived demonstration. The ink has no time: this is
    what orients and orders the strokes the eyes read, as a writer knows where they began."""
    start = None
    if program is not None and np.any(program.pen_down):
        start = np.asarray(program.p_tip_world)[int(np.argmax(np.asarray(program.pen_down, bool)))]
    else:
        first = [s for s in cmg.strokes_world if len(s)]
        start = np.asarray(first[0])[0] if first else None
    if start is None:
        return None
    d = (paper.to_mm(start) - paper.to_mm(np.asarray(origin_world, float)))[0]
    return float(d[0]), float(d[1])


def look_at_drawing(room, ink, calib, cmg, program=None, cfg: LookConfig | None = None) -> LookResult:
    """Lift, move the arm out of sight, look at the paper (from home or closer: module
    docstring), see the ink; the trunk ends at home, the arm in its look posture."""
    from shapeshaper.lesson.calibrate import felt_paper_plane, paper_dlt, square_pixel_paper_dlt
    from shapeshaper.vision.gaze import dlt_at_gaze, resolution_on_plane
    from shapeshaper.vision.ink_view import InkViewConfig, see_ink, see_ink_views
    from shapeshaper.world.execute import execute
    from shapeshaper.world.gaze import head_pose_world, trunk_index, with_trunk
    from shapeshaper.world.neck import NeckMove, neck_readings
    from shapeshaper.world.poses import lift_pose, look_pose

    cfg = DEFAULT_LOOK if cfg is None else cfg
    q = room.joint_readings()
    lift = lift_pose(room.model, q, normal_world=cmg.plane.normal)  # off the paper as perceived
    look = look_pose(room.model)
    # what lies on the paper is read with the eyes' DLTs for the paper, on the paper as the brush
    # felt it while calibrating (if the board has not moved since), else as the eyes perceived it
    L_left, L_right = paper_dlt(calib)
    paper = felt_paper_plane(calib, cmg.plane) or cmg.plane
    origin = np.array(room.body.area_center_world)
    strokes = [s for s in cmg.strokes_world if len(s)]
    if program is not None and np.any(program.pen_down):
        strokes.append(np.asarray(program.p_tip_world)[np.asarray(program.pen_down, bool)])
    region = drawing_region(paper, strokes, cfg.region_margin_mm) if strokes else np.array([paper.point])
    centre = region[len(region) // 2]
    gaze = None
    if cfg.closer and room.body.name == "left":
        # the eyes as square-pixel pinholes agreeing with their DLTs where these were learned
        L_left, L_right = square_pixel_paper_dlt(calib, paper)
        size = (room.renderer.width, room.renderer.height)
        gaze = choose_gaze(room.model, L_left, L_right, paper, region, look, size, cfg)
    if gaze is None or gaze.home:
        L_left, L_right = paper_dlt(calib)
        execute(room, np.vstack([q, lift, look]), np.array([0.0, 0.4, 1.4]), hold_s=0.2, paper=cmg.plane)
        nan = (float("nan"), float("nan"))
        res = [resolution_on_plane(L, paper, centre) if _is_dlt(L) else nan for L in (L_left, L_right)]
        trunk = room.joint_readings()[trunk_index(room.model)] if room.body.trunk_joints else np.zeros(0)
        gaze = Gaze(trunk, L_left, L_right, (res[0], res[1]), home=True)
        ink.upload(room.renderer)
        left, right = room.render_pair()
        seen = see_ink(left, right, L_left, L_right, InkViewConfig(), plane=paper, origin_world=origin,
                       start_hint_mm=start_hint_mm(paper, origin, cmg, program))
        return LookResult(seen, left, right, gaze)
    L_home = paper_dlt(calib)
    execute(room, np.vstack([q, lift, look]), np.array([0.0, 0.4, 1.4]), hold_s=0.2, paper=cmg.plane)
    ink.upload(room.renderer)
    home_left, home_right = room.render_pair()
    q_gaze = with_trunk(room.model, look, gaze.trunk)
    neck_move = None if gaze.neck is None else NeckMove(room, gaze.neck, cfg.move_s)
    execute(room, np.vstack([room.joint_readings(), q_gaze]), np.array([0.0, cfg.move_s]), hold_s=cfg.hold_s,
            on_step=neck_move)
    # the eyes' DLTs where the encoders say the trunk (and neck) are: the robot's own head chain
    T_home = head_pose_world(room.model, room.q_home)
    T_gaze = head_pose_world(room.model, room.joint_readings(), None if gaze.neck is None else neck_readings(room))
    L_gl, L_gr = dlt_at_gaze(L_left, T_home, T_gaze), dlt_at_gaze(L_right, T_home, T_gaze)
    left, right = room.render_pair()
    # the region both eyes see from here (the drawing's, with its margin), no farther
    half = 0.5 * np.ptp(paper.to_mm(region), axis=0) + 2.0
    hint = start_hint_mm(paper, centre, cmg, program)
    view = InkViewConfig(half_extent_mm=(float(half[0]), float(half[1])), depth_search_mm=cfg.depth_search_mm)
    if cfg.fuse_home:  # both gazes' four images, each weighted by its pixels per mm^2 of paper
        Ls = [L_home[0], L_home[1], L_gl, L_gr]
        w = [1.0 / float(np.prod(resolution_on_plane(L, paper, centre))) for L in Ls]
        seen = see_ink_views([home_left, home_right, left, right], Ls, view, weights=w, plane=paper,
                             origin_world=centre, start_hint_mm=hint)
    else:
        seen = see_ink(left, right, L_gl, L_gr, view, plane=paper, origin_world=centre, start_hint_mm=hint)
    neck_back = None if gaze.neck is None else NeckMove(room, np.zeros(3), cfg.move_s)
    execute(room, np.vstack([room.joint_readings(), look]), np.array([0.0, cfg.move_s]), hold_s=0.1,
            on_step=neck_back)
    res = [resolution_on_plane(L, paper, centre) for L in (L_gl, L_gr)]
    return LookResult(seen, left, right, Gaze(gaze.trunk, L_gl, L_gr, (res[0], res[1]), home=False,
                                              neck=gaze.neck))
