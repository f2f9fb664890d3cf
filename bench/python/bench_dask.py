# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""fisheyetri.dask throughput on 1 and 2 worker processes (prints figures; not a test).

The scene of bench_cli_scale.py (P points x `views` views over `cameras` fisheye cameras) is
written to Parquet (`files` files), then on a distributed.LocalCluster of 1 and of 2 worker
processes (one thread each): read_parquet -> triangulate_observations (shuffle by point_id,
`partitions` partitions) -> to_parquet of the points. Prints the wall time, observations and
points per second and the 2-worker / 1-worker speed-up.

    python bench/python/bench_dask.py [--points 1000000] [--views 10] [--cameras 1000] [--method auto]
"""

import argparse
import json
import os
import shutil
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import dask.dataframe as dd  # noqa: E402
import distributed  # noqa: E402
import pyarrow as pa  # noqa: E402
import pyarrow.parquet as pq  # noqa: E402

import fisheyetri as ft  # noqa: E402
import fisheyetri.dask as ftd  # noqa: E402
from bench_cli_scale import make_scene  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--views", type=int, default=10)
    ap.add_argument("--cameras", type=int, default=1000)
    ap.add_argument("--files", type=int, default=16)
    ap.add_argument("--partitions", type=int, default=16)
    ap.add_argument("--method", default="auto")
    a = ap.parse_args()
    folder = tempfile.mkdtemp(prefix="fisheyetri_dask_")
    try:
        cams, _, pid, cid, uv = make_scene(a.points, a.views, a.cameras)
        M = len(pid)
        src = os.path.join(folder, "obs")
        os.makedirs(src)
        for k, rows in enumerate(np.array_split(np.arange(M), a.files)):
            pq.write_table(pa.table({"point_id": pid[rows], "camera_id": cid[rows], "u": uv[rows, 0], "v": uv[rows, 1]}),
                           os.path.join(src, f"part{k:03d}.parquet"))
        del pid, cid, uv
        method = int(getattr(ft, "METHOD_" + a.method.upper()))
        times = {}
        for workers in (1, 2):
            out = os.path.join(folder, f"points{workers}")
            with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                          dashboard_address=None) as cluster, distributed.Client(cluster):
                t0 = time.perf_counter()
                obs = dd.read_parquet(src)
                pts = ftd.triangulate_observations(cams, obs, npartitions=a.partitions, method=method)
                pts.to_parquet(out)
                times[workers] = time.perf_counter() - t0
            points = pq.read_table(out).num_rows
            assert points == a.points, points
        print(f"bench_dask: {a.points} points x {a.views} views = {M} observations over {a.cameras} cameras from "
              f"Parquet ({a.files} files, {a.partitions} partitions), method {a.method}, LocalCluster processes x 1 thread")
        print(f"{'workers':>8} {'wall s':>8} {'obs/s':>12} {'points/s':>12}")
        for w, t in times.items():
            print(f"{w:>8} {t:>8.1f} {M / t:>12.3g} {a.points / t:>12.3g}")
        print(f"speed-up 2 workers / 1 worker: {times[1] / times[2]:.2f}")
        print(json.dumps({"bench": "bench_dask", "observations": M, "points": a.points, "wall_s_1": round(times[1], 2),
                          "wall_s_2": round(times[2], 2), "speedup": round(times[1] / times[2], 3)}))
    finally:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
