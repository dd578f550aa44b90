"""What a lesson recording holds: its application id, timelines, entity paths and layout.

**Timelines**

- ``lesson_time`` (duration, s): the whole lesson on one clock, stage after stage in the order
  logged (babbling :data:`BABBLE_STEP_S` per view, the demonstration in real time,
  :data:`MENTAL_STEP_S` per mental simulation, the drawing in physics time; :data:`STAGE_GAP_S`
  between stages): play it from the teacher's first frame to the last drop of ink.
- ``babble_pose`` (sequence): the calibration views of the arm's babbling.
- ``demo_frame`` (sequence): the teacher's demonstration, one step per camera frame (30 fps).
- ``mental_sim`` (sequence): one step per mental simulation logged.
- ``mental_time`` (duration; 1 s = 1 TBG time unit): samples inside one mental simulation.
- ``physics_time`` (duration, s): the simulator's clock while the robot draws.

**Entities** (world frame = the paper's egocentric frame, metres; see :data:`ENTITIES`)

- ``world/bodies/<body>``: each body's pose (``rr.Transform3D`` from ``xpos``/``xquat``), with its
  visual geoms as static children ``world/bodies/<body>/<geom>`` (robot meshes as ``rr.Mesh3D``
  from ``model.mesh_vert``/``mesh_face``; boxes, capsules, spheres, cylinders of the room).
- ``world/eyes/<eye>``: camera pose + pinhole (MuJoCo cameras look along -z, y up: RUB);
  ``.../image`` (JPEG), ``.../pen`` (the tracked marker), ``.../strokes`` (pen-down strokes),
  ``.../avp`` (the eye's AVP, labelled critical points), ``.../calibration`` (babbling views).
- ``world/teacher/pen`` (the marker as reconstructed by the learned stereo DLT),
  ``world/teacher/pen_true`` (simulator truth, for evaluation).
- ``world/cmg/points`` (labelled CPs), ``world/cmg/strokes``, ``world/cmg/normal``.
- ``world/mental/virtual``, ``world/mental/predicted``, ``world/mental/targets`` per mental sim;
  ``scores/mental`` and ``scores/best_mental``; ``mental/sim_<i>/joints/<J>`` and
  ``mental/sim_<i>/tbg/cp<k>`` over ``mental_time`` for simulations that stored them.
- ``world/brush/tip``, ``world/ink/strokes``, ``paper/ink`` and ``paper/cmg`` (texels of the paper),
  ``robot/joints/<J>``, ``robot/q_ref/<J>``, ``robot/contact_force``, during execution;
  ``paper/texture`` at the end.
- ``summary`` (markdown) and ``scores/final/<name>``.

Pixel convention: shapeshaper puts pixel (i, j)'s centre at (i, j); rerun at (i + 0.5, j + 0.5).
2-D points and the principal point are shifted by half a pixel when logged (:func:`rerun_px`).
"""

from __future__ import annotations

import numpy as np
import rerun.blueprint as rrb

__all__ = [
    "APPLICATION_ID",
    "TIMELINES",
    "ENTITIES",
    "EYE_NAMES",
    "STAGE_GAP_S",
    "BABBLE_STEP_S",
    "MENTAL_STEP_S",
    "default_blueprint",
    "rerun_px",
]

APPLICATION_ID = "shapeshaper"
"""rerun application id of every shapeshaper recording."""

TIMELINES = ("lesson_time", "babble_pose", "demo_frame", "mental_sim", "mental_time", "physics_time")
"""The timelines of a lesson recording."""

ENTITIES = {
    "scene": ("world/bodies", "world/eyes/left_eye", "world/eyes/right_eye"),
    "calibration": ("world/calibration/marker_model", "world/eyes/left_eye/calibration",
                    "world/eyes/right_eye/calibration"),
    "demonstration": ("world/eyes/left_eye/image", "world/eyes/right_eye/image", "world/eyes/left_eye/pen",
                      "world/eyes/right_eye/pen", "world/eyes/left_eye/avp", "world/eyes/right_eye/avp",
                      "world/teacher/pen", "world/cmg/points", "world/cmg/strokes"),
    "mental": ("world/mental/virtual", "world/mental/predicted", "scores/mental"),
    "execution": ("world/brush/tip", "world/ink/strokes", "paper/ink", "robot/contact_force"),
    "final": ("summary",),
}
"""Entity paths each stage logs (prefixes; per-body, per-joint and per-simulation children too)."""

EYE_NAMES = ("left_eye", "right_eye")
"""The robot's two cameras (MuJoCo camera names, also their entity names under ``world/eyes``)."""

STAGE_GAP_S = 0.5
"""Gap between two stages on ``lesson_time``, s."""
BABBLE_STEP_S = 0.1
"""``lesson_time`` per babbling view, s."""
MENTAL_STEP_S = 0.25
"""``lesson_time`` per mental simulation, s (imagination is shown compressed)."""


def rerun_px(uv) -> np.ndarray:
    """shapeshaper pixel coordinates (N, 2) (centre of pixel i at i) -> rerun's (centre at i + 0.5)."""
    return np.asarray(uv, float).reshape(-1, 2) + 0.5


def default_blueprint() -> rrb.Blueprint:
    """The layout: the 3-D world on the left; both eyes, scores and joint angles on the right."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="world", origin="world"),
            rrb.Vertical(
                rrb.Horizontal(
                    rrb.Spatial2DView(name="left eye", origin="world/eyes/left_eye"),
                    rrb.Spatial2DView(name="right eye", origin="world/eyes/right_eye"),
                ),
                rrb.Tabs(
                    rrb.TimeSeriesView(name="scores", origin="scores"),
                    rrb.TimeSeriesView(name="joints (drawing)", origin="robot/joints"),
                    rrb.TimeSeriesView(name="mental joints & TBGs", origin="mental"),
                    rrb.Spatial2DView(name="paper", origin="paper"),
                    rrb.TextDocumentView(name="summary", origin="summary"),
                ),
                row_shares=[1, 1],
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(state="expanded", timeline="lesson_time"),
        collapse_panels=False,
    )
