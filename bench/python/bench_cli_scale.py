# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The CLI at SfM scale, end to end (prints figures; not a test).

Makes P points seen by `views` of `cameras` fisheye cameras (unified model, xi = 0.9, on a sphere
of radius 10 looking at a ball of radius 1 around the origin, every point projected into its
cameras with 0.5 px uniform noise), writes the rig (cv::omnidir YAML) and the observations CSV
(point_id,camera_id,u,v; rows shuffled by camera, as an SfM export lists them per image), then
runs ``fisheyetri triangulate --out points.ply`` as a child process: read, triangulate, write the
PLY. Prints the wall time, the child's peak RSS (getrusage of the children) and the CLI summary,
against the goals of issue 14 (<= 60 s on 2 threads, <= 2.5 GB).

    python bench/python/bench_cli_scale.py [--points 1000000] [--views 10] [--cameras 1000]
        [--threads 2] [--method auto] [--dir DIR] [--keep]
"""

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

import fisheyetri as ft

K = np.array([[300.0, 0.0, 640.0], [0.0, 300.0, 480.0], [0.0, 0.0, 1.0]])
XI = 0.9


def look_at(center):
    z = -np.asarray(center, float)
    z /= np.linalg.norm(z)
    up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    return np.vstack([x, np.cross(z, x), z])


def make_scene(points, views, cameras, seed=1):
    rng = np.random.default_rng(seed)
    # Cameras on a Fibonacci sphere of radius 10.
    k = np.arange(cameras) + 0.5
    phi = np.arccos(1 - 2 * k / cameras)
    theta = np.pi * (1 + 5**0.5) * k
    C = 10 * np.column_stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)])
    cams = []
    for c in C:
        R = look_at(c)
        cams.append(ft.Camera(K=K, D=np.zeros(4), xi=XI, R=R, t=-(R @ c)))
    X = rng.uniform(-1, 1, size=(points, 3))
    # Each point's views: distinct cameras (offset + 97 j mod cameras, j < views <= cameras / 97).
    offset = rng.integers(0, cameras, size=points)
    cam_of = (offset[:, None] + 97 * np.arange(views)[None, :]) % cameras
    pid = np.repeat(np.arange(points, dtype=np.int64), views)
    cid = cam_of.reshape(-1).astype(np.int32)
    order = np.argsort(cid, kind="stable")  # rows per image
    pid, cid = pid[order], cid[order]
    uv = np.empty((len(pid), 2))
    bounds = np.searchsorted(cid, np.arange(cameras + 1))
    for c in range(cameras):
        rows = slice(bounds[c], bounds[c + 1])
        uv[rows] = ft.projectPoints(X[pid[rows]], cams[c]).reshape(-1, 2)
    uv += rng.uniform(-0.5, 0.5, size=uv.shape)
    return cams, X, pid, cid, uv


def write_csv(path, pid, cid, uv):
    try:
        import pyarrow as pa
        import pyarrow.csv as pacsv

        table = pa.table({"point_id": pid, "camera_id": cid, "u": uv[:, 0], "v": uv[:, 1]})
        pacsv.write_csv(table, path, write_options=pacsv.WriteOptions(quoting_style="none"))
    except ImportError:
        with open(path, "w") as f:
            f.write("point_id,camera_id,u,v\n")
            np.savetxt(f, np.column_stack([pid, cid, uv]), fmt=["%d", "%d", "%.17g", "%.17g"], delimiter=",")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--views", type=int, default=10)
    ap.add_argument("--cameras", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--method", default="auto")
    ap.add_argument("--dir", default=None, help="work folder (default: a temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the files")
    a = ap.parse_args()
    folder = a.dir or tempfile.mkdtemp(prefix="fisheyetri_cli_scale_")
    os.makedirs(folder, exist_ok=True)
    t0 = time.perf_counter()
    cams, X, pid, cid, uv = make_scene(a.points, a.views, a.cameras)
    rig, obs, ply = (os.path.join(folder, n) for n in ("rig.yml", "obs.csv", "points.ply"))
    ft.writeOmnidirCalibration(rig, cams)
    write_csv(obs, pid, cid, uv)
    made = time.perf_counter() - t0
    M = len(pid)
    del X, pid, cid, uv
    cmd = [sys.executable, "-m", "fisheyetri.cli", "triangulate", "--cameras", rig, "--observations", obs, "--out", ply,
           "--threads", str(a.threads), "--method", a.method, "--no-progress"]
    t1 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t1
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    rss_gb = usage.ru_maxrss * 1024 / 1e9
    cpu = usage.ru_utime + usage.ru_stime  # the machine may be shared: CPU time is ours alone
    print(f"bench_cli_scale: {a.points} points x {a.views} views = {M} observations over {a.cameras} cameras, "
          f"method {a.method}, {a.threads} threads; scene made in {made:.1f} s ({os.path.getsize(obs) / 1e6:.0f} MB CSV)")
    print(r.stdout.rstrip())
    if r.returncode != 0:
        print(r.stderr, file=sys.stderr)
        sys.exit(r.returncode)
    print(f"{'wall s':>10} {'CPU s':>10} {'peak RSS GB':>12} {'obs/s':>12} | goals: <= 60 s, <= 2.5 GB (10^7 observations, 2 threads)")
    print(f"{wall:>10.1f} {cpu:>10.1f} {rss_gb:>12.2f} {M / wall:>12.3g}")
    print(f"load average during the run: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(json.dumps({"bench": "bench_cli_scale", "points": a.points, "views": a.views, "cameras": a.cameras,
                      "observations": M, "threads": a.threads, "method": a.method, "wall_s": round(wall, 2), "cpu_s": round(cpu, 2),
                      "peak_rss_gb": round(rss_gb, 3)}))
    if not a.keep and not a.dir:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
