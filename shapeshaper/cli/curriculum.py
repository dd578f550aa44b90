"""``shapeshaper curriculum``: many lessons, wave after wave, on Ray workers, one long-term memory."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from shapeshaper.errors import Interrupted, UserError

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command("curriculum")
    def curriculum_cmd(
        plan: Path | None = typer.Argument(None, help="A TOML plan of [[wave]] tables with lessons = [...] "
                                           "(see docs/curriculum.md)."),
        shapes: str | None = typer.Option(None, "--shapes", help="Instead of a plan: comma-separated shape "
                                          "names, one wave."),
        seed: int = typer.Option(0, "--seed", help="With --shapes: the lessons' seed."),
        out: Path = typer.Option(..., "--out", help="Run folder: lesson records (resumable), report.json, "
                                 "report.csv, report.png."),
        home: Path | None = typer.Option(None, "--home", help="Home folder (calibration, long-term memory)."),
        workers: int | None = typer.Option(None, "--workers", help="CPUs of the local Ray instance started "
                                           "for the run (default: this machine's cores)."),
        address: str | None = typer.Option(None, "--address", help="Join this Ray cluster instead "
                                           "(e.g. 127.0.0.1:6379, or auto)."),
        mental_only: bool = typer.Option(False, "--mental-only", help="Every lesson stops after learning in "
                                         "mental space."),
        as_json: bool = typer.Option(False, "--json", help="Print the report as JSON."),
        rrd: bool = typer.Option(False, "--rrd", help="Also write one rerun recording per lesson (RUN/rrd/)."),
    ) -> None:
        """Teach a curriculum: waves of lessons in parallel, each wave starting from the memory the
        previous ones left; re-running the same command resumes it."""
        from shapeshaper.curriculum import check_shapes, load_plan, make_engine, plan_from_shapes, run_curriculum
        from shapeshaper.curriculum.progress import Display

        if (plan is None) == (shapes is None):
            raise UserError("give either a PLAN file or --shapes a,b,c")
        if address is not None and workers is not None:
            raise UserError("give at most one of --workers and --address (a cluster has its own CPUs)")
        p = load_plan(plan, mental_only=mental_only) if plan is not None else \
            plan_from_shapes(str(shapes), seed=seed, mental_only=mental_only)
        check_shapes(p)  # every shape resolved before any work

        def say(line: str) -> None:
            print(f"curriculum: {line}", file=sys.stderr, flush=True)

        import contextlib

        # Ray's driver prints its workers' faults (a killed worker, a retry) on stdout: stdout is the report's
        with contextlib.redirect_stdout(sys.stderr):
            engine = make_engine(workers, address, say=say)
            display = Display(len(p.lessons), engine.slots)
            try:
                say(f"{len(p.lessons)} lessons in {len(p.waves)} wave(s) on {engine.name} ({engine.slots} at once)")
                report = run_curriculum(p, out, home, engine=engine, say=say, rrd=rrd, display=display,
                                        source=str(plan) if plan is not None else f"--shapes {shapes}")
            except KeyboardInterrupt:
                raise Interrupted(f"finished lessons are kept in {out}/lessons; the home folder's memory holds the "
                                  "waves merged so far; run the same command again to go on") from None
            finally:
                engine.close()
        if as_json:
            typer.echo(json.dumps(report))
            return
        t = report["totals"]
        typer.echo(f"{t['done']} of {t['lessons']} lessons done, {t['failed']} failed; {t['mental_simulations']} "
                   f"mental simulations; memory {report['memory']['path']} ({report['memory']['entries']} "
                   f"associations); {t['wall_s']:.1f} s")
        for w in report["waves"]:
            typer.echo(f"  {w['name']}: {w['done']}/{w['lessons']} done, memory {w['entries_before']} -> "
                       f"{w['entries_after']}")
        typer.echo(f"wrote {report['outputs']['json']}, {report['outputs']['csv']}, {report['outputs']['png']}")
