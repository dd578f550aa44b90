"""Both hands at once (``teach --arm both``): a drawing symmetric about a vertical axis, each
hand drawing one half, mirrored, at the same time.

The lesson, after the teacher's demonstration and the robot's perception of it (the CMG):

1. **Symmetry.** The perceived strokes are paired: each stroke left of the drawing's vertical
   axis with the stroke right of it that is its mirror image (either direction). A drawing
   that cannot be paired within :data:`SYMMETRY_TOL_MM` is refused (UserError, exit 2).
2. **Learning** the left halves with the left arm (trunk + left arm, the usual lesson in mental
   space: long-term memory, the search, line following).
3. **One network for both hands.** Each stroke's motor targets and their mirror images about
   the axis drive the two-armed PMP network (:mod:`shapeshaper.motor.coupled`): one TBG for
   both, the trunk shared, so the hands arrive at each target at the same time and neither
   pulls the trunk away from the other. The reaches between strokes are coupled the same way.
4. **Drawing**: one joint trajectory for the trunk and both arms on the position actuators;
   each brush leaves its own ink; the eyes read both from one sheet.

The report (:class:`BothHands`) has the two hands' timing mismatch per stroke (first and last
ink contact, ms), the ink's Eq. 7 and judgement against the CMG, the ink's distance from the
demonstration (simulator truth, for evaluation), and the trunk's motion with both hands against
that of the left arm drawing its half alone (mental).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapeshaper import config
from shapeshaper.errors import UserError
from shapeshaper.goal import MotorGoal, PaperPlane
from shapeshaper.learning.program import MotorProgram
from shapeshaper.world.ink import Ink

__all__ = ["SYMMETRY_TOL_MM", "AXIS_CROSSING_MM", "HAND_CLEARANCE_MM", "PRESS_FACTOR", "RIGHT_TIP_SITE",
           "RIGHT_TIP_GEOM", "MirrorPairs", "pair_strokes", "BothHands", "draw_with_both_hands"]

SYMMETRY_TOL_MM = 3.0
"""Largest two-way mean distance between a right stroke and the mirror image of its left partner,
mm (the eyes' reconstruction is good to ~1 mm; a drawing off by more is not symmetric)."""
AXIS_CROSSING_MM = 2.0
"""A stroke may reach at most this far across the axis into the other hand's half, mm."""
PRESS_FACTOR = 1.5
"""Both brushes press ``PRESS_FACTOR * config.PRESS_DEPTH_M`` into the paper: they press one sheet
on one sponge, which recedes under both forces; pressed as one brush presses, the first to land
lost its contact when the other landed (``pair:arch``: the hands 384 ms apart at the start,
12 ms at 1.5)."""
HAND_CLEARANCE_MM = 12.0
"""The two brush tips keep at least this far apart while drawing (imagined), mm: two bristle
balls (6 mm each) with a margin; the simulator does not collide the brushes, a real pair would."""
RIGHT_TIP_SITE = "r_brush_tip"
"""The right brush's tip site in the two-handed scene (the left one is ``brush_tip``)."""
RIGHT_TIP_GEOM = "r_brush_tip_geom"
"""The right brush's inking geom in the two-handed scene."""


@dataclass(frozen=True)
class MirrorPairs:
    """How a perceived drawing splits into mirrored halves.

    Attributes:
        axis_mm: x of the vertical axis in the paper plane's mm.
        pairs: (left stroke, right stroke) indices of the CMG, in drawing order of the left ones.
        reversed: per pair, the right stroke runs the other way round than the mirrored left one.
        mismatch_mm: per pair, the two-way mean distance between the right stroke and the mirror
            image of the left one, mm.
    """

    axis_mm: float
    pairs: tuple[tuple[int, int], ...]
    reversed: tuple[bool, ...]
    mismatch_mm: tuple[float, ...]

    def mirror_world(self, plane: PaperPlane, p_world: np.ndarray) -> np.ndarray:
        """World points (..., 3) mirrored about the plane through the axis, normal to ``e1``."""
        e1 = plane.basis()[0]
        p = np.asarray(p_world, float)
        d = (p - plane.point) @ e1 - self.axis_mm / 1000.0
        return p - 2.0 * d[..., None] * e1


def _two_way_mean_mm(a: np.ndarray, b: np.ndarray) -> float:
    from shapeshaper.metrics import distances_to_polylines

    return 0.5 * (float(np.mean(distances_to_polylines(a, [b]))) + float(np.mean(distances_to_polylines(b, [a]))))


def pair_strokes(cmg: MotorGoal, tol_mm: float = SYMMETRY_TOL_MM) -> MirrorPairs:
    """Pair the CMG's strokes into mirror images about a vertical axis (see the module doc).

    Raises:
        UserError: an odd number of strokes, or a stroke without a mirror partner within ``tol_mm``.
    """
    strokes = [cmg.plane.to_mm(s) for s in cmg.strokes_world]
    n = len(strokes)
    if n == 0 or n % 2:
        raise UserError(f"--arm both draws a drawing symmetric about a vertical axis, as pairs of mirrored strokes; "
                        f"this one has {n} stroke(s)")
    axis = float(np.mean(np.concatenate(strokes)[:, 0]))
    for _ in range(2):  # the axis, then again from the pairs' own midpoints
        _check_sides(strokes, axis)
        left = [k for k in range(n) if np.mean(strokes[k][:, 0]) < axis]
        right = [k for k in range(n) if k not in left]
        if len(left) != len(right):
            raise UserError(f"--arm both: the drawing is not symmetric about a vertical axis ({len(left)} stroke(s) "
                            f"left of it, {len(right)} right)")
        pairs, rev, miss = [], [], []
        flip = np.array([2.0 * axis, 0.0])

        def mirror(s, flip=flip):
            return s * np.array([-1.0, 1.0]) + flip

        free = set(right)
        for k in left:
            best = min(free, key=lambda j: _two_way_mean_mm(strokes[j], mirror(strokes[k])))
            free.discard(best)
            m = mirror(strokes[k])
            pairs.append((k, best))
            miss.append(_two_way_mean_mm(strokes[best], m))
            rev.append(bool(np.linalg.norm(strokes[best][0] - m[0]) > np.linalg.norm(strokes[best][0] - m[-1])))
        axis = float(np.mean([0.5 * (np.mean(strokes[a][:, 0]) + np.mean(strokes[b][:, 0])) for a, b in pairs]))
    _check_sides(strokes, axis)
    worst = int(np.argmax(miss))
    if miss[worst] > tol_mm:
        a, b = pairs[worst]
        raise UserError(f"--arm both: the drawing is not symmetric about a vertical axis: stroke {b + 1} lies "
                        f"{miss[worst]:.1f} mm from the mirror image of stroke {a + 1} (at most {tol_mm:g} mm)")
    return MirrorPairs(axis, tuple(pairs), tuple(rev), tuple(float(m) for m in miss))


REACH_TOL_M = 0.003
"""A critical point a hand's tip cannot be brought nearer than this to is out of its reach, m."""


def _check_reach(model, half: MotorGoal, pairs: MirrorPairs) -> None:
    """Refuse (UserError) a drawing whose left half's critical points the left hand, or whose
    mirror images the right hand, cannot reach, before learning: damped least squares on the
    robot's own kinematics, each hand's trunk and arm (the tip's position alone)."""
    from shapeshaper.world.reach import solve_tip_ik

    for site, arm, mirror in (("brush_tip", config.ARM_JOINTS, False), (RIGHT_TIP_SITE, config.RIGHT_ARM_JOINTS, True)):
        joints = config.TRUNK_JOINTS + arm
        idx = np.array([model.joint(n).qposadr[0] for n in joints])
        q = model.key_qpos[model.key("home").id][idx]
        for cp in half.critical_points:
            p = pairs.mirror_world(half.plane, cp.pos) if mirror else cp.pos
            sol = solve_tip_ik(model, p, axis_world=None, q_init=q, site=site, joints=joints, tol_m=REACH_TOL_M / 3)
            if sol.position_error_m > REACH_TOL_M:
                hand = "right" if mirror else "left"
                raise UserError(f"--arm both: the {hand} hand cannot reach the drawing: its {cp.type} point stays "
                                f"{sol.position_error_m * 1000:.0f} mm out of reach; draw it smaller (--scale)")
            q = sol.q


def _check_sides(strokes: list[np.ndarray], axis: float) -> None:
    """Refuse a stroke reaching across the axis by more than :data:`AXIS_CROSSING_MM` on both of
    its sides (each hand draws its own half)."""
    for k, s in enumerate(strokes):
        over = min(float(np.max(s[:, 0])) - axis, axis - float(np.min(s[:, 0])))
        if over > AXIS_CROSSING_MM:
            raise UserError(f"--arm both: stroke {k + 1} crosses the drawing's vertical axis by {over:.0f} mm "
                            f"(at most {AXIS_CROSSING_MM:g}): each hand draws its own half, the hands would cross")


def _sub_goal(cmg: MotorGoal, strokes: list[int]) -> MotorGoal:
    """The CMG of some of its strokes, renumbered from 0 in the order given."""
    new = {k: i for i, k in enumerate(strokes)}
    from dataclasses import replace

    cps = tuple(replace(cp, stroke=new[cp.stroke]) for cp in cmg.critical_points if cp.stroke in new)
    return MotorGoal(cps, tuple(cmg.strokes_world[k] for k in strokes), cmg.plane, chain=cmg.chain, tool=cmg.tool,
                     scale=cmg.scale)


@dataclass(frozen=True, eq=False)
class BothHands:
    """What drawing with both hands did (``to_json`` goes in the lesson summary as ``both_hands``).

    Attributes:
        pairs: the mirror pairing of the perceived strokes.
        program: the two-handed motor program (trunk, left arm, right arm; its ``p_tip_world`` the
            left tip's).
        paths_world: per hand, its imagined pen-down paths (world m), in drawing order.
        mental_score, mental_judgement: Eq. 7 of both hands' imagined paths against the CMG; the
            robot's judgement of them against the perceived drawing.
        imagined_mismatch_mm: per hand, the two-way mean distance of its imagined pen-down paths
            from the perceived strokes it draws, mm.
        trunk_ptp_deg: the trunk joints' peak-to-peak motion with both hands (mental), deg.
        trunk_ptp_one_arm_deg: the same, the left arm drawing its half alone (mental), deg.
        timing_mismatch_ms: per stroke pair, the larger of the two hands' differences in first and
            last ink contact, ms (NaN where a hand left no ink); empty in mental space.
        ink_score, ink_judgement: Eq. 7 of both hands' ink against the CMG; the robot's judgement
            of it (NaN in mental space).
        visual_score, visual_judgement: the same of the ink as the eyes see it afterwards (both
            arms out of their view).
        ink_strokes_world: both hands' ink strokes (world m), the left hand's first.
        ink: the sheet with both hands' ink; seen_left, seen_right: the eyes' images of it.
        ink_vs_demo_mm: (mean, worst) two-way distance of the ink from the demonstration as placed,
            paper mm (simulator truth, for evaluation; set by the lesson).
    """

    pairs: MirrorPairs
    program: MotorProgram
    paths_world: tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]
    mental_score: float
    mental_judgement: float
    imagined_mismatch_mm: tuple[float, float]
    trunk_ptp_deg: tuple[float, ...]
    trunk_ptp_one_arm_deg: tuple[float, ...]
    timing_mismatch_ms: tuple[float, ...] = ()
    ink_score: float = float("nan")
    ink_judgement: float = float("nan")
    visual_score: float = float("nan")
    visual_judgement: float = float("nan")
    ink_strokes_world: tuple[np.ndarray, ...] = ()
    ink: Ink | None = None
    seen_left: np.ndarray | None = None
    seen_right: np.ndarray | None = None
    ink_vs_demo_mm: tuple[float, float] = (float("nan"), float("nan"))

    def to_json(self) -> dict:
        r = lambda v: None if v is None or not np.isfinite(v) else round(float(v), 3)  # noqa: E731
        out = {"axis_mm": r(self.pairs.axis_mm), "pairs": [list(p) for p in self.pairs.pairs],
               "symmetry_mismatch_mm": [r(v) for v in self.pairs.mismatch_mm],
               "mental_score": r(self.mental_score), "mental_judgement": r(self.mental_judgement),
               "imagined_mismatch_mm": [r(v) for v in self.imagined_mismatch_mm],
               "trunk_ptp_deg": [r(v) for v in self.trunk_ptp_deg],
               "trunk_ptp_one_arm_deg": [r(v) for v in self.trunk_ptp_one_arm_deg]}
        if self.ink is not None:
            out.update({"timing_mismatch_ms": [r(v) for v in self.timing_mismatch_ms],
                        "ink_score": r(self.ink_score), "ink_judgement": r(self.ink_judgement),
                        "visual_score": r(self.visual_score), "visual_judgement": r(self.visual_judgement),
                        "ink_vs_demo_mean_mm": r(self.ink_vs_demo_mm[0]),
                        "ink_vs_demo_worst_mm": r(self.ink_vs_demo_mm[1]),
                        "ink_strokes": len(self.ink_strokes_world)})
        return out


@dataclass(frozen=True)
class _Plan:
    """The imagined pen-down paths of both hands as one plan (what ``order_like_plan`` reads)."""

    p_tip_world: np.ndarray
    pen_down: np.ndarray

    @classmethod
    def of(cls, paths) -> _Plan:
        ps, pens = [], []
        for p in paths:
            ps += [p, p[-1:]]
            pens += [np.ones(len(p), bool), np.zeros(1, bool)]
        return cls(np.concatenate(ps), np.concatenate(pens))


def _coupled_reach(body2, q, p_from, p_via, n_samples: int, pmp):
    """A two-handed PMP reach through ``p_via`` (k, 2, 3) in turn (one TBG per via point)."""
    from shapeshaper.learning.compose import REACH_STIFFNESS
    from shapeshaper.motor.coupled import imagine_coupled
    from shapeshaper.motor.pmp import ShapingParams

    k = p_via.shape[0]
    params = ShapingParams.of(np.full((k, 3), REACH_STIFFNESS), np.arange(k, dtype=float), np.ones(k))
    return imagine_coupled(body2, q, np.swapaxes(p_via, 0, 1), params, n_samples=k * n_samples + 1,
                           p_start_world=p_from, pmp=pmp)


def draw_with_both_hands(room, cmg: MotorGoal, calib, *, memory=None, cfg=None, shape_name: str = "", say=None,
                         mental_only: bool = False):
    """Learn the left halves, imagine both hands together, draw (unless ``mental_only``).

    Returns ``(learned left-half drawing, BothHands)`` (in mental space: without the ink).
    """
    from shapeshaper.learning import LearnConfig, learn_drawing
    from shapeshaper.learning.encoding import to_shaping_params
    from shapeshaper.learning.program import assemble_program
    from shapeshaper.learning.rehearsal import Rehearsal, stroke_goals
    from shapeshaper.motor.chain import chain_from_model
    from shapeshaper.motor.coupled import CoupledBody, imagine_coupled
    from shapeshaper.motor.pmp import BodyModel, PmpConfig

    say = say or (lambda s: None)
    cfg = cfg or LearnConfig()
    pairs = pair_strokes(cmg)
    say(f"both hands: {len(pairs.pairs)} mirrored stroke pair(s), axis at x = {pairs.axis_mm:.1f} mm, "
        f"symmetric within {max(pairs.mismatch_mm):.1f} mm")
    model = room.model
    trunk, left_arm, right_arm = config.TRUNK_JOINTS, config.ARM_JOINTS, config.RIGHT_ARM_JOINTS
    left_chain = chain_from_model(model, site="brush_tip", joints=trunk + left_arm)
    left = BodyModel(left_chain, np.array([config.A_TRUNK] * 3 + [config.A_ARM] * 7), name="left")
    body2 = CoupledBody.from_model(model, ("brush_tip", RIGHT_TIP_SITE), (left_arm, right_arm), trunk)
    q_now = room.joint_readings()  # trunk, left arm, right arm
    half = _sub_goal(cmg, [a for a, _ in pairs.pairs])
    _check_reach(model, half, pairs)
    learned = learn_drawing(left, q_now[:10], half, memory=memory, cfg=cfg, shape_name=shape_name, progress=say)

    plane = cmg.plane
    nrm = np.asarray(plane.normal, float)
    base = PmpConfig(press_depth_m=PRESS_FACTOR * config.PRESS_DEPTH_M)
    mirror = lambda p: pairs.mirror_world(plane, p)  # noqa: E731
    pieces, tips = [], []
    q = q_now.copy()
    tip = body2.fk(q)
    pen_down = False
    paths: tuple[list[np.ndarray], list[np.ndarray]] = ([], [])
    for k, (goal, sl) in enumerate(zip(stroke_goals(half), learned.strokes)):
        start_l = goal.pressed(base.press_depth_m)[0]
        start = np.stack([start_l, mirror(start_l)])
        via = ([tip - cfg.pen_lift_m * nrm] if pen_down else []) + [start - cfg.pen_lift_m * nrm, start]
        reach = _coupled_reach(body2, q, tip, np.array(via), cfg.reach_samples, PmpConfig(plane_constraint=False))
        pieces.append(("reach", k, reach.t, reach.q, reach.p_tip_world[0]))
        tips.append(reach.p_tip_world)
        q = reach.q_final
        if len(sl.genes):
            reh = Rehearsal(left, q[:10], goal, pmp=base, samples_per_target=cfg.samples_per_target)
            if len(sl.vias):
                reh = reh.with_vias(sl.vias)
            m = len(sl.genes)
            targets = reh.p_targets[:m]
            sim = imagine_coupled(body2, q, np.stack([targets, mirror(targets)]),
                                  to_shaping_params(sl.genes, total=float(m)),
                                  n_samples=reh.n_samples(m), duration=float(m),
                                  p_start_world=np.stack([reh.p_start, mirror(reh.p_start)]), pmp=base)
        else:  # a dab with both hands
            sim = _coupled_reach(body2, q, start, start[None], cfg.samples_per_target, base)
        pieces.append(("stroke", k, sim.t, sim.q, sim.p_tip_world[0]))
        tips.append(sim.p_tip_world)
        for h in range(2):
            paths[h].append(sim.p_tip_world[h])
        q, tip, pen_down = sim.q_final, sim.p_tip_world[:, -1], True
        say(f"both hands: stroke pair {k + 1} imagined together (tracking {1000 * sim.tracking_rms_m().max():.2f} mm)")
    lift = _coupled_reach(body2, q, tip, (tip - cfg.pen_lift_m * nrm)[None], cfg.reach_samples,
                          PmpConfig(plane_constraint=False))
    pieces.append(("reach", len(pairs.pairs) - 1, lift.t, lift.q, lift.p_tip_world[0]))
    tips.append(lift.p_tip_world)
    program = assemble_program(pieces, body2.joint_names)
    right_tip = np.concatenate([p[1][1 if i else 0:] for i, p in enumerate(tips)])
    gap_mm = 1000.0 * float(np.min(np.linalg.norm(program.p_tip_world - right_tip, axis=1)))
    if gap_mm < HAND_CLEARANCE_MM:
        raise UserError(f"--arm both: the two brushes would come {gap_mm:.0f} mm close (at least "
                        f"{HAND_CLEARANCE_MM:g} mm apart): draw the two halves further apart")
    hands = _imagined(cmg, pairs, program, paths, learned)
    say(f"both hands: imagined together, Eq. 7 {hands.mental_score:.3f}, judgement {hands.mental_judgement:.3f}")
    if mental_only:
        return learned, hands
    return learned, _execute_both(room, hands, right_tip, cmg, calib)


def _imagined(cmg, pairs, program, paths, learned) -> BothHands:
    """Both hands' imagined drawing, judged against the CMG."""
    from shapeshaper.ct import analyze
    from shapeshaper.ct.score import score as score_graphs
    from shapeshaper.learning.judgement import judge_drawings
    from shapeshaper.learning.rehearsal import path_mm

    plane = cmg.plane
    order = sorted([(pairs.pairs[i][h], paths[h][i]) for h in range(2) for i in range(len(paths[h]))],
                   key=lambda x: x[0])  # the strokes in the demonstration's order
    mm = [path_mm(plane, p) for _, p in order]
    mental = float(score_graphs(cmg.graph_mm(), analyze(mm, y_up=True, units="mm")))
    judged = float(judge_drawings([plane.to_mm(s) for s in cmg.strokes_world], mm).value)
    imagined = tuple(float(np.mean([_two_way_mean_mm(plane.to_mm(p), plane.to_mm(cmg.strokes_world[pairs.pairs[i][h]]))
                                    for i, p in enumerate(paths[h])])) for h in range(2))
    return BothHands(pairs, program, (tuple(paths[0]), tuple(paths[1])), mental, judged,
                     (imagined[0], imagined[1]),
                     tuple(float(v) for v in np.degrees(np.ptp(program.q[:, :3], axis=0))),
                     tuple(float(v) for v in np.degrees(np.ptp(learned.program.q[:, :3], axis=0))))


def _execute_both(room, hands: BothHands, right_tip, cmg, calib) -> BothHands:
    """Draw both hands' program on the actuators, each brush inking, and look at the sheet."""
    from dataclasses import replace

    from shapeshaper.lesson.draw import _look, _score, ink_judgement, ink_score
    from shapeshaper.lesson.seen_vs_plan import order_like_plan
    from shapeshaper.world.execute import execute
    from shapeshaper.world.ink import InkConfig
    from shapeshaper.world.tip_timing import sample_times

    program = hands.program
    # one clock, paced by whichever hand would move faster (their paths are mirror images)
    t = np.maximum(sample_times(program.p_tip_world, program.q), sample_times(right_tip, program.q))
    room.reset()
    ink_l, ink_r = Ink(room.model), Ink(room.model, InkConfig(tip_geom=RIGHT_TIP_GEOM))
    execution = execute(room, program.q, t, ink=ink_l, on_step=lambda r: ink_r.on_step(r.data), paper=cmg.plane)
    ink_r.finish()
    mismatch = []
    for a, b in [(s[2], s[3]) for s in program.segments if s[0] == "stroke"]:
        ta, tb = _segment_times(execution, a, b)
        ends = []
        for ink in (ink_l, ink_r):
            spans = [s for s in ink.strokes_time if len(s) and s[-1] >= ta and s[0] <= tb]
            times = np.concatenate(spans) if spans else np.zeros(0)
            ends.append((times.min(), times.max()) if times.size else (np.nan, np.nan))
        mismatch.append(1000.0 * max(abs(ends[0][0] - ends[1][0]), abs(ends[0][1] - ends[1][1])))
    strokes_world = tuple(ink_l.strokes_world) + tuple(ink_r.strokes_world)
    for s in ink_r.strokes:  # one sheet: the eyes read both hands' ink from it
        ink_l.add_stroke(s)
    meant = [cmg.plane.to_mm(s) for s in cmg.strokes_world]
    seen, left, right, _ = _look(room, ink_l, calib, cmg)  # both arms out of the eyes' view
    plan = _Plan.of([p for i in range(len(hands.paths_world[0])) for p in (hands.paths_world[0][i],
                                                                          hands.paths_world[1][i])])
    seen_world = list(order_like_plan([s for s in seen.strokes_world if len(s) >= 2], plan))
    return replace(hands, timing_mismatch_ms=tuple(mismatch), ink_score=ink_score(cmg, strokes_world),
                   ink_judgement=ink_judgement(meant, strokes_world, cmg.plane),
                   visual_score=_score(cmg, seen_world)[0],
                   visual_judgement=ink_judgement(meant, seen_world, cmg.plane),
                   ink_strokes_world=strokes_world, ink=ink_l, seen_left=left, seen_right=right)


def _segment_times(execution, a: int, b: int) -> tuple[float, float]:
    """Robot time span (s, from the execution's start: the physics clock after the room's reset)
    over which the execution followed program samples ``a`` to ``b - 1``."""
    t = np.asarray(execution.t_draw, float)
    return float(t[a]), float(t[b - 1])
