# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Benchmark: reading a COLMAP model's cameras, before and after a change, in one run.

Two fisheyetri packages are compared: the installed one ("after") and one found under ``--before DIR``
(a folder holding an older ``fisheyetri`` package, put first on PYTHONPATH), alternating runs so that
the shared machine's noise falls on both. Each model (the real ones given by ``--model DIR``, and a
synthetic one of ``--points`` points from test/python/colmap_scene.py, as text and, with pycolmap, as
binary) is measured three ways:

- ``read``: ``colmap_model.read_model`` + ``cameras_for_images`` in one process, the median of
  ``--repeats`` calls (the model's reading: cameras, images, points3D, checks, and the lenses);
- ``cameras``: the wall time of ``fisheyetri cameras <model>/cameras.{txt,bin}`` as a subprocess;
- ``retriangulate``: the wall time of ``fisheyetri retriangulate --method algebraic --threads 1
  --max-angular-error 0 -q`` as a subprocess (the whole command; its reading is a part of it).

Printed: the median of each (over ``--runs`` alternated subprocess runs) for before and after and
their ratio after/before (< 1: after is faster).

    nice build/venv/bin/python bench/python/bench_colmap_read.py --before /tmp/before --model sparse/0

``--before`` holds a copy of an installed package, e.g. ``cp -r $(python -c 'import fisheyetri, os;
print(os.path.dirname(fisheyetri.__file__))') /tmp/before/`` taken before the change is installed.
Both packages are byte-compiled first (``compileall``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "test" / "python"))

READ = """
import sys, time, statistics
from fisheyetri import colmap_model as cm
folder, repeats = sys.argv[1], int(sys.argv[2])
times = []
for _ in range(repeats):
    t = time.perf_counter()
    m = cm.read_model(folder)
    cams = cm.cameras_for_images(m)
    times.append(time.perf_counter() - t)
print(statistics.median(times))
"""


def env_for(before: str | None) -> dict:
    env = dict(os.environ)
    if before:
        env["PYTHONPATH"] = before + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def wall(cmd: list, env: dict) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def synthetic_models(points: int, work: str) -> list:
    from colmap_scene import make_scene, write_text_model

    text = os.path.join(work, f"synthetic_{points}_txt")
    os.makedirs(text)
    write_text_model(make_scene(num_points=points, seed=3), text)
    out = [("synthetic text", text)]
    try:
        import pycolmap
    except ImportError:
        return out
    binary = os.path.join(work, f"synthetic_{points}_bin")
    os.makedirs(binary)
    r = pycolmap.Reconstruction()
    r.read_text(text)
    r.write_binary(binary)
    for extra in ("rigs.bin", "frames.bin"):
        if os.path.exists(os.path.join(binary, extra)):
            os.unlink(os.path.join(binary, extra))
    return out + [("synthetic binary", binary)]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--before", required=True, help="folder holding the older fisheyetri package")
    p.add_argument("--model", action="append", default=[], help="a real COLMAP model folder (repeatable)")
    p.add_argument("--points", type=int, default=20000, help="points of the synthetic model (0: none)")
    p.add_argument("--runs", type=int, default=7, help="alternated subprocess runs per variant")
    p.add_argument("--repeats", type=int, default=5, help="read_model calls per 'read' run")
    a = p.parse_args()
    work = tempfile.mkdtemp(prefix="bench_colmap_read_")
    models = [(f"real {os.path.basename(os.path.normpath(m))}", os.path.abspath(m)) for m in a.model]
    if a.points:
        models += synthetic_models(a.points, work)
    variants = [("before", env_for(os.path.abspath(a.before))), ("after", env_for(None))]
    py = sys.executable
    # Byte-compiled first: with PYTHONDONTWRITEBYTECODE set, a copied package whose .pyc are stale
    # would be compiled again at every start (about 20 ms of cli.py), a bias against it.
    import fisheyetri

    for package in (os.path.join(os.path.abspath(a.before), "fisheyetri"), os.path.dirname(fisheyetri.__file__)):
        subprocess.run([py, "-m", "compileall", "-q", package], check=True)
    print(f"{'model':<22}{'measure':<15}{'before s':>11}{'after s':>11}{'after/before':>14}")
    for label, folder in models:
        ext = ".bin" if os.path.exists(os.path.join(folder, "cameras.bin")) else ".txt"
        cams_file = os.path.join(folder, "cameras" + ext)
        figures = {k: {v: [] for v, _ in variants} for k in ("read", "cameras", "retriangulate")}
        for run in range(a.runs):
            for name, env in variants if run % 2 == 0 else variants[::-1]:
                out = subprocess.run([py, "-c", READ, folder, str(a.repeats)], env=env, check=True,
                                     capture_output=True, text=True)
                figures["read"][name].append(float(out.stdout.strip().splitlines()[-1]))
                figures["cameras"][name].append(wall([py, "-m", "fisheyetri.cli", "cameras", cams_file], env))
                dst = os.path.join(work, f"out_{name}_{run}")
                figures["retriangulate"][name].append(wall(
                    [py, "-m", "fisheyetri.cli", "retriangulate", "--colmap-model", folder, "--out", dst, "--method",
                     "algebraic", "--threads", "1", "--max-angular-error", "0", "-q", "--no-progress"], env))
        for measure, by in figures.items():
            b, f = statistics.median(by["before"]), statistics.median(by["after"])
            print(f"{label:<22}{measure:<15}{b:>11.4f}{f:>11.4f}{f / b:>14.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
