"""The skeleton of a mask of ink and its polylines: thinning to one-cell-wide lines, the branches
between their junctions and ends, spurs pruned, and each line as an ordered polyline of cells.

:func:`thin` is Zhang-Suen thinning (compiled); :func:`skeleton_polylines` walks the thinned
cells. Cell units throughout; :mod:`~shapeshaper.vision.ink_view` maps them onto the paper.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from shapeshaper.shapes.geometry import path_length

__all__ = ["thin", "skeleton_polylines"]


@numba.njit(cache=True)
def _thin(img):
    """Zhang-Suen thinning of a binary image (uint8 0/1), in place; border cells must be 0."""
    h, w = img.shape
    changed = True
    marks = np.zeros((h * w, 2), np.int64)
    while changed:
        changed = False
        for step in range(2):
            n = 0
            for i in range(1, h - 1):
                for j in range(1, w - 1):
                    if img[i, j] == 0:
                        continue
                    p2, p3, p4 = img[i - 1, j], img[i - 1, j + 1], img[i, j + 1]
                    p5, p6, p7 = img[i + 1, j + 1], img[i + 1, j], img[i + 1, j - 1]
                    p8, p9 = img[i, j - 1], img[i - 1, j - 1]
                    b = p2 + p3 + p4 + p5 + p6 + p7 + p8 + p9
                    if b < 2 or b > 6:
                        continue
                    a = ((p2 == 0 and p3 == 1) + (p3 == 0 and p4 == 1) + (p4 == 0 and p5 == 1)
                         + (p5 == 0 and p6 == 1) + (p6 == 0 and p7 == 1) + (p7 == 0 and p8 == 1)
                         + (p8 == 0 and p9 == 1) + (p9 == 0 and p2 == 1))
                    if a != 1:
                        continue
                    if step == 0:
                        if p2 * p4 * p6 != 0 or p4 * p6 * p8 != 0:
                            continue
                    else:
                        if p2 * p4 * p8 != 0 or p2 * p6 * p8 != 0:
                            continue
                    marks[n, 0] = i
                    marks[n, 1] = j
                    n += 1
            for k in range(n):
                img[marks[k, 0], marks[k, 1]] = 0
            if n > 0:
                changed = True
    return img


def thin(mask: np.ndarray) -> np.ndarray:
    """One-cell-wide skeleton (bool) of a binary mask (Zhang & Suen 1984)."""
    m = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), np.uint8)
    m[1:-1, 1:-1] = np.asarray(mask, bool)
    return _thin(m)[1:-1, 1:-1].astype(bool)


_NB = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


def _neighbours(sk: np.ndarray, p: tuple[int, int]) -> list[tuple[int, int]]:
    """Skeleton cells m-adjacent to ``p``: 4-neighbours, and diagonal neighbours not already
    joined through a shared 4-neighbour (so a staircase is a simple path, not a chain of triangles)."""
    i, j = p
    h, w = sk.shape

    def on(a, b):
        return 0 <= a < h and 0 <= b < w and bool(sk[a, b])

    out = []
    for di, dj in _NB:
        a, b = i + di, j + dj
        if not on(a, b):
            continue
        if di != 0 and dj != 0 and (on(i + di, j) or on(i, j + dj)):
            continue
        out.append((a, b))
    return out


def _branches(sk: np.ndarray) -> tuple[list[list[tuple[int, int]]], set]:
    """Cut the skeleton at its nodes (degree != 2) into branches (lists of (row, col) cells, each
    running node to node, or a closed loop)."""
    pts = list(zip(*np.nonzero(sk)))
    deg = {p: len(_neighbours(sk, p)) for p in pts}
    nodes = {p for p, d in deg.items() if d != 2}
    # clusters of adjacent junction cells act as one junction: keep them all as nodes
    seen_edges: set = set()
    branches = []
    prev: tuple[int, int] | None
    for n in nodes:
        for q in _neighbours(sk, n):
            if (n, q) in seen_edges:
                continue
            path = [n, q]
            seen_edges.add((n, q))
            seen_edges.add((q, n))
            prev, cur = n, q
            while cur not in nodes:
                nxt = [r for r in _neighbours(sk, cur) if r != prev and (cur, r) not in seen_edges]
                if not nxt:
                    break
                # prefer 4-neighbours (the staircase), then the straightest
                nxt.sort(key=lambda r: abs(r[0] - cur[0]) + abs(r[1] - cur[1]))
                r = nxt[0]
                seen_edges.add((cur, r))
                seen_edges.add((r, cur))
                path.append(r)
                prev, cur = cur, r
            branches.append(path)
    # closed loops without any node
    visited = {p for b in branches for p in b}
    for p in pts:
        if p in visited or deg[p] != 2:
            continue
        path = [p]
        visited.add(p)
        prev, cur = None, p
        while True:
            nxt = [r for r in _neighbours(sk, cur) if r != prev and r not in visited]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            visited.add(cur)
            path.append(cur)
        path.append(p)
        branches.append(path)
    return branches, nodes


def _length(path) -> float:
    return path_length(path)


def _leaving(cb, n: int = 6) -> np.ndarray:
    """Unit direction along a branch ((row, col) cells, a list or an array) from its first cell,
    over ``n`` cells."""
    b = np.asarray(cb, float)
    d = b[min(len(b) - 1, n)] - b[0]
    return d / max(float(np.linalg.norm(d)), 1e-9)


def _corner_tip(spur, cell_branches, arm_cells: int = 6) -> bool:
    """Whether a short spur (free end first) is the tip of a corner rather than a blot: at its
    junction exactly two other branches leave, less than 90 deg apart over ``arm_cells`` or twice
    that (a turn sharper than a right angle; near the junction thinning rounds the corner, and
    where a cusp's arms part they bend apart before they run on as drawn), and the spur points
    away from both (a cusp's tip, or two strokes' meeting, which a thick line fills in and
    thinning leaves as a spur)."""
    j = spur[-1]
    arms = []
    for cb in cell_branches:
        if cb is spur or cb[::-1] == list(spur):
            continue
        for end, body in ((cb[0], cb), (cb[-1], cb[::-1])):
            if max(abs(end[0] - j[0]), abs(end[1] - j[1])) <= 1:
                arms.append(body)
    if len(arms) != 2:
        return False
    out = _leaving(spur[::-1])
    for n in (arm_cells, 2 * arm_cells):
        a, b = _leaving(arms[0], n), _leaving(arms[1], n)
        if float(a @ b) > 0.0:
            # one arm's line going straight on past where the other ends on it is a T's stem,
            # not a corner's tip: the tip of a corner lies between its arms
            off = sorted(math.degrees(math.acos(min(1.0, max(-1.0, -float(out @ d))))) for d in (a, b))
            if off[0] <= TEE_STRAIGHT_DEG and off[1] >= 3.0 * max(off[0], 15.0):
                return False
            mean = (a + b) / max(float(np.hypot(*(a + b))), 1e-9)
            return float(out @ mean) < -0.5
    return False


TEE_STRAIGHT_DEG = 20.0
"""A spur within this of one arm's line carried straight on (and three times as far from the
other's, 45 deg at least) is that line going on past a T, not a corner's tip, deg."""

BAND_PART_DEG = 60.0
"""Two lines run along a band when both leave each of its junctions within this of the band's own
direction carried on, deg."""


def _band_sides(branches, k: int, junction: set, ends: dict, find, band_cells: float, arm_cells: int):
    """For a branch ``k`` joining two three-way junctions: the two lines that run along it and
    part at both ends (:func:`skeleton_polylines`), as ``((left at the first end, left at the
    last end), (right, right))`` branch ends, or None."""
    b = branches[k]
    if band_cells <= 0 or _length(b) < band_cells:
        return None
    c0, c1 = (tuple(int(v) for v in b[i]) for i in (0, -1))
    if c0 not in junction or c1 not in junction:
        return None
    j0, j1 = find(c0), find(c1)
    if j0 == j1 or len(ends.get(j0, ())) != 3 or len(ends.get(j1, ())) != 3:
        return None
    u = b[-1] - b[0]
    u = u / max(float(np.hypot(*u)), 1e-9)  # along the band, first end to last
    cos_part = float(np.cos(np.radians(BAND_PART_DEG)))
    sides = []
    for j, back in ((j0, -u), (j1, u)):  # the band carried on past each end
        arms = [m for m in ends[j] if m[0] != k]
        if len(arms) != 2:
            return None
        # over ``arm_cells`` (two line widths): near the junction thinning bends the arms apart
        d = [_leaving(branches[kk] if ss == 0 else branches[kk][::-1], arm_cells) for kk, ss in arms]
        if min(float(x @ back) for x in d) < cos_part:
            return None
        cross = [float(u[0] * x[1] - u[1] * x[0]) for x in d]
        if cross[0] * cross[1] >= 0.0:
            return None
        sides.append((arms[0], arms[1]) if cross[0] > 0 else (arms[1], arms[0]))
    return (sides[0][0], sides[1][0]), (sides[0][1], sides[1][1])


def skeleton_polylines(sk: np.ndarray, *, spur_cells: float = 8.0, min_cells: float = 4.0,
                       merge_cells: float = 0.0, band_cells: float = 0.0, depth=None,
                       tip_out=None) -> list[np.ndarray]:
    """Polylines (N_i, 2) of (col, row) cells along a skeleton: branches cut at nodes, spurs
    pruned, branches joined through junctions by the straightest continuation.

    Two lines crossing thin into two three-way junctions a few cells apart, joined by a short
    branch, rather than one four-way junction: two three-way junctions joined by a branch shorter
    than ``merge_cells`` (about two lines' widths) are one crossing, and that branch is dropped,
    so the crossing lines continue straight through it. Junctions of more lines (strokes leaving
    from a crossing) are left as they are.

    A short free branch at the tip of a corner sharper than a right angle (:func:`_corner_tip`: a
    cusp's tip, or where two strokes meet, filled in by the line's width; shorter than
    ``max(spur_cells, merge_cells)``) is not pruned: the line is drawn up to it and back, the
    corner's two arms joined through it. ``tip_out((col, row),
    (dcol, drow))``, if given, moves the tip cell outward along the spur's direction to the
    corner's apex (the ink view: where the brush's centre was). A short branch carrying one arm's
    line straight on (:data:`TEE_STRAIGHT_DEG`) is no corner's tip: that line goes on past where
    the other ends on it (a T), and the branch is kept when it is longer than a blot's spur.

    Two lines that touch and run together for a while (a contact drawn with the brush's width)
    fuse into one *band*: a branch at least ``band_cells`` long (0: never) between two three-way
    junctions, where at each end both other branches carry the band on within
    :data:`BAND_PART_DEG` and leave it on opposite sides. Both lines run along it: the band is
    drawn twice, once by the line on each side, which comes in on that side at one end and leaves
    on the same side at the other (lines that touch part the way they came; lines crossing at so
    shallow an angle read the same way). Each line's copy lies off the band's centre toward its
    own side, half a cell (two lines, not one drawn twice) or, with ``depth`` (each cell's
    distance to the ink's edge, cells: the mask's distance transform), by how much wider than a
    line the band is there, if more.
    """
    sk = np.asarray(sk, bool).copy()
    # a corner's tip, filled in by the line's width, runs up to about two widths (``merge_cells``)
    # beyond the junction where its arms part: the arms of a cusp leave its tip together
    tip_cells = max(spur_cells, merge_cells)
    # prune free spurs (end point to junction, short), repeatedly; the tip of a corner is kept
    tips: set = set()
    for _ in range(3):
        cell_branches, nodes = _branches(sk)
        deg = {p: len(_neighbours(sk, p)) for p in nodes}
        removed = False
        for cb in cell_branches:
            a, z = cb[0], cb[-1]
            one_free = (deg.get(a, 2) == 1) != (deg.get(z, 2) == 1)  # one end free, the other a junction
            if one_free and _length(cb) < tip_cells:
                spur = cb if deg.get(a) == 1 else cb[::-1]  # free end first
                if _corner_tip(spur, cell_branches, int(max(6.0, merge_cells))):
                    tips.add(spur[0])
                    continue
                if _length(cb) >= spur_cells:  # too long for a blot: a branch of its own
                    continue
                for p in spur[:-1]:  # keep the junction cell
                    sk[p] = False
                removed = True
        if not removed:
            break
    cell_branches, nodes = _branches(sk)
    # a corner's tip is drawn there and back: the spur becomes a loop at its junction, which the
    # pairing below joins to the corner's two arms
    branches: list[np.ndarray] = []
    tip_loops: set[int] = set()  # indices of the corners' tips, drawn there and back
    for cb in cell_branches:
        if len(cb) < 2:
            continue
        at_junction = len(_neighbours(sk, cb[0])) >= 3 or len(_neighbours(sk, cb[-1])) >= 3
        if tips & {cb[0], cb[-1]} and at_junction and _length(cb) < tip_cells:  # still a corner's tip
            tip_arm = np.asarray(cb if cb[-1] in tips else cb[::-1], float)  # junction to tip
            if tip_out is not None:
                d = tip_arm[-1] - tip_arm[max(0, len(tip_arm) - 7)]
                d = d / max(float(np.hypot(*d)), 1e-9)
                apex = np.asarray(tip_out(tip_arm[-1][::-1], d[::-1]), float)[::-1]  # (col, row) -> (row, col)
                tip_arm = np.vstack([tip_arm, apex[None]])
            tip_loops.add(len(branches))
            branches.append(np.vstack([tip_arm, tip_arm[-2::-1]]))
        else:
            branches.append(np.asarray(cb, float))
    # join branches at junctions: group branch ends by the junction cluster they touch
    junction = {p for p in nodes if len(_neighbours(sk, p)) >= 3}
    clusters: dict = {}
    for p in junction:  # union adjacent junction cells
        clusters[p] = p
    def find(p):
        while clusters[p] != p:
            clusters[p] = clusters[clusters[p]]
            p = clusters[p]
        return p
    for p in junction:
        for q in _neighbours(sk, p):
            if q in junction:
                clusters[find(p)] = find(q)
    def end_cells(b):
        return (int(b[0][0]), int(b[0][1])), (int(b[-1][0]), int(b[-1][1]))

    n_ends: dict = {}
    for b in branches:
        for c in end_cells(b):
            if c in junction:
                n_ends[find(c)] = n_ends.get(find(c), 0) + 1
    # a crossing: two three-way junctions joined by a short branch (and nothing else merged in)
    bridges = set()
    for k, b in enumerate(branches):
        a, z = end_cells(b)
        if (a in junction and z in junction and find(a) != find(z) and _length(b) < merge_cells
                and n_ends.get(find(a)) == 3 and n_ends.get(find(z)) == 3):
            n_ends[find(a)] = n_ends[find(z)] = 0  # each junction is merged once
            clusters[find(a)] = find(z)
            bridges.add(k)
    ends: dict = {}
    for k, b in enumerate(branches):
        if k in bridges:
            continue
        for side in (0, 1):
            cell = tuple(int(v) for v in (b[0] if side == 0 else b[-1]))
            if cell in junction:
                ends.setdefault(find(cell), []).append((k, side))
    # direction leaving the junction along each branch (over ~6 cells)
    def out_dir(k, side):
        return _leaving(branches[k] if side == 0 else branches[k][::-1])
    line_half = float(np.median(np.asarray(depth, float)[sk])) if depth is not None and sk.any() else 0.0
    link: dict = {}
    for k in range(len(branches)):  # bands: drawn twice, once by each line running along them
        if k in bridges:
            continue
        sides = _band_sides(branches, k, junction, ends, find, band_cells, int(max(6.0, merge_cells)))
        if sides is None or any(m in link for pair in sides for m in pair):
            continue
        (l0, l1), (r0, r1) = sides
        twin = len(branches)
        band = branches[k]
        t = np.gradient(band, axis=0)
        t /= np.maximum(np.hypot(t[:, 0], t[:, 1]), 1e-9)[:, None]
        left = np.column_stack([-t[:, 1], t[:, 0]])  # (row, col): cross(along, left) > 0
        off = np.full((len(band), 1), 0.5)
        if depth is not None:
            cells = band.astype(int)
            off = np.maximum(np.asarray(depth, float)[cells[:, 0], cells[:, 1]] - line_half, 0.5)[:, None]
        branches[k] = band + off * left
        branches.append(band - off * left)
        along = [(k, 0), (k, 1), (twin, 0), (twin, 1)]
        for e0, e1 in ((l0, (k, 0)), ((k, 1), l1), (r0, (twin, 0)), ((twin, 1), r1)):
            link[e0], link[e1] = e1, e0
        for j in (find(tuple(int(v) for v in band[0])), find(tuple(int(v) for v in band[-1]))):
            ends[j] = [m for m in ends[j] if m not in link and m not in along]
    for _, members in ends.items():
        free = list(members)
        loops = [k for k in tip_loops if (k, 0) in free and (k, 1) in free]
        if len(loops) == 1 and len(free) == 4:  # a corner: one arm, up to its tip and back, the other arm
            k = loops[0]
            a, b = [m for m in free if m[0] != k]
            link[a], link[(k, 0)] = (k, 0), a
            link[(k, 1)], link[b] = b, (k, 1)
            continue
        while len(free) >= 2:
            best, pair = 2.0, None
            for i in range(len(free)):
                for j in range(i + 1, len(free)):
                    if free[i][0] == free[j][0] and len(free) > 2:
                        continue
                    c = float(out_dir(*free[i]) @ out_dir(*free[j]))  # -1 = straight through
                    if c < best:
                        best, pair = c, (free[i], free[j])
            if pair is None or best > 0.5:  # sharper than 60 deg: not a continuation
                break
            link[pair[0]] = pair[1]
            link[pair[1]] = pair[0]
            free.remove(pair[0])
            free.remove(pair[1])
    # walk chains of linked branches
    used = [k in bridges for k in range(len(branches))]
    out = []
    def walk(k, side):
        """Start at branch k entering from its ``side`` end; follow links from the other end."""
        pts = []
        while k is not None and not used[k]:
            used[k] = True
            b = branches[k] if side == 0 else branches[k][::-1]
            pts.append(b if not pts else b[1:])
            nxt = link.get((k, 1 - side))
            if nxt is None:
                break
            k, side = nxt
        return np.concatenate(pts)
    order = sorted(range(len(branches)), key=lambda k: ((k, 0) in link) + ((k, 1) in link))
    for k in order:  # chain starts first (a branch with a free end)
        if used[k]:
            continue
        side = 0 if (k, 0) not in link else 1
        out.append(walk(k, side))
    return [p[:, ::-1].copy() for p in out if _length(p) >= min_cells]  # (row, col) -> (col, row)
