"""Ink: where the brush touched the paper, as strokes in paper coordinates and as the paper's texture.

At every physics step :meth:`Ink.on_step` looks for contacts between geom ``brush_tip_geom`` and
geom ``paper`` whose normal force exceeds ``InkConfig.force_threshold_n``. Each such step leaves
one ink point at the contact point (the force-weighted mean of the pair's contact points),
expressed in **paper coordinates**: millimetres in the paper geom's own frame, origin at the
sheet's centre, x along its width (world +x at rest), y up (world +z). The sheet rides on the
sponge spring, so the world point is transformed with the paper geom's current pose
(``data.geom_xpos``, ``data.geom_xmat``); the depth along the paper normal is dropped.

Points form strokes: contact lost for more than ``break_steps`` physics steps ends a stroke
(shorter losses - a bristle bouncing - are bridged). The strokes are painted as dark anti-aliased
lines ``brush_width_mm`` wide into the sheet's own texture, shaped like the 2-D texture
``paper_ink`` of the visual film ``paper_face`` (``scenes/drawing_room.xml``: 800 x 600 texels
over the 400 x 300 mm sheet, 0.5 mm per texel; texel column i, row j has its centre at paper
(x, y) = (-200 + 0.5 (i + 1/2), 150 - 0.5 (j + 1/2)) mm, row 0 at the top edge).

Each :class:`Ink` is one sheet: it owns its texture (several sheets of one room - the attempts
of a drawing - never overwrite each other). The board shows a sheet once it is put there:
:meth:`Ink.to_model` copies the sheet into ``model.tex_data`` (what every renderer of the model
uploads), :meth:`Ink.upload` also sends it to a renderer's GL context (a 1.4 MB copy: do it when
the eyes look, or every few frames if they watch).

The ink is the simulator's record of the drawing (what the paper would show); the robot itself
only ever sees it through its eyes (:mod:`shapeshaper.vision.ink_view`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import cv2
import mujoco
import numba
import numpy as np

from shapeshaper.errors import InvalidArgumentError, ShapeshaperError

__all__ = ["InkConfig", "Ink", "brush_paper_contact", "INK_RGB", "PAPER_TEXTURE", "PAPER_FACE_GEOM"]

PAPER_TEXTURE = "paper_ink"
"""Name of the paper's 2-D texture in the scene."""
PAPER_FACE_GEOM = "paper_face"
"""Name of the paper's visual film (carries the texture)."""
INK_RGB = (18, 18, 28)
"""Colour of dry ink in the texture (a blue-black), 0-255."""


@numba.njit(cache=True)
def _paint_segments(alpha, segs, radius):
    """Max-composite round-brush segments (M, 4: c0, r0, c1, r1 in texels) into ``alpha`` (uint8)."""
    h, w = alpha.shape
    for k in range(segs.shape[0]):
        c0, r0, c1, r1 = segs[k, 0], segs[k, 1], segs[k, 2], segs[k, 3]
        dc, dr = c1 - c0, r1 - r0
        ll = dc * dc + dr * dr
        lo_c = max(0, int(np.floor(min(c0, c1) - radius - 1.0)))
        hi_c = min(w - 1, int(np.ceil(max(c0, c1) + radius + 1.0)))
        lo_r = max(0, int(np.floor(min(r0, r1) - radius - 1.0)))
        hi_r = min(h - 1, int(np.ceil(max(r0, r1) + radius + 1.0)))
        for i in range(lo_r, hi_r + 1):
            for j in range(lo_c, hi_c + 1):
                t = 0.0
                if ll > 0.0:
                    t = ((j - c0) * dc + (i - r0) * dr) / ll
                    t = min(1.0, max(0.0, t))
                ec, er = j - (c0 + t * dc), i - (r0 + t * dr)
                cover = radius + 0.5 - np.sqrt(ec * ec + er * er)
                if cover > 0.0:
                    v = 255 if cover >= 1.0 else int(255.0 * cover + 0.5)
                    if v > alpha[i, j]:
                        alpha[i, j] = v


@dataclass(frozen=True)
class InkConfig:
    """How contacts become ink.

    Attributes:
        force_threshold_n: smallest normal force of the brush-paper contact that leaves ink, N
            (the drawing press is ~0.5-1 N; a graze below this leaves nothing).
        brush_width_mm: width of the painted line, mm (the 6 mm bristle ball flattened by ~1 N).
        break_steps: contact lost for more than this many physics steps ends a stroke.
        tip_geom, paper_geom: the geoms whose contact leaves ink.
    """

    force_threshold_n: float = 0.05
    brush_width_mm: float = 3.5
    break_steps: int = 5
    tip_geom: str = "brush_tip_geom"
    paper_geom: str = "paper"

    def __post_init__(self) -> None:
        if not (self.force_threshold_n >= 0.0 and np.isfinite(self.force_threshold_n)):
            raise InvalidArgumentError(f"ink force threshold must be >= 0 N, got {self.force_threshold_n}")
        if not (self.brush_width_mm > 0.0):
            raise InvalidArgumentError(f"brush width must be > 0 mm, got {self.brush_width_mm}")
        if self.break_steps < 0:
            raise InvalidArgumentError(f"break_steps must be >= 0, got {self.break_steps}")


def brush_paper_contact(model: mujoco.MjModel, data: mujoco.MjData, tip_id: int, paper_id: int,
                        force6: np.ndarray | None = None) -> tuple[float, np.ndarray | None]:
    """Total normal force (N) of the contacts between geoms ``tip_id`` and ``paper_id``, and their
    force-weighted world contact point (m; None without a pressing contact)."""
    n = data.ncon
    if n == 0:  # the brush in the air: most steps
        return 0.0, None
    f6 = np.zeros(6) if force6 is None else force6
    contacts = data.contact  # one view of all contacts' fields, not a struct per contact
    geoms, efc, pos = contacts.geom.tolist(), contacts.efc_address, contacts.pos
    total, p = 0.0, np.zeros(3)
    for i in range(n):
        g1, g2 = geoms[i]
        if not ((g1 == tip_id and g2 == paper_id) or (g1 == paper_id and g2 == tip_id)):
            continue
        if efc[i] < 0:
            continue
        mujoco.mj_contactForce(model, data, i, f6)
        fn = float(f6[0])
        if fn > 0.0:
            total += fn
            p += fn * pos[i]
    return total, (p / total if total > 0.0 else None)


class Ink:
    """One sheet of paper on the board of a drawing room and the ink on it. Creating one takes a
    fresh sheet with its own texture; the model's texture (what the eyes render) is left as it
    is until the sheet is put on the board (:meth:`to_model`, :meth:`upload`).

    Args:
        model: the room's model (the sheet's frames, and the texture :meth:`to_model` writes).
        cfg: thresholds and brush width.

    Attributes (after drawing):
        strokes: list of (N_i, 2) arrays, paper mm (see the module docstring).
        strokes_force: list of (N_i,) normal forces, N.
        strokes_time: list of (N_i,) simulation times, s.
        strokes_world: list of (N_i, 3) world contact points, m (evaluation).
    """

    def __init__(self, model: mujoco.MjModel, cfg: InkConfig = InkConfig()):
        self.model = model
        self.cfg = cfg
        self._tip = model.geom(cfg.tip_geom).id
        self._paper = model.geom(cfg.paper_geom).id
        self.tex_id = model.texture(PAPER_TEXTURE).id
        self.width_tx = int(model.tex_width[self.tex_id])
        self.height_tx = int(model.tex_height[self.tex_id])
        self.nchannel = int(model.tex_nchannel[self.tex_id])
        adr = int(model.tex_adr[self.tex_id])
        n = self.width_tx * self.height_tx * self.nchannel
        self._tex_model = model.tex_data[adr:adr + n].reshape(self.height_tx, self.width_tx, self.nchannel)
        if not np.shares_memory(self._tex_model, model.tex_data):  # pragma: no cover - binding change
            raise RuntimeError("model.tex_data slicing made a copy: cannot put a sheet on the board")
        self._blank = np.full_like(self._tex_model, 255)  # a fresh sheet: white texels (the material tints them)
        self._tex = self._blank.copy()  # this sheet's texture
        face = model.geom(PAPER_FACE_GEOM)
        self.paper_size_mm = (2000.0 * float(face.size[0]), 2000.0 * float(face.size[2]))
        self.mm_per_texel = (self.paper_size_mm[0] / self.width_tx, self.paper_size_mm[1] / self.height_tx)
        self._force6 = np.zeros(6)
        self.clear()

    # -- recording ------------------------------------------------------------------------------
    def clear(self) -> None:
        """Remove all ink from this sheet (strokes and texture; put it on the board again,
        :meth:`upload`, for the eyes to see a clean sheet)."""
        self.strokes: list[np.ndarray] = []
        self.strokes_force: list[np.ndarray] = []
        self.strokes_time: list[np.ndarray] = []
        self.strokes_world: list[np.ndarray] = []
        self._cur: list[tuple[float, float, float, float, float, float, float]] | None = None
        self._since_contact = 0
        self._alpha = np.zeros((self.height_tx, self.width_tx), np.uint8)
        self._painted: list[int] = []  # per stroke: points already painted
        self._tex[...] = self._blank

    def contact(self, data: mujoco.MjData) -> tuple[float, np.ndarray | None]:
        """(total normal force N, force-weighted world contact point or None) of brush and paper now."""
        return brush_paper_contact(self.model, data, self._tip, self._paper, self._force6)

    def on_step(self, data: mujoco.MjData) -> float:
        """Record the ink of the current physics state (call after every ``mj_step``).

        Returns the total brush-paper normal force, N (0 without contact).
        """
        force, p_world = self.contact(data)
        if p_world is not None and force > self.cfg.force_threshold_n:
            xy = self.world_to_paper_mm(data, p_world)
            if self._cur is None:
                self._cur = []
            self._cur.append((float(xy[0]), float(xy[1]), float(force), float(data.time), float(p_world[0]),
                              float(p_world[1]), float(p_world[2])))
            self._since_contact = 0
        elif self._cur is not None:
            self._since_contact += 1
            if self._since_contact > self.cfg.break_steps:
                self._end_stroke()
        return force

    def add_stroke(self, xy_mm: np.ndarray, force_n: float = 1.0) -> None:
        """Put a stroke of ink directly on the paper (paper mm, (N, 2)): a reference sheet or a
        test pattern, no brush involved. Closes any stroke being drawn first."""
        xy = np.asarray(xy_mm, float).reshape(-1, 2)
        if len(xy) == 0 or not np.all(np.isfinite(xy)):
            raise InvalidArgumentError("an ink stroke needs >= 1 finite (x, y) point in mm")
        self.finish()
        self.strokes.append(xy.copy())
        self.strokes_force.append(np.full(len(xy), float(force_n)))
        self.strokes_time.append(np.full(len(xy), np.nan))
        self.strokes_world.append(np.full((len(xy), 3), np.nan))

    def finish(self) -> None:
        """Close the current stroke (end of a drawing)."""
        if self._cur is not None:
            self._end_stroke()

    def _end_stroke(self) -> None:
        a = np.asarray(self._cur, float)
        self.strokes.append(a[:, 0:2].copy())
        self.strokes_force.append(a[:, 2].copy())
        self.strokes_time.append(a[:, 3].copy())
        self.strokes_world.append(a[:, 4:7].copy())
        self._cur = None
        self._since_contact = 0

    def all_strokes(self) -> list[np.ndarray]:
        """Finished strokes plus the one being drawn, paper mm."""
        out = list(self.strokes)
        if self._cur:
            out.append(np.asarray(self._cur, float)[:, 0:2])
        return out

    @property
    def n_points(self) -> int:
        return sum(len(s) for s in self.all_strokes())

    @property
    def n_drawing(self) -> int:
        """Points of the stroke being drawn (0 when the brush is not drawing one)."""
        return len(self._cur) if self._cur else 0

    def drawing_stroke(self, n_points: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The first ``n_points`` (None: all) points of the stroke being drawn: paper mm (N, 2)
        and world contact points (N, 3), m; empty arrays when no stroke is being drawn."""
        a = np.asarray(self._cur[:n_points] if self._cur else np.zeros((0, 7)), float).reshape(-1, 7)
        return a[:, 0:2], a[:, 4:7]

    # -- frames ---------------------------------------------------------------------------------
    def world_to_paper_mm(self, data: mujoco.MjData, p_world: np.ndarray) -> np.ndarray:
        """Paper coordinates (mm) of world points (3,) or (N, 3), m, with the sheet where it is now."""
        R = data.geom_xmat[self._paper].reshape(3, 3)
        if np.ndim(p_world) == 1:  # one point (every contact step): no batch indexing
            local = (p_world - data.geom_xpos[self._paper]) @ R  # R^T (p - x)
            return np.array((1000.0 * local[0], 1000.0 * local[2]))
        p_local = (np.asarray(p_world) - data.geom_xpos[self._paper]) @ R
        return 1000.0 * p_local[:, [0, 2]]

    def paper_mm_to_world(self, data: mujoco.MjData, xy_mm: np.ndarray) -> np.ndarray:
        """World points (N, 3), m, on the paper's front surface at paper coordinates (N, 2), mm."""
        xy = np.atleast_2d(np.asarray(xy_mm, float)) / 1000.0
        half_t = float(self.model.geom_size[self._paper][1])
        local = np.column_stack([xy[:, 0], np.full(len(xy), -half_t), xy[:, 1]])
        R = data.geom_xmat[self._paper].reshape(3, 3)
        return data.geom_xpos[self._paper] + local @ R.T

    def paper_mm_to_texel(self, xy_mm: np.ndarray) -> np.ndarray:
        """Texel coordinates (column, row) of paper points (N, 2), mm (texel centres at integers)."""
        xy = np.atleast_2d(np.asarray(xy_mm, float))
        col = (xy[:, 0] + 0.5 * self.paper_size_mm[0]) / self.mm_per_texel[0] - 0.5
        row = (0.5 * self.paper_size_mm[1] - xy[:, 1]) / self.mm_per_texel[1] - 0.5
        return np.column_stack([col, row])

    # -- the texture ----------------------------------------------------------------------------
    def paint(self) -> int:
        """Paint the ink not painted yet into this sheet's texture; returns the texels that changed.

        Each ink segment covers the texels whose centre lies within half the brush width of it
        (a round brush), with a one-texel linear edge (anti-aliasing).
        """
        strokes = self.all_strokes()
        while len(self._painted) < len(strokes):
            self._painted.append(0)
        segs = []
        for k, s in enumerate(strokes):
            start = self._painted[k]
            if start >= len(s):
                continue
            first = max(0, start - 1)  # join to the last painted point
            px = self.paper_mm_to_texel(s[first:])
            if len(px) == 1:
                segs.append(np.hstack([px, px]))
            else:
                segs.append(np.hstack([px[:-1], px[1:]]))
            self._painted[k] = len(s)
        if not segs:
            return 0
        radius = 0.5 * self.cfg.brush_width_mm / self.mm_per_texel[0]
        before = self._alpha.copy()
        _paint_segments(self._alpha, np.ascontiguousarray(np.concatenate(segs)), radius)
        changed = self._alpha != before
        a = self._alpha[changed].astype(np.float32)[:, None] / 255.0
        ink = np.asarray(INK_RGB[: self.nchannel], np.float32)
        self._tex[changed] = np.round(self._blank[changed] * (1.0 - a) + ink * a).astype(np.uint8)
        return int(changed.sum())

    def to_model(self) -> None:
        """Put this sheet on the board: paint, then copy its texture into ``model.tex_data`` (the
        paper every renderer of the model uploads; another sheet there is replaced)."""
        self.paint()
        self._tex_model[...] = self._tex

    def upload(self, renderer) -> None:
        """Put this sheet on the board (:meth:`to_model`) and send it to a renderer's GL context
        (a ``StereoRenderer``): what the eyes see from then on."""
        self.to_model()
        renderer.upload_texture(self.tex_id)

    def texture_image(self) -> np.ndarray:
        """This sheet's painted texture (H, W, 3) RGB uint8, row 0 at the paper's top edge (a copy)."""
        self.paint()
        return self._tex[..., :3].copy()

    def save_png(self, path: str | os.PathLike) -> Path:
        """Write this sheet (its texture, 0.5 mm per pixel) as a PNG, atomically; returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        img = cv2.cvtColor(self.texture_image(), cv2.COLOR_RGB2BGR)
        ok, buf = cv2.imencode(".png", img)
        if not ok:  # pragma: no cover
            raise ShapeshaperError(f"could not encode the paper as PNG for {path}")
        from shapeshaper.atomic import write_bytes

        write_bytes(path, buf.tobytes())
        return path
