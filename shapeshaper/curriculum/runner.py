"""A curriculum run: waves of lessons on an engine, one long-term memory, resumable.

The run folder holds what survives a crash, each file written atomically:

* ``plan.json`` - the plan the folder belongs to (another plan is refused);
* ``lessons/KEY.json`` - one per lesson that ended (done or failed): its task's result;
* ``waves/K.start.json`` - the memory wave K started from (a resumed wave starts from it again);
* ``waves/K.merged.json`` - written once wave K's memory is in the home folder: the wave is over;
* ``rrd/KEY.rrd`` with ``--rrd``; ``report.json``, ``report.csv``, ``report.png`` at the end.

Running the same command again skips the waves that are over and the lessons that are done; a
lesson that failed in an unfinished wave is run again. The home folder's memory is written once per
wave (:meth:`~shapeshaper.learning.memory.LongTermMemory.update`: under its lock, one atomic
write), never with part of a wave.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from pathlib import Path

from shapeshaper.atomic import write_bytes, write_json
from shapeshaper.curriculum.merge import canonical, memory_from_json, merge_wave
from shapeshaper.curriculum.plan import LessonSpec, Plan
from shapeshaper.curriculum.progress import Display
from shapeshaper.curriculum.report import lesson_row, write_report
from shapeshaper.curriculum.task import calibrate_home, run_lesson
from shapeshaper.errors import CalibrationError, UserError

__all__ = ["run_curriculum", "RUN_FORMAT", "RUN_VERSION", "memory_sha256"]

RUN_FORMAT = "shapeshaper-curriculum-run"
RUN_VERSION = 1
RUN_RESERVE_BYTES = 4 << 20
"""Room the run folder must have before the run starts, bytes."""


def memory_sha256(doc: dict) -> str:
    """SHA-256 of a memory document in canonical JSON (equal hashes: equal memories)."""
    return hashlib.sha256(canonical(doc).encode("utf-8")).hexdigest()


def _read_json(path: Path, what: str):
    import json

    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise UserError(f"{what} {path} is unreadable ({exc.__class__.__name__}): use another --out") from None


def _claim_run_folder(run: Path, plan: Plan) -> None:
    """Write ``plan.json`` in a new run folder; in an existing one, check it holds this plan."""
    doc = {"format": RUN_FORMAT, "version": RUN_VERSION, "plan": plan.to_json()}
    path = run / "plan.json"
    if path.is_file():
        old = _read_json(path, "run record")
        if not isinstance(old, dict) or old.get("format") != RUN_FORMAT:
            raise UserError(f"{run} is not a curriculum run folder (its plan.json is another file): use another --out")
        if canonical(old.get("plan")) != canonical(doc["plan"]):
            raise UserError(f"{run} holds a run of another plan (or other options): use another --out to run this one")
        return
    if run.is_dir() and any(not p.name.startswith(".") for p in run.iterdir()):
        raise UserError(f"{run} is a folder with other files in it: give an empty or new --out")
    write_json(path, doc)


def _records(run: Path, plan: Plan) -> dict[str, dict]:
    out = {}
    for s in plan.lessons:
        p = run / "lessons" / f"{s.key}.json"
        if p.is_file():
            rec = _read_json(p, "lesson record")
            if isinstance(rec, dict) and rec.get("status") in ("done", "failed"):
                out[s.key] = rec
    return out


def _home_memory(home: Path) -> dict:
    from shapeshaper.learning.memory import LongTermMemory

    return LongTermMemory.open(home).to_json()


def _write_home_memory(home: Path, start: dict, merged, learned) -> str:
    """Put a wave's merged memory in the home folder: as merged if the home still holds the wave's
    start (or already the merged memory), else merged into what another writer left there."""
    from shapeshaper.learning.memory import LongTermMemory

    how = {"note": "merged"}
    ok = {canonical(start), canonical(merged.to_json()),  # the wave's start, or its end (a resumed merge)
          canonical(memory_from_json(merged.to_json()).to_json())}  # as read back (genes stored as exp(log))

    def change(current):
        if canonical(current.to_json()) in ok:
            return merged
        how["note"] = "merged into entries another process wrote to the home folder during the wave"
        return merge_wave(current.to_json(), learned)[0]

    LongTermMemory.update(home, change)
    return how["note"]


def _line(spec: LessonSpec, rec: dict) -> str:
    if rec["status"] != "done":
        return f"  {spec.key}: FAILED: {rec.get('error')}"
    d = rec["summary"]
    ink = "" if d.get("ink_score") is None else f", ink {d['ink_score']:.3f}"
    return (f"  {spec.key}: S = {d['best_mental_score']:.3f}{ink}, {d['mental_simulations']} mental simulations, "
            f"{d['memory']['recalled_targets']} recalled, {rec['wall_s']:.1f} s on {rec.get('worker')}")


def run_curriculum(plan: Plan, out, home=None, *, engine, say: Callable[[str], None] | None = None,
                   rrd: bool = False, display: Display | None = None, source: str = "") -> dict:
    """Run (or resume) a curriculum in run folder ``out`` with the long-term memory of ``home``.

    Args:
        plan: the waves of lessons.
        engine: a :class:`~shapeshaper.curriculum.engine.SequentialEngine` or
            :class:`~shapeshaper.curriculum.engine.RayEngine`.
        say: called with one line per notable event (default: nothing).
        rrd: also write one rerun recording per lesson (``rrd/KEY.rrd``).
        display: the progress display (default: none).
        source: what the plan came from, for the report.

    Returns:
        The report (also written as ``report.json``, ``report.csv``, ``report.png``).

    Raises:
        UserError: the run folder belongs to another plan or cannot be written; the home folder's
            memory is unreadable. CalibrationError: the eyes could not be calibrated.
    """
    from shapeshaper.home import CALIBRATION_FILE, ensure_writable, resolve_home

    say = say or (lambda s: None)
    t0 = time.perf_counter()
    run = Path(out)
    ensure_writable(run, RUN_RESERVE_BYTES, what="run folder")
    _claim_run_folder(run, plan)
    home_dir = resolve_home(home)
    ensure_writable(home_dir, 1 << 20, what="home folder")
    records = _records(run, plan)
    disp = display or Display(len(plan.lessons), engine.slots, enabled=False)
    tell = disp.note if display is not None else say  # one line per wave merged, calibration learned
    merged_waves = [(run / "waves" / f"{k}.merged.json").is_file() for k in range(len(plan.waves))]
    todo = [s for s in plan.lessons if not merged_waves[s.wave] and records.get(s.key, {}).get("status") != "done"]
    disp.start(done=sum(r["status"] == "done" for r in records.values()),
               failed=sum(r["status"] == "failed" for r in records.values()))
    calibration = None
    try:
        if todo:
            calibration = _calibration(home_dir / CALIBRATION_FILE, engine, disp, tell)
        options = {"mental_only": plan.mental_only, "rrd": bool(rrd),
                   "threads": getattr(engine, "threads_per_task", None)}
        for k, wave in enumerate(plan.waves):
            if merged_waves[k]:
                continue
            start_path = run / "waves" / f"{k}.start.json"
            if start_path.is_file():
                start = _read_json(start_path, "wave record")
            else:
                start = _home_memory(home_dir)
                write_json(start_path, start)
            specs = {s.key: s for s in wave}
            rerun = [s for s in wave if records.get(s.key, {}).get("status") != "done"]
            jobs = []
            if rerun:
                mem_ref, cal_ref = engine.put(start), engine.put(calibration)
                for s in rerun:
                    if s.key in records:  # failed in an earlier run of this unfinished wave
                        disp.retried()
                    jobs.append((s.key, run_lesson, (s.to_json(), cal_ref, mem_ref, options)))

            def done(key: str, result: dict, specs: dict = specs) -> None:
                spec = specs[key]
                rec = {"spec": spec.to_json(), **result}
                data = rec.pop("rrd", None)
                if data:
                    rec["rrd"] = str(write_bytes(run / "rrd" / f"{key}.rrd", data))
                write_json(run / "lessons" / f"{key}.json", rec)
                records[key] = rec
                disp.finished(_line(spec, rec), rec["status"] == "done")

            engine.run(jobs, done, on_start=disp.started, on_tick=disp.tick)
            learned = [(s.index, records[s.key]["new_entries"]) for s in wave
                       if records.get(s.key, {}).get("status") == "done"]
            merged, changed = merge_wave(start, learned)
            note = _write_home_memory(home_dir, start, merged, learned)
            name = plan.names[k] if k < len(plan.names) else f"wave {k + 1}"
            write_json(run / "waves" / f"{k}.merged.json", {
                "name": name, "entries_before": len(start.get("entries", [])), "entries_after": len(merged),
                "changed": changed, "merged": [s.key for s in wave if records.get(s.key, {}).get("status") == "done"],
                "memory_sha256": memory_sha256(merged.to_json()), "note": note})
            label = name if name == f"wave {k + 1}" else f"wave {k + 1} ({name})"
            tell(f"{label}: memory {len(start.get('entries', []))} -> {len(merged)} associations "
                      f"({changed} added or improved){'' if note == 'merged' else '; ' + note}")
    finally:
        disp.close()
    return _report(plan, run, home_dir, records, engine, source, time.perf_counter() - t0)


def _calibration(path: Path, engine, disp: Display, tell: Callable[[str], None]) -> bytes:
    """The calibration file's bytes, learned by one task if the home folder has no valid one."""
    cached = path.read_bytes() if path.is_file() else None
    got: dict = {}
    engine.run([("calibration", calibrate_home, (cached,))], lambda k, r: got.update(r), on_tick=disp.tick)
    if got.get("status") != "done":
        raise CalibrationError(f"the eyes could not be calibrated: {got.get('error')}")
    data = got["calibration"]
    if not got.get("cached"):
        tell("calibration: learned from arm babbling (cached in the home folder)")
    if data != cached:
        write_bytes(path, data)
    return data


def _report(plan: Plan, run: Path, home: Path, records: dict, engine, source: str, wall_s: float) -> dict:
    from shapeshaper.learning.memory import MEMORY_FILE

    rows = [lesson_row(s, records.get(s.key)) for s in plan.lessons]
    waves = []
    for k, wave in enumerate(plan.waves):
        p = run / "waves" / f"{k}.merged.json"
        w = _read_json(p, "wave record") if p.is_file() else {}
        waves.append({"name": plan.names[k] if k < len(plan.names) else f"wave {k + 1}", "lessons": len(wave),
                      "done": sum(r["status"] == "done" for r in rows if r["wave"] == k + 1),
                      "failed": sum(r["status"] == "failed" for r in rows if r["wave"] == k + 1),
                      **{x: w.get(x) for x in ("entries_before", "entries_after", "changed", "memory_sha256")}})
    done = [r for r in rows if r["status"] == "done"]
    doc = {"format": "shapeshaper-curriculum-report", "version": 1, "plan": source,
           "mental_only": plan.mental_only, "run": str(run), "home": str(home),
           "memory": {"path": str(home / MEMORY_FILE), "entries": waves[-1]["entries_after"] if waves else None,
                      "sha256": waves[-1]["memory_sha256"] if waves else None},
           "engine": {"name": engine.name, "slots": engine.slots, "address": getattr(engine, "address", None)},
           "totals": {"lessons": len(rows), "done": len(done), "failed": sum(r["status"] == "failed" for r in rows),
                      "mental_simulations": sum(r["mental_simulations"] for r in done),
                      "line_simulations": sum(r["line_simulations"] for r in done),
                      "lesson_wall_s": round(sum(r["wall_s"] or 0.0 for r in rows), 3),
                      "wall_s": round(wall_s, 3)},
           "waves": waves, "lessons": rows}
    write_report(run, doc)
    return {**doc, "outputs": {"json": str(run / "report.json"), "csv": str(run / "report.csv"),
                               "png": str(run / "report.png")}}
