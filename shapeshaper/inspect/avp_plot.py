"""Pictures of a shape and its AVP, like the paper's Fig. 5 (OpenCV, no display needed).

Left panel: the drawn trace with its labelled critical points; right panel: the AVP graph (CPs as
nodes at their places, drawn edges solid, pen-up edges dashed). ``*`` marks the starting point.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from shapeshaper.atomic import write_bytes
from shapeshaper.ct.graph import ShapeGraph
from shapeshaper.ct.palette import cp_colour_bgr

__all__ = ["render_avp", "save_avp_png"]


def render_avp(strokes, graph: ShapeGraph, *, y_up: bool | None = None, panel_px: int = 420) -> np.ndarray:
    """An RGB image ``(panel_px, 2 panel_px, 3)`` uint8 of the trace and its AVP side by side.

    ``strokes`` and the graph's positions are in the same units (any); ``y_up`` (default: the
    graph's) says whether the second coordinate grows upwards."""
    import cv2

    y_up = graph.y_up if y_up is None else y_up
    raws = [np.asarray(s, dtype=float).reshape(-1, 2) for s in strokes]
    pts = np.concatenate(raws + [graph.positions]) if len(graph) else np.concatenate(raws)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = max(float((hi - lo).max()), 1e-9)
    margin = 36
    scale = (panel_px - 2 * margin) / span
    centre = 0.5 * (lo + hi)

    def px(p: np.ndarray) -> np.ndarray:
        p = np.atleast_2d(p)
        u = (p[:, 0] - centre[0]) * scale + panel_px / 2
        v = (p[:, 1] - centre[1]) * scale
        v = panel_px / 2 - v if y_up else panel_px / 2 + v
        return np.round(np.column_stack((u, v)) * 4).astype(np.int32)  # 2 fractional bits

    img = np.full((panel_px, 2 * panel_px, 3), 255, np.uint8)
    aa, sh = cv2.LINE_AA, 2
    for r in raws:
        cv2.polylines(img, [px(r).reshape(-1, 1, 2)], False, (150, 150, 150), 2, aa, sh)
    right = np.array([panel_px * 4, 0], np.int32)
    pos = [px(cp.pos)[0] for cp in graph.points]
    for e in graph.edges:
        a, b = pos[e.src] + right, pos[e.dst] + right
        if e.kind == "pen":
            n = max(int(np.hypot(*(b - a)) / 4 / 8), 1)
            for k in range(0, n, 2):
                p0 = a + (b - a) * k // n
                p1 = a + (b - a) * min(k + 1, n) // n
                cv2.line(img, tuple(int(v) for v in p0), tuple(int(v) for v in p1), (170, 170, 170), 1, aa, sh)
        else:
            cv2.line(img, tuple(int(v) for v in a), tuple(int(v) for v in b), (90, 90, 90), 2, aa, sh)
    font = cv2.FONT_HERSHEY_SIMPLEX
    for i, (cp, p) in enumerate(zip(graph.points, pos)):
        col = cp_colour_bgr(cp.type)  # drawn in BGR, returned as RGB
        for off in (np.array([0, 0], np.int32), right):
            q = p + off
            cv2.circle(img, tuple(int(v) for v in q), 5 * 4, col, 2, aa, sh)
            c = (int(q[0]) // 4 + 7, int(q[1]) // 4 - 7)
            cv2.putText(img, cp.type, c, font, 0.55, col, 1, aa)
        if i == 0:  # the start: '*'
            q = p // 4
            for ang in (0, 60, 120):
                d = np.array([np.cos(np.radians(ang)), np.sin(np.radians(ang))]) * 9
                cv2.line(img, (int(q[0] - d[0]), int(q[1] - d[1])), (int(q[0] + d[0]), int(q[1] + d[1])),
                         (0, 0, 0), 2, aa)
    cv2.line(img, (panel_px, 0), (panel_px, panel_px), (220, 220, 220), 1)
    cv2.putText(img, "trace", (10, 22), font, 0.6, (80, 80, 80), 1, aa)
    cv2.putText(img, f"AVP: {graph}", (panel_px + 10, 22), font, 0.5, (80, 80, 80), 1, aa)
    return img[:, :, ::-1].copy()


def save_avp_png(path: str | os.PathLike, strokes, graph: ShapeGraph, **kw) -> Path:
    """Write :func:`render_avp` as a PNG at ``path``, atomically; returns the path written."""
    import cv2

    rgb = render_avp(strokes, graph, **kw)
    ok, buf = cv2.imencode(".png", rgb[:, :, ::-1])
    if not ok:  # pragma: no cover
        raise OSError("PNG encoding failed")
    return write_bytes(path, buf.tobytes())
