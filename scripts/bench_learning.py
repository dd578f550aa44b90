"""Learning benchmark: every primitive from scratch, 'S' after 'bump-up' in memory, 'iCub' and
'gandhi' per stroke. Full pipeline (rendered demonstration, perception, learning; mental only).

    python scripts/bench_learning.py [--json]
"""

from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
import time

from shapeshaper.lesson.teach import teach
from shapeshaper.world.room import DrawingRoom

PRIMITIVES = ("line", "bump-up", "bump-down", "bump-left", "bump-right", "cusp", "wiggle", "dot", "cross", "tee",
              "star", "contact", "peck", "angle")


def run() -> dict:
    room = DrawingRoom()
    rows = []
    with tempfile.TemporaryDirectory() as base:
        calib_home = os.path.join(base, "calib")
        teach("line", home=calib_home, mental_only=True, room=room)  # calibrate once, cache it
        calib = os.path.join(calib_home, "calibration.json")

        def fresh_home(name):
            h = os.path.join(base, name)
            os.makedirs(h, exist_ok=True)
            with open(calib, "rb") as src, open(os.path.join(h, "calibration.json"), "wb") as dst:
                dst.write(src.read())
            return h

        def row(label, s):
            return {"case": label, "avp": "".join(s.avp), "mental_simulations": s.mental_simulations,
                    "line_simulations": s.drawing.line_following_sims,
                    "learning_s": round(s.timings["learning_s"], 3), "best_mental_score": round(s.best_mental_score, 4),
                    "strokes": [(st["score"], st["mental_simulations"]) for st in s.strokes]}

        for name in PRIMITIVES + ("S",):
            s = teach(name, home=fresh_home(f"scratch-{name}"), mental_only=True, room=room)
            rows.append(row(f"{name} (scratch)", s))
        h = fresh_home("bump-then-S")
        rows.append(row("bump-up (scratch)", teach("bump-up", home=h, mental_only=True, room=room)))
        s = teach("S", home=h, mental_only=True, room=room)
        r = row("S after bump-up", s)
        r["first_score"] = s.strokes[0]["first_score"]
        rows.append(r)
        for name in ("iCub", "gandhi"):
            rows.append(row(f"{name} (scratch)", teach(name, home=fresh_home(f"scratch-{name}"), mental_only=True,
                                                      room=room)))
    return {"machine": {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
                        "python": platform.python_version()}, "rows": rows}


def main() -> None:
    t = time.perf_counter()
    out = run()
    out["total_s"] = round(time.perf_counter() - t, 1)
    if "--json" in sys.argv:
        print(json.dumps(out))
        return
    print(f"{'case':<22} {'AVP':<22} {'sims':>6} {'line':>6} {'learn s':>8} {'S':>6}  per stroke (S, sims)")
    for r in out["rows"]:
        per = " ".join(f"{a:.2f}/{b}" for a, b in r["strokes"]) if len(r["strokes"]) > 1 else ""
        print(f"{r['case']:<22} {r['avp'][:22]:<22} {r['mental_simulations']:>6} {r['line_simulations']:>6} "
              f"{r['learning_s']:>8.2f} "
              f"{r['best_mental_score']:>6.3f}  {per}")
    print(f"machine: {out['machine']}, total {out['total_s']} s")


if __name__ == "__main__":
    main()
