# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""atheris target: the CLI's argument handling (fisheyetri.cli.main) on argument lists decoded
from bytes, over a small rig. The contract: exit 0 or 1 (one stderr line), or argparse's
SystemExit 0 / 2; no other exception, no temporary left behind.
    python test/fuzz/python/fuzz_cli_args.py CORPUS_DIR [libFuzzer flags]"""

import contextlib
import io
import os
import sys
import tempfile

import atheris

with atheris.instrument_imports():
    import numpy as np
    import fisheyetri as ft
    from fisheyetri import cli

DIR = tempfile.mkdtemp(prefix="fisheyetri_fuzz_cli_")
inst = ft.makeSyntheticInstance(numCameras=3, seed=5, imageNoise=0.5)
ft.writeOmnidirCalibration(os.path.join(DIR, "rig.yml"), inst.cameras)
uv = np.asarray(inst.imagePoints)
with open(os.path.join(DIR, "obs.csv"), "w") as f:
    f.write("point_id,camera_id,u,v\n" + "".join(f"p,{v},{uv[v, 0]},{uv[v, 1]}\n" for v in range(3)))
TOKENS = ["triangulate", "cameras", "--cameras", "--observations", "--out", "--format", "--csv", "--method",
          "--threads", "--camera-format", "--progress", "--no-progress", "--quiet", "--version", "-h",
          os.path.join(DIR, "rig.yml"), os.path.join(DIR, "obs.csv"), os.path.join(DIR, "out.ply"),
          os.path.join(DIR, "out.csv"), os.path.join(DIR, "missing"), DIR, "auto", "sdp", "local", "algebraic",
          "ply", "csv", "colmap", "kalibr", "basalt", "omnidir", "0", "1", "-1", "x", "", "opencv", "opencv-fisheye",
          "vins"]


def test_one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    argv = []
    for _ in range(fdp.ConsumeIntInRange(0, 12)):
        if fdp.ConsumeBool():
            argv.append(TOKENS[fdp.ConsumeIntInRange(0, len(TOKENS) - 1)])
        else:
            argv.append(fdp.ConsumeUnicodeNoSurrogates(12))
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            rc = cli.main(argv)
        except SystemExit as e:
            if e.code not in (0, 2):
                raise AssertionError(f"{argv}: SystemExit {e.code}")
            rc = None
    if rc is not None and rc not in (0, 1):
        raise AssertionError(f"{argv}: exit {rc}")
    # One line: one newline (str.splitlines would also split at the \v or \x1c a fuzzed name holds).
    if rc == 1 and len(err.getvalue().strip("\n").split("\n")) != 1:
        raise AssertionError(f"{argv}: stderr {err.getvalue()!r}")
    if any(n.endswith(".tmp") for n in os.listdir(DIR)):
        raise AssertionError(f"{argv}: a temporary was left behind")


if __name__ == "__main__":
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()
