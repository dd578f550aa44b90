#!/usr/bin/env python
"""Before and after looking closer: whole lessons with the single home view and with the closer look.

For each shape, a fresh long-term memory (the eyes' calibration shared), the whole lesson twice:
the robot reads its drawing from home only (``LookConfig(closer=False)``), then leaning in
(the default, :mod:`shapeshaper.lesson.look`). Printed: the visual score (Eq. 7 of the ink as
the eyes see it) and the robot's judgement of it, the lesson's wall time, and the gaze of the
kept drawing's closer look (the trunk's angles, mm of paper per pixel along x and z, left / right
eye). Same seed, same scores; the wall times depend on the machine's load.

Usage: python scripts/bench_look.py [--shapes cusp,contact,...] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
from pathlib import Path

DEFAULT = "cusp,contact,angle,bump-right,eight,iCub,S"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--shapes", default=DEFAULT)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    import shapeshaper.lesson.draw as draw_mod
    from shapeshaper.lesson.look import LookConfig, set_default_look
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.room import DrawingRoom

    gazes: list = []
    look = draw_mod._look

    def recording_look(*a, **k):  # the gaze of every look, in order (the kept one is picked below)
        out = look(*a, **k)
        gazes.append(out[3])
        return out

    draw_mod._look = recording_look  # type: ignore[assignment]
    base = Path(tempfile.mkdtemp(prefix="ss_look_"))
    calib = base / "calib"
    results: dict = {}
    print("| shape | visual S home | visual S closer | visual J home | visual J closer | wall s home | "
          "wall s closer | closer gaze: trunk rad | mm/px x / z (left; right) |")
    print("|---|---:|---:|---:|---:|---:|---:|---|---|")
    with DrawingRoom() as room:
        for name in args.shapes.split(","):
            row: dict = {}
            for mode in ("home", "closer"):
                set_default_look(LookConfig(closer=mode == "closer"))
                home = base / f"{name}_{mode}"
                home.mkdir()
                if (calib / "calibration.json").exists():
                    shutil.copy(calib / "calibration.json", home / "calibration.json")
                gazes.clear()
                j = teach(name, home=home, room=room).to_json()
                if not (calib / "calibration.json").exists():
                    calib.mkdir(exist_ok=True)
                    shutil.copy(home / "calibration.json", calib / "calibration.json")
                kept = int(j.get("kept_attempt", 1)) - 1
                g = gazes[kept] if kept < len(gazes) else None
                row[mode] = {"visual_score": j["visual_score"], "visual_judgement": j["visual_judgement"],
                             "wall_s": j["wall_s"], "gaze": None if g is None else g.to_json()}
            results[name] = row
            g = row["closer"]["gaze"]
            res = "n/a" if g is None else (
                f"{g['mm_per_px']['left']['x']:.2f} / {g['mm_per_px']['left']['z']:.2f}; "
                f"{g['mm_per_px']['right']['x']:.2f} / {g['mm_per_px']['right']['z']:.2f}")
            trunk = "n/a" if g is None else " / ".join(f"{v:.2f}" for v in g["trunk_rad"])
            h, c = row["home"], row["closer"]
            print(f"| {name} | {h['visual_score']:.3f} | {c['visual_score']:.3f} | {h['visual_judgement']:.3f} | "
                  f"{c['visual_judgement']:.3f} | {h['wall_s']:.1f} | {c['wall_s']:.1f} | {trunk} | {res} |",
                  flush=True)
    set_default_look(LookConfig())
    draw_mod._look = look  # type: ignore[assignment]
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    main()
