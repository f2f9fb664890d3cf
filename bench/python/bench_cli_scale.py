# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The CLI at SfM scale, end to end, with each observations reader (prints figures; not a test).

For every size M (observations), makes M / views points seen by `views` of `cameras` fisheye
cameras (unified model, xi = 0.9, on a sphere of radius 10 looking at a ball of radius 1 around
the origin, every point projected into its cameras with 0.5 px uniform noise), writes the rig
(cv::omnidir YAML) and the observations CSV as a user writes it (numpy.savetxt, six decimals;
rows grouped by camera, as an SfM export lists them per image), then runs, as a child process,

    fisheyetri triangulate --cameras rig.yml --observations obs.csv --out points.ply --threads 2 --no-progress -q

once per reader: "pyarrow" (pyarrow installed: its CSV reader and PLY writer) and "numpy" (the
child runs with pyarrow made unimportable, as after a plain ``pip install .``: numpy.loadtxt in
chunks and the plain-Python PLY writer). Prints the wall and CPU time, the child's peak RSS
(os.wait4) in MiB and per observation, and the growth per observation between sizes, against the
goals of issues 14 and 29 (10^7 observations: <= 60 s on 2 threads, <= 2.5 GB peak RSS), judged by
the wall time and by the CPU time (on a shared machine the wall time includes waiting for a core).

    python bench/python/bench_cli_scale.py [--observations 100000 1000000 10000000] [--views 10]
        [--cameras 1000] [--threads 2] [--method auto] [--readers pyarrow numpy] [--dir DIR] [--keep]
"""

import argparse
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

import fisheyetri as ft

K = np.array([[300.0, 0.0, 640.0], [0.0, 300.0, 480.0], [0.0, 0.0, 1.0]])
XI = 0.9
GOAL_SECONDS, GOAL_BYTES, GOAL_M = 60.0, 2.5e9, 10_000_000

# The child: the CLI, with pyarrow unimportable for the "numpy" reader (sys.modules[name] = None
# makes every later import of it raise ImportError, as when it is not installed).
CHILD = (
    "import sys\n"
    "reader = sys.argv.pop(1)\n"
    "if reader == 'numpy':\n"
    "    sys.modules['pyarrow'] = None\n"
    "from fisheyetri.cli import main\n"
    "sys.exit(main(sys.argv[1:]))\n"
)


def look_at(center):
    z = -np.asarray(center, float)
    z /= np.linalg.norm(z)
    up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    return np.vstack([x, np.cross(z, x), z])


def make_cameras(cameras):
    # On a Fibonacci sphere of radius 10, looking at the origin.
    k = np.arange(cameras) + 0.5
    phi = np.arccos(1 - 2 * k / cameras)
    theta = np.pi * (1 + 5**0.5) * k
    C = 10 * np.column_stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)])
    cams = []
    for c in C:
        R = look_at(c)
        cams.append(ft.Camera(K=K, D=np.zeros(4), xi=XI, R=R, t=-(R @ c)))
    return cams


def make_scene(points, views, cameras, seed=1):
    rng = np.random.default_rng(seed)
    cams = make_cameras(cameras)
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


def write_csv(path, pid, cid, uv, chunk=1_000_000):
    """As a user writes it: numpy.savetxt, integer ids, pixels with six decimals."""
    with open(path, "w") as f:
        f.write("point_id,camera_id,u,v\n")
        for s in range(0, len(pid), chunk):
            e = s + chunk
            np.savetxt(f, np.column_stack([pid[s:e], cid[s:e], uv[s:e]]), fmt=["%d", "%d", "%.6f", "%.6f"], delimiter=",")


def installed_mb(module):
    """The size on disk of an installed package (MB), or None."""
    spec = importlib.util.find_spec(module)
    if spec is None or not spec.submodule_search_locations:
        return None
    total = 0
    for root in spec.submodule_search_locations:
        for d, _, files in os.walk(root):
            total += sum(os.path.getsize(os.path.join(d, f)) for f in files)
    return total / 1e6


def run_cli(reader, rig, obs, ply, threads, method):
    """(wall s, CPU s, peak RSS bytes, stdout, stderr, return code) of one CLI run."""
    cmd = [sys.executable, "-c", CHILD, reader, "triangulate", "--cameras", rig, "--observations", obs, "--out", ply,
           "--threads", str(threads), "--method", method, "--no-progress", "-q"]
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=out, stderr=err, text=True)
        _, status, usage = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss * 1024, out.read(), err.read(), p.returncode


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--observations", type=int, nargs="+", default=[100_000, 1_000_000, 10_000_000])
    ap.add_argument("--views", type=int, default=10)
    ap.add_argument("--cameras", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--method", default="auto")
    ap.add_argument("--readers", nargs="+", choices=("pyarrow", "numpy"), default=None,
                    help="default: both when pyarrow is installed, else numpy")
    ap.add_argument("--dir", default=None, help="work folder (default: a temporary one); an obs_<M>.csv there is reused")
    ap.add_argument("--keep", action="store_true", help="keep the files")
    a = ap.parse_args()
    have_pyarrow = importlib.util.find_spec("pyarrow") is not None
    readers = a.readers or (["pyarrow", "numpy"] if have_pyarrow else ["numpy"])
    if "pyarrow" in readers and not have_pyarrow:
        sys.exit("bench_cli_scale: --readers pyarrow needs pyarrow installed (pip install pyarrow)")
    folder = a.dir or tempfile.mkdtemp(prefix="fisheyetri_cli_scale_")
    os.makedirs(folder, exist_ok=True)
    sizes = {m: installed_mb(m) for m in ("numpy", "pyarrow")}
    print(f"bench_cli_scale: {a.views} views per point over {a.cameras} cameras, method {a.method}, {a.threads} threads; "
          f"numpy {np.__version__}, pyarrow {'installed' if have_pyarrow else 'not installed'}; installed size "
          + ", ".join(f"{m} {s:.0f} MB" for m, s in sizes.items() if s is not None))
    rig = os.path.join(folder, "rig.yml")
    ft.writeOmnidirCalibration(rig, make_cameras(a.cameras))
    print(f"{'reader':<8} {'observations':>12} {'CSV MB':>7} {'wall s':>7} {'CPU s':>7} {'peak RSS MiB':>12} "
          f"{'bytes/obs':>9} {'growth B/obs':>12} {'goal: wall/CPU':>14}")
    rows = []
    for M in a.observations:
        points = M // a.views
        obs = os.path.join(folder, f"obs_{points * a.views}.csv")
        if not os.path.exists(obs):
            _, _, pid, cid, uv = make_scene(points, a.views, a.cameras)
            write_csv(obs, pid, cid, uv)
            del pid, cid, uv
        n = points * a.views
        for reader in readers:
            ply = os.path.join(folder, f"points_{reader}_{n}.ply")
            wall, cpu, rss, out, err, code = run_cli(reader, rig, obs, ply, a.threads, a.method)
            if code != 0:
                print(f"{reader} at {n} observations: exit {code}\n{out}{err}", file=sys.stderr)
                sys.exit(code)
            previous = [r for r in rows if r["reader"] == reader]
            growth = ((rss - previous[-1]["peak_rss_bytes"]) / (n - previous[-1]["observations"])
                      if previous and n > previous[-1]["observations"] else float("nan"))
            # Wall time on a shared machine includes waiting for a core; the CPU time (user + system,
            # every thread) is what the run costs, and bounds its wall time on an idle machine.
            goal = "" if n != GOAL_M else "/".join(
                "met" if t <= GOAL_SECONDS and rss <= GOAL_BYTES else "MISSED" for t in (wall, cpu))
            print(f"{reader:<8} {n:>12} {os.path.getsize(obs) / 1e6:>7.0f} {wall:>7.1f} {cpu:>7.1f} {rss / 2**20:>12.0f} "
                  f"{rss / n:>9.0f} {growth:>12.0f} {goal:>14}", flush=True)
            rows.append({"bench": "bench_cli_scale", "reader": reader, "observations": n, "points": points,
                         "cameras": a.cameras, "threads": a.threads, "method": a.method, "wall_s": round(wall, 2),
                         "cpu_s": round(cpu, 2), "peak_rss_bytes": rss, "peak_rss_mib": round(rss / 2**20, 1),
                         "bytes_per_observation": round(rss / n, 1)})
            if not a.keep:
                os.unlink(ply)
    print(f"goals at {GOAL_M} observations: <= {GOAL_SECONDS:.0f} s on {a.threads} threads, <= {GOAL_BYTES / 1e9:.1f} GB peak RSS "
          f"(judged by the wall time and by the CPU time, which bounds the wall time on an idle machine); "
          f"load average at the end {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    for r in rows:
        print(json.dumps(r))
    if not a.keep and not a.dir:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
