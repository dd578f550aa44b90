"""Learning benchmark: every primitive from scratch, 'S' after 'bump-up' in memory, 'iCub' and
'gandhi' per stroke. Full pipeline (rendered demonstration, perception, learning; mental only).

    python scripts/bench_learning.py [--json] [--k-box K_MIN,K_MAX]

``--k-box``: the stiffness range of Kxx and Kzz explored (default: the ``ParamBox`` default), e.g.
``--k-box 0.3,9`` for ratios 1/30 to 30.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
import time

from shapeshaper.learning import LearnConfig
from shapeshaper.learning.encoding import ParamBox
from shapeshaper.lesson.teach import teach as _teach
from shapeshaper.world.room import DrawingRoom

PRIMITIVES = ("line", "bump-up", "bump-down", "bump-left", "bump-right", "cusp", "wiggle", "dot", "cross", "tee",
              "star", "contact", "peck", "angle")


def run(box: ParamBox | None = None) -> dict:
    room = DrawingRoom()
    cfg = LearnConfig() if box is None else LearnConfig(box=box)

    def teach(name, **kw):
        return _teach(name, learn_cfg=cfg, **kw)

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
                    "mental_judgement": round(s.drawing.judgement, 4),
                    "not_learned": s.drawing.strokes_not_learned,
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
                        "python": platform.python_version()},
            "k_box": [cfg.box.k_min, cfg.box.k_max], "rows": rows}


def main() -> None:
    t = time.perf_counter()
    box = None
    if "--k-box" in sys.argv:
        k_min, k_max = (float(v) for v in sys.argv[sys.argv.index("--k-box") + 1].split(","))
        box = ParamBox(k_min=k_min, k_max=k_max)
    out = run(box)
    out["total_s"] = round(time.perf_counter() - t, 1)
    if "--json" in sys.argv:
        print(json.dumps(out))
        return
    print(f"{'case':<22} {'AVP':<22} {'sims':>6} {'line':>6} {'learn s':>8} {'S':>6} {'J':>6} {'miss':>4}  "
          "per stroke (S, sims)")
    for r in out["rows"]:
        per = " ".join(f"{a:.2f}/{b}" for a, b in r["strokes"]) if len(r["strokes"]) > 1 else ""
        print(f"{r['case']:<22} {r['avp'][:22]:<22} {r['mental_simulations']:>6} {r['line_simulations']:>6} "
              f"{r['learning_s']:>8.2f} "
              f"{r['best_mental_score']:>6.3f} {r['mental_judgement']:>6.3f} {r['not_learned']:>4}  {per}")
    print(f"stiffness box Kxx, Kzz in {out['k_box']}; machine: {out['machine']}, total {out['total_s']} s")


if __name__ == "__main__":
    main()
