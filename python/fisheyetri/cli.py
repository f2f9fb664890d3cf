# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The ``fisheyetri`` command line.

::

    fisheyetri triangulate --cameras rig.yaml --observations obs.csv --out points.ply
        [--format ply|csv|colmap] [--csv per_point.csv] [--method auto|sdp|local|algebraic]
        [--threads N] [--camera-format auto|omnidir|opencv|opencv-fisheye|kalibr|basalt|colmap|camodocal|vins]
        [--progress|--no-progress] [--quiet]
        [--max-angular-error DEG] [--inlier-rule max-consensus|at-point|at-point-msac] [--min-triangulation-angle DEG]
    fisheyetri cameras rig.yaml [--camera-format ...]
    fisheyetri retriangulate --colmap-model DIR --out DIR2 [--max-angular-error DEG] (default 2)
        [--inlier-rule max-consensus|at-point|at-point-msac]
        [--min-triangulation-angle DEG] [--repeated-images best|first] [--method ...] [--threads N]
        [--progress|--no-progress] [--quiet]

``--cameras``: a cv::omnidir FileStorage calibration (.xml/.yml/.yaml/.json with camera_matrix,
distortion_coefficients, xi and per-view extrinsics), a cv::calibrateCamera / cv::fisheye FileStorage
calibration (no xi; ``opencv`` reads 4 coefficients as k1 k2 p1 p2, ``opencv-fisheye`` as cv::fisheye's
k1..k4), a Kalibr or OpenVINS camchain YAML (cam0, cam1, ...; camera 0 is the world frame), a
basalt calibration JSON (value0), a COLMAP cameras.txt or cameras.bin, a camodocal (VINS) camera YAML or
a VINS-Fusion config (cam0_calib, body_T_cam0, ...; camera 0 is the world frame), with
every lens model these formats hold; detected from the content (``detectCalibrationFormat``)
unless ``--camera-format`` says. ``fisheyetri cameras`` prints each camera's model, parameters, the
model's largest ray angle and the image's field of view (from the lifts of its border pixels); COLMAP
cameras by their CAMERA_ID. ``fisheyetri retriangulate`` re-triangulates every track of a COLMAP sparse
model (text or binary) and writes the model, in the same format, to DIR2 with certificates.csv
(see :mod:`fisheyetri.retriangulate`). ``--observations``: CSV with header ``point_id,camera_id,u,v`` where
camera_id is the 0-based index of the camera in the rig.

Exit codes: 0 success, 1 bad input (a one-line message on stderr, no output written), 2 usage
errors (argparse), 130 interrupted (SIGINT), 143 terminated (SIGTERM). Outputs are written to temporary files in the target folder
and renamed into place only when all of them are complete.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import sys
import threading
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

import fisheyetri as ft

from . import cli_certificates
from . import io as ftio
from .cli_settings import INLIER_RULES, METHODS, add_settings_options, method_code, settings_of  # noqa: F401
from .errors import one_line
from .io import InputError

PROG = "fisheyetri"
CAMERA_FORMATS = ("auto", "omnidir", "opencv", "opencv-fisheye", "kalibr", "basalt", "colmap", "camodocal", "vins")
OUTPUT_FORMATS = ("ply", "csv", "colmap")
# METHODS, INLIER_RULES: the --method and --inlier-rule names (cli_settings, from the settings table).


# ------------------------------------------------------------------------------------ cameras


# cv::Error::StsParseError: the detection read the file and found no format in it (not: cannot open it).
_NO_FORMAT_FOUND = -212


def read_cameras(path: str, fmt: str = "auto") -> Tuple[List[ft.Camera], str]:
    """The rig of a calibration file and the format it was read as (``ft.readCameras``: detected from
    the content unless fmt names the format); InputError on any problem."""
    cams, fmt, _ = read_cameras_and_ids(path, fmt)
    return cams, fmt


def _detected_format(path: str) -> str:
    """The format ``ft.readCameras`` would detect, or "" when none is (readCameras then says why)."""
    try:
        return str(ft.detectCalibrationFormat(path))
    except ft.error:
        return ""


def _read_rig(path: str, fmt: str, colmap_ids: bool) -> Tuple[List[ft.Camera], str, Optional[List[int]]]:
    """One parse of the file: (cameras, the format read as, COLMAP's CAMERA_IDs when colmap_ids and
    the file is a COLMAP cameras file, else None). A reader's ft.error carries the format it read as
    in its attribute ``format`` ("" when no format was detected), as ft.readCameras sets it."""
    if colmap_ids and fmt == "auto":
        # Detected once here; readCameras then reads it as that format (its own rule, except that a
        # detected "opencv" reads with lens "auto", which only "auto" asks for).
        detected = _detected_format(path)
        fmt = detected if detected and detected != "opencv" else fmt
    if colmap_ids and fmt == "colmap":
        try:  # the cameras by CAMERA_ID: the same cameras, in the same order, as readCameras(path, "colmap")
            by_id = ft.readColmapCameras(path)
        except ft.error as e:
            e.format = "colmap"
            raise
        return list(by_id.values()), "colmap", list(by_id.keys())
    cams, fmt = ft.readCameras(path, fmt, return_format=True)
    return list(cams), fmt, None


def read_cameras_and_ids(path: str, fmt: str = "auto", colmap_ids: bool = False
                         ) -> Tuple[List[ft.Camera], str, Optional[List[int]]]:
    """read_cameras, and with colmap_ids the CAMERA_IDs of a COLMAP cameras file from the same read
    (None for the other formats); InputError on any problem."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if not os.path.isfile(path):
        raise InputError(f"{path}: not a regular file")
    try:
        cams, fmt, ids = _read_rig(path, fmt, colmap_ids)
    except ft.error as e:
        msg, read_as = one_line(e), getattr(e, "format", "")
        if not read_as:  # the detection failed
            raise InputError(msg + ("; use --camera-format" if e.code == _NO_FORMAT_FOUND else "")) from None
        # The C++ readers name the file themselves ("readX: <path>: what"); keep that, once.
        if path in msg:
            raise InputError(f"cannot read the {read_as} calibration: {msg}") from None
        raise InputError(f"{path}: cannot read the {read_as} calibration: {msg}") from None
    except (RuntimeError, ValueError) as e:  # e.g. a YAML/JSON parser error that is not a cv::Exception
        raise InputError(f"{path}: cannot read the {'' if fmt == 'auto' else fmt + ' '}calibration: {one_line(e)}") from None
    if not cams:
        raise InputError(f"{path}: the {fmt} calibration has no cameras")
    return cams, fmt, ids


# ------------------------------------------------------------------------------------ methods


def triangulate_rows(
    cameras: Sequence[ft.Camera],
    obs: ftio.ObservationList,
    method: int,
    threads: int = 1,
    progress: Optional[bool] = None,
    settings: Optional[Dict[str, Any]] = None,
) -> Any:
    """triangulateObservations() on `threads` threads (the C++ threads; the GIL is released), with a
    tqdm progress bar on stderr fed by its progress callback. Returns the ObservationBatch.
    `settings`: further TriangulationParams keywords (maxAngularError, ...)."""
    P = len(obs.point_ids)
    bar = None
    if progress is not False and P > 0:
        try:
            from tqdm import tqdm
        except ImportError:  # pragma: no cover - tqdm is a dependency
            tqdm = None
        if tqdm is not None:
            # progress=None: only on a terminal, and only once the run takes longer than a second.
            bar = tqdm(
                total=P,
                unit="pt",
                desc="triangulating",
                file=sys.stderr,
                disable=None if progress is None else False,
                delay=0.0 if progress else 1.0,
                leave=False,
                # A terminal that reports no size (a bare pty) would give tqdm a width <= 0: no bar.
                ncols=max(20, shutil.get_terminal_size((80, 24)).columns),
            )

    def report(done: int, total: int) -> None:
        if bar is not None:
            bar.update(done - bar.n)

    previous = ft.getNumThreads()
    ft.setNumThreads(threads)
    try:
        return ft.triangulateObservations(
            cameras, obs.point_index, obs.camera_index, obs.uv, report, method=method, **dict(settings or {})
        )
    finally:
        ft.setNumThreads(previous)
        if bar is not None:
            bar.close()


# ------------------------------------------------------------------------------------ summary


def summary_lines(table: Dict[str, np.ndarray], elapsed: float, method_name: str, threads: int) -> List[str]:
    """The end-of-run table: counts per status, exact rate, mean errors, time."""
    status = table["status"]
    P = len(status)
    lines = []
    lines.append(f"{'status':<22}{'points':>10}{'share':>9}")
    codes = sorted(set(int(s) for s in status)) or [int(ft.STATUS_OK)]
    for c in codes:
        n = int(np.sum(status == c))
        lines.append(f"{ft.statusToString(c):<22}{n:>10}{(100.0 * n / P if P else 0.0):>8.1f}%")
    lines.append(f"{'total':<22}{P:>10}")
    exact = int(np.sum(table["exact"]))
    finite = np.all(np.isfinite(table["points"]), axis=1)

    def mean(a: np.ndarray) -> str:
        a = a[np.isfinite(a)]
        return f"{float(np.mean(a)):.4g}" if a.size else "-"

    lines.append(f"exact (certified globally optimal): {exact} of {P} ({(100.0 * exact / P if P else 0.0):.1f}%)")
    lines.append(
        f"with a 3-D point: {int(finite.sum())}; mean reprojection error {mean(table['mean_reprojection_px'][finite])} px, "
        f"mean angular error {mean(table['mean_angular_deg'][finite])} deg, mean residual 1 - g "
        f"{mean(table['residual'][finite])}"
    )
    rate = P / elapsed if elapsed > 0 else float("inf")
    lines.append(f"method {method_name}, {threads} thread(s), {elapsed:.2f} s ({rate:.3g} points/s)")
    return lines


# ------------------------------------------------------------------------------------ commands


def _default_threads() -> int:
    try:
        return max(1, len(getattr(os, "sched_getaffinity")(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def output_format(args: argparse.Namespace) -> str:
    if args.format:
        return str(args.format)
    ext = os.path.splitext(args.out)[1].lower()
    return {".csv": "csv", ".txt": "colmap"}.get(ext, "ply")


def cmd_triangulate(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    def say(*a: Any) -> None:
        if not args.quiet:
            print(*a)

    fmt = output_format(args)
    outputs = [args.out] + ([args.csv] if args.csv else [])
    if args.csv and os.path.abspath(args.csv) == os.path.abspath(args.out):
        raise InputError(f"{args.csv}: --csv and --out are the same file")
    if args.certificates_json:
        if os.path.abspath(args.certificates_json) in map(os.path.abspath, outputs):
            raise InputError(f"{args.certificates_json}: --certificates-json is the same file as another output")
        outputs.append(args.certificates_json)
    for path in outputs:  # before any work: a bad target fails fast
        ftio.AtomicOutputs.check_target(path)
    method, method_name, settings = settings_of(args)
    if args.certificates_json:
        settings = dict(settings, exportCertificates=True)
    if args.threads < 1:
        raise InputError(f"--threads must be >= 1 (got {args.threads})")
    cameras, cam_fmt = read_cameras(args.cameras, args.camera_format)
    if len(cameras) < 2:
        raise InputError(f"{args.cameras}: the rig has {len(cameras)} camera; triangulation needs at least two")
    obs = ftio.read_observation_list(args.observations, len(cameras))
    say(
        f"{PROG}: {len(cameras)} cameras ({cam_fmt}, {args.cameras}); {len(obs.point_ids)} points, "
        f"{obs.num_observations} observations ({args.observations}); method {method_name}"
    )
    try:
        batch = triangulate_rows(cameras, obs, method, args.threads, args.progress, settings=settings)
    except ft.error as e:
        raise InputError(f"triangulation failed: {one_line(e)}") from None
    table = ftio.per_point_table_rows(batch, obs)
    elapsed = time.perf_counter() - t0
    comments = [
        f"fisheyetri {ft.__version__} triangulate, method {method_name}",
        f"cameras {os.path.basename(args.cameras)}, observations {os.path.basename(args.observations)}",
        "status: 0 OK 1 DEGENERATE 2 BEHIND_CAMERA 3 OUTSIDE_VALID_REGION 4 NOT_CERTIFIED 5 NOT_CONVERGED "
        "6 LOW_PARALLAX 7 NO_CONSENSUS 8 AT_INFINITY",
    ]
    with ftio.AtomicOutputs() as out:
        f = out.open(args.out)
        if fmt == "ply":
            written = ftio.write_ply(f, table, comments, point_ids=obs.point_ids)
        elif fmt == "csv":
            written = ftio.write_points_csv(f, obs.point_ids, table)
        else:
            written = ftio.write_colmap_points3d_rows(f, obs.point_ids, table, obs)
        if args.csv:
            ftio.write_points_csv(out.open(args.csv), obs.point_ids, table)
        if args.certificates_json:
            certified = cli_certificates.write_jsonl(out.open(args.certificates_json), obs.point_ids, batch.certificates)
        out.commit()
    for line in summary_lines(table, elapsed, method_name, args.threads):
        say(line)
    say(f"wrote {args.out} ({fmt}, {written} points)" + (f" and {args.csv} (csv, {len(obs.point_ids)} points)" if args.csv else ""))
    if args.certificates_json:
        say(f"wrote {args.certificates_json} (JSON Lines, {certified} certificates)")
    return 0


class AtomicFolder:
    """An output folder written all-or-nothing: files go to a scratch folder beside the target and
    move into place only on commit() (a rename of the whole folder when the target does not exist,
    else one os.replace per file); leaving the ``with`` block otherwise removes the scratch folder."""

    def __init__(self, target: str) -> None:
        self.target = os.path.abspath(target)
        parent = os.path.dirname(self.target)
        if os.path.exists(self.target) and not os.path.isdir(self.target):
            raise InputError(f"{target}: exists and is not a folder")
        if not os.path.isdir(parent):
            raise InputError(f"{target}: parent folder {parent} does not exist")
        if not os.access(parent, os.W_OK):
            raise InputError(f"{target}: parent folder {parent} is not writable")
        self.scratch = ""
        self._done = False

    def __enter__(self) -> "AtomicFolder":
        import tempfile

        self.scratch = tempfile.mkdtemp(prefix="." + os.path.basename(self.target) + ".", suffix=".tmp",
                                        dir=os.path.dirname(self.target))
        return self

    def path(self, name: str) -> str:
        return os.path.join(self.scratch, name)

    def commit(self) -> None:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(self.scratch, 0o777 & ~umask)
        for name in os.listdir(self.scratch):
            os.chmod(self.path(name), 0o666 & ~umask)
        if not os.path.exists(self.target):
            os.rename(self.scratch, self.target)
        else:
            for name in sorted(os.listdir(self.scratch)):
                os.replace(self.path(name), os.path.join(self.target, name))
            os.rmdir(self.scratch)
        self._done = True

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if not self._done and self.scratch and os.path.isdir(self.scratch):
            shutil.rmtree(self.scratch, ignore_errors=True)


def cmd_retriangulate(args: argparse.Namespace) -> int:
    from . import colmap_model, retriangulate

    t0 = time.perf_counter()

    def say(*a: Any) -> None:
        if not args.quiet:
            print(*a)

    method, method_name, settings = settings_of(args)
    if args.threads < 1:
        raise InputError(f"--threads must be >= 1 (got {args.threads})")
    src, dst = os.path.abspath(args.colmap_model), os.path.abspath(args.out)
    if src == dst:
        raise InputError(f"{args.out}: --out is the input model folder; give another folder")
    folder = AtomicFolder(args.out)  # checks the target before any work
    certificates_path = certificates_json_target(args.certificates_json, dst)
    model = colmap_model.read_model(args.colmap_model)
    say(
        f"{PROG}: COLMAP {model.format} model {args.colmap_model}: {len(model.camera_ids)} cameras, {model.num_images} "
        f"images, {model.num_points} points, {len(model.track_image)} observations; method {method_name}, "
        f"max angular error {args.max_angular_error:g} deg"
    )
    bar = None
    if args.progress is not False and model.num_points > 0:
        from tqdm import tqdm

        bar = tqdm(total=model.num_points, unit="pt", desc="re-triangulating", file=sys.stderr,
                   disable=None if args.progress is None else False, delay=0.0 if args.progress else 1.0, leave=False,
                   ncols=max(20, shutil.get_terminal_size((80, 24)).columns))
    previous = ft.getNumThreads()
    ft.setNumThreads(args.threads)
    try:
        result = retriangulate.retriangulate_model(
            model, method, args.max_angular_error, args.min_triangulation_angle,
            inlier_rule=INLIER_RULES[args.inlier_rule], repeated_images=args.repeated_images,
            export_certificates=bool(args.certificates_json),
            progress=(lambda done, total: bar.update(done - bar.n)) if bar is not None else None,
        )
    except ft.error as e:
        raise InputError(f"triangulation failed: {one_line(e)}") from None
    finally:
        ft.setNumThreads(previous)
        if bar is not None:
            bar.close()
    certified = 0
    with folder, ftio.AtomicOutputs() as out:
        colmap_model.write_model(folder.scratch, model, result.keep, result.xyz, result.error, result.linked)
        with open(folder.path("certificates.csv"), "w", encoding="utf-8", newline="\n") as f:
            retriangulate.write_certificates(f, model, result)
        if certificates_path is not None:
            # One line per written point with a certificate, in the order of points3D (result.keep).
            inside, path = certificates_path
            ids = model.point_ids[result.keep].tolist()
            kept = [result.certificates[k] for k in result.keep.tolist()]
            if inside:
                with open(folder.path(path), "w", encoding="utf-8", newline="\n") as f:
                    certified = cli_certificates.write_jsonl(f, ids, kept)
            else:
                certified = cli_certificates.write_jsonl(out.open(path), ids, kept)
        folder.commit()
        out.commit()
    for line in retriangulate.summary_lines(model, result, time.perf_counter() - t0, method_name, args.threads):
        say(line)
    say(f"wrote {args.out} ({model.format}: cameras, images, points3D with {len(result.keep)} points; certificates.csv)")
    if certificates_path is not None:
        say(f"wrote {args.certificates_json} (JSON Lines, {certified} certificates)")
    return 0


# The files retriangulate writes into its output folder (colmap_model.write_model, certificates.csv).
MODEL_FILES = {"cameras.txt", "images.txt", "points3D.txt", "cameras.bin", "images.bin", "points3D.bin", "certificates.csv"}


def certificates_json_target(path: Optional[str], model_folder: str) -> "Optional[tuple[bool, str]]":
    """retriangulate's --certificates-json: None without it; (True, name) for a file directly in the
    output model folder (written with the folder, all or nothing), else (False, path) (checked now)."""
    if not path:
        return None
    full = os.path.abspath(path)
    if os.path.dirname(full) == model_folder:
        if os.path.basename(full) in MODEL_FILES:
            raise InputError(f"{path}: --certificates-json is the same file as another output")
        return True, os.path.basename(full)
    if full == model_folder:
        raise InputError(f"{path}: --certificates-json is the output model folder")
    ftio.AtomicOutputs.check_target(path)
    return False, path


def border_field_of_view(c: ft.Camera, per_side: int = 128) -> str:
    """The image's field of view from the lifts of its border pixels (centres 0 .. W-1, 0 .. H-1):
    horizontal and vertical across the middle row and column, diagonal across the corners, each the sum
    of the two ends' angles off the optical axis (so beyond 180 deg too), and the largest off-axis
    angle on the border; border pixels that do not lift (beyond the model) are counted."""
    w, h = int(c.imageSize[0]), int(c.imageSize[1])
    if w <= 0 or h <= 0:
        return "image field of view unknown (no image size in the file)"
    xs, ys = np.linspace(0.0, w - 1.0, per_side), np.linspace(0.0, h - 1.0, per_side)
    border = np.concatenate([np.c_[xs, np.zeros_like(xs)], np.c_[xs, np.full_like(xs, h - 1.0)],
                             np.c_[np.zeros_like(ys), ys], np.c_[np.full_like(ys, w - 1.0), ys]])
    mid = [[0.0, (h - 1) / 2], [w - 1.0, (h - 1) / 2], [(w - 1) / 2, 0.0], [(w - 1) / 2, h - 1.0],
           [0.0, 0.0], [w - 1.0, h - 1.0], [w - 1.0, 0.0], [0.0, h - 1.0]]
    pts = np.vstack([border, np.array(mid)])
    bearings, status = ft.liftPoints(pts, c, return_status=True)
    ok = status == ft.LIFT_OK
    off_axis = np.degrees(np.arccos(np.clip(bearings[:, 2] / np.linalg.norm(bearings, axis=1), -1.0, 1.0)))
    if not ok[: len(border)].any():
        return "image field of view unknown (no border pixel lifts)"
    a = np.where(ok, off_axis, np.nan)[len(border):]

    def across(i: int, j: int) -> str:
        return "n/a" if np.isnan(a[i]) or np.isnan(a[j]) else f"{a[i] + a[j]:.1f}"

    diag = [a[4] + a[5], a[6] + a[7]]
    diag_s = "n/a" if np.isnan(diag).all() else f"{np.nanmax(diag):.1f}"
    text = (f"image field of view {across(0, 1)} x {across(2, 3)} deg (diagonal {diag_s} deg, border up to "
            f"{np.nanmax(np.where(ok[: len(border)], off_axis[: len(border)], np.nan)):.1f} deg off axis)")
    missed = int((~ok[: len(border)]).sum())
    if missed:
        text += f"; {missed} of {len(border)} border pixels beyond the model"
    return text


def camera_line(c: ft.Camera) -> str:
    """One camera: model, parameters by name, image size, centre, the model's largest ray angle and
    the image's field of view (from its border)."""
    names = ft.modelParamNames(c.model)
    params = " ".join(f"{n} {v:.6g}" for n, v in zip(names, c.params))
    skew = f" skew {c.K[0, 1]:.4g}" if c.model == "UNIFIED" and c.K[0, 1] != 0 else ""
    size = f"{c.imageSize[0]}x{c.imageSize[1]}" if c.imageSize[0] > 0 else "unknown"
    return (
        f"{c.model} {params}{skew} size {size} centre [{', '.join(f'{x:.6g}' for x in c.center)}] "
        f"max ray angle {np.degrees(c.maxRayAngle()):.1f} deg (the model's limit); {border_field_of_view(c)}"
    )


def cmd_cameras(args: argparse.Namespace) -> int:
    cameras, fmt, ids = read_cameras_and_ids(args.path, args.camera_format, colmap_ids=True)
    print(f"{args.path}: {len(cameras)} camera(s), read as {fmt}")
    if ids is not None:  # COLMAP's own CAMERA_IDs, with the index --observations' camera_id refers to
        for i, (cid, c) in enumerate(zip(ids, cameras)):
            print(f"  CAMERA_ID {cid} (index {i}): {camera_line(c)}")
        return 0
    for i, c in enumerate(cameras):
        print(f"  {i}: {camera_line(c)}")
    return 0


def add_progress_options(p: argparse.ArgumentParser) -> None:
    """--progress / --no-progress and -q, the same on every command that runs a batch."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show the progress bar (default: on a terminal, for runs over a second)")
    g.add_argument("--no-progress", dest="progress", action="store_false", help="never show the progress bar")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Certified triangulation in calibrated camera rigs of any central lens model (fisheye, catadioptric, ...).",
    )
    p.add_argument("--version", action="version", version=f"{PROG} {ft.__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    t = sub.add_parser(
        "triangulate",
        help="triangulate the tracks of an observations CSV in a calibrated rig",
        description="Triangulates every point of an observations CSV (point_id,camera_id,u,v) in the rig "
        "of a calibration file, and writes the points (PLY, CSV or COLMAP points3D.txt).",
    )
    t.add_argument("--cameras", required=True, metavar="FILE",
                   help="calibration: cv::omnidir FileStorage (.xml/.yml/.json), Kalibr camchain (.yaml), basalt (.json), "
                   "COLMAP cameras.txt or camodocal (.yaml)")
    t.add_argument("--camera-format", choices=CAMERA_FORMATS, default="auto",
                   help="format of --cameras (default: detected from the content)")
    t.add_argument("--observations", required=True, metavar="CSV",
                   help="CSV with header point_id,camera_id,u,v (camera_id: 0-based index in the rig)")
    t.add_argument("--out", required=True, metavar="FILE", help="output file")
    t.add_argument("--format", choices=OUTPUT_FORMATS, default=None,
                   help="output format (default: from the extension of --out: .csv csv, .txt colmap, else ply)")
    t.add_argument("--csv", metavar="FILE", default=None,
                   help="also write the per-point CSV (status, cost, bound, exact, residual, gap, errors) here")
    cli_certificates.add_option(t)
    t.add_argument("--threads", type=int, default=_default_threads(), metavar="N",
                   help="worker threads (default: the available cores)")
    add_settings_options(t, max_angular_error=0.0, views="views", meaning={
        "--max-angular-error": "outlier views: the inlier threshold in degrees",
        "--min-triangulation-angle": "flag points whose inlier rays meet at less than DEG degrees as LOW_PARALLAX"})
    add_progress_options(t)
    t.set_defaults(func=cmd_triangulate)

    r = sub.add_parser(
        "retriangulate",
        help="re-triangulate every track of a COLMAP model (certified, outlier-robust)",
        description="Reads a COLMAP sparse model (cameras, images, points3D; text or binary), re-triangulates "
        "every point3D's track with the certified robust path, and writes the model in the same format to "
        "--out: new XYZ and ERROR, rejected observations unlinked, points without a valid estimate dropped, "
        "and certificates.csv (point3D_id,status,exact,cost,bound,num_inliers).",
    )
    r.add_argument("--colmap-model", required=True, metavar="DIR", help="COLMAP model folder (.txt or .bin files)")
    r.add_argument("--out", required=True, metavar="DIR2", help="output model folder (created; files replaced)")
    add_settings_options(r, max_angular_error=2.0, views="observations", meaning={
        "--max-angular-error": "inlier threshold in degrees, COLMAP's default 2",
        "--min-triangulation-angle": "drop points whose inlier rays meet at less than DEG degrees (LOW_PARALLAX)"})
    r.add_argument("--repeated-images", choices=["best", "first"], default="best",
                   help="an image twice in a track: best (default: keep the observation of lower MSAC score, the "
                        "first or the best-fitting later one; one more solve per such point) or first (keep the "
                        "first, as before)")
    cli_certificates.add_option(r, "; one line per written point (points3D's order) with a certificate, from the "
                                   "solve that gave its XYZ; a bare file name inside --out goes with the model")
    r.add_argument("--threads", type=int, default=_default_threads(), metavar="N",
                   help="worker threads (default: the available cores)")
    add_progress_options(r)
    r.set_defaults(func=cmd_retriangulate)

    c = sub.add_parser("cameras", help="print the cameras of a calibration file",
                       description="Reads a calibration file as triangulate does and prints each camera's model, "
                       "parameters, image size, centre and largest ray angle.")
    c.add_argument("path", metavar="FILE")
    c.add_argument("--camera-format", choices=CAMERA_FORMATS, default="auto")
    c.set_defaults(func=cmd_cameras)
    return p


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread so that the outputs' temporaries are removed (Python's
    default for SIGTERM ends the process at once, leaving them behind)."""


def _raise_terminated(signum: int, frame: Any) -> None:
    raise Terminated()


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _raise_terminated) if in_main_thread else None
    try:
        return int(args.func(args))
    except InputError as e:
        print(f"{PROG}: error: {one_line(e)}", file=sys.stderr)
        return 1
    except OSError as e:  # writing the outputs (disk full, permissions)
        what = f"{e.filename or ''}: {e.strerror or e}"
        print(f"{PROG}: error: {one_line(what)}", file=sys.stderr)
        return 1
    except Terminated:
        print(f"{PROG}: terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    finally:
        if in_main_thread and previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
