"""Pictures of a lesson (PNG, OpenCV drawing; no display, no plotting library).

- :func:`demonstration_png`: the analysed demonstration - both eyes' last frames with the tracked
  pen, each eye's AVP (:func:`shapeshaper.inspect.avp_plot.render_avp`) and the CMG on the paper (Fig. 5).
- :func:`mental_montage_png`: a grid of mental simulations - CMG critical points (start green,
  targets blue), virtual trajectory, predicted tip path, score (Figs. 13, 15).
- :func:`joints_and_gains_png`: the tip along x, y, z, the joint angles and the TBG gains over
  mental time (Figs. 10, 16).
- :func:`ink_over_demo_png`: the ink on the paper over the teacher's placed demonstration.

Each returns an RGB image (H, W, 3) uint8 and, given ``path``, writes it as a PNG atomically.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from shapeshaper import config
from shapeshaper.ct.palette import cp_colour_rgb
from shapeshaper.errors import InvalidArgumentError
from shapeshaper.learning.replay import learned_simulations
from shapeshaper.masks import runs
from shapeshaper.shapes.geometry import arc_length

__all__ = [
    "demonstration_png",
    "mental_montage_png",
    "joints_and_gains_png",
    "ink_over_demo_png",
    "lesson_pictures",
    "save_png",
    "PALETTE",
    "DEMO_RGB",
    "DEMO_ALPHA",
]

FONT = cv2.FONT_HERSHEY_SIMPLEX
AA = cv2.LINE_AA
PALETTE = [  # RGB, one per joint / TBG (10 distinguishable colours)
    (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
    (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207),
]
DEMO_RGB = (40, 200, 40)
"""Colour of the demonstration under the ink (:func:`ink_over_demo_png`), blended with ``DEMO_ALPHA``."""
DEMO_ALPHA = 0.7
_START_RGB = (0, 170, 0)
_TARGET_RGB = (0, 90, 255)


def save_png(path, rgb: np.ndarray) -> Path:
    """Write an RGB image as a PNG, atomically (temp file + replace), with the usual file mode."""
    from shapeshaper.atomic import write_bytes

    p = Path(path)
    ok, buf = cv2.imencode(".png", np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:  # pragma: no cover
        raise InvalidArgumentError(f"could not encode {p} as PNG")
    write_bytes(p, buf.tobytes())
    return p


def _out(rgb: np.ndarray, path) -> np.ndarray:
    if path is not None:
        save_png(path, rgb)
    return rgb


def _text(img, s, org, scale=0.5, color=(60, 60, 60), thick=1) -> None:
    """Text on an RGB image (cv2 draws in the array's own channel order: pass RGB colours)."""
    cv2.putText(img, str(s), (int(org[0]), int(org[1])), FONT, scale, tuple(int(v) for v in color), thick, AA)


def _title_strip(width: int, s: str, h: int = 30) -> np.ndarray:
    strip = np.full((h, width, 3), 255, np.uint8)
    _text(strip, s, (10, h - 9), 0.6, (30, 30, 30), 1)
    return strip


def _pad_to(img: np.ndarray, width: int) -> np.ndarray:
    if img.shape[1] >= width:
        return img
    out = np.full((img.shape[0], width, 3), 255, np.uint8)
    out[:, : img.shape[1]] = img
    return out


def _star(img, c, r, color, thick=2) -> None:
    c = np.asarray(c, float)
    for ang in (0, 60, 120):
        d = np.array([np.cos(np.radians(ang)), np.sin(np.radians(ang))]) * r
        cv2.line(img, tuple(np.round(c - d).astype(int)), tuple(np.round(c + d).astype(int)), color, thick, AA)


def _polyline(img, pts, color, thick=1, dashed=False) -> None:
    p = np.round(np.asarray(pts, float) * 4).astype(np.int32)  # 2 fractional bits
    if len(p) < 2:
        if len(p) == 1:
            cv2.circle(img, tuple(p[0]), 2 * 4, color, -1, AA, 2)
        return
    if not dashed:
        cv2.polylines(img, [p.reshape(-1, 1, 2)], False, color, thick, AA, 2)
        return
    s = arc_length(p) / 4.0
    on = (s // 6.0).astype(int) % 2 == 0
    for i in range(len(p) - 1):
        if on[i]:
            cv2.line(img, tuple(p[i]), tuple(p[i + 1]), color, thick, AA, 2)


# -- 1. the demonstration ----------------------------------------------------------------------
def _eye_panel(frame: np.ndarray, track, pen_down: np.ndarray, avp, size=(640, 480), margin_px: float = 30.0
               ) -> np.ndarray:
    """The eye's frame cropped around the pen's track (4:3, ``margin_px`` around it) and zoomed to
    ``size``, with the pen-down track (red) and the eye's AVP (labelled circles)."""
    h, w = frame.shape[:2]
    seen = ~np.asarray(track.lost, bool)
    uv_all = track.uv[seen] if seen.any() else np.array([[w / 2 - 0.5, h / 2 - 0.5]])
    lo, hi = uv_all.min(axis=0) - margin_px, uv_all.max(axis=0) + margin_px
    cw = max(hi[0] - lo[0], (hi[1] - lo[1]) * size[0] / size[1], 40.0)
    cw = min(cw, w, h * size[0] / size[1])
    ch = cw * size[1] / size[0]
    cx, cy = 0.5 * (lo + hi)
    x0 = float(np.clip(cx - cw / 2, -0.5, w - 0.5 - cw))  # crop in pixel-corner units of the centre convention
    y0 = float(np.clip(cy - ch / 2, -0.5, h - 0.5 - ch))
    k = size[0] / cw
    A = np.array([[k, 0.0, -(x0 + 0.5) * k], [0.0, k, -(y0 + 0.5) * k]])  # corner coords -> zoomed corner coords
    img = cv2.warpAffine(frame, A, size, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    to = lambda uv: (np.asarray(uv, float).reshape(-1, 2) - (x0, y0)) * k - 0.5  # noqa: E731 - centre convention
    down = np.asarray(pen_down, bool) & seen
    for a, b in runs(down):
        _polyline(img, to(track.uv[a:b]), (255, 40, 40), 2)
    for cp in avp.points:
        p = to(cp.pos)[0]
        col = cp_colour_rgb(cp.type)
        cv2.circle(img, tuple(np.round(p).astype(int)), 8, (255, 255, 255), 4, AA)
        cv2.circle(img, tuple(np.round(p).astype(int)), 8, col, 2, AA)
        _text(img, f"{cp.type}", p + (10, -9), 0.6, (255, 255, 255), 4)
        _text(img, f"{cp.type}", p + (10, -9), 0.6, col, 2)
    _text(img, f"x{k:.1f}", (8, size[1] - 10), 0.5, (255, 255, 255), 3)
    _text(img, f"x{k:.1f}", (8, size[1] - 10), 0.5, (40, 40, 40), 1)
    return img


def demonstration_png(demo, obs, path=None, *, frame: int | None = None) -> np.ndarray:
    """The analysed demonstration (Fig. 5): both eyes' view (frame ``frame``, default the last)
    with the pen-down track and the eye's AVP; each eye's trace and AVP graph; the CMG's trace
    and graph on the paper (mm), with the three AVPs' types."""
    from shapeshaper.inspect.avp_plot import render_avp

    i = demo.n_frames - 1 if frame is None else int(frame)
    eyes = [_eye_panel(demo.frames_left[i], obs.track_left, obs.pen_down, obs.avp_left),
            _eye_panel(demo.frames_right[i], obs.track_right, obs.pen_down, obs.avp_right)]
    row1 = np.hstack([eyes[0], np.full((eyes[0].shape[0], 8, 3), 255, np.uint8), eyes[1]])
    width = row1.shape[1]
    panel = (width // 2 - 4) // 2
    avp_l = render_avp(obs.strokes_left, obs.avp_left, y_up=False, panel_px=panel)
    avp_r = render_avp(obs.strokes_right, obs.avp_right, y_up=False, panel_px=panel)
    row2 = np.hstack([avp_l, np.full((avp_l.shape[0], width - 2 * avp_l.shape[1], 3), 255, np.uint8), avp_r])
    cmg = obs.cmg
    strokes_mm = [cmg.plane.to_mm(s) for s in cmg.strokes_world]
    cmg_img = render_avp(strokes_mm, cmg.graph_mm(), y_up=True, panel_px=panel)
    info = np.full((cmg_img.shape[0], width - cmg_img.shape[1], 3), 255, np.uint8)
    lines = [f"shape '{demo.name}': {demo.n_frames} frames at {demo.rate_hz:g} fps",
             f"AVP left eye : {' '.join(obs.avp_left.types)}",
             f"AVP right eye: {' '.join(obs.avp_right.types)}",
             f"eyes agree   : {'yes' if obs.eyes_agree else 'NO'}",
             f"CMG (paper)  : {' '.join(cmg.types)}",
             f"pen down     : {int(np.sum(obs.pen_down))} of {len(obs.pen_down)} frames",
             f"strokes      : {len(cmg.strokes_world)}"]
    for k, s in enumerate(lines):
        _text(info, s, (20, 40 + 28 * k), 0.6, (40, 40, 40))
    row3 = np.hstack([cmg_img, info])
    mid = _title_strip(width, "left eye: trace | AVP (px)")
    _text(mid, "right eye: trace | AVP (px)", (width - 2 * avp_r.shape[1] // 2 + 10, 21), 0.6, (30, 30, 30))
    out = np.vstack([_title_strip(width, f"what the eyes saw (frame {i}, zoomed on the pen's track): pen-down "
                                         "track, each eye's AVP"), row1, mid, row2,
                     _title_strip(width, "the CMG: the strokes rectified onto the perceived paper plane (mm)"), row3])
    return _out(out, path)


# -- 2. mental simulations ----------------------------------------------------------------------
def _fit(points: list[np.ndarray], size: int, margin: int) -> tuple[np.ndarray, float]:
    allp = np.concatenate([p.reshape(-1, 2) for p in points if len(p)])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    span = max(float((hi - lo).max()), 1e-6)
    return 0.5 * (lo + hi), (size - 2 * margin) / span


def _mental_panel(snap, plane, size: int, index_label: str) -> np.ndarray:
    img = np.full((size, size, 3), 255, np.uint8)
    tip = plane.to_mm(np.asarray(snap.p_tip_world))
    virt = plane.to_mm(np.asarray(snap.p_virtual_world))
    cps = plane.to_mm(np.asarray(snap.p_cp_world)) if snap.p_cp_world is not None else np.zeros((0, 2))
    c, k = _fit([tip, cps] if len(cps) else [tip], size, 34)
    to_px = lambda p: np.column_stack([(p[:, 0] - c[0]) * k + size / 2, size / 2 - (p[:, 1] - c[1]) * k])  # noqa: E731
    _polyline(img, to_px(tip), (20, 20, 120), 2)
    _polyline(img, to_px(virt), (255, 140, 0), 1, dashed=True)  # on top: the tip tracks it closely
    for j, p in enumerate(to_px(cps)):
        _star(img, p, 7, _START_RGB if j == 0 else _TARGET_RGB, 2)
    ok = np.isfinite(snap.score) and snap.score >= config.S_TG
    col = (0, 140, 0) if ok else ((200, 40, 40) if np.isfinite(snap.score) else (90, 90, 90))
    _text(img, index_label, (6, 18), 0.45, (70, 70, 70))
    _text(img, "S = " + (f"{snap.score:.3f}" if np.isfinite(snap.score) else "-"), (6, size - 8), 0.6, col, 1)
    bar = 10.0 * k  # a 10 mm scale bar
    if bar < size - 20:
        x1 = size - 8
        cv2.line(img, (int(x1 - bar), size - 14), (x1, size - 14), (80, 80, 80), 2)
        _text(img, "10 mm", (int(x1 - bar), size - 20), 0.35, (80, 80, 80))
    cv2.rectangle(img, (0, 0), (size - 1, size - 1), (200, 200, 200), 1)
    return img


def mental_montage_png(snapshots, plane, path=None, *, cols: int = 4, panel_px: int = 260,
                       title: str = "mental simulations") -> np.ndarray:
    """A grid of mental simulations (Figs. 13, 15), in paper-plane mm (x right, y up): the CPs
    aimed at (start: green star, targets: blue stars), the virtual trajectory (dashed orange), the
    predicted tip path (solid) and the score (green when it reaches S_TG).

    Args:
        snapshots: :class:`~shapeshaper.learning.MentalSnapshot` s, in order.
        plane: the perceived paper plane (``cmg.plane``).
    """
    snaps = list(snapshots)
    if not snaps:
        raise InvalidArgumentError("no mental simulation to show")
    cols = max(1, min(int(cols), len(snaps)))
    rows = int(np.ceil(len(snaps) / cols))
    gap = 6
    W = cols * panel_px + (cols + 1) * gap
    grid = np.full((rows * panel_px + (rows + 1) * gap, W, 3), 255, np.uint8)
    for n, s in enumerate(snaps):
        r, c = divmod(n, cols)
        y0, x0 = gap + r * (panel_px + gap), gap + c * (panel_px + gap)
        grid[y0:y0 + panel_px, x0:x0 + panel_px] = _mental_panel(s, plane, panel_px, f"{n + 1}. {s.label}")
    legend = _title_strip(W, f"{title}: start * green, targets * blue, virtual trajectory dashed orange, "
                             f"predicted tip solid; S_TG = {config.S_TG}", 30)
    return _out(np.vstack([legend, grid]), path)


# -- 3. joints and TBG gains over time -----------------------------------------------------------
def _nice_ticks(lo: float, hi: float, n: int = 5) -> np.ndarray:
    span = hi - lo
    if not span > 0:
        return np.array([lo])
    raw = span / n
    mag = 10 ** np.floor(np.log10(raw))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), default=raw)
    return np.arange(np.ceil(lo / step) * step, hi + 1e-9 * span, step)


def _plot(size, t, series, *, colors, labels=None, title="", ylabel="", dashed=None, legend_cols=5,
          ylim=None) -> np.ndarray:
    """A line plot (RGB) with axes, ticks, title and legend."""
    w, h = size
    img = np.full((h, w, 3), 255, np.uint8)
    left, right, top, bottom = 62, 12, 26, 34 + (18 * int(np.ceil(len(labels) / legend_cols)) if labels else 0)
    x0, x1, y0, y1 = left, w - right, top, h - bottom
    ys = [np.asarray(s, float) for s in series]
    finite = np.concatenate([y[np.isfinite(y)] for y in ys]) if ys else np.zeros(0)
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if ylim is not None:
        lo, hi = float(ylim[0]), float(ylim[1])
        ys = [np.clip(y, lo, hi) for y in ys]
    if hi - lo < 1e-9:
        lo, hi = lo - 0.5, hi + 0.5
    pad = 0.05 * (hi - lo)
    lo, hi = lo - pad, hi + pad
    t = np.asarray(t, float)
    t0, t1 = float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0
    X = lambda v: x0 + (np.asarray(v) - t0) / (t1 - t0) * (x1 - x0)  # noqa: E731
    Y = lambda v: y1 - (np.asarray(v) - lo) / (hi - lo) * (y1 - y0)  # noqa: E731
    for v in _nice_ticks(lo, hi):
        yy = int(round(float(Y(v))))
        cv2.line(img, (x0, yy), (x1, yy), (232, 232, 232), 1)
        _text(img, f"{v:.4g}", (4, yy + 4), 0.38, (90, 90, 90))
    for v in _nice_ticks(t0, t1, 8):
        xx = int(round(float(X(v))))
        cv2.line(img, (xx, y1), (xx, y1 + 4), (90, 90, 90), 1)
        _text(img, f"{v:.3g}", (xx - 10, y1 + 17), 0.38, (90, 90, 90))
    cv2.rectangle(img, (x0, y0), (x1, y1), (120, 120, 120), 1)
    for k, y in enumerate(ys):
        good = np.isfinite(y)
        _polyline(img, np.column_stack([X(t[good]), Y(y[good])]), colors[k % len(colors)], 2,
                  dashed=bool(dashed and dashed[k]))
    _text(img, title, (x0, 18), 0.5, (30, 30, 30))
    if ylabel:
        _text(img, ylabel, (x1 - 8 * len(ylabel) - 4, 18), 0.4, (90, 90, 90))
    if labels:
        cw = (x1 - x0) // legend_cols
        for k, lab in enumerate(labels):
            r, c = divmod(k, legend_cols)
            lx, ly = x0 + c * cw, y1 + 32 + 18 * r
            cv2.line(img, (lx, ly - 4), (lx + 18, ly - 4), colors[k % len(colors)], 3)
            _text(img, lab, (lx + 22, ly), 0.38, (50, 50, 50))
    return img


def joints_and_gains_png(snapshot, path=None, *, width: int = 1200, time_label: str = "mental time (TBG units)"
                         ) -> np.ndarray:
    """Figs. 10 and 16: the predicted tip along x, y, z (mm; the virtual trajectory dashed), the
    10 joint angles (deg; J0-J2 trunk, J3-J9 left arm) and the TBG gains over mental time, of one
    mental simulation (a :class:`~shapeshaper.learning.MentalSnapshot` with ``t``,
    ``q``, ``tbg_gain``)."""
    if snapshot.t is None or snapshot.q is None:
        raise InvalidArgumentError("this mental simulation kept no joint trajectory to plot")
    t = np.asarray(snapshot.t, float)
    step = max(1, len(t) // 2000)
    t = t[::step]
    tip = 1000.0 * np.asarray(snapshot.p_tip_world, float)[::step]
    virt = 1000.0 * np.asarray(snapshot.p_virtual_world, float)[::step]
    pw = (width - 2 * 6) // 3
    axes = []
    for a, name in enumerate("XYZ"):
        axes.append(_plot((pw, 230), t, [tip[:, a], virt[:, a]], colors=[(20, 20, 120), (150, 150, 255)],
                          labels=["predicted tip", "virtual"], dashed=[False, True], legend_cols=2,
                          title=f"{name} (mm)", ylabel=name.lower()))
    top = np.hstack([axes[0], np.full((230, 6, 3), 255, np.uint8), axes[1], np.full((230, 6, 3), 255, np.uint8),
                     axes[2]])
    top = _pad_to(top, width)
    q = np.degrees(np.asarray(snapshot.q, float)[::step])
    joint_names = getattr(snapshot, "joint_names", None) or (
        config.DRIVEN_JOINTS if q.shape[1] == len(config.DRIVEN_JOINTS) else tuple(f"q{j}" for j in range(q.shape[1])))
    names = [f"J{j} {n}" for j, n in enumerate(joint_names)][: q.shape[1]]
    joints = _plot((width, 330), t, list(q.T), colors=PALETTE, labels=names,
                   title=f"joint angles (deg) over {time_label}")
    parts = [_title_strip(width, f"{snapshot.label}: S = {snapshot.score:.3f}" if np.isfinite(snapshot.score)
                          else snapshot.label), top, joints]
    if snapshot.tbg_gain is not None:
        g = np.asarray(snapshot.tbg_gain, float)[::step]
        top_g = float(np.percentile(g[np.isfinite(g)], 99.0)) * 1.5 if np.isfinite(g).any() else 1.0
        clipped = bool(np.nanmax(g) > top_g) if np.isfinite(g).any() else False
        gains = _plot((width, 250), t, list(g.T), colors=PALETTE, labels=[f"TBG {k + 1}" for k in range(g.shape[1])],
                      title=f"TBG gains (1/time unit) over {time_label}"
                            + (f" - clipped at {top_g:.3g}: each gain peaks at its deadline" if clipped else ""),
                      ylim=(0.0, top_g) if clipped else None)
        parts.append(gains)
    return _out(np.vstack(parts), path)


# -- 4. the ink over the demonstration ------------------------------------------------------------
def ink_over_demo_png(ink, demo, data=None, path=None, *, cmg=None, margin_mm: float = 15.0, zoom: float | None = None,
                      note: str = "") -> np.ndarray:
    """The paper as the ink left it, under the teacher's placed demonstration (pen-down samples of
    the demonstration mapped onto the paper, translucent green) and, given ``cmg``, its labelled
    critical points; cropped to the drawing plus ``margin_mm`` and zoomed ``zoom`` times (None:
    the longer side about 600 px).

    Args:
        ink: the :class:`~shapeshaper.world.Ink` of the drawing.
        demo: the :class:`~shapeshaper.lesson.demonstration.Demonstration` (its placement and timeline).
        data: the room's ``MjData`` (the paper's pose, to map world points onto it; None: the
            sheet at rest, at the home keyframe).
        note: appended to the title (e.g. which attempt the sheet is).
    """
    if data is None:  # the sheet at rest: the home keyframe
        import mujoco

        data = mujoco.MjData(ink.model)
        mujoco.mj_resetDataKeyframe(ink.model, data, ink.model.key("home").id)
        mujoco.mj_kinematics(ink.model, data)
    tex = ink.texture_image().copy()
    tl = demo.timeline
    p_world = tl.p_world(demo.placement)
    demo_tx = []
    for k in sorted(set(int(s) for s in tl.stroke if s >= 0)):
        sel = (tl.stroke == k) & (tl.lift_m <= 1e-4)
        if sel.sum() >= 1:
            demo_tx.append(ink.paper_mm_to_texel(ink.world_to_paper_mm(data, p_world[sel])))
    ink_tx = [ink.paper_mm_to_texel(s) for s in ink.all_strokes()]
    pts = np.concatenate(demo_tx + ink_tx) if (demo_tx or ink_tx) else np.array([[tex.shape[1] / 2, tex.shape[0] / 2]])
    m = margin_mm / ink.mm_per_texel[0]
    c0, r0 = np.maximum(np.floor(pts.min(axis=0) - m).astype(int), 0)
    c1, r1 = np.minimum(np.ceil(pts.max(axis=0) + m).astype(int), [tex.shape[1] - 1, tex.shape[0] - 1])
    overlay = tex.copy()
    for s in demo_tx:
        _polyline(overlay, s, DEMO_RGB, max(2, int(round(1.2 / ink.mm_per_texel[0]))))
    out = cv2.addWeighted(overlay, DEMO_ALPHA, tex, 1.0 - DEMO_ALPHA, 0)
    inked = tex.astype(np.int16).sum(axis=2) < 3 * 128  # the ink stays on top of the demonstration
    out[inked] = tex[inked]
    crop = out[r0:r1 + 1, c0:c1 + 1]
    if zoom is None:  # the longer side ~600 px
        zoom = float(np.clip(600.0 / max(crop.shape[:2]), 1.0, 8.0))
    img = cv2.resize(crop, (int(crop.shape[1] * zoom), int(crop.shape[0] * zoom)), interpolation=cv2.INTER_AREA
                     if zoom < 1 else cv2.INTER_LINEAR).copy()
    if cmg is not None and len(cmg.critical_points):
        cps = ink.paper_mm_to_texel(ink.world_to_paper_mm(data, cmg.positions_world))
        for i, (cp, p) in enumerate(zip(cmg.critical_points, cps)):
            q = ((p - (c0, r0)) + 0.5) * zoom - 0.5
            col = cp_colour_rgb(cp.type)
            cv2.circle(img, tuple(np.round(q).astype(int)), 8, col, 2, AA)
            _text(img, f"{i}:{cp.type}", q + (10, -8), 0.5, col)
    bar = 10.0 / ink.mm_per_texel[0] * zoom
    h = img.shape[0]
    cv2.line(img, (10, h - 12), (int(10 + bar), h - 12), (60, 60, 60), 2)
    _text(img, "10 mm", (10, h - 18), 0.4, (60, 60, 60))
    n_pts = sum(len(s) for s in ink.all_strokes())
    text = f"ink ({len(ink.all_strokes())} strokes, {n_pts} points) over the demonstration '{demo.name}' (green)"
    text += f", {note}" if note else ""
    (tw, _), _ = cv2.getTextSize(text, FONT, 0.6, 1)
    title = _title_strip(max(img.shape[1], tw + 20), text)
    return _out(np.vstack([title, _pad_to(img, title.shape[1])]), path)


# -- all of a lesson ----------------------------------------------------------------------------
def lesson_pictures(summary, out, *, snapshots=None, body=None) -> dict:
    """Write the pictures of a lesson (a :class:`~shapeshaper.lesson.teach.LessonSummary`) into
    folder ``out``: ``demonstration.png``, ``mental_montage.png``, ``joints_gains.png`` (the learned
    simulation of the stroke with the most TBGs) and, if it drew, ``ink_over_demo.png`` (the sheet of the
    drawing kept, as ``ink.png``). Returns name -> path.

    ``snapshots``: the mental simulations to show (default: each stroke's learned one, replayed
    by :func:`~shapeshaper.learning.learned_simulations`)."""
    out = Path(out)
    paths = {}
    demo, obs = getattr(summary, "demonstration", None), summary.observation
    if demo is not None:
        demonstration_png(demo, obs, out / "demonstration.png")
        paths["demonstration_png"] = str(out / "demonstration.png")
    if snapshots is None and summary.drawing is not None:
        body = body or getattr(summary, "body_model", None)
        if body is None:
            from shapeshaper.motor import BodyModel
            from shapeshaper.world.model import load_model

            body = BodyModel.from_model(load_model())
        snapshots = learned_simulations(summary.drawing, obs.cmg, body)
    snapshots = list(snapshots or [])
    if snapshots:
        mental_montage_png(snapshots, obs.cmg.plane, out / "mental_montage.png",
                           title=f"'{summary.shape}': mental simulations")
        paths["mental_montage_png"] = str(out / "mental_montage.png")
        with_q = [s for s in snapshots if s.q is not None and s.t is not None]
        if with_q:
            most = max(with_q, key=lambda s: 0 if s.tbg_gain is None else s.tbg_gain.shape[1])  # most TBGs
            joints_and_gains_png(most, out / "joints_gains.png")
            paths["joints_gains_png"] = str(out / "joints_gains.png")
    real = getattr(summary, "real", None)
    if real is not None and demo is not None:
        made = getattr(real, "drawings_made", 1)
        note = f"attempt {real.kept_attempt} of {made} (kept)" if made > 1 else ""
        ink_over_demo_png(real.ink, demo, None, out / "ink_over_demo.png", cmg=obs.cmg, note=note)
        paths["ink_over_demo_png"] = str(out / "ink_over_demo.png")
    return paths
