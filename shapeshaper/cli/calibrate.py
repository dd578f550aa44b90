"""``shapeshaper calibrate``: learn the stereo calibration by babbling the arm (Appendix A)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from shapeshaper.cli.board import ARM_HELP, BODY_HELP, OFFSET_HELP, TILT_HELP, TIP_HELP, board_pose, body_choice
from shapeshaper.errors import UserError

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command()
    def calibrate(
        out: Path | None = typer.Option(None, "--out", help="Also write the calibration to this JSON file."),
        as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
        home: Path | None = typer.Option(None, "--home", help="Home folder (default $SHAPESHAPER_HOME or the "
                                            "user data folder); the calibration is cached there."),
        force: bool = typer.Option(False, "--force", help="Babble again even if a valid cached calibration exists."),
        poses: int = typer.Option(80, "--poses", help="Arm configurations to babble through (>= 6)."),
        seed: int = typer.Option(0, "--seed", help="Random seed of the babbling (>= 0)."),
        rrd: Path | None = typer.Option(None, "--rrd", help="Also write a rerun recording (.rrd) of the babbling "
                                           "(a cached calibration has no babbling to record: add --force)."),
        spawn: bool = typer.Option(False, "--spawn", help="With --rrd: also open the rerun viewer (needs a display)."),
        board_tilt: float = typer.Option(0.0, "--board-tilt", help=TILT_HELP),
        board_offset: float = typer.Option(0.0, "--board-offset", help=OFFSET_HELP),
        arm: str = typer.Option("left", "--arm", help=ARM_HELP),
        body: str = typer.Option("icub", "--body", help=BODY_HELP),
        tip: str | None = typer.Option(None, "--tip", help=TIP_HELP),
    ) -> None:
        """Babble the arm, track the brush's marker in both eyes, fit each eye's 11 DLT parameters."""
        from shapeshaper.home import resolve_home
        from shapeshaper.lesson.calibrate import BabbleConfig, calibration_file, calibration_fingerprint
        from shapeshaper.lesson.calibrate import calibrate as run
        from shapeshaper.vision.calib_io import load_cached_calibration, save_calibration

        if seed < 0:
            raise UserError(f"--seed must be >= 0, got {seed}")
        cfg = BabbleConfig(n_poses=poses, seed=seed)
        board = board_pose(board_tilt, board_offset)
        drawer = body_choice(arm, body, tip)  # the eyes of its scene; an iCub arm babbles for them
        home_dir = resolve_home(home)
        cache = home_dir / calibration_file(board, drawer.scene)
        calib = None if force else load_cached_calibration(cache, calibration_fingerprint(cfg, board, drawer.scene))
        cached = calib is not None
        seconds = 0.0
        result = None
        if calib is None:
            print("babbling...", file=sys.stderr)
            result = run(cfg=cfg, board=board, body=drawer)
            calib, seconds = result.calibration, result.seconds
            save_calibration(calib, cache)
        if rrd is not None or spawn:  # --rrd (shapeshaper.inspect)
            import mujoco

            from shapeshaper.inspect import cli_recording
            from shapeshaper.world.bodies import load_body_model

            with cli_recording(rrd, spawn) as recording:
                model = load_body_model(drawer.calibration_choice, board)
                data = mujoco.MjData(model)
                mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
                mujoco.mj_forward(model, data)
                recording.log_scene(model, data)
                recording.log_calibration(result if result is not None else calib)
                recording.log_final({"calibration": str(cache), "cached": cached,
                                     "reprojection_rms_px": list(calib.reprojection_rms_px)})
            if cached:
                print("the calibration was cached: the recording has no babbling views (use --force)",
                      file=sys.stderr)
        if out is not None:
            try:
                save_calibration(calib, out)
            except OSError as exc:
                raise UserError(f"cannot write {out}: {exc.strerror}") from exc
        ev = calib.meta.get("eval", {})
        if as_json:
            doc = calib.to_dict()
            doc.update({"cached": cached, "path": str(cache), "seconds": seconds})
            typer.echo(json.dumps(doc))
            return
        typer.echo(f"calibration {'(cached) ' if cached else ''}{cache}")
        typer.echo(f"  points used        {calib.n_points} (of {calib.meta.get('n_poses')} poses)")
        typer.echo(f"  reprojection RMS   left {calib.reprojection_rms_px[0]:.3f} px, right "
                   f"{calib.reprojection_rms_px[1]:.3f} px")
        if ev:
            typer.echo("  evaluation vs the simulator's truth (not used to calibrate):")
            typer.echo(f"    3-D RMS, calibration views   {ev['calib_points_3d_rms_mm']:.2f} mm")
            typer.echo(f"    3-D RMS, drawing-area grid   {ev['area_grid_3d_rms_mm']:.2f} mm "
                       f"(in the paper plane {ev['area_grid_in_plane_rms_mm']:.2f} mm)")
            for label, e in (("", ev), ("paper DLT, ", ev.get("paper_dlt") or {})):
                if "area_reprojection_rms_px" in e:
                    bias = e.get("paper_backprojection_bias_mm", {})
                    typer.echo(f"    {label}reprojection over the drawing volume {e['area_reprojection_rms_px']:.2f} "
                               f"px RMS; one eye onto the paper: bias left {bias.get('left', float('nan')):.2f} mm, "
                               f"right {bias.get('right', float('nan')):.2f} mm")
        touch = calib.meta.get("touch")
        if touch:
            typer.echo(f"  touched the paper  {touch.get('touched')} of {touch.get('targets')} points, "
                       f"{touch.get('used', 0)} dots used in the fit")
        if not cached:
            typer.echo(f"  babbling + fit     {seconds:.2f} s")
