"""The robot's eyes: offscreen stereo rendering of the drawing room (headless, EGL).

Images are RGB ``uint8`` arrays of shape (240, 320, 3), row 0 at the top. Pixel convention
everywhere in shapeshaper: pixel (column i, row j) has its centre at (u, v) = (i, j), v downward.
The head geoms (the eyes sit inside the head) are in geom group 3, hidden from the eye cameras.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from shapeshaper import config

__all__ = ["EYES", "EyeCamera", "StereoRenderer", "true_camera", "world_to_pixel"]

EYES = ("left_eye", "right_eye")


@dataclass(frozen=True)
class EyeCamera:
    """A pinhole camera in the world (evaluation truth; the robot learns its own DLT).

    Attributes:
        K: 3x3 intrinsics in the pixel-centre convention, px.
        R_world_cam: rotation of the camera frame (x right, y down, z forward) in the world.
        p_cam_world: camera centre in the world, m.
        width, height: image size, px.
    """

    K: np.ndarray
    R_world_cam: np.ndarray
    p_cam_world: np.ndarray
    width: int
    height: int

    def project(self, p_world: np.ndarray) -> np.ndarray:
        """Pixel coordinates (N, 2) of world points (N, 3)."""
        return world_to_pixel(self, p_world)

    def depth(self, p_world: np.ndarray) -> np.ndarray:
        """Depth of world points along the optical axis, m."""
        p = np.atleast_2d(p_world) - self.p_cam_world
        return p @ self.R_world_cam[:, 2]


def true_camera(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> EyeCamera:
    """The simulator's camera ``name`` as a pinhole model (needs ``mj_kinematics``/``mj_camlight``)."""
    cam = model.camera(name)
    w, h = (int(v) for v in model.cam_resolution[cam.id])
    fovy = np.radians(model.cam_fovy[cam.id])
    f = (h / 2.0) / np.tan(fovy / 2.0)
    # MuJoCo's frustum is symmetric about the image centre, i.e. (w/2, h/2) in pixel-corner
    # coordinates; in the pixel-centre convention that is (w/2 - 1/2, h/2 - 1/2).
    K = np.array([[f, 0.0, w / 2.0 - 0.5], [0.0, f, h / 2.0 - 0.5], [0.0, 0.0, 1.0]])
    R_mj = data.cam_xmat[cam.id].reshape(3, 3)  # MuJoCo camera: x right, y up, looks along -z
    R_world_cam = R_mj @ np.diag([1.0, -1.0, -1.0])  # -> x right, y down, z forward
    return EyeCamera(K, R_world_cam, data.cam_xpos[cam.id].copy(), w, h)


def world_to_pixel(camera: EyeCamera, p_world: np.ndarray) -> np.ndarray:
    """Pinhole projection of world points (N, 3), m, to the camera's pixels (N, 2), px."""
    p = (np.atleast_2d(p_world) - camera.p_cam_world) @ camera.R_world_cam
    uvw = p @ camera.K.T
    return uvw[:, :2] / uvw[:, 2:3]


class StereoRenderer:
    """Renders both eyes offscreen. One OpenGL context: use from one thread; ``close()`` it.

    Args:
        model: the drawing-room model.
        eyes: camera names, default ``("left_eye", "right_eye")``.
    """

    def __init__(self, model: mujoco.MjModel, eyes: tuple[str, ...] = EYES):
        self.model = model
        self.eyes = tuple(eyes)
        w, h = (int(v) for v in model.cam_resolution[model.camera(self.eyes[0]).id])
        if (w, h) == (0, 0):
            w, h = config.EYE_WIDTH_PX, config.EYE_HEIGHT_PX
        self.width, self.height = w, h
        self._renderer = mujoco.Renderer(model, height=h, width=w)
        self._option = mujoco.MjvOption()
        self._option.geomgroup[:] = 0
        self._option.geomgroup[0] = 1  # the room
        self._option.geomgroup[2] = 1  # the robot's visual geoms (group 3, the head, stays hidden)
        self._option.sitegroup[:] = 0
        self._buffers = {eye: np.zeros((h, w, 3), np.uint8) for eye in self.eyes}

    def render(self, data: mujoco.MjData, eye: str) -> np.ndarray:
        """RGB image (H, W, 3) uint8 of one eye; the returned array is a fresh copy."""
        self._renderer.update_scene(data, camera=eye, scene_option=self._option)
        return self._renderer.render(out=self._buffers[eye]).copy()

    def render_pair(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) RGB images."""
        return self.render(data, self.eyes[0]), self.render(data, self.eyes[1])

    def upload_texture(self, tex_id: int) -> None:
        """Send ``model.tex_data`` of texture ``tex_id`` to this renderer's GL context (after the
        texture was changed in place, e.g. ink painted into the paper)."""
        r = self._renderer
        r._gl_context.make_current()
        mujoco.mjr_uploadTexture(self.model, r._mjr_context, int(tex_id))

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> StereoRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - best effort
        try:
            self.close()
        except BaseException:  # a Ctrl-C landing here must not make the interpreter exit by SIGINT
            pass
