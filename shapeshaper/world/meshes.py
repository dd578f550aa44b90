"""The official iCub meshes, decimated for fast software rendering, in a cache folder.

The robot MJCF (``assets/icub_mjcf``) names the official STL files of the ``icub-models``
package; no mesh file is kept in the repository. On first use each one is read from the
installed package, decimated to a face budget (fast-simplification, quadric error metric) and
written to the cache folder, which :func:`ensure_mesh_cache` returns for ``<compiler meshdir>``.

Cache folder: ``$SHAPESHAPER_CACHE`` if set, else ``$XDG_CACHE_HOME/shapeshaper`` (default
``~/.cache/shapeshaper``), then ``meshes/<key>`` where the key hashes the icub-models version, the
budgets and this module's algorithm version, so a change of any of them rebuilds the cache.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

from shapeshaper.errors import ModelError

__all__ = [
    "official_mesh_dir",
    "cache_root",
    "read_stl",
    "write_stl",
    "decimate",
    "face_budget",
    "ensure_mesh_cache",
]

_ALGORITHM_VERSION = "1"

# Face budgets for the parts the eyes see large (the left arm, the hand, the chest); every other
# mesh gets DEFAULT_BUDGET. The budgets let a stereo pair render at >= 200 pairs/s on
# a 2-core llvmpipe machine while the silhouettes stay recognisable.
_BUDGETS = {
    "sim_sea_2-5_l_hand_prt-binary.stl": 400,
    "sim_sea_2-5_l_wrist_pitch_prt-binary.stl": 200,
    "sim_sea_2-5_l_forearm_prt-binary.stl": 800,
    "sim_sea_2-5_l_elbow_prosup_prt-binary.stl": 300,
    "sim_sea_2-5_l_elbow_prt-binary.stl": 1000,
    "sim_sea_2-5_l_upper_arm_prt-binary.stl": 1000,
    "sim_sea_2-5_chest_bb_prt-binary.stl": 1500,
    "sim_sea_2-5_head_prt-binary.stl": 1200,
}
DEFAULT_BUDGET = 600


def official_mesh_dir() -> Path:
    """Folder of the official iCub STL meshes installed by the ``icub-models`` package."""
    try:
        import icub_models
    except ImportError as exc:  # pragma: no cover - a declared dependency
        raise ModelError("the icub-models package is not installed (pip install icub-models)") from exc
    urdf = Path(icub_models.get_model_file("iCubGazeboV2_5"))
    mesh_dir = urdf.parents[2] / "meshes" / "simmechanics"
    if not mesh_dir.is_dir():
        raise ModelError(f"icub-models meshes not found at {mesh_dir}")
    return mesh_dir


def cache_root() -> Path:
    """Root of shapeshaper's cache (meshes), created on demand."""
    env = os.environ.get("SHAPESHAPER_CACHE")
    if env:
        root = Path(env)
    else:
        root = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "shapeshaper"
    return root


def read_stl(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Read a binary STL file; return (vertices (V, 3) float64, faces (F, 3) int64), welded."""
    data = Path(path).read_bytes()
    if len(data) < 84:
        raise ModelError(f"{path}: not a binary STL file")
    n = int(np.frombuffer(data[80:84], np.uint32)[0])
    if len(data) != 84 + 50 * n:
        raise ModelError(f"{path}: not a binary STL file (size does not match {n} triangles)")
    rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    tri = np.frombuffer(data[84:], rec, count=n)["v"].reshape(-1, 3).astype(np.float64)
    verts, inverse = np.unique(tri, axis=0, return_inverse=True)
    faces = inverse.reshape(-1, 3).astype(np.int64)
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    return verts, faces[keep]


def write_stl(path: str | os.PathLike, verts: np.ndarray, faces: np.ndarray) -> None:
    """Write a binary STL file atomically (temporary file, then rename)."""
    tri = np.asarray(verts, np.float64)[np.asarray(faces)]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, norm, out=np.zeros_like(normals), where=norm > 0)
    rec = np.zeros(len(tri), np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    rec["n"] = normals
    rec["v"] = tri
    from shapeshaper.atomic import write_bytes

    header = b"shapeshaper decimated iCub mesh".ljust(80, b" ")
    write_bytes(path, header + np.uint32(len(tri)).tobytes() + rec.tobytes())


def decimate(verts: np.ndarray, faces: np.ndarray, target_faces: int) -> tuple[np.ndarray, np.ndarray]:
    """Reduce a triangle mesh to about ``target_faces`` faces (quadric edge collapse)."""
    if len(faces) <= target_faces:
        return verts, faces
    import fast_simplification

    reduction = 1.0 - target_faces / len(faces)
    v, f = fast_simplification.simplify(verts.astype(np.float32), faces.astype(np.int32), target_reduction=reduction)
    v = np.asarray(v, np.float64)
    f = np.asarray(f, np.int64)
    if len(f) < 4:  # degenerate result: keep the original rather than an empty mesh
        return verts, faces
    return v, f


def face_budget(filename: str) -> int:
    """Target face count of one official mesh file in the render cache."""
    return _BUDGETS.get(filename, DEFAULT_BUDGET)


def _cache_key(filenames: list[str]) -> str:
    try:
        from importlib.metadata import version

        icub_version = version("icub-models")
    except Exception:  # pragma: no cover
        icub_version = "unknown"
    h = hashlib.sha256()
    h.update(f"{_ALGORITHM_VERSION}|{icub_version}".encode())
    for name in sorted(filenames):
        h.update(f"|{name}:{face_budget(name)}".encode())
    return h.hexdigest()[:16]


def ensure_mesh_cache(filenames: list[str]) -> Path:
    """Make sure the decimated version of each official mesh exists; return the cache folder."""
    src_dir = official_mesh_dir()
    out = cache_root() / "meshes" / _cache_key(filenames)
    out.mkdir(parents=True, exist_ok=True)
    for name in filenames:
        dst = out / name
        if dst.exists():
            continue
        src = src_dir / name
        if not src.exists():
            raise ModelError(f"official mesh {name!r} not found in {src_dir}")
        verts, faces = read_stl(src)
        verts, faces = decimate(verts, faces, face_budget(name))
        write_stl(dst, verts, faces)
    return out
