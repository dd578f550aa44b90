"""``shapeshaper render``: the two eyes' images of the drawing room at the home pose."""

from __future__ import annotations

from pathlib import Path

import typer

from shapeshaper.errors import UserError

__all__ = ["register", "render_home"]


def render_home(out: Path, overview: bool = True) -> list[Path]:
    """Write ``left.png`` and ``right.png`` (and ``overview.png``) of the home pose into ``out``."""
    import cv2
    import mujoco

    from shapeshaper.world.room import DrawingRoom

    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot create output folder {out}: {exc.strerror}") from exc
    written = []
    with DrawingRoom() as room:
        left, right = room.render_pair()
        images = {"left.png": left, "right.png": right}
        if overview:
            r = mujoco.Renderer(room.model, height=480, width=640)
            try:
                opt = mujoco.MjvOption()
                opt.geomgroup[3] = 1  # the head too
                r.update_scene(room.data, camera="overview", scene_option=opt)
                images["overview.png"] = r.render()
            finally:
                r.close()
    for name, rgb in images.items():
        path = out / name
        tmp = path.with_suffix(".tmp.png")
        if not cv2.imwrite(str(tmp), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
            raise UserError(f"cannot write {path}")
        tmp.replace(path)
        written.append(path)
    return written


def register(app: typer.Typer) -> None:
    @app.command()
    def render(
        out: Path = typer.Option(..., "--out", help="Folder for left.png, right.png and overview.png."),
    ) -> None:
        """Render both eyes (320x240) of the drawing room at the home pose."""
        for path in render_home(out):
            typer.echo(str(path))
