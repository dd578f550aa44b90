"""The coarse polyline on which meetings between parts of a drawing are found.

All strokes that are not dots, resampled to about ``coarse_resolution`` points per shape size, with
the arc position of every vertex, its segments, the distances between all vertices and how far the
path between two vertices of one stroke went (its excursion). Lengths in the input's units.
"""

from __future__ import annotations

import numpy as np

from shapeshaper.ct.meeting_kernels import coarse_matrices, coarse_polyline_kernel, nearest_arc_vertex
from shapeshaper.ct.params import CTParams
from shapeshaper.ct.stroke import ResampledStroke

__all__ = ["CoarsePolyline", "point_segment_distance"]


def point_segment_distance(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distances ``(P, S)`` from points ``pts`` ``(P, 2)`` to segments ``a -> b`` ``(S, 2)`` (their
    units), and the segment parameter in [0, 1] of the nearest point."""
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    ll = abx * abx + aby * aby
    inv = 1.0 / np.where(ll > 0, ll, 1.0)
    apx = pts[:, 0:1] - a[None, :, 0]
    apy = pts[:, 1:2] - a[None, :, 1]
    t = np.clip((apx * abx + apy * aby) * inv, 0.0, 1.0)
    dx = apx - t * abx
    dy = apy - t * aby
    return np.sqrt(dx * dx + dy * dy), t


class CoarsePolyline:
    """Coarse polyline of all non-dot strokes, with the arc position of every vertex.

    Attributes:
        vx, vy, s, k: the vertices' coordinates (contiguous arrays), their arc positions in their
            stroke, their stroke numbers.
        first, last: stroke number -> index of its first and last vertex.
        seg_v: index of the first vertex of each segment; ``a``, ``b``: the segments' ends
            ``(S, 2)`` (built when asked for);
            ``sk``: their stroke; ``s0``, ``s1``: arc positions of their ends; ``segment_ends``:
            the ends as contiguous coordinate arrays ``(ax, ay, bx, by)``.
        d: ``(V, V)`` distances between vertices; ``seg_len``: the longest segment.
        exc: ``(V, V)`` excursion: the farthest the path between vertices ``v`` and ``w`` of one
            stroke goes from ``v`` (zero between strokes, never used there).
        ``d`` and ``exc`` are set by :meth:`fill_matrices` (``None`` and empty before), or by the
        :class:`~shapeshaper.ct.meeting_scene.MeetingScene` of a drawing whose parts never come
        close (``exc`` in the rows its meeting steps read, no ``d``).
    """

    def __init__(self, strokes: list[ResampledStroke], size: float, p: CTParams):
        ks = [st.k for st in strokes]
        strides = [max(1, int(round((size / p.coarse_resolution) / float(st.s[1] - st.s[0])))) if len(st.q) > 1 else 1
                   for st in strokes]
        starts = [0]
        for st in strokes:
            starts.append(starts[-1] + len(st.q))
        if len(strokes) == 1:
            q, s = strokes[0].q, strokes[0].s
        else:
            q, s = np.concatenate([st.q for st in strokes]), np.concatenate([st.s for st in strokes])
        fv, fs, ints, seg_len = coarse_polyline_kernel(
            np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(s, dtype=float),
            np.array(starts, dtype=np.int64), np.array(strides, dtype=np.int64), np.array(ks, dtype=np.int64))
        n_v, n_s, n_r = fv.shape[1], fs.shape[1], len(ks)
        self.vx, self.vy, self.s = fv[0], fv[1], fv[2]
        self.segment_ends: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = (fs[0], fs[1], fs[2], fs[3])
        self.s0, self.s1 = fs[4], fs[5]
        self.k = ints[:n_v]
        self.seg_v = ints[n_v : n_v + n_s]
        self.sk = ints[n_v + n_s : n_v + 2 * n_s]
        first, last = ints[n_v + 2 * n_s : n_v + 2 * n_s + n_r], ints[n_v + 2 * n_s + n_r :]
        self.seg_len = float(seg_len)
        self.first: dict[int, int] = dict(zip(ks, first.tolist()))
        self.last: dict[int, int] = dict(zip(ks, last.tolist()))
        self._runs = (first, last)
        self.d: np.ndarray | None = None
        self.exc: np.ndarray = np.zeros((0, 0))

    @property
    def a(self) -> np.ndarray:
        """The segments' first ends, ``(S, 2)``."""
        return np.column_stack(self.segment_ends[:2])

    @property
    def b(self) -> np.ndarray:
        """The segments' second ends, ``(S, 2)``."""
        return np.column_stack(self.segment_ends[2:])

    def fill_matrices(self) -> None:
        """Computes :attr:`d` and :attr:`exc` (:func:`~shapeshaper.ct.meeting_kernels.coarse_matrices`)."""
        self.d, self.exc = coarse_matrices(self.vx, self.vy, *self._runs)

    def vertex_at(self, k: int, s_val: float) -> int:
        """The vertex of stroke ``k`` nearest to arc position ``s_val``."""
        return int(nearest_arc_vertex(self.s, self.first[k], self.last[k], float(s_val)))

    def point_on_segment(self, j: int, t: float) -> float:
        """Arc position of the point at parameter ``t`` of segment ``j``."""
        return self.s0[j] + t * (self.s1[j] - self.s0[j])
