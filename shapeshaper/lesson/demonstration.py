"""The teacher's demonstration as the robot's eyes recorded it.

Paper Sect. 3. The teacher's pen, a green ball of radius :data:`PEN_MARKER_RADIUS_M` at its tip,
moves over the drawing area with human-like timing (:func:`shapeshaper.shapes.timing.demonstrate`)
while the robot holds its home pose and both eyes render every frame at 30 fps.

At the home pose the brush hangs 2-3 cm in front of the paper and can hide the teacher's marker
where a stroke passes just behind it. :func:`watch` is how the robot watches: when its eyes lost
the pen on the paper for longer than perception can bridge (the observation says so in its
``notes``), it moves its arm out of its eyes' view of the drawing area
(:func:`shapeshaper.world.poses.look_pose`, the pose it also looks at its own drawing from; trunk
and head at home, where the eyes were calibrated) and asks the teacher to draw again. What the robot
makes of the frames is :func:`shapeshaper.lesson.observe.observe` (and
:func:`shapeshaper.lesson.observe.watch` watches again when the arm hid the pen).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.shapes.placement import DrawingArea, Placement, place
from shapeshaper.shapes.timing import PenTimeline, demonstrate

__all__ = ["PEN_MARKER_RADIUS_M", "Demonstration", "drawing_area", "record_demonstration"]

PEN_MARKER_RADIUS_M = 0.007
"""Radius of the green ball at the teacher's pen tip: its centre is this far off the paper, m."""


def drawing_area(model=None) -> DrawingArea:
    """The scene's drawing area: where site ``drawing_area`` of ``model`` is at the home keyframe
    (the teacher draws on the board where it truly stands; None: the nominal scene's area)."""
    from shapeshaper.world import layout

    c, h = layout.DRAWING_AREA_CENTER_WORLD, layout.DRAWING_AREA_HALF_M
    tilt = 0.0
    if model is not None:
        import mujoco

        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        mujoco.mj_kinematics(model, data)
        site = data.site("drawing_area")
        c = site.xpos.copy()
        h = model.site_size[site.id][[0, 2]].copy()
        n = site.xmat.reshape(3, 3)[:, 1]  # the sheet's +y: into the board
        tilt = float(np.arctan2(-n[2], n[1]))
    return DrawingArea(center_m=(float(c[0]), float(c[2])), half_extents_m=(float(h[0]), float(h[1])),
                       y_m=float(c[1]), tilt_rad=tilt)


@dataclass(frozen=True)
class Demonstration:
    """What the eyes recorded while the teacher drew.

    Attributes:
        name: the shape's name.
        placement: where on the paper the shape was drawn (trace mm -> world m).
        timeline: the pen's timing (the teacher's side; evaluation only beyond ``rate_hz``).
        frames_left, frames_right: (N, 240, 320, 3) uint8 RGB images.
        p_pen_world_true: (N, 3) the pen tip, m (simulator truth, evaluation only).
        seconds: wall time to render, s.
    """

    name: str
    placement: Placement
    timeline: PenTimeline
    frames_left: np.ndarray
    frames_right: np.ndarray
    p_pen_world_true: np.ndarray
    seconds: float = 0.0

    @property
    def n_frames(self) -> int:
        return len(self.frames_left)

    @property
    def rate_hz(self) -> float:
        return self.timeline.rate_hz


def record_demonstration(room, shape, *, scale: float | None = None, size_mm: float | None = None,
                         rate_hz: float = config.DEMO_FPS, arm_out_of_view: bool = False,
                         posture: np.ndarray | None = None) -> Demonstration:
    """The teacher draws ``shape`` (a :class:`~shapeshaper.shapes.library.Shape`) in ``room``, at
    ``scale`` (default 1) or at ``size_mm`` (the drawing's longest side, mm; not both), placed by
    :func:`~shapeshaper.shapes.placement.place`.

    The robot holds its home pose (its eyes still; with ``arm_out_of_view`` the arm at the look
    pose, trunk at home), or ``posture`` (the driven joints, rad: e.g. the trunk leaned in,
    :func:`~shapeshaper.world.gaze.with_trunk`), and both eyes render every frame.
    """
    from shapeshaper.world.poses import look_pose

    if arm_out_of_view and posture is not None:
        raise InvalidArgumentError("give arm_out_of_view or a posture, not both")

    t0 = time.perf_counter()
    placement = place(shape.trace, drawing_area(room.model), scale, size_mm=size_mm)
    timeline = demonstrate(shape.trace, rate_hz=rate_hz)
    p = timeline.p_world(placement)
    room.reset()
    q_watch = look_pose(room.model) if arm_out_of_view else posture
    if q_watch is not None:  # held there: no physics runs while the teacher draws
        room.hold(q_watch)
    n = len(p)
    left = np.empty((n, room.renderer.height, room.renderer.width, 3), np.uint8)
    right = np.empty_like(left)
    for i in range(n):
        room.set_pen(p[i])
        left[i], right[i] = room.render_pair()
    room.set_pen(None)
    return Demonstration(shape.name, placement, timeline, left, right, p, time.perf_counter() - t0)
