"""Writing the eyes' frames as video (OpenCV): the demonstration films that ``demo`` and
``teach`` save beside their results.

Ground floor: imports only OpenCV and the standard library.
"""

from __future__ import annotations

from pathlib import Path

import cv2

__all__ = ["write_video"]


def write_video(path: Path, frames, fps: float) -> Path:
    """Write RGB frames (N, H, W, 3), uint8, as an mp4 (mp4v) file at ``fps`` frames per second;
    PNG frames in a folder named like the file (without suffix) if no codec is available. Returns
    the path written (the file or that folder)."""
    h, w = frames.shape[1:3]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), float(fps), (w, h))  # type: ignore[attr-defined]
    if not writer.isOpened():  # pragma: no cover - codec missing
        folder = path.with_suffix("")
        folder.mkdir(parents=True, exist_ok=True)
        for i, f in enumerate(frames):
            cv2.imwrite(str(folder / f"{i:04d}.png"), cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
        return folder
    try:
        for f in frames:
            writer.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
    finally:
        writer.release()
    return path
