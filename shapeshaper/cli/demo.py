"""``shapeshaper demo``: the teacher draws; the robot watches and forms its AVPs and CMG."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from shapeshaper.cli.board import ARM_HELP, BODY_HELP, OFFSET_HELP, TILT_HELP, TIP_HELP, board_pose, body_choice

__all__ = ["register", "demo_summary"]


def _avp_json(graph) -> list[dict]:
    out = []
    for cp in graph.points:
        d = {"type": cp.type, "stroke": int(cp.stroke), "index": int(cp.index),
             "pos": [round(float(cp.pos[0]), 3), round(float(cp.pos[1]), 3)]}
        if cp.orientation:
            d["orientation"] = cp.orientation
        out.append(d)
    return out


def demo_summary(demo, obs) -> dict:
    """The JSON summary of a demonstration and what the robot made of it."""
    return {
        "shape": demo.name,
        "frames": int(demo.n_frames),
        "rate_hz": float(demo.rate_hz),
        "placement": demo.placement.to_json(),
        "avp_left": _avp_json(obs.avp_left),
        "avp_right": _avp_json(obs.avp_right),
        "eyes_agree": bool(obs.eyes_agree),
        "cmg": obs.cmg.to_json(),
    }


def register(app: typer.Typer) -> None:
    @app.command()
    def demo(
        shape: str | None = typer.Option(None, "--shape", help="A built-in shape, lasa:NAME[/K] or kanji:字 "
                                            "(see `shapeshaper shapes`)."),
        text: str | None = typer.Option(None, "--text", help="Text in a Hershey single-stroke font."),
        shape_file: Path | None = typer.Option(None, "--shape-file", help="A trace (JSON) or SVG file."),
        out: Path = typer.Option(..., "--out", help="Folder for the eyes' videos and the tracks."),
        scale: float | None = typer.Option(None, "--scale", help="Size factor on the paper (> 0; default 1)."),
        size: float | None = typer.Option(None, "--size", help="Instead of --scale: the longest side of the "
                                             "drawing on the paper, mm."),
        as_json: bool = typer.Option(False, "--json", help="Print the placement, both AVPs and the CMG as JSON."),
        home: Path | None = typer.Option(None, "--home", help="Home folder (calibration cache)."),
        rrd: Path | None = typer.Option(None, "--rrd", help="Also write a rerun recording (.rrd) of the "
                                           "demonstration."),
        spawn: bool = typer.Option(False, "--spawn", help="With --rrd: also open the rerun viewer (needs a display)."),
        board_tilt: float = typer.Option(0.0, "--board-tilt", help=TILT_HELP),
        board_offset: float = typer.Option(0.0, "--board-offset", help=OFFSET_HELP),
        arm: str = typer.Option("left", "--arm", help=ARM_HELP),
        body: str = typer.Option("icub", "--body", help=BODY_HELP),
        tip: str | None = typer.Option(None, "--tip", help=TIP_HELP),
    ) -> None:
        """The teacher draws a shape; both eyes film it (30 fps); the robot extracts AVPs and the CMG."""
        from shapeshaper.atomic import write_json
        from shapeshaper.lesson.calibrate import get_calibration
        from shapeshaper.lesson.observe import watch
        from shapeshaper.media import write_video
        from shapeshaper.shapes import check_scale_or_size, choose_shape, scale_for_size
        from shapeshaper.world.room import DrawingRoom

        sh = choose_shape(shape, text, shape_file)
        board = board_pose(board_tilt, board_offset)
        drawer = body_choice(arm, body, tip)
        scale, size = check_scale_or_size(scale, size)
        if size is not None:
            scale_for_size(sh.trace, size)  # a shape without extent cannot be sized: refused before any work
        from shapeshaper.shapes.timing import demonstrate

        demonstrate(sh.trace)  # a demonstration too long to give is refused before any work
        from shapeshaper.home import ensure_writable

        ensure_writable(out, 4 << 20, what="output folder")  # before any work
        from shapeshaper.inspect import cli_recording

        with cli_recording(rrd, spawn) as recording, DrawingRoom(board=board, body=drawer) as room:
            calib, cached = get_calibration(home, room=room)
            if not cached:
                print("calibrated the eyes by babbling (cached for next time)", file=sys.stderr)
            dem, obs = watch(room, sh, calib, scale=scale, size_mm=size,
                             say=lambda line: print(line, file=sys.stderr))  # again, arm away, if it hid the pen
            if dem.placement.note:
                print(dem.placement.note, file=sys.stderr)
            if recording is not None:  # --rrd (shapeshaper.inspect)
                room.reset()
                recording.log_scene(room.model, room.data)
                recording.log_calibration(calib)
                recording.log_demonstration(dem, obs)
                recording.log_final(demo_summary(dem, obs))
        videos = {eye: str(write_video(out / f"{eye}_eye.mp4", frames, dem.rate_hz))
                  for eye, frames in (("left", dem.frames_left), ("right", dem.frames_right))}
        tracks = {
            "rate_hz": dem.rate_hz,
            "left": {"u": obs.track_left.u.tolist(), "v": obs.track_left.v.tolist(),
                     "lost": obs.track_left.lost.tolist()},
            "right": {"u": obs.track_right.u.tolist(), "v": obs.track_right.v.tolist(),
                      "lost": obs.track_right.lost.tolist()},
            "pen_down": obs.pen_down.tolist(),
        }
        write_json(out / "tracks.json", tracks)
        summary = demo_summary(dem, obs)
        summary["outputs"] = {"videos": videos, "tracks": str(out / "tracks.json")}
        from shapeshaper.inspect.pictures import demonstration_png

        demonstration_png(dem, obs, out / "demonstration.png")
        summary["outputs"]["picture"] = str(out / "demonstration.png")
        if recording is not None:
            summary["outputs"]["rrd"] = str(recording.path)
        write_json(out / "demo.json", summary)
        if as_json:
            typer.echo(json.dumps(summary))
            return
        typer.echo(f"{dem.name}: {dem.n_frames} frames at {dem.rate_hz:g} fps; placement {summary['placement']}")
        typer.echo(f"  AVP left  {' '.join(obs.avp_left.types)}")
        typer.echo(f"  AVP right {' '.join(obs.avp_right.types)}")
        typer.echo(f"  CMG       {' '.join(obs.cmg.types)}")
        typer.echo(f"  wrote {out}")
