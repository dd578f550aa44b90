"""The room in a recording: the MuJoCo model's visual geoms, bodies and eyes.

:class:`SceneLog` logs the room's visual geoms once as static assets under
``world/bodies/<body>/<geom>`` (robot meshes as ``rr.Mesh3D`` from ``model.mesh_vert`` /
``mesh_face``; boxes, planes, spheres, ellipsoids, capsules, cylinders of the room), the eyes'
pinholes, and the bodies' and eyes' poses (world frame, m).
"""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr

from shapeshaper.inspect.schema import EYE_NAMES
from shapeshaper.inspect.timeline import TimelineLog, timed

__all__ = ["GEOM_GROUPS_SHOWN", "SceneLog", "body_name", "geom_entity", "geom_archetype", "xyzw"]

GEOM_GROUPS_SHOWN = (0, 2, 3)
"""MuJoCo geom groups logged: room, robot visual, head (group 4 = collision capsules, 1 = hidden)."""


def geom_entity(model: mujoco.MjModel, g: int) -> str:
    """Entity path of geom ``g``: ``world/bodies/<body>/<geom name>`` (an unnamed mesh geom is
    named after its mesh, ``<mesh>_g<id>``; any other unnamed geom ``geom<id>``)."""
    b = int(model.geom_bodyid[g])
    name = model.geom(g).name
    if not name:
        t = int(model.geom_type[g])
        name = (f"{model.mesh(int(model.geom_dataid[g])).name}_g{g}" if t == mujoco.mjtGeom.mjGEOM_MESH
                else f"geom{g}")
    return f"world/bodies/{body_name(model, b)}/{name}"


def body_name(model: mujoco.MjModel, b: int) -> str:
    """Entity name of body ``b``: its MuJoCo name, ``body<id>`` if unnamed."""
    return model.body(b).name or f"body{b}"


def xyzw(quat_wxyz) -> rr.Quaternion:
    """A MuJoCo quaternion (w, x, y, z) as rerun's quaternion (x, y, z, w)."""
    w, x, y, z = (float(v) for v in quat_wxyz)
    return rr.Quaternion(xyzw=[x, y, z, w])


def _rgba8(rgba) -> tuple[int, ...]:
    c = np.clip(np.asarray(rgba, float), 0.0, 1.0)
    return tuple(int(round(255 * v)) for v in c)


def _vertex_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    n = np.zeros_like(v)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])  # area-weighted face normals
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(ln > 0, ln, 1.0)


def geom_archetype(model: mujoco.MjModel, g: int):
    """The rerun archetype drawing geom ``g`` in its own frame (m), in its material's colour;
    None for a geom type not drawn."""
    t = int(model.geom_type[g])
    mat = int(model.geom_matid[g])
    rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
    col = _rgba8(rgba)
    s = model.geom_size[g]
    G = mujoco.mjtGeom
    if t == G.mjGEOM_MESH:
        m = int(model.geom_dataid[g])
        va, vn = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
        fa, fnum = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
        v = np.asarray(model.mesh_vert[va:va + vn], np.float32)
        f = np.asarray(model.mesh_face[fa:fa + fnum], np.uint32)
        return rr.Mesh3D(vertex_positions=v, triangle_indices=f, vertex_normals=_vertex_normals(v, f),
                         albedo_factor=col)
    if t == G.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[s], colors=[col], fill_mode="solid")
    if t == G.mjGEOM_PLANE:
        hx = s[0] if s[0] > 0 else 2.0
        hy = s[1] if s[1] > 0 else 2.0
        return rr.Boxes3D(half_sizes=[[hx, hy, 1e-4]], colors=[col], fill_mode="solid")
    if t == G.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[s[0]] * 3], colors=[col], fill_mode="solid")
    if t == G.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[s[:3]], colors=[col], fill_mode="solid")
    if t == G.mjGEOM_CAPSULE:  # MuJoCo: centred, half-length s[1] along z; rerun: from the origin along +z
        return rr.Capsules3D(lengths=[2 * s[1]], radii=[s[0]], translations=[[0, 0, -s[1]]], colors=[col],
                             fill_mode="solid")
    if t == G.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * s[1]], radii=[s[0]], colors=[col], fill_mode="solid")
    return None


class SceneLog(TimelineLog):
    """Logs the room: its geometry once, and its bodies' and eyes' poses.

    After :meth:`log_scene`: ``_model`` (the room's model), ``_bodies`` ((id, entity name) of each
    body with a logged geom, the world body excepted), ``_tip_site`` (the brush tip's site),
    ``_contact_geoms`` (brush tip and paper geoms) and ``_pen_body`` ((id, name, rerun quaternion)
    of the teacher's pen, if logged).
    """

    def __init__(self, rec: rr.RecordingStream):
        super().__init__(rec)
        self._model: mujoco.MjModel | None = None
        self._bodies: list[tuple[int, str]] = []
        self._tip_site = -1
        self._contact_geoms: tuple[int, int] | None = None
        self._pen_body: tuple[int, str, rr.Quaternion] | None = None

    @timed
    def log_scene(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """The room's visual geoms, once, as static assets under ``world/bodies/<body>/<geom>``,
        and every body's and eye's pose now, on every timeline (the start of each stage).
        Logged once: later calls do nothing."""
        if self._model is not None:
            return
        self._model = model
        self._log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        bodies = set()
        for g in range(model.ngeom):
            if int(model.geom_group[g]) not in GEOM_GROUPS_SHOWN:
                continue
            b = int(model.geom_bodyid[g])
            path = geom_entity(model, g)
            arch = geom_archetype(model, g)
            if arch is None:
                continue
            self._log(path, rr.Transform3D(translation=model.geom_pos[g], quaternion=xyzw(model.geom_quat[g])),
                      arch, static=True)
            bodies.add(b)
        self._bodies = [(b, body_name(model, b)) for b in sorted(bodies) if b != 0]
        self._tip_site = model.site("brush_tip").id
        pb = model.body("teacher_pen").id
        self._pen_body = (pb, body_name(model, pb), xyzw(data.xquat[pb])) if pb in bodies else None
        self._contact_geoms = (model.geom("brush_tip_geom").id, model.geom("paper").id)
        for eye in EYE_NAMES:
            cam = model.camera(eye)
            w, h = (int(v) for v in model.cam_resolution[cam.id])
            f = (h / 2.0) / np.tan(np.radians(model.cam_fovy[cam.id]) / 2.0)
            self._log(f"world/eyes/{eye}", rr.Pinhole(focal_length=float(f), width=w, height=h,
                                                      principal_point=[w / 2.0, h / 2.0],
                                                      camera_xyz=rr.ViewCoordinates.RUB, image_plane_distance=0.08),
                      static=True)
        self._at(**{k: 0 for k in ("babble_pose", "demo_frame", "mental_sim")}, physics_time=float(data.time),
                 lesson_time=0.0)
        self._log_poses(data)
        self.rec.reset_time()

    def _log_poses(self, data: mujoco.MjData) -> None:
        """Every logged body's and eye's pose in ``data``, on the current timelines."""
        for b, name in self._bodies:
            self._log(f"world/bodies/{name}", rr.Transform3D(translation=data.xpos[b],
                                                             quaternion=xyzw(data.xquat[b])))
        m = self._model
        assert m is not None
        for eye in EYE_NAMES:
            c = m.camera(eye).id
            self._log(f"world/eyes/{eye}", rr.Transform3D(translation=data.cam_xpos[c],
                                                          mat3x3=data.cam_xmat[c].reshape(3, 3)))
