#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""bench_auto and bench_observations of two builds in interleaved rounds (the order alternates), n = 4:
per column the ratio after / before of each build's minimum over the rounds (robust on a loaded
machine), and the median and range of the per-round ratios (thread CPU us per point).

    python3 bench/python/bench_ratios.py BEFORE_BENCH_DIR AFTER_BENCH_DIR [ROUNDS=12]
"""
import json, subprocess, sys, statistics
before, after = sys.argv[1], sys.argv[2]
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 12
def run(d, prog, args):
    out = subprocess.run([f"{d}/{prog}", *args], capture_output=True, text=True, check=True).stdout
    return json.loads([l for l in out.splitlines() if l.startswith("{")][-1])
ka = ["us_algebraic", "us_auto", "us_algebraic_batch", "us_auto_batch", "us_auto_call_batch_tracks"]
ko = ["us_obs_algebraic", "us_obs_auto", "us_obs_auto_shuffled"]
vals = {before: {}, after: {}}; per = {}
for r in range(rounds):
    res = {}
    for d in ([before, after] if r % 2 == 0 else [after, before]):
        j = run(d, "bench_auto", ["1000", "0.1", "4", "nosdp"])["rows"][0]
        res[d] = {k: j[k] for k in ka}
        j = run(d, "bench_observations", ["2000", "0.1", "4"])
        res[d].update({k: j[k] for k in ko})
    for k in ka + ko:
        for d in (before, after): vals[d].setdefault(k, []).append(res[d][k])
        per.setdefault(k, []).append(res[after][k] / res[before][k])
    print("round", r, {k: round(v[-1], 3) for k, v in per.items()}, flush=True)
print(f"after/before over {rounds} interleaved rounds: ratio of minima | median of per-round ratios [min, max]")
for k in ka + ko:
    print(f"  {k:28s} {min(vals[after][k]) / min(vals[before][k]):.3f} | {statistics.median(per[k]):.3f} [{min(per[k]):.3f}, {max(per[k]):.3f}]"
          f"   min us: before {min(vals[before][k]):.3f} after {min(vals[after][k]):.3f}")
