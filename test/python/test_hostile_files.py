# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Hostile files and signals through the Python package and the CLI: each is a clear error
naming the file (exit 1, one line), never a traceback, a hang or a partial output file."""

import math
import os
import resource
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import io as ftio

DATA = Path(__file__).resolve().parents[1] / "data"
KALIBR_CAM0 = (
    "cam0:\n  camera_model: omni\n  intrinsics: [0.8, 460.0, 460.0, 370.0, 250.0]\n"
    "  distortion_model: radtan\n  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]\n  resolution: [752, 480]\n"
)


def alias_bomb() -> str:
    y = "a0: &a0 [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n"
    for i in range(1, 10):
        y += f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]\n"
    return y + "cam0:\n  camera_model: omni\n  intrinsics: *a9\n  distortion_model: none\n"


def hostile_calibrations(d: Path):
    """name -> (path, text the one-line error must contain)."""
    garbage = bytes((i * 7919 + 13) % 256 for i in range(4096))
    cases = {
        "yaml alias bomb": ("bomb.yaml", alias_bomb(), "intrinsics"),
        "deeply nested yaml": ("deep.yaml", "cam0: " + "[" * 100000 + "]" * 100000 + "\n", ""),
        "deeply nested json": ("deep.json", '{"value0": ' + "[" * 100000 + "]" * 100000 + "}", ""),
        "number 1e999": ("huge.yaml", KALIBR_CAM0.replace("460.0", "1e999", 1), "intrinsics"),
        "nan as text": ("nan.yaml", KALIBR_CAM0.replace("0.8", ".nan", 1), "non-finite"),
        "duplicate keys": ("dup.yaml", KALIBR_CAM0 + KALIBR_CAM0, "duplicate key 'cam0'"),
        "duplicate json keys": ("dup.json", (DATA / "basalt_ucm.json").read_text().replace(
            '"value0": {', '"value0": {"T_imu_cam": [], ', 1), "duplicate key 'T_imu_cam'"),
        # cut inside cam0's intrinsics list (a cut after a whole camera is a valid shorter chain)
        "truncated": ("cut.yaml", (DATA / "kalibr_chain3.yaml").read_text().split("818.25")[0], ""),
        "binary garbage": ("garbage.json", garbage, ""),
    }
    out = {}
    for name, (fname, content, needle) in cases.items():
        p = d / fname
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
        out[name] = (p, needle)
    big = d / "big.yaml"
    with open(big, "wb") as f:
        f.truncate((16 << 20) + 1)  # sparse
    out["file above the size limit"] = (big, "limited to")
    return out


HOSTILE = ["yaml alias bomb", "deeply nested yaml", "deeply nested json", "number 1e999", "nan as text",
           "duplicate keys", "duplicate json keys", "truncated", "binary garbage", "file above the size limit"]


@pytest.mark.parametrize("case", HOSTILE)
def test_hostile_calibration_file_is_one_line_error_naming_it(tmp_path, capsys, case):
    path, needle = hostile_calibrations(tmp_path)[case]
    t0 = time.perf_counter()
    for fmt in ("auto", "kalibr", "basalt", "omnidir", "opencv", "opencv-fisheye", "colmap", "vins"):
        rc = cli.main(["cameras", str(path), "--camera-format", fmt])
        err = capsys.readouterr().err
        assert rc == 1, (fmt, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0], (fmt, err)
        if fmt != "auto" and needle and fmt == ("basalt" if path.suffix == ".json" else "kalibr"):
            assert needle in lines[0], (fmt, lines[0])
    assert time.perf_counter() - t0 < 30  # generous: a hang would be minutes


def test_calibration_reader_on_a_directory_names_it(tmp_path):
    for read in (ft.readKalibrCamchain, ft.readBasaltCalibration, ft.readOmnidirCalibration):
        with pytest.raises(ft.error, match="is a directory"):
            read(str(tmp_path))


def observations(tmp_path, text, name="obs.csv"):
    p = tmp_path / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text)
    return p


@pytest.mark.parametrize("content,needle", [
    (b"\x00\xff\xfe garbage \x00\n\x89PNG\r\n", ""),
    ("point_id,camera_id,u,v\n0,0,1e999,5\n", "not finite"),
    ("point_id,camera_id,u,v\n0,0,nan,5\n", "not finite"),
    ("point_id,camera_id,u,v\n0,0,1,2\n0,1,\"" + "x" * 200000 + "\n", "CSV"),
    ("point_id,camera_id,u,v\n0,99999999999999999999999,1,2\n", "unknown camera id"),
    ("point_id,camera_id,u,v\n0,0,1,2\n0,0,1,2\n", "observed twice"),
])
def test_hostile_observations_are_input_errors_naming_the_file(tmp_path, content, needle):
    p = observations(tmp_path, content)
    with pytest.raises(ftio.InputError) as e:
        ftio.read_observations(str(p), 2)
    assert str(p) in str(e.value) and needle in str(e.value)
    assert "\n" not in str(e.value)
    with pytest.raises(ftio.InputError, match="not a regular file"):
        ftio.read_observations(str(tmp_path), 2)


# ------------------------------------------------------------------------- signals, disk full


def write_long_job(tmp_path, points=6000):
    """A rig file and an observations CSV that takes METHOD_SDP many seconds."""
    inst = ft.makeSyntheticInstance(numCameras=4, seed=3, imageNoise=1.0)
    rig = tmp_path / "rig.yml"
    ft.writeOmnidirCalibration(str(rig), inst.cameras)  # no calibration error: one K, D, xi
    rows = ["point_id,camera_id,u,v"]
    uv = np.asarray(inst.imagePoints)
    for p in range(points):
        for v in range(4):
            rows.append(f"{p},{v},{uv[v, 0] + 1e-3 * (p % 97)},{uv[v, 1] - 1e-3 * (p % 89)}")
    obs = tmp_path / "obs.csv"
    obs.write_text("\n".join(rows) + "\n")
    return rig, obs


def start_cli(args, **kw):
    return subprocess.Popen([sys.executable, "-u", "-m", "fisheyetri.cli", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def outputs_left(folder: Path, keep):
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


@pytest.mark.parametrize("signum,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_cli_stopped_by_a_signal_leaves_no_output_file(tmp_path, signum, code):
    rig, obs = write_long_job(tmp_path)
    out = tmp_path / "points.ply"
    proc = start_cli(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--csv",
                      tmp_path / "points.csv", "--method", "sdp", "--threads", "2", "--no-progress"])
    first = proc.stdout.readline()  # printed once the inputs are read, before triangulating
    assert first.startswith("fisheyetri:"), first + proc.stderr.read()
    time.sleep(0.3)
    t0 = time.perf_counter()
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=60)
    stopped = time.perf_counter() - t0
    assert proc.returncode == code, err
    assert err.strip().splitlines()[-1] in ("fisheyetri: interrupted", "fisheyetri: terminated")
    assert outputs_left(tmp_path, {"rig.yml", "obs.csv"}) == []
    print(f"stopped {stopped:.3f} s after the signal")


def test_cli_failing_to_write_leaves_no_partial_output_file(tmp_path):
    rig, obs = write_long_job(tmp_path, points=400)
    out = tmp_path / "points.ply"

    def limit_file_size():  # writes beyond 4 KB fail with EFBIG (Python ignores SIGXFSZ)
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))

    proc = start_cli(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--method", "algebraic",
                      "--no-progress"], preexec_fn=limit_file_size)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1, err
    assert len(err.strip().splitlines()) == 1 and "File too large" in err, err
    assert outputs_left(tmp_path, {"rig.yml", "obs.csv"}) == []


# ------------------------------------------------------------------------- batches


def test_ctrl_c_during_a_long_python_batch_returns_quickly(tmp_path):
    """SIGINT raised 0.5 s into a triangulatePoints call that would run for many seconds: the
    KeyboardInterrupt must reach Python within 0.2 s (measured in the child, from the signal)."""
    script = textwrap.dedent("""
        import os, signal, threading, time
        import numpy as np
        import fisheyetri as ft
        inst = ft.makeSyntheticInstance(numCameras=4, seed=3, imageNoise=1.0)
        tracks = np.repeat(np.asarray(inst.imagePoints)[None], 20000, axis=0)
        sent = []
        def interrupt():
            time.sleep(0.5)
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=interrupt, daemon=True).start()
        try:
            ft.triangulatePoints(inst.cameras, tracks, method=ft.METHOD_SDP)
            print("finished")
        except KeyboardInterrupt:
            print(f"interrupted {time.perf_counter() - sent[0]:.4f}")
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    word, *rest = r.stdout.split()
    assert word == "interrupted", r.stdout
    assert float(rest[0]) <= 0.2, f"KeyboardInterrupt {rest[0]} s after SIGINT"


def limit_address_space():  # 8 GB: an allocation beyond fails at once instead of swapping the machine
    resource.setrlimit(resource.RLIMIT_AS, (8 << 30, 8 << 30))


def test_batch_too_large_for_memory_is_a_memory_error_not_a_crash():
    inst = ft.makeSyntheticInstance(numCameras=2, seed=1)
    huge = np.broadcast_to(np.asarray(inst.imagePoints)[None], (2**31 - 1, 2, 2))  # 64 GB if copied
    r = subprocess.run([sys.executable, "-c", textwrap.dedent("""
        import numpy as np, fisheyetri as ft
        inst = ft.makeSyntheticInstance(numCameras=2, seed=1)
        huge = np.broadcast_to(np.asarray(inst.imagePoints)[None], (2**31 - 1, 2, 2))
        try:
            ft.triangulatePoints(inst.cameras, huge)
            print("ran")
        except MemoryError as e:
            print("MemoryError")
    """)], capture_output=True, text=True, timeout=300, preexec_fn=limit_address_space)
    assert huge.shape[0] == 2**31 - 1
    assert r.returncode == 0 and r.stdout.strip() == "MemoryError", (r.returncode, r.stdout, r.stderr[-2000:])


def test_observation_list_too_large_for_memory_is_a_memory_error_not_a_crash():
    r = subprocess.run([sys.executable, "-c", textwrap.dedent("""
        import numpy as np, fisheyetri as ft
        inst = ft.makeSyntheticInstance(numCameras=2, seed=1)
        M = 2**36  # about 11 TB of copies and results
        pid = np.broadcast_to(np.int64(0), (M,))
        cid = np.broadcast_to(np.int32(0), (M,))
        uv = np.broadcast_to(np.asarray(inst.imagePoints)[:1], (M, 2))
        try:
            ft.triangulateObservations(inst.cameras, pid, cid, uv)
            print("ran")
        except MemoryError as e:
            print("MemoryError")
    """)], capture_output=True, text=True, timeout=300, preexec_fn=limit_address_space)
    assert r.returncode == 0 and r.stdout.strip() == "MemoryError", (r.returncode, r.stdout, r.stderr[-2000:])


def test_ctrl_c_during_a_long_observation_batch_returns_quickly():
    """SIGINT 0.5 s into a triangulateObservations call of many seconds (METHOD_SDP): the
    KeyboardInterrupt reaches Python within 0.2 s of the signal."""
    script = textwrap.dedent("""
        import os, signal, threading, time
        import numpy as np
        import fisheyetri as ft
        inst = ft.makeSyntheticInstance(numCameras=4, seed=3, imageNoise=1.0)
        P = 20000
        pid = np.repeat(np.arange(P), 4)
        cid = np.tile(np.arange(4), P)
        uv = np.tile(np.asarray(inst.imagePoints), (P, 1))
        sent = []
        def interrupt():
            time.sleep(0.5)
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=interrupt, daemon=True).start()
        try:
            ft.triangulateObservations(inst.cameras, pid, cid, uv, method=ft.METHOD_SDP)
            print("finished")
        except KeyboardInterrupt:
            print(f"interrupted {time.perf_counter() - sent[0]:.4f}")
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    word, *rest = r.stdout.split()
    assert word == "interrupted", r.stdout
    assert float(rest[0]) <= 0.2, f"KeyboardInterrupt {rest[0]} s after SIGINT"
