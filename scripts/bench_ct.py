#!/usr/bin/env python
"""Benchmark the critical-point analysis: precision/recall per type over the labelled corpus, and
the time to analyse a 7500-sample predicted brush path.

    python scripts/bench_ct.py [--n-per 16] [--seed 0] [--json OUT] [--failures]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _timing(repeat: int = 7, number: int = 50) -> dict:
    from shapeshaper.ct import analyze, shape_size
    from shapeshaper.ct.params import DEFAULT_PARAMS
    from shapeshaper.ct.stroke import resample_stroke

    t = np.linspace(0.5 * math.pi, 3.5 * math.pi, 7500)  # two arches and a cusp, 7500 samples
    s = np.c_[10 * (t - np.sin(t)), 10 * (1 - np.cos(t))]
    size = shape_size([s])

    def best(fn) -> float:
        # CPU time of this process, best of several runs (the machine is shared: wall time is noisier)
        runs = []
        for _ in range(repeat):
            t0 = time.process_time()
            for _ in range(number):
                fn()
            runs.append((time.process_time() - t0) / number)
        return 1e3 * min(runs)

    total = best(lambda: analyze([s]))
    resample = best(lambda: resample_stroke(0, s, size, DEFAULT_PARAMS))
    short = s[::25]  # the same path decimated to 300 samples: the cost hardly depends on the length
    total_300 = best(lambda: analyze([short]))
    return {
        "stroke_samples": 7500,
        "avp": str(analyze([s])),
        "total_ms": total,
        "resampling_ms": resample,
        "after_resampling_ms": total - resample,
        "total_ms_300_samples": total_300,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-per", type=int, default=None,
                    help="drawings per family and condition (default: the package's)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, default=None, help="write the report as JSON")
    ap.add_argument("--failures", action="store_true", help="list the drawings with any mismatch")
    a = ap.parse_args()

    from shapeshaper.ct.corpus.bench import DEFAULT_N_PER, corpus_benchmark

    t0 = time.perf_counter()
    r = corpus_benchmark(n_per=a.n_per or DEFAULT_N_PER, seed=a.seed, details=a.failures)
    r["wall_s"] = time.perf_counter() - t0
    r["timing"] = _timing()
    r["machine"] = {"python": platform.python_version(), "cpu": platform.processor() or platform.machine(),
                    "cores": os.cpu_count()}
    c = r["corpus"]
    print(f"corpus: {c['items']} drawings, {c['critical_points']} critical points, {len(c['families'])} families "
          f"({c['hershey_glyphs']} Hershey glyphs), conditions {', '.join(c['conditions'])}, seed {c['seed']}")
    print(f"match: same type within {r['match_frac']:.0%} of the shape size\n")
    print("| type | truth | detected | precision | recall |\n|---|---:|---:|---:|---:|")
    for t, v in r["per_type"].items():
        print(f"| {t} | {v['truth']} | {v['detected']} | {100 * v['precision']:.1f} % | {100 * v['recall']:.1f} % |")
    o = r["overall"]
    print(f"| all | | | {100 * o['precision']:.1f} % | {100 * o['recall']:.1f} % |")
    tm = r["timing"]
    print(f"\n7500-sample stroke ({tm['avp']}): {tm['total_ms']:.2f} ms "
          f"(resampling {tm['resampling_ms']:.2f} ms + analysis {tm['after_resampling_ms']:.2f} ms; "
          f"{tm['total_ms_300_samples']:.2f} ms at 300 samples) CPU; "
          f"corpus mean {r['ms_per_item']:.2f} ms per drawing (wall)")
    if a.failures:
        for f in r["failures"]:
            print(f"  {f['name']}: got {f['got']}, want {f['want']}  {f['errors']}")
    if a.json:
        fd, tmp = tempfile.mkstemp(dir=a.json.parent if str(a.json.parent) else ".", suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            json.dump(r, fh, indent=1)
        os.replace(tmp, a.json)
    ok = all(min(v["precision"], v["recall"]) >= 0.97 for v in r["per_type"].values())
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
