"""``shapeshaper teach``: watch the teacher draw a shape, then learn to draw it (mental space)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from shapeshaper.cli.board import ARM_HELP, BODY_HELP, OFFSET_HELP, TILT_HELP, TIP_HELP, board_pose, body_choice
from shapeshaper.errors import Interrupted, UserError

__all__ = ["register"]

OUT_RESERVE_BYTES = 4 << 20
"""Room the output folder must have before a lesson starts (videos, pictures, ink), bytes."""


def _kept_state(home_dir: Path) -> int | None:
    """Associations in the home folder's long-term memory now (None: unreadable)."""
    from shapeshaper.learning.memory import LongTermMemory

    try:
        return len(LongTermMemory.open(home_dir))
    except UserError:
        return None


def _kept_message(home_dir: Path, before: int | None) -> str:
    """What an interrupted lesson leaves behind: the memory (loadable, written atomically) and the
    calibration cache."""
    from shapeshaper.home import CALIBRATION_FILE
    from shapeshaper.learning.memory import MEMORY_FILE

    after = _kept_state(home_dir)
    if after is None:
        mem = f"long-term memory {home_dir / MEMORY_FILE} unreadable"
    else:
        new = "" if before is None else f", {max(0, after - before)} new from this lesson"
        mem = f"long-term memory {home_dir / MEMORY_FILE} kept with {after} associations{new}"
    stem, _, ext = CALIBRATION_FILE.rpartition(".")
    cached = any(home_dir.glob(f"{stem}*.{ext}"))  # one per scene (lesson.calibrate.calibration_file)
    cal = "calibration cached" if cached else "no calibration cached yet"
    return f"{mem}; {cal}; nothing half-written"


def register(app: typer.Typer) -> None:
    @app.command("teach")
    def teach_cmd(
        shape: str | None = typer.Option(None, "--shape", help="A built-in shape, lasa:NAME[/K] or kanji:字 "
                                            "(see `shapeshaper shapes`)."),
        text: str | None = typer.Option(None, "--text", help="A text to write (Hershey single-stroke font)."),
        shape_file: Path | None = typer.Option(None, "--shape-file", help="A trace (JSON) or SVG file."),
        seed: int = typer.Option(0, "--seed", help="Random seed of the search (same seed, same result)."),
        scale: float | None = typer.Option(None, "--scale", help="Size factor of the demonstration (default 1)."),
        size: float | None = typer.Option(None, "--size", help="Instead of --scale: the longest side of the "
                                             "drawing on the paper, mm."),
        home: Path | None = typer.Option(None, "--home", help="Home folder (calibration, long-term memory)."),
        as_json: bool = typer.Option(False, "--json", help="Print the lesson summary as JSON."),
        mental_only: bool = typer.Option(False, "--mental-only", help="Stop after learning in mental space."),
        out: Path | None = typer.Option(None, "--out", help="Folder for the ink PNG, ink.json, the eyes' "
                                           "views, the demonstration videos and summary.json."),
        rrd: Path | None = typer.Option(None, "--rrd", help="Also write a rerun recording (.rrd) of the whole "
                                           "lesson (`rerun FILE` opens it)."),
        spawn: bool = typer.Option(False, "--spawn", help="With --rrd: also open the rerun viewer (needs a display)."),
        board_tilt: float = typer.Option(0.0, "--board-tilt", help=TILT_HELP),
        board_offset: float = typer.Option(0.0, "--board-offset", help=OFFSET_HELP),
        arm: str = typer.Option("left", "--arm", help=ARM_HELP),
        body: str = typer.Option("icub", "--body", help=BODY_HELP),
        tip: str | None = typer.Option(None, "--tip", help=TIP_HELP),
    ) -> None:
        """Teach the robot a shape: it watches the teacher, learns in mental space, and draws it."""
        from shapeshaper.lesson.teach import teach

        given = [o for o in (shape, text, shape_file) if o is not None]
        if len(given) != 1:
            raise UserError("give exactly one of --shape, --text, --shape-file")
        from shapeshaper.shapes.placement import check_scale_or_size

        scale, size = check_scale_or_size(scale, size)  # bad options before any work
        board = board_pose(board_tilt, board_offset)
        drawer = body_choice(arm, body, tip)
        from shapeshaper.home import ensure_writable, resolve_home

        if out is not None:  # before any work: a full or read-only output folder is a clear error now
            ensure_writable(out, OUT_RESERVE_BYTES, what="output folder")
        home_dir = resolve_home(home)
        kept_before = None

        def lesson() -> None:
            def progress(line: str) -> None:
                print(f"teach: {line}", file=sys.stderr, flush=True)

            def run(recording=None, observer=None):
                return teach(shape, text=text, shape_file=shape_file, home=home_dir, seed=seed, scale=scale,
                             size_mm=size, mental_only=mental_only, progress=progress, board=board, body=drawer,
                             on_step=None if recording is None else recording.on_step, observer=observer)

            recording = None
            if rrd is None and not spawn:  # no recording: the inspect room (rerun) is not even imported
                summary = run()
            else:
                # -- inspect (--rrd, --spawn; pictures in --out): shapeshaper.inspect ----------------
                from shapeshaper.inspect import LessonObserver, cli_recording, record_lesson

                with cli_recording(rrd, spawn) as recording:
                    observer = None if recording is None else LessonObserver(recording)
                    summary = run(recording, observer)
                    if recording is not None:
                        record_lesson(recording, summary, observer=observer)
                # -- end inspect -----------------------------------------------------------------------
            outputs = {}
            if out is not None:
                from shapeshaper.lesson.teach import write_outputs

                try:
                    outputs = write_outputs(summary, out)
                    from shapeshaper.inspect.pictures import lesson_pictures  # inspect: the lesson's pictures

                    outputs.update(lesson_pictures(summary, out))
                except KeyboardInterrupt:
                    raise Interrupted(_kept_message(home_dir, kept_before) + f"; {out} may lack some outputs") from None
            if recording is not None:
                outputs["rrd"] = str(recording.path)
            folder = out
            doc = summary.to_json()
            if outputs:
                doc["outputs"] = outputs
            if as_json:
                typer.echo(json.dumps(doc))
                return
            typer.echo(f"{doc['shape']}: AVP {' '.join(doc['avp'])}")
            for s in doc["strokes"]:
                rec = "memory" if any(s["recalled"]) else "scratch"
                typer.echo(f"  stroke {s['stroke']}: {''.join(s['types']):<12} S = {s['score']:.3f}  "
                           f"{s['mental_simulations']:>5} mental simulations ({rec})")
            typer.echo(f"best mental score {doc['best_mental_score']:.3f}, "
                       f"{doc['mental_simulations']} mental simulations, "
                       f"{doc['pen_up_down']} pen-up/down, {doc['wall_s']:.1f} s; memory {doc['memory']['path']} "
                       f"({doc['memory']['entries_after']} associations)")
            if "ink_score" in doc:
                vs = "n/a" if doc["visual_score"] is None else f"{doc['visual_score']:.3f}"
                typer.echo(f"drawn: ink score {doc['ink_score']:.3f}, seen by the eyes {vs}; Frechet "
                           f"{doc['frechet_mm']} mm, planarity {doc['planarity_mm']} mm, {doc['ink_strokes']} ink "
                           f"stroke(s), {doc['robot_time_s']} s of robot time")
                for c in doc["corrections"]:
                    typer.echo(f"  correction: {c}")
                if doc["drawings_made"] > 1:
                    seen = ", ".join(f"{a['attempt']}: {'n/a' if a['visual_score'] is None else a['visual_score']}"
                                     + (" (kept)" if a["kept"] else "") for a in doc["every_attempt"])
                    typer.echo(f"  kept attempt {doc['kept_attempt']} of {doc['drawings_made']}, the best the eyes "
                               f"saw (seen score per attempt {seen}); the pictures and ink.json are of it")
            if "ink_score" in doc.get("both_hands", {}):
                h = doc["both_hands"]
                typer.echo(f"drawn with both hands: ink score {h['ink_score']}, seen by the eyes {h['visual_score']}; "
                           f"ink vs demonstration {h['ink_vs_demo_mean_mm']} mm mean, {h['ink_vs_demo_worst_mm']} mm "
                           f"worst; the hands' timing differs by {h['timing_mismatch_ms']} ms per stroke pair")
            if folder is not None:
                typer.echo(f"wrote {folder}")

        try:
            kept_before = _kept_state(home_dir)
            lesson()
        except KeyboardInterrupt:  # Ctrl-C anywhere in the lesson: one line saying what was kept
            raise Interrupted(_kept_message(home_dir, kept_before)) from None
