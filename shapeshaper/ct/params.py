"""Tolerances of the critical-point analysis, as fractions of the shape's size.

Every length is a fraction of the shape size ``size`` (the diagonal of the bounding box of all
strokes, :func:`~shapeshaper.ct.sizes.shape_size`), so the analysis is invariant to translation and
scale and works in mm or pixels alike. The attributes are named for the paper's CP types they tune
(Sect. 3: B by ``prominence_frac`` and ``plateau_frac``, C by ``cusp_*``, W by ``wiggle_*``, D by
``dot_frac``, Co by ``contact_angle_deg``; the meetings T, A, P, X, Co, S by ``meet_frac``,
``end_meet_frac`` and ``nonlocal_frac``).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CTParams", "DEFAULT_PARAMS"]


@dataclass(frozen=True)
class CTParams:
    """Tolerances of :func:`shapeshaper.ct.analyze`.

    Attributes:
        resolution: resampling points per shape size (arc-length spacing ``h = size / resolution``).
        smooth_frac: Gaussian smoothing scale along the arc, fraction of ``size``.
        smooth_spacing: the smoothing scale is at least this many times the median distance between
            consecutive input samples (sparse camera tracks need more smoothing than dense paths).
        prominence_frac: hysteresis of the coordinate extrema (B): an extremum counts only when the
            coordinate rises and falls by at least this fraction of ``size`` around it.
        plateau_frac: a B sits at the middle of the stretch within this fraction of ``size`` of the
            extremal value (flat tops of drawn shapes).
        end_zone_frac: arc length near a stroke end, fraction of ``size``, where no interior CP is
            reported (the end point takes precedence).
        cusp_turn_deg: a cusp (C) turns the path by at least this angle within ``cusp_window_frac``...
        cusp_turn_slow_deg: ...or by at least this angle where the pen (nearly) stops: both
            velocities vanish together (Eq. 4).
        cusp_speed_ratio: "nearly stops": pen speed below this fraction of the stroke's median.
        cusp_turn_mid_deg: ...or by at least this angle where the pen slows below
            ``cusp_speed_mid_ratio`` of its median speed (sparse samples miss the full stop).
        cusp_prefilter_deg: points turning less than this over a fixed arc are not examined.
        cusp_window_frac: arc length of the chords that measure the turn at a cusp, fraction of
            ``size``.
        cusp_smooth_frac: the chords are taken on a path smoothed only this much (fraction of
            ``size``, or a quarter of the input's sample spacing when larger).
        cusp_merge_frac: a U and a V extremum closer than this (arc length, fraction of ``size``) are
            one point where both velocities vanish, a cusp.
        wiggle_axis_deg: a W is an inflection whose tangent is within this angle of an axis.
        wiggle_turn_deg: hysteresis of the tangent-angle extrema (inflections), degrees.
        wiggle_smooth_frac: inflections are found on the path smoothed at this scale (a wiggle is a
            feature of the whole shape, tremor makes small ones everywhere).
        wiggle_read_frac: ...and its tangent direction is also read as the chord from this far
            before it to this far after it (arc length, fraction of ``size``).
        wiggle_end_frac: no wiggle closer than this to a stroke end (fraction of ``size``).
        wiggle_reach_frac: the stationary coordinate must move on by ``wiggle_move_frac`` of ``size``
            on both sides within this arc length (fraction of ``size``), the same way.
        meet_frac: two parts of the drawing meet (T, A, Co, P) when closer than this fraction of
            ``size``.
        end_meet_frac: an end point meets another part (T, A) when closer than this fraction of
            the size of the two strokes together (the diagonal of their joint bounding box; ``size``
            for a drawing of those strokes alone): an end is a single noisy sample, so it gets a
            wider margin, and whether it meets a part is local to the two, so other strokes on
            the page do not widen it. The end zone (``end_zone_frac``, at least 2 ``meet_frac``)
            that decides whether the part met is near an end (A) or not (T) uses the same size.
        nonlocal_frac: two visits of one stroke to a meeting closer than this along the arc are one
            branch (whether two parts of one stroke can meet at all is decided by the path between
            them: it must go 2.5 ``meet_frac`` away).
        contact_angle_deg: two parts meeting at less than this angle touch (Co) rather than cross (X).
        dot_frac: a stroke whose extent is below this fraction of ``size`` is a dot (D).
        coarse_resolution: points per ``size`` of the polyline used to find meetings.
    """

    resolution: int = 200
    smooth_frac: float = 0.012
    smooth_spacing: float = 0.6
    prominence_frac: float = 0.04
    plateau_frac: float = 0.015
    end_zone_frac: float = 0.04
    cusp_turn_deg: float = 142.0
    cusp_turn_slow_deg: float = 100.0
    cusp_speed_ratio: float = 0.35
    cusp_turn_mid_deg: float = 128.0
    cusp_prefilter_deg: float = 75.0
    cusp_speed_mid_ratio: float = 0.45
    cusp_window_frac: float = 0.03
    cusp_smooth_frac: float = 0.004
    cusp_merge_frac: float = 0.04
    wiggle_axis_deg: float = 10.0
    wiggle_turn_deg: float = 30.0
    wiggle_smooth_frac: float = 0.03
    wiggle_read_frac: float = 0.03
    wiggle_reach_frac: float = 0.35
    wiggle_move_frac: float = 0.02
    wiggle_end_frac: float = 0.15
    meet_frac: float = 0.03
    end_meet_frac: float = 0.05
    nonlocal_frac: float = 0.15
    contact_angle_deg: float = 25.0
    dot_frac: float = 0.15
    coarse_resolution: int = 60


DEFAULT_PARAMS = CTParams()
