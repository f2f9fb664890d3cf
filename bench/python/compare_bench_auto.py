#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Old vs new bench_auto, alternated, medians of the per-call and core columns (us/point, thread CPU)."""
import json, subprocess, statistics, sys
old, new, reps = sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 3
keys = ["us_algebraic", "us_auto", "us_algebraic_core", "us_auto_core", "us_gauss_newton_core", "us_certificate1_core"]
runs = {"old": [], "new": []}
for _ in range(reps):
    for name, exe in (("old", old), ("new", new)):
        out = subprocess.run([exe, "2000", "0.5", "4", "nosdp"], capture_output=True, text=True).stdout
        runs[name].append(json.loads([l for l in out.splitlines() if l.startswith("{")][0])["rows"][0])
print(f"{'column':24s} {'old':>8s} {'new':>8s} {'new/old':>8s}   ({reps} alternated runs each, n = 4, medians)")
for k in keys:
    o = statistics.median(r[k] for r in runs["old"]); n = statistics.median(r[k] for r in runs["new"])
    print(f"{k:24s} {o:8.3f} {n:8.3f} {n / o:8.2f}")
