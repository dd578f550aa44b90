"""A curriculum's report: one row per lesson (``report.json``, ``report.csv``) and a picture of the
explorative simulations along the curriculum, coloured by how much each lesson recalled from the
long-term memory (``report.png``: the paper's learning speed-up made visible).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

__all__ = ["lesson_row", "CSV_COLUMNS", "write_report", "report_png", "REUSE_COLOURS"]

CSV_COLUMNS = ("index", "wave", "shape", "seed", "status", "avp", "mental_simulations", "line_simulations",
               "targets", "recalled_targets", "reuse", "eq7", "mental_judgement", "ink_score", "ink_judgement",
               "ink_demo_mean_mm", "memory_added", "wall_s", "worker", "error")
"""The columns of ``report.csv`` (``eq7``: Eq. 7 of the learned drawing against the CMG;
``ink_demo_mean_mm``: two-way mean distance of the ink from the demonstration, evaluation only)."""

REUSE_COLOURS = {"from scratch": (150, 150, 150), "partly recalled": (240, 160, 40), "recalled": (40, 160, 80),
                 "failed": (220, 40, 40)}
"""Bar colours of ``report.png`` (RGB) by what the lesson recalled from memory."""


def _reuse_class(row: dict) -> str:
    if row["status"] != "done":
        return "failed"
    if not row["recalled_targets"]:
        return "from scratch"
    return "recalled" if row["recalled_targets"] >= row["targets"] else "partly recalled"


def lesson_row(spec, record: dict | None) -> dict:
    """The report's row of one lesson (``spec``: its
    :class:`~shapeshaper.curriculum.plan.LessonSpec`; ``record``: what its task returned, None if
    it never ran)."""
    row: dict = {c: None for c in CSV_COLUMNS}
    row.update(index=spec.index, wave=spec.wave + 1, shape=spec.label, seed=spec.seed,
               status="not run" if record is None else record["status"])
    if record is None:
        return row
    row.update(wall_s=record.get("wall_s"), worker=record.get("worker"), error=record.get("error"))
    doc = record.get("summary")
    if record["status"] != "done" or doc is None:
        return row
    targets = sum(len(s["recalled"]) for s in doc["strokes"])
    recalled = int(doc["memory"]["recalled_targets"])
    row.update(avp=" ".join(doc["avp"]), mental_simulations=doc["mental_simulations"],
               line_simulations=doc["line_simulations"], targets=targets, recalled_targets=recalled,
               reuse=round(recalled / targets, 3) if targets else 0.0, eq7=doc["best_mental_score"],
               mental_judgement=doc.get("mental_judgement"), ink_score=doc.get("ink_score"),
               ink_judgement=doc.get("ink_judgement"), ink_demo_mean_mm=record.get("ink_demo_mean_mm"),
               memory_added=len(record.get("new_entries", [])))
    return row


def _csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(CSV_COLUMNS), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: "" if r.get(k) is None else r[k] for k in CSV_COLUMNS})
    return buf.getvalue()


def report_png(rows: list[dict], wave_names=(), path=None, *, bar_px: int = 36, height: int = 420) -> np.ndarray:
    """Explorative mental simulations per lesson (bars on a log scale, the count at their foot; plan
    order, waves separated), coloured by
    reuse (:data:`REUSE_COLOURS`), with the line-following simulations written above each bar
    (``+N``). RGB image."""
    import cv2

    from shapeshaper.inspect.pictures import save_png

    font, aa = cv2.FONT_HERSHEY_SIMPLEX, cv2.LINE_AA
    left, right, top, bottom = 70, 20, 60, 110
    n = max(1, len(rows))
    width = max(620, left + right + n * bar_px)
    img = np.full((height + top + bottom, width, 3), 255, np.uint8)
    mental = [r["mental_simulations"] or 0 for r in rows]
    line = [r["line_simulations"] or 0 for r in rows]
    top_decade = int(np.ceil(np.log10(max(mental + [10]))))
    y0 = top + height

    def y(v: float) -> int:  # a log scale: 1 simulation and 1000 both readable
        return int(round(y0 - np.log10(1.0 + v) / top_decade * (height - 40)))

    for d in range(top_decade + 1):
        v = 10 ** d
        cv2.line(img, (left, y(v)), (width - right, y(v)), (225, 225, 225), 1)
        cv2.putText(img, f"{v}", (8, y(v) + 4), font, 0.4, (80, 80, 80), 1, aa)
    cv2.putText(img, "explorative mental simulations per lesson (log scale; +N: line following)", (left, 22),
                font, 0.5, (30, 30, 30), 1, aa)
    for i, r in enumerate(rows):
        x = left + i * bar_px
        col = REUSE_COLOURS[_reuse_class(r)]
        cv2.rectangle(img, (x + 4, y(mental[i])), (x + bar_px - 4, y0), col, -1)
        if line[i]:
            cv2.putText(img, f"+{line[i]}", (x + 2, y(mental[i]) - 4), font, 0.32, (90, 90, 90), 1, aa)
        cv2.putText(img, str(mental[i]), (x + 6, y0 - 4), font, 0.32, (255, 255, 255), 1, aa)
        label = np.full((bar_px, bottom - 20, 3), 255, np.uint8)  # the shape's name, written upwards
        cv2.putText(label, str(r["shape"])[:14], (2, bar_px // 2 + 4), font, 0.4, (40, 40, 40), 1, aa)
        img[y0 + 6: y0 + 6 + bottom - 20, x: x + bar_px] = np.rot90(label)
        if i and r["wave"] != rows[i - 1]["wave"]:
            cv2.line(img, (x, top), (x, y0), (90, 90, 90), 1)
        if i == 0 or r["wave"] != rows[i - 1]["wave"]:
            w = r["wave"] - 1
            name = wave_names[w] if w < len(wave_names) else f"wave {r['wave']}"
            cv2.putText(img, name[:20], (x + 4, top + 14), font, 0.42, (60, 60, 60), 1, aa)
    cv2.line(img, (left, y0), (width - right, y0), (60, 60, 60), 1)
    lx = left
    for name, col in REUSE_COLOURS.items():
        cv2.rectangle(img, (lx, 30), (lx + 12, 40), col, -1)
        cv2.putText(img, name, (lx + 16, 40), font, 0.4, (60, 60, 60), 1, aa)
        lx += 22 + 8 * len(name)
    if path is not None:
        save_png(path, img)
    return img


def write_report(run_dir, doc: dict) -> dict:
    """Write ``report.json``, ``report.csv`` and ``report.png`` in ``run_dir`` (``doc``: the report,
    ``doc["lessons"]``: its rows). Returns {name: path}."""
    from shapeshaper.atomic import write_json, write_text

    run = Path(run_dir)
    paths = {"json": str(run / "report.json"), "csv": str(run / "report.csv"), "png": str(run / "report.png")}
    doc = {**doc, "outputs": paths}
    write_text(run / "report.csv", _csv(doc["lessons"]))
    report_png(doc["lessons"], [w["name"] for w in doc.get("waves", [])], run / "report.png")
    write_json(run / "report.json", doc)
    return paths
