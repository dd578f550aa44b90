"""Watching the teacher: demonstration → both eyes' tracks → AVPs → the Concrete Motor Goal.

Paper Sect. 3 and 4.1. Both eyes filmed the teacher's pen at 30 fps
(:func:`shapeshaper.lesson.demonstration.record_demonstration`); from then on the robot has only
the pixels:

1. **Tracking** — the green marker in each eye, sub-pixel centroids U(t), V(t), lost frames flagged.
2. **Pen on paper** — the marker is reconstructed in 3-D with the learned DLT (Eq. A.4). The paper
   plane is estimated from the reconstruction: the board stands in front of the robot (prior:
   its normal is the robot's forward axis), so the frames farthest along that axis are the pen
   touching it; a plane is fitted to them (its normal re-estimated when the points spread in 2-D,
   kept at the prior for a line or a dot) and frames within ``down_tol_m`` of it are *pen down*.
   The drawn point is the marker centre moved onto the paper by the marker's radius along the
   plane normal (the pen is a known tool). Strokes are the pen-down runs.
3. **AVP** — catastrophe-theory analysis (:func:`shapeshaper.ct.analyze`) of each eye's strokes in
   pixels; both eyes should agree.
4. **CMG** — the two eyes see the same pen at the same instants, so each frame of a stroke is
   triangulated (Eq. A.4) and projected onto the paper plane; the critical points of these
   rectified strokes, in mm on the paper, are the CMG (types and positions), put back in the
   world frame. This goes beyond the paper, which triangulated each eye's CPs: an eye sees the
   board in perspective, which moves a bump's extremum along a flat curve and can merge two close
   bumps into a wiggle in one eye and not the other; the rectified view has neither problem. The
   eyes' own AVPs are kept and compared; when both eyes agree with each other and not with the
   rectified view (its noise where an eye lost the pen), the eyes' types are kept. The CMG
   (:class:`shapeshaper.goal.MotorGoal`) carries the task details of the paper: body chain, tool,
   scale, joint limits.

The simulator's truth is kept beside (``*_true``) for evaluation only.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from shapeshaper.ct import ShapeGraph, analyze
from shapeshaper.errors import UserError
from shapeshaper.goal import DOT_MM, MotorGoal, MotorGoalPoint, PaperPlane, dot_if_tiny
from shapeshaper.lesson.demonstration import PEN_MARKER_RADIUS_M, Demonstration, record_demonstration
from shapeshaper.masks import runs
from shapeshaper.vision.calib_io import StereoCalibration
from shapeshaper.vision.dlt import back_project_to_plane, project, reconstruct
from shapeshaper.vision.tracking import GREEN_PEN, Track, track

__all__ = ["RELIABLE_AREA_FRAC", "MAX_BRIDGE_FRAMES", "SMOOTH_FRAMES", "LIFT_TRIM_M", "PLANE_SEED_M", "Observation",
           "observe", "watch", "smooth_in_time"]

RELIABLE_AREA_FRAC = 0.7
"""A marker blob smaller than this fraction of the track's median is half hidden: not trusted."""
MAX_BRIDGE_FRAMES = 12
"""Frames an eye may miss inside a pen-down stretch and still be bridged (0.4 s at 30 fps)."""
SMOOTH_FRAMES = 1.0
"""The perceived pen track is smoothed over time by a Gaussian of this many frames
(:func:`smooth_in_time`)."""
LIFT_TRIM_M = 0.001
"""At a stroke's ends, frames already this far off the paper are the pen landing or leaving, m."""


@dataclass(frozen=True)
class Observation:
    """Everything the robot perceived of one demonstration.

    Attributes:
        track_left, track_right: the green marker in each eye.
        marker_world: (N, 3) the marker reconstructed in 3-D where both eyes saw it (else the
            nearest such frame's value), m.
        seen: (N,) bool, both eyes saw the marker.
        pen_down: (N,) bool, the pen was judged on the paper.
        strokes_left, strokes_right: each eye's pen-down strokes, px.
        stroke_frames: the (start, stop) frame range of each stroke.
        avp_left, avp_right: each eye's AVP (px, v down).
        cmg: the Concrete Motor Goal.
        seconds: wall time of the perception, s.
        notes: what the robot could not see well and what it did about it (e.g. an eye that lost
            the pen for longer than can be bridged while it was on the paper).
        pen_lost_on_paper: an eye lost the pen on the paper for longer than can be bridged (a
            stroke may be split there: :func:`watch` watches again).
    """

    track_left: Track
    track_right: Track
    marker_world: np.ndarray
    seen: np.ndarray
    pen_down: np.ndarray
    strokes_left: tuple[np.ndarray, ...]
    strokes_right: tuple[np.ndarray, ...]
    stroke_frames: tuple[tuple[int, int], ...]
    avp_left: ShapeGraph
    avp_right: ShapeGraph
    cmg: MotorGoal
    seconds: float = 0.0
    notes: tuple[str, ...] = ()
    pen_lost_on_paper: bool = False

    @property
    def eyes_agree(self) -> bool:
        """Both eyes' AVPs have the same critical point types in the same order."""
        return self.avp_left.types == self.avp_right.types


PLANE_SEED_M = 0.012
"""First guess of the pen on the paper: frames within this of the farthest ones (the pen lifts 3 cm), m."""


def _estimate_plane(p: np.ndarray, *, down_tol_m: float, prior_normal=(0.0, 1.0, 0.0)) -> PaperPlane:
    """The plane the pen-down marker centres lie on (robust to the lifted frames).

    The board is in front of the robot (prior normal: its forward axis); the frames farthest along
    it are the pen on the paper. A plane is fitted to them (its normal re-estimated when they
    spread in 2-D, kept at the prior for a line or a dot) and the selection narrowed around it.
    """
    n0 = np.asarray(prior_normal, float)
    n0 = n0 / np.linalg.norm(n0)
    depth = p @ n0
    far = depth > np.percentile(depth, 95) - PLANE_SEED_M
    normal, c = n0, p[far].mean(axis=0)
    for tol in (0.008, 0.005, down_tol_m, down_tol_m):
        pts = p[far]
        if len(pts) < 2:
            break
        c = pts.mean(axis=0)
        _, sv, vt = np.linalg.svd(pts - c, full_matrices=False)
        if len(pts) >= 6 and sv[1] > 0.2 * sv[0] and sv[1] > 0.003 * np.sqrt(len(pts)):
            cand = vt[2] if vt[2] @ n0 > 0 else -vt[2]
            if cand @ n0 > np.cos(np.radians(30.0)):  # a board, not a wall beside the robot
                normal = cand
        c = c + float(np.median((pts - c) @ normal)) * normal
        far = (p - c) @ normal > -tol
    return PaperPlane(c, normal)


def observe(demo: Demonstration, calib: StereoCalibration, *, down_tol_m: float = 0.0025,
            robot_model=None) -> Observation:
    """Perceive a demonstration with a learned calibration; returns AVPs and the CMG.

    Faults (the paper's "pathological conditions"): frames where one eye lost the pen (or saw it
    half hidden) inside a pen-down stretch of at most :data:`MAX_BRIDGE_FRAMES` are bridged with
    the other eye: its ray is intersected with the paper plane estimated from the stereo frames,
    and the point is projected back into the eye that missed it. A longer gap is taken as the
    pen lifted and said in ``notes``. An eye that saw nothing is refused: one eye cannot tell
    when the pen touches the paper (the pen lifts toward the robot, along the eye's line of
    sight), so the robot does not guess.

    Raises:
        UserError: an eye (naming it) or both never saw the pen, or the pen was never on the paper.
    """
    t0 = time.perf_counter()
    tl, tr = track(demo.frames_left, GREEN_PEN), track(demo.frames_right, GREEN_PEN)
    rel_l, rel_r = _reliable(tl), _reliable(tr)
    n = len(tl)
    seen = rel_l & rel_r
    if rel_l.sum() < 2 and rel_r.sum() < 2:
        raise UserError(f"neither eye saw the teacher's pen (left {int(rel_l.sum())}, right {int(rel_r.sum())} of "
                        f"{n} frames): cannot observe the demonstration")
    for eye, rel, other, rel_o in (("left", rel_l, "right", rel_r), ("right", rel_r, "left", rel_l)):
        if seen.sum() < 2 and rel.sum() < rel_o.sum():
            raise UserError(f"the {eye} eye saw the teacher's pen in only {int(rel.sum())} of {n} frames (the {other} "
                            f"eye in {int(rel_o.sum())}): with one eye the robot cannot tell when the pen touches the "
                            f"paper (it lifts along that eye's line of sight), so it does not guess; clear the {eye} "
                            "eye's view and show the shape again")
    if seen.sum() < 2:
        raise UserError("the teacher's pen was not seen by both eyes at the same time: "
                        "cannot observe the demonstration")
    frames_all = np.arange(n)
    marker = np.zeros((n, 3))
    marker[seen] = reconstruct(calib.left, calib.right, tl.uv[seen], tr.uv[seen])
    for c in range(3):  # frames an eye missed (or saw half hidden): interpolated in time
        marker[~seen, c] = np.interp(frames_all[~seen], frames_all[seen], marker[seen, c])
    plane_marker = _estimate_plane(marker[seen], down_tol_m=down_tol_m)
    notes = []
    dist = plane_marker.distance(marker)
    down = (dist > -down_tol_m) & seen
    # bridge frames an eye missed inside a pen-down stretch (a short occlusion, e.g. by the hand)
    down_b = down.copy()
    pen_lost = False
    for a, b in runs(~seen):
        if a > 0 and b < n and down[a - 1] and down[b]:
            if b - a <= MAX_BRIDGE_FRAMES:
                down_b[a:b] = True
            else:
                lost = [e for e, r in (("left", rel_l), ("right", rel_r)) if not r[a:b].all()]
                who = "both eyes" if len(lost) == 2 else f"the {lost[0]} eye" if lost else "an eye"
                pen_lost = True
                notes.append(f"{who} lost the pen for {b - a} frames ({(b - a) / demo.rate_hz:.2f} s, frames "
                             f"{a}-{b - 1}) while it was on the paper: longer than can be bridged, taken as the pen "
                             "lifted")
    # bridged frames one eye saw: its ray meets the marker's plane (not a chord in time), and the
    # eye that missed the pen gets that point's projection
    uv_l, uv_r = _interp_unreliable(tl.uv, rel_l), _interp_unreliable(tr.uv, rel_r)
    mono = down_b & ~seen
    for L, rel, L_o, uv_o in ((calib.left, rel_l, calib.right, uv_r), (calib.right, rel_r, calib.left, uv_l)):
        m = mono & rel
        if m.any():
            marker[m] = back_project_to_plane(L, (tl if L is calib.left else tr).uv[m], plane_marker.point,
                                             plane_marker.normal)
            uv_o[m] = project(L_o, marker[m])
    paper = PaperPlane(plane_marker.point + PEN_MARKER_RADIUS_M * plane_marker.normal, plane_marker.normal)
    frames = []
    for a, b in runs(down_b):  # trim the pen landing / leaving (moving along the normal, not the paper)
        if b - a < 2:
            continue
        while b - a > 2 and dist[a] < -LIFT_TRIM_M:
            a += 1
        while b - a > 2 and dist[b - 1] < -LIFT_TRIM_M:
            b -= 1
        frames.append((int(a), int(b)))
    if not frames:
        raise UserError("the teacher's pen was never seen on the paper")
    strokes_l = [uv_l[a:b] for a, b in frames]
    strokes_r = [uv_r[a:b] for a, b in frames]
    # a stroke the stereo reconstruction finds dot-sized on the paper is a dot in each eye too
    # (an eye alone cannot tell a dab from a tiny shape: shape analysis is scale-free)
    for k, (a, b) in enumerate(frames):
        if np.hypot(*np.ptp(paper.to_mm(_onto_paper(marker[a:b], paper)), axis=0)) < DOT_MM:
            strokes_l[k] = np.repeat(strokes_l[k].mean(axis=0, keepdims=True), len(strokes_l[k]), axis=0)
            strokes_r[k] = np.repeat(strokes_r[k].mean(axis=0, keepdims=True), len(strokes_r[k]), axis=0)
    avp_l = analyze(strokes_l, y_up=False, units="px")
    avp_r = analyze(strokes_r, y_up=False, units="px")
    strokes_world = tuple(_onto_paper(smooth_in_time(marker[a:b], SMOOTH_FRAMES), paper) for a, b in frames)
    avp_paper = analyze([dot_if_tiny(paper.to_mm(sw)) for sw in strokes_world], y_up=True, units="mm")
    e = paper.basis()
    cps = [MotorGoalPoint(cp.type, paper.point + (np.asarray(cp.pos, float) / 1000.0) @ e, cp.stroke,
                          frames[cp.stroke][0] + int(cp.index), cp.orientation) for cp in avp_paper.points]
    if (avp_l.types == avp_r.types and avp_l.types != avp_paper.types and "D" not in avp_paper.types
            and not _cusps_foreshortened(avp_l.types, avp_paper.types)):
        # both eyes agree and the rectified view does not (noise where an eye lost the pen): the
        # eyes' CPs are kept, each placed where the pen was, on the paper, at that instant
        cps = _eyes_cps(avp_l, avp_paper, frames, marker, paper)
    limits = None
    if robot_model is not None:
        from shapeshaper.world.model import joint_addresses

        limits = robot_model.jnt_range[joint_addresses(robot_model).ids].copy()
    cmg = MotorGoal(tuple(cps), strokes_world, paper, scale=1.0, joint_limits=limits)
    return Observation(tl, tr, marker, seen, down_b, tuple(strokes_l), tuple(strokes_r), tuple(frames), avp_l,
                       avp_r, cmg, time.perf_counter() - t0, tuple(notes), pen_lost)


def _cusps_foreshortened(eye_types: tuple[str, ...], paper_types: tuple[str, ...]) -> bool:
    """True when the rectified view differs from the eyes only by cusps (C) the eyes see as bumps
    (B): an eye looks down at the board, so it foreshortens the paper's vertical and widens the
    angle at a corner; where the pen stops and turns, only the rectified view measures the turn."""
    return len(eye_types) == len(paper_types) and all(
        e == g or (e == "B" and g == "C") for e, g in zip(eye_types, paper_types))


def _eyes_cps(avp_eye: ShapeGraph, avp_paper: ShapeGraph, frames, marker: np.ndarray, paper: PaperPlane
              ) -> list[MotorGoalPoint]:
    """CMG points with the eyes' types: each at the rectified CP of the same type within 4 frames,
    else where the reconstructed pen was on the paper at the eye CP's frame."""
    e = paper.basis()
    out = []
    for cp in avp_eye.points:
        near = [g for g in avp_paper.points if g.type == cp.type and g.stroke == cp.stroke
                and abs(g.index - cp.index) <= 4]
        if near:
            g = min(near, key=lambda g: abs(g.index - cp.index))
            pos = paper.point + (np.asarray(g.pos, float) / 1000.0) @ e
        else:
            f = int(np.clip(frames[cp.stroke][0] + cp.index, 0, len(marker) - 1))
            pos = _onto_paper(marker[f:f + 1], paper)[0]
        out.append(MotorGoalPoint(cp.type, pos, cp.stroke, frames[cp.stroke][0] + int(cp.index), cp.orientation))
    return out


def _reliable(tr: Track) -> np.ndarray:
    """Frames where an eye saw the whole marker: seen, with a blob at least
    :data:`RELIABLE_AREA_FRAC` of the track's median (a half-hidden ball's centroid is biased)."""
    ok = ~tr.lost
    if not ok.any():
        return ok
    med = float(np.median(tr.area_px[ok]))
    return ok & (tr.area_px >= RELIABLE_AREA_FRAC * med)


def _interp_unreliable(uv: np.ndarray, reliable: np.ndarray) -> np.ndarray:
    """Pixels with the unreliable frames interpolated in time from the reliable ones (never NaN)."""
    out = np.array(uv, float)
    if reliable.all() or not reliable.any():
        return out
    f = np.arange(len(out))
    for c in (0, 1):
        out[~reliable, c] = np.interp(f[~reliable], f[reliable], out[reliable, c])
    return out


def smooth_in_time(p: np.ndarray, sigma_frames: float) -> np.ndarray:
    """A track (N, d), one point a frame, smoothed by a Gaussian of ``sigma_frames`` over time.

    The eyes place the pen ~1 mm apart from frame to frame at ~1-2 mm per pixel; the pen itself
    moves smoothly. Smoothing along time, not along the path, keeps a corner where the pen stops
    (its frames crowd there). The ends are padded by point reflection (``2 p_0 - p_k``), which
    keeps a stroke's ends and its direction there."""
    p = np.asarray(p, float)
    half = int(np.ceil(3.0 * sigma_frames))
    if sigma_frames <= 0 or len(p) < 3 or half < 1:
        return p.copy()
    half = min(half, len(p) - 1)
    k = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma_frames) ** 2)
    k /= k.sum()
    ext = np.vstack([2 * p[0] - p[half:0:-1], p, 2 * p[-1] - p[-2:-half - 2:-1]])
    return np.column_stack([np.convolve(ext[:, c], k, mode="valid") for c in range(p.shape[1])])


def _onto_paper(p_marker: np.ndarray, paper: PaperPlane) -> np.ndarray:
    """The drawn point under each reconstructed marker centre: its orthogonal projection onto the
    paper plane. (Forcing the stereo rays onto the plane instead would turn the pen's lift while
    it lands or leaves into a shift along the paper, as the eyes look down at it.)"""
    return p_marker - np.outer(paper.distance(p_marker), paper.normal)


def watch(room, shape, calib, *, scale: float | None = None, size_mm: float | None = None, say=None):
    """The robot watches the teacher draw ``shape`` and perceives it; returns (demonstration,
    observation).

    When its eyes lost the pen on the paper for longer than can be bridged
    (:attr:`Observation.pen_lost_on_paper`), it moves its arm out of its eyes' view and watches the
    teacher draw again; that second look is kept (and its notes, if any). ``say``: optional
    ``say(line)`` for progress.
    """
    demo = record_demonstration(room, shape, scale=scale, size_mm=size_mm)
    obs = observe(demo, calib, robot_model=room.model)
    if obs.pen_lost_on_paper:
        if say:
            for note in obs.notes:
                say(f"observation: {note}")
            say("observation: the arm moved out of the eyes' view; the teacher draws again")
        demo = record_demonstration(room, shape, scale=scale, size_mm=size_mm, arm_out_of_view=True)
        obs = observe(demo, calib, robot_model=room.model)
    return demo, obs
