# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Where `fisheyetri triangulate` spends its time and memory, step by step (prints figures; not a
test): the steps of cli.cmd_triangulate run in this process, each with its CPU time (every
thread) and the process's peak RSS during it (Linux: VmHWM, reset before each step).

    python bench/python/bench_cli_phases.py RIG OBS_CSV [--reader pyarrow|numpy] [--threads 2]

RIG and OBS_CSV as bench_cli_scale.py --dir DIR leaves them (DIR/rig.yml, DIR/obs_<M>.csv).
--reader numpy makes pyarrow unimportable first, as after a plain ``pip install .``.
"""

import argparse
import os
import sys
import tempfile
import time


def vm(field):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    return 0


def reset_peak():
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("rig")
    ap.add_argument("observations")
    ap.add_argument("--reader", choices=("pyarrow", "numpy"), default="pyarrow")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    if a.reader == "numpy":
        sys.modules["pyarrow"] = None
    import fisheyetri as ft
    from fisheyetri import cli
    from fisheyetri import io as ftio

    rows = []

    def step(name, fn):
        reset_peak()
        c0 = time.process_time()
        out = fn()
        rows.append((name, time.process_time() - c0, vm("VmHWM"), vm("VmRSS")))
        return out

    cams, _ = step("cameras", lambda: cli.read_cameras(a.rig))
    obs = step("read", lambda: ftio.read_observation_list(a.observations, len(cams)))
    batch = step("solve", lambda: cli.triangulate_rows(cams, obs, ft.METHOD_AUTO, a.threads, False, {}))
    table = step("table", lambda: ftio.per_point_table_rows(batch, obs))
    with tempfile.TemporaryDirectory() as d:
        def ply():
            with ftio.AtomicOutputs() as out:
                ftio.write_ply(out.open(os.path.join(d, "points.ply")), table, [])
                out.commit()
        step("ply", ply)
    M = obs.num_observations
    print(f"bench_cli_phases: {M} observations, {len(obs.point_ids)} points, reader {a.reader}, {a.threads} threads")
    print(f"{'step':<8} {'CPU s':>7} {'peak RSS MiB':>12} {'after MiB':>10} {'peak bytes/obs':>14}")
    for name, cpu, peak, now in rows:
        print(f"{name:<8} {cpu:>7.2f} {peak / 2**20:>12.0f} {now / 2**20:>10.0f} {peak / M:>14.0f}")


if __name__ == "__main__":
    main()
