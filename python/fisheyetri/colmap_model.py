# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""COLMAP sparse models (cameras, images, points3D; text or binary) as numpy arrays, read and written.

The readers are vectorized: a points3D.txt of 10^6 points is parsed by one numpy number parser
over the whole file, and the binary files are gathered by byte masks, so no Python code runs per
observation (only per image, and per point for the binary record offsets). They read untrusted
files: every count is checked against the bytes that remain before anything is allocated, and every
problem is an :class:`~fisheyetri.io.InputError` on one line that names the file (and the line or
record). The model must be consistent: image ids, camera ids and point ids are unique, each track
element names an existing image and point2D, and that point2D names the track's point back.

File layouts (COLMAP's ``src/colmap/scene/reconstruction_io*``; little-endian binary):

- cameras.bin: u64 count; per camera u32 CAMERA_ID, i32 MODEL_ID, u64 WIDTH, u64 HEIGHT, f64 PARAMS[]
  (read by C++, readColmapCamerasFromBuffer, from the bytes read here: one reader, one model table,
  no temporary file).
- images.bin: u64 count; per image u32 IMAGE_ID, f64 QW QX QY QZ TX TY TZ (cam_from_world), u32
  CAMERA_ID, NAME (NUL-terminated), u64 NUM_POINTS2D, then per point2D f64 X, f64 Y, i64 POINT3D_ID
  (-1: none).
- points3D.bin: u64 count; per point u64 POINT3D_ID, f64 X Y Z, u8 R G B, f64 ERROR, u64
  TRACK_LENGTH, then per element u32 IMAGE_ID, u32 POINT2D_IDX.

Pixels are kept in COLMAP's convention (pixel centres at +0.5); :func:`cameras_for_images` gives
fisheyetri cameras whose cx, cy are shifted by -0.5 (as readColmapCameras does), so observations go
to them through ``xy - 0.5`` (colmapToOpenCVPixels).

The writers write the same format: ``write_model`` keeps cameras (and any rigs/frames file) byte
for byte, rewrites the point3D ids of images and writes the new points3D.
"""

from __future__ import annotations

import os
import shutil
import struct
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

import fisheyetri as ft

from .errors import one_line
from .io import InputError

__all__ = ["ColmapModel", "read_model", "write_model", "detect_model_format", "cameras_for_images", "MODEL_PARAM_COUNTS"]

# COLMAP camera models: id -> (name, parameter count), from the C++ reader's table (colmapCameraModels).
MODEL_PARAM_COUNTS: Dict[int, Tuple[str, int]] = {i: (name, n) for i, name, n, _ in ft.colmapCameraModels()}
NAMES = ("cameras", "images", "points3D")
# Files of newer COLMAP models that the re-triangulation does not change: copied as they are.
PASSTHROUGH = ("rigs", "frames")
MAX_NAME_BYTES = 65536  # an image NAME longer than this is not a file name

_POINT_HEAD = np.dtype([("id", "<u8"), ("xyz", "<f8", 3), ("rgb", "u1", 3), ("error", "<f8"), ("n", "<u8")])
_POINT2D = np.dtype([("xy", "<f8", 2), ("id", "<i8")])
assert _POINT_HEAD.itemsize == 51 and _POINT2D.itemsize == 24


@dataclass
class ColmapModel:
    """A COLMAP model as arrays (COLMAP's pixel convention), with its lenses as fisheyetri cameras.

    Images (N): ``image_ids`` int64, ``qvec`` (N, 4) QW QX QY QZ and ``tvec`` (N, 3) of
    cam_from_world, ``image_camera_ids`` int64 (their CAMERA_ID), ``names``; their point2Ds flat: image i owns rows
    ``p2d_start[i] : p2d_start[i + 1]`` of ``p2d_xy`` (K, 2) and ``p2d_point3d`` (K,) int64 (-1 none).
    Points (P): ``point_ids`` int64, ``xyz`` (P, 3), ``rgb`` (P, 3) uint8, ``error`` (P,); their
    tracks flat: point p owns elements ``track_start[p] : track_start[p + 1]`` of ``track_image``
    (M,) int64 (an IMAGE_ID) and ``track_p2d`` (M,) int64 (a POINT2D_IDX).
    ``track_image_index`` / ``track_flat`` (M,): the element's image row and its row in the flat
    point2D arrays (filled by the consistency check).
    """

    path: str
    format: str  # "text" or "binary"
    camera_text: str  # cameras.txt as read (text models; "" for binary ones, whose bytes C++ reads)
    camera_ids: np.ndarray
    image_ids: np.ndarray
    image_camera_ids: np.ndarray
    qvec: np.ndarray
    tvec: np.ndarray
    names: List[str]
    p2d_start: np.ndarray
    p2d_xy: np.ndarray
    p2d_point3d: np.ndarray
    point_ids: np.ndarray
    xyz: np.ndarray
    rgb: np.ndarray
    error: np.ndarray
    track_start: np.ndarray
    track_image: np.ndarray
    track_p2d: np.ndarray
    track_image_index: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    track_flat: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    image_header_lines: List[str] = field(default_factory=list)  # text: each image's first line as read
    images_bytes: Optional[bytes] = None  # binary: the file, for patching point3D ids in place
    images_p2d_mask: Optional[np.ndarray] = None  # binary: the bytes of images.bin that hold point2Ds
    # The lenses by CAMERA_ID (readColmapCameras' cameras: cx, cy shifted by -0.5, identity poses), read by
    # read_model from the cameras file's bytes; empty: cameras_for_images reads the file at path.
    cameras: Dict[int, Any] = field(default_factory=dict)

    @property
    def num_images(self) -> int:
        return int(len(self.image_ids))

    @property
    def num_points(self) -> int:
        return int(len(self.point_ids))

    @property
    def track_lengths(self) -> np.ndarray:
        return np.diff(self.track_start)

    def track_point_index(self) -> np.ndarray:
        """(M,) the point row of every track element."""
        return np.repeat(np.arange(self.num_points, dtype=np.int64), self.track_lengths)


# ------------------------------------------------------------------------------------ helpers


def _file(folder: str, name: str, ext: str) -> str:
    return os.path.join(folder, name + ext)


def detect_model_format(folder: str) -> str:
    """"text" when DIR holds cameras.txt, images.txt, points3D.txt; "binary" for the .bin trio."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: no such model folder" if not os.path.exists(folder) else f"{folder}: not a folder")
    for fmt, ext in (("binary", ".bin"), ("text", ".txt")):
        if all(os.path.isfile(_file(folder, n, ext)) for n in NAMES):
            return fmt
    for ext in (".bin", ".txt"):
        have = [n for n in NAMES if os.path.isfile(_file(folder, n, ext))]
        if have:
            missing = [_file(folder, n, ext) for n in NAMES if n not in have]
            what = "not a regular file" if os.path.exists(missing[0]) else "no such file"
            raise InputError(f"{missing[0]}: {what} (a COLMAP model needs cameras, images and points3D{ext})")
    raise InputError(f"{folder}: no COLMAP model (cameras, images, points3D as .txt or .bin)")


def _read_bytes(path: str) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None


def _ascii(path: str, data: bytes) -> str:
    if b"\0" in data:
        raise InputError(f"{path}: contains NUL bytes (not a COLMAP text file)")
    try:
        return data.decode("ascii") if data.isascii() else data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(f"{path}: not UTF-8 text (byte {e.start})") from None


def _data_lines(text: str) -> List[Tuple[int, str]]:
    """(1-based line number, stripped line) of the lines that are neither empty nor comments."""
    out = []
    for i, line in enumerate(text.split("\n")):
        s = line.strip()
        if s and s[0] != "#":
            out.append((i + 1, s))
    return out


def _check_id(path: str, where: str, what: str, value: float, top: int) -> int:
    if not (np.isfinite(value) and value == int(value) and 0 <= value <= top):
        raise InputError(f"{path}:{where}: {what} {float(value):.17g} is not an integer in [0, {top}]")
    return int(value)


# ------------------------------------------------------------------------------------ text


def _count_tokens(text: str) -> int:
    """The whitespace-separated tokens of text, counted on its bytes (no string per token)."""
    raw = np.frombuffer(text.encode("utf-8"), dtype=np.uint8)
    if not len(raw):
        return 0
    space = (raw == 32) | (raw == 9) | (raw == 13) | (raw == 10) | (raw == 11) | (raw == 12)
    return int(np.count_nonzero(~space[1:] & space[:-1]) + (0 if space[0] else 1))


def _parse_numbers(path: str, text: str, where: str, n_tokens: Optional[int] = None) -> np.ndarray:
    """All whitespace-separated numbers of text (one C parse); InputError when a token is not one.
    n_tokens: the token count when the caller knows it (else counted here)."""
    if n_tokens is None:
        n_tokens = _count_tokens(text) if len(text) > 4096 else len(text.split())
    import warnings

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # older numpy warns (and stops) at the first token that is not a number
            values = np.fromstring(text, dtype=np.float64, sep=" ") if n_tokens else np.zeros(0)
    except ValueError:  # numpy >= 2: a token that is not a number is an error
        values = None
    if values is None or len(values) != n_tokens:
        bad = "a token"
        if len(text) < (1 << 20):
            for tok in text.split():
                try:
                    float(tok)
                except ValueError:
                    bad = tok
                    break
        raise InputError(f"{path}:{where}: {bad[:40]!r} is not a number")
    return values


def _points3d_text(path: str) -> Dict[str, np.ndarray]:
    lines = _data_lines(_ascii(path, _read_bytes(path)))
    P = len(lines)
    if P == 0:
        z = np.zeros(0, np.int64)
        return {"point_ids": z, "xyz": np.zeros((0, 3)), "rgb": np.zeros((0, 3), np.uint8), "error": np.zeros(0),
                "track_start": np.zeros(1, np.int64), "track_image": z, "track_p2d": z.copy()}
    body = "\n".join(s for _, s in lines)
    # Tokens per line, vectorized: a token starts at a non-space byte after a space or a line start.
    raw = np.frombuffer(body.encode("latin-1", errors="replace"), dtype=np.uint8)
    space = (raw == 32) | (raw == 9) | (raw == 13) | (raw == 10)
    starts = ~space & np.concatenate([[True], space[:-1]])
    line_of = np.cumsum(raw == 10)[starts]
    counts = np.bincount(line_of, minlength=P).astype(np.int64) if P else np.zeros(0, np.int64)
    bad = np.flatnonzero((counts < 8) | ((counts - 8) % 2 != 0))
    if len(bad):
        no, _ = lines[int(bad[0])]
        raise InputError(
            f"{path}:{no}: expected POINT3D_ID X Y Z R G B ERROR TRACK[] as (IMAGE_ID, POINT2D_IDX) pairs, "
            f"got {int(counts[bad[0]])} fields"
        )
    try:
        values = _parse_numbers(path, body, "", int(counts.sum()))
    except InputError:
        for no, s in lines:  # the slow path, only to name the line
            _parse_numbers(path, s, str(no))
        raise
    off = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    head = values[off[:, None] + np.arange(8)] if P else np.zeros((0, 8))
    pos = np.arange(len(values), dtype=np.int64) - np.repeat(off, counts)
    track = values[pos >= 8].reshape(-1, 2)

    def integral(col: np.ndarray, top: float, what: str, rows: np.ndarray) -> np.ndarray:
        ok = np.isfinite(col) & (col == np.floor(col)) & (col >= 0) & (col <= top)
        if not ok.all():
            i = int(np.flatnonzero(~ok)[0])
            row = i // (col.shape[1] if col.ndim == 2 else 1)
            raise InputError(f"{path}:{lines[int(rows[row])][0]}: {what} {float(col.flat[i]):.17g} is not an integer "
                             f"in [0, {int(top)}]")
        return col.astype(np.int64)

    rows = np.arange(P)
    ids = integral(head[:, 0], 2.0**53, "POINT3D_ID", rows)
    rgb = integral(head[:, 4:7], 255, "R G B", rows).astype(np.uint8) if P else np.zeros((0, 3), np.uint8)
    if not np.all(np.isfinite(head[:, 1:4])):
        i = int(np.flatnonzero(~np.all(np.isfinite(head[:, 1:4]), axis=1))[0])
        raise InputError(f"{path}:{lines[i][0]}: X Y Z are not finite")
    lengths = (counts - 8) // 2
    track_rows = np.repeat(rows, lengths)
    t_img = integral(track[:, 0], 2.0**32 - 1, "IMAGE_ID", track_rows)
    t_p2d = integral(track[:, 1], 2.0**32 - 1, "POINT2D_IDX", track_rows)
    return {
        "point_ids": ids, "xyz": head[:, 1:4].copy(), "rgb": rgb.reshape(-1, 3), "error": head[:, 7].copy(),
        "track_start": np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64), "track_image": t_img,
        "track_p2d": t_p2d, "_lines": np.array([no for no, _ in lines], dtype=np.int64),
    }


def _images_text(path: str) -> Dict[str, Any]:
    """images.txt: a header line per image, then its POINTS2D line (which may be empty)."""
    text = _ascii(path, _read_bytes(path))
    raw_lines = text.split("\n")
    ids: List[int] = []
    cams: List[int] = []
    poses: List[np.ndarray] = []
    names: List[str] = []
    headers: List[str] = []
    xy_parts: List[np.ndarray] = []
    counts: List[int] = []
    i = 0
    while i < len(raw_lines):
        s = raw_lines[i].strip()
        i += 1
        if not s or s[0] == "#":
            continue
        no = i
        tok = s.split()
        if len(tok) < 10:
            raise InputError(
                f"{path}:{no}: expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME, got {len(tok)} fields"
            )
        nums = _parse_numbers(path, " ".join(tok[:9]), str(no))
        if not np.all(np.isfinite(nums[1:8])):
            raise InputError(f"{path}:{no}: QW QX QY QZ TX TY TZ are not finite")
        with np.errstate(over="ignore"):  # a norm past 1e308 is inf: refused below, without a warning
            qnorm = float(np.linalg.norm(nums[1:5]))
        if not 0.5 < qnorm < 2.0:
            raise InputError(f"{path}:{no}: quaternion QW QX QY QZ has norm {qnorm:.4g}; expected a unit quaternion")
        ids.append(_check_id(path, str(no), "IMAGE_ID", nums[0], 2**32 - 1))
        cams.append(_check_id(path, str(no), "CAMERA_ID", nums[8], 2**32 - 1))
        poses.append(nums[1:8])
        names.append(" ".join(tok[9:]))
        headers.append(s)
        pts = raw_lines[i] if i < len(raw_lines) else ""
        i += 1
        vals = _parse_numbers(path, pts, str(no + 1))
        if len(vals) % 3:
            raise InputError(f"{path}:{no + 1}: POINTS2D must be (X, Y, POINT3D_ID) triples, got {len(vals)} numbers")
        v = vals.reshape(-1, 3)
        if not np.all(np.isfinite(v[:, :2])):
            raise InputError(f"{path}:{no + 1}: a point2D X Y is not finite")
        pid = v[:, 2]
        if not np.all((pid == np.floor(pid)) & (pid >= -1) & (pid <= 2.0**53)):
            raise InputError(f"{path}:{no + 1}: a POINT3D_ID is not -1 or an integer >= 0")
        xy_parts.append(v)
        counts.append(len(v))
    allv = np.concatenate(xy_parts) if xy_parts else np.zeros((0, 3))
    pose = np.array(poses).reshape(-1, 7)
    return {
        "image_ids": np.array(ids, dtype=np.int64), "camera_ids_of_images": np.array(cams, dtype=np.int64),
        "qvec": pose[:, :4].copy(), "tvec": pose[:, 4:].copy(), "names": names, "headers": headers,
        "p2d_start": np.concatenate([[0], np.cumsum(counts)]).astype(np.int64) if counts else np.zeros(1, np.int64),
        "p2d_xy": allv[:, :2].copy(), "p2d_point3d": allv[:, 2].astype(np.int64),
    }


def _cameras_text(path: str) -> Tuple[str, np.ndarray]:
    text = _ascii(path, _read_bytes(path))
    ids = []
    for no, s in _data_lines(text):
        tok = s.split()
        try:
            v = int(tok[0])
        except ValueError:
            raise InputError(f"{path}:{no}: CAMERA_ID {tok[0][:40]!r} is not an integer") from None
        if not 0 <= v <= 2**32 - 1:  # the fuzzer's 130-digit id overflowed int64 before
            raise InputError(f"{path}:{no}: CAMERA_ID {tok[0][:40]!r} is not an integer in [0, {2**32 - 1}]")
        ids.append(v)
    return text, np.array(ids, dtype=np.int64)


# ------------------------------------------------------------------------------------ binary


class _Reader:
    """Bounded little-endian reads from a file's bytes; every overrun is an InputError naming the file."""

    def __init__(self, path: str, data: bytes):
        self.path, self.data, self.pos = path, data, 0

    def need(self, n: int, what: str) -> None:
        if n < 0 or self.pos + n > len(self.data):
            raise InputError(f"{self.path}: truncated: {what} needs {n} bytes at byte {self.pos}, the file has {len(self.data)}")

    def unpack(self, fmt: str, what: str) -> Tuple[Any, ...]:
        n = struct.calcsize(fmt)
        self.need(n, what)
        out = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += n
        return out

    def count(self, record_bytes: int, what: str) -> int:
        (n,) = self.unpack("<Q", "the record count")
        if n * record_bytes > len(self.data) - self.pos:
            raise InputError(f"{self.path}: truncated or corrupt: {n} {what} need at least {n * record_bytes} bytes, "
                             f"{len(self.data) - self.pos} remain")
        return int(n)

    def end(self) -> None:
        if self.pos != len(self.data):
            raise InputError(f"{self.path}: {len(self.data) - self.pos} bytes after the last record (not a COLMAP file?)")


def _region_mask(size: int, starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """A bool mask over size bytes, True on [starts[i], starts[i] + lengths[i]) (sorted, disjoint regions),
    made by one np.repeat of alternating gaps and regions (memory: the mask itself)."""
    starts = np.asarray(starts, dtype=np.int64)
    lengths = np.asarray(lengths, dtype=np.int64)
    if len(starts) == 0:
        return np.zeros(size, dtype=bool)
    ends = starts + lengths
    gaps = starts - np.concatenate([[0], ends[:-1]]).astype(np.int64)
    runs = np.empty(2 * len(starts) + 1, dtype=np.int64)
    runs[0:-1:2], runs[1::2] = gaps, lengths
    runs[-1] = size - (int(ends[-1]) if len(ends) else 0)
    values = np.zeros(len(runs), dtype=bool)
    values[1::2] = True
    return np.repeat(values, runs)


def _images_bin(path: str) -> Dict[str, Any]:
    data = _read_bytes(path)
    r = _Reader(path, data)
    n = r.count(4 + 56 + 4 + 1 + 8, "images")
    ids = np.zeros(n, np.int64)
    cams = np.zeros(n, np.int64)
    pose = np.zeros((n, 7))
    names: List[str] = []
    starts = np.zeros(n, np.int64)
    counts = np.zeros(n, np.int64)
    for k in range(n):
        img_id, *p, cam_id = r.unpack("<I7dI", f"image record {k}")
        end = data.find(b"\0", r.pos, r.pos + MAX_NAME_BYTES)
        if end < 0:
            raise InputError(f"{path}: image record {k} (image {img_id}): NAME has no NUL terminator "
                             f"within {MAX_NAME_BYTES} bytes (truncated or corrupt)")
        names.append(data[r.pos:end].decode("utf-8", errors="replace"))
        r.pos = end + 1
        (m,) = r.unpack("<Q", f"image record {k} (NUM_POINTS2D)")
        r.need(24 * m, f"image record {k} (image {img_id}): {m} points2D")
        ids[k], cams[k], pose[k] = img_id, cam_id, p
        starts[k], counts[k] = r.pos, m
        r.pos += 24 * m
    r.end()
    if not np.all(np.isfinite(pose)):
        k = int(np.flatnonzero(~np.all(np.isfinite(pose), axis=1))[0])
        raise InputError(f"{path}: image {ids[k]}: QW QX QY QZ TX TY TZ are not finite")
    with np.errstate(over="ignore"):  # a norm past 1e308 is inf: refused below, without a warning
        qn = np.linalg.norm(pose[:, :4], axis=1)
    if np.any(~((qn > 0.5) & (qn < 2.0))):
        k = int(np.flatnonzero(~((qn > 0.5) & (qn < 2.0)))[0])
        raise InputError(f"{path}: image {ids[k]}: quaternion has norm {qn[k]:.4g}; expected a unit quaternion")
    mask = _region_mask(len(data), starts, 24 * counts)
    p2d = np.frombuffer(data, dtype=np.uint8)[mask].view(_POINT2D)
    xy = np.array(p2d["xy"], dtype=np.float64).reshape(-1, 2)
    pid = np.array(p2d["id"], dtype=np.int64)
    if not np.all(np.isfinite(xy)):
        raise InputError(f"{path}: a point2D X Y is not finite")
    if np.any(pid < -1):
        raise InputError(f"{path}: a POINT3D_ID is below -1")
    return {
        "image_ids": ids, "camera_ids_of_images": cams, "qvec": pose[:, :4].copy(), "tvec": pose[:, 4:].copy(),
        "names": names, "headers": [], "p2d_start": np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
        "p2d_xy": xy, "p2d_point3d": pid, "_bytes": data, "_mask": mask,
    }


def _points3d_bin(path: str) -> Dict[str, np.ndarray]:
    data = _read_bytes(path)
    r = _Reader(path, data)
    n = r.count(51, "points3D")
    offsets = np.zeros(n, np.int64)
    lengths = np.zeros(n, np.int64)
    pos, size = r.pos, len(data)
    unpack = struct.Struct("<Q").unpack_from
    for k in range(n):  # the record offsets: sequential by nature (each depends on the previous length)
        if pos + 51 > size:
            raise InputError(f"{path}: truncated: point record {k} needs 51 bytes at byte {pos}, the file has {size}")
        (m,) = unpack(data, pos + 43)
        if 8 * m > size - pos - 51:
            raise InputError(f"{path}: truncated or corrupt: point record {k} has a track of {m} elements "
                             f"({8 * m} bytes), {size - pos - 51} remain")
        offsets[k], lengths[k] = pos, m
        pos += 51 + 8 * m
    r.pos = pos
    r.end()
    buf = np.frombuffer(data, dtype=np.uint8)
    track_mask = _region_mask(size, offsets + 51, 8 * lengths)
    head_mask = _region_mask(size, offsets, np.full(n, 51, np.int64))
    head = buf[head_mask].view(_POINT_HEAD)
    track = buf[track_mask].view("<u4").reshape(-1, 2).astype(np.int64)
    xyz = np.array(head["xyz"], dtype=np.float64).reshape(-1, 3)
    if not np.all(np.isfinite(xyz)):
        k = int(np.flatnonzero(~np.all(np.isfinite(xyz), axis=1))[0])
        raise InputError(f"{path}: point {int(head['id'][k])}: X Y Z are not finite")
    return {
        "point_ids": np.array(head["id"], dtype=np.int64), "xyz": xyz, "rgb": np.array(head["rgb"], np.uint8).reshape(-1, 3),
        "error": np.array(head["error"], dtype=np.float64),
        "track_start": np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        "track_image": track[:, 0].copy(), "track_p2d": track[:, 1].copy(),
    }


# ------------------------------------------------------------------------------------ model


def _first_duplicate(ids: np.ndarray) -> Optional[int]:
    s = np.sort(ids)
    d = np.flatnonzero(s[1:] == s[:-1])
    return int(s[d[0]]) if len(d) else None


def _check_consistency(m: ColmapModel, files: Dict[str, str]) -> None:
    """Unique ids, known cameras and images, point2D indices in range, and tracks that agree with the
    images' point3D ids both ways; fills track_image_index and track_flat."""
    for what, ids, f in (("CAMERA_ID", m.camera_ids, files["cameras"]), ("IMAGE_ID", m.image_ids, files["images"]),
                         ("POINT3D_ID", m.point_ids, files["points3D"])):
        d = _first_duplicate(ids)
        if d is not None:
            raise InputError(f"{f}: {what} {d} occurs twice")
    cam_sorted = np.sort(m.camera_ids)
    if m.num_images:
        img_cam = np.searchsorted(cam_sorted, m.image_camera_ids)
        if len(cam_sorted):
            bad = (img_cam >= len(cam_sorted)) | (cam_sorted[np.minimum(img_cam, len(cam_sorted) - 1)] != m.image_camera_ids)
        else:  # no camera at all: every image names an unknown one
            bad = np.ones(len(m.image_camera_ids), bool)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise InputError(f"{files['images']}: image {m.image_ids[k]} names CAMERA_ID {m.image_camera_ids[k]}, "
                             f"which {files['cameras']} does not hold")
    order = np.argsort(m.image_ids, kind="stable")
    sorted_ids = m.image_ids[order]
    at = np.searchsorted(sorted_ids, m.track_image)
    known = (at < len(sorted_ids)) & (sorted_ids[np.minimum(at, max(len(sorted_ids) - 1, 0))] == m.track_image) if len(sorted_ids) else np.zeros(len(at), bool)
    point_of = m.track_point_index()
    if not known.all():
        e = int(np.flatnonzero(~known)[0])
        raise InputError(f"{files['points3D']}: point {m.point_ids[point_of[e]]}'s track names IMAGE_ID {m.track_image[e]}, "
                         f"which {files['images']} does not hold")
    img = order[at] if len(at) else np.zeros(0, np.int64)
    n2d = np.diff(m.p2d_start)
    inside = m.track_p2d < n2d[img] if len(img) else np.zeros(0, bool)
    if not inside.all():
        e = int(np.flatnonzero(~inside)[0])
        raise InputError(f"{files['points3D']}: point {m.point_ids[point_of[e]]}'s track names POINT2D_IDX {m.track_p2d[e]} "
                         f"of image {m.track_image[e]}, which has {n2d[img[e]]} points2D")
    flat = m.p2d_start[img] + m.track_p2d if len(img) else np.zeros(0, np.int64)
    back = m.p2d_point3d[flat] != m.point_ids[point_of] if len(flat) else np.zeros(0, bool)
    if back.any():
        e = int(np.flatnonzero(back)[0])
        raise InputError(f"{files['images']}: image {m.track_image[e]} point2D {m.track_p2d[e]} has POINT3D_ID "
                         f"{m.p2d_point3d[flat[e]]}, but it is in the track of point {m.point_ids[point_of[e]]} "
                         f"({files['points3D']})")
    linked = np.flatnonzero(m.p2d_point3d >= 0)
    if len(linked) != len(np.unique(flat)):
        hit = np.zeros(len(m.p2d_point3d), bool)
        hit[flat] = True
        k = int(linked[~hit[linked]][0]) if np.any(~hit[linked]) else int(flat[0])
        i = int(np.searchsorted(m.p2d_start, k, side="right") - 1)
        raise InputError(f"{files['images']}: image {m.image_ids[i]} point2D {k - m.p2d_start[i]} has POINT3D_ID "
                         f"{m.p2d_point3d[k]}, but no track of {files['points3D']} holds it")
    m.track_image_index, m.track_flat = img.astype(np.int64), flat.astype(np.int64)


def read_model(folder: str, fmt: str = "auto") -> ColmapModel:
    """Reads a COLMAP model folder (text or binary, detected unless fmt says) and checks it."""
    if fmt == "auto":
        fmt = detect_model_format(folder)
    ext = ".txt" if fmt == "text" else ".bin"
    files = {n: _file(folder, n, ext) for n in NAMES}
    for f in files.values():
        if not os.path.isfile(f):
            raise InputError(f"{f}: no such file" if not os.path.exists(f) else f"{f}: not a regular file")
    if fmt == "text":
        cam_text, cam_ids = _cameras_text(files["cameras"])
        im = _images_text(files["images"])
        pt = _points3d_text(files["points3D"])
    else:
        cam_text, lenses = "", _lenses(files["cameras"], _read_bytes(files["cameras"]))
        cam_ids = np.array(list(lenses), dtype=np.int64)
        im = _images_bin(files["images"])
        pt = _points3d_bin(files["points3D"])
    m = ColmapModel(
        path=folder, format=fmt, camera_text=cam_text, camera_ids=cam_ids, image_ids=im["image_ids"],
        image_camera_ids=im["camera_ids_of_images"],
        qvec=im["qvec"], tvec=im["tvec"], names=im["names"], p2d_start=im["p2d_start"], p2d_xy=im["p2d_xy"],
        p2d_point3d=im["p2d_point3d"], point_ids=pt["point_ids"], xyz=pt["xyz"], rgb=pt["rgb"], error=pt["error"],
        track_start=pt["track_start"], track_image=pt["track_image"], track_p2d=pt["track_p2d"],
        image_header_lines=im["headers"], images_bytes=im.get("_bytes"), images_p2d_mask=im.get("_mask"),
    )
    _check_consistency(m, files)
    # cameras.txt's lenses after the checks that name its lines (its text was read once, above).
    m.cameras = lenses if fmt == "binary" else _lenses(files["cameras"], cam_text.encode("utf-8"))
    return m


def _lenses(path: str, data: bytes) -> Dict[int, Any]:
    """The cameras file's lenses by CAMERA_ID, read by C++ (readColmapCamerasFromBuffer: cameras.txt or
    cameras.bin by content, COLMAP's model table, its checks) from its bytes; InputError naming path."""
    try:
        return dict(ft.readColmapCamerasFromBuffer(data, path))
    except ft.error as e:
        msg = one_line(e)
        raise InputError(msg if path in msg else f"{path}: {msg}") from None


def quaternion_to_rotation(q: np.ndarray) -> np.ndarray:
    """(N, 4) QW QX QY QZ (normalized here) -> (N, 3, 3) rotation matrices."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    R = np.empty((len(q), 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - w * z)
    R[:, 0, 2] = 2 * (x * z + w * y)
    R[:, 1, 0] = 2 * (x * y + w * z)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - w * x)
    R[:, 2, 0] = 2 * (x * z - w * y)
    R[:, 2, 1] = 2 * (y * z + w * x)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def cameras_for_images(model: ColmapModel) -> List[Any]:
    """One fisheyetri Camera per image (row order): its camera's lens (readColmapCameras: every
    COLMAP model, cx and cy shifted by -0.5) and the image's pose (R, t of cam_from_world)."""
    lenses = model.cameras
    if not lenses:  # a model not made by read_model: its cameras file, by the same C++ reader
        cam_file = _file(model.path, "cameras", ".txt" if model.format == "text" else ".bin")
        lenses = _lenses(cam_file, _read_bytes(cam_file))
    R = quaternion_to_rotation(model.qvec)
    cams = []
    for i in range(model.num_images):
        lens = lenses[int(model.image_camera_ids[i])]
        try:
            cams.append(ft.Camera(model=lens.model, params=lens.params, R=R[i], t=model.tvec[i], imageSize=lens.imageSize))
        except (ft.error, ValueError) as e:
            msg = one_line(e)
            raise InputError(f"{_file(model.path, 'images', '.txt' if model.format == 'text' else '.bin')}: "
                             f"image {model.image_ids[i]}: {msg}") from None
    return cams


# ------------------------------------------------------------------------------------ writers


def _texts(a: np.ndarray) -> List[str]:
    """Shortest round-trip text of every entry (Python's repr of floats, str of integers)."""
    return list(map(repr if a.dtype.kind == "f" else str, a.tolist()))


CHUNK = 1 << 16


def _write_points3d_text(path: str, m: ColmapModel, keep: np.ndarray, xyz: np.ndarray, error: np.ndarray,
                         linked: np.ndarray) -> None:
    """points3D.txt of the kept points (rows `keep`, ascending) with new xyz and error; their tracks
    hold the elements where linked (only kept points have any). Written in chunks of points."""
    lengths = np.bincount(m.track_point_index()[linked], minlength=m.num_points)[keep]
    starts = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    t_img, t_p2d = m.track_image[linked], m.track_p2d[linked]
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        mean_track = float(np.mean(lengths)) if len(keep) else 0.0
        f.write("# 3D point list with one line of data per point:\n")
        f.write("#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n")
        f.write(f"# Number of points: {len(keep)}, mean track length: {mean_track}\n")
        for j0 in range(0, len(keep), CHUNK):
            rows = keep[j0:j0 + CHUNK]
            e0, e1 = int(starts[j0]), int(starts[min(j0 + CHUNK, len(keep))])
            pairs = [a + " " + b for a, b in zip(_texts(t_img[e0:e1]), _texts(t_p2d[e0:e1]))]
            cols = [_texts(m.point_ids[rows]), _texts(xyz[rows, 0]), _texts(xyz[rows, 1]), _texts(xyz[rows, 2]),
                    _texts(m.rgb[rows, 0]), _texts(m.rgb[rows, 1]), _texts(m.rgb[rows, 2]), _texts(error[rows])]
            local = (starts[j0:j0 + len(rows) + 1] - e0).tolist()
            out = [" ".join(head) + " " + " ".join(pairs[local[k]:local[k + 1]]) + "\n"
                   for k, head in enumerate(zip(*cols))]
            f.write("".join(out))


def _write_points3d_bin(path: str, m: ColmapModel, keep: np.ndarray, xyz: np.ndarray, error: np.ndarray,
                        track_keep: np.ndarray) -> None:
    elem_keep = track_keep  # only kept points have linked elements (write_model)
    lengths = np.bincount(m.track_point_index()[elem_keep], minlength=m.num_points)[keep]
    head = np.zeros(len(keep), dtype=_POINT_HEAD)
    head["id"], head["xyz"], head["rgb"], head["error"], head["n"] = m.point_ids[keep], xyz[keep], m.rgb[keep], error[keep], lengths
    track = np.zeros((int(lengths.sum()), 2), dtype="<u4")
    track[:, 0], track[:, 1] = m.track_image[elem_keep], m.track_p2d[elem_keep]
    size = 8 + 51 * len(keep) + 8 * int(lengths.sum())
    offsets = 8 + np.concatenate([[0], np.cumsum(51 + 8 * lengths)[:-1]]).astype(np.int64) if len(keep) else np.zeros(0, np.int64)
    buf = np.zeros(size, dtype=np.uint8)
    buf[:8] = np.frombuffer(struct.pack("<Q", len(keep)), np.uint8)
    if len(keep):
        buf[_region_mask(size, offsets, np.full(len(keep), 51, np.int64))] = head.view(np.uint8)
        buf[_region_mask(size, offsets + 51, 8 * lengths)] = track.view(np.uint8).reshape(-1)
    with open(path, "wb") as f:
        f.write(buf.tobytes())


def _write_images_text(path: str, m: ColmapModel, p2d_point3d: np.ndarray) -> None:
    n = np.diff(m.p2d_start)
    per_image = np.bincount(np.repeat(np.arange(m.num_images), n)[p2d_point3d >= 0], minlength=m.num_images)
    mean_obs = float(np.mean(per_image)) if m.num_images else 0.0
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write("# Image list with two lines of data per image:\n")
        f.write("#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n")
        f.write("#   POINTS2D[] as (X, Y, POINT3D_ID)\n")
        f.write(f"# Number of images: {m.num_images}, mean observations per image: {mean_obs}\n")
        for i in range(m.num_images):
            a, b = int(m.p2d_start[i]), int(m.p2d_start[i + 1])
            f.write(m.image_header_lines[i] + "\n")
            for c0 in range(a, b, CHUNK):
                c1 = min(b, c0 + CHUNK)
                tri = [x + " " + y + " " + k for x, y, k in
                       zip(_texts(m.p2d_xy[c0:c1, 0]), _texts(m.p2d_xy[c0:c1, 1]), _texts(p2d_point3d[c0:c1]))]
                f.write((" " if c0 > a else "") + " ".join(tri))
            f.write("\n")


def _write_images_bin(path: str, m: ColmapModel, p2d_point3d: np.ndarray) -> None:
    assert m.images_bytes is not None and m.images_p2d_mask is not None
    buf = np.frombuffer(m.images_bytes, dtype=np.uint8).copy()
    p2d = buf[m.images_p2d_mask].view(_POINT2D).copy()
    p2d["id"] = p2d_point3d
    buf[m.images_p2d_mask] = p2d.view(np.uint8)
    with open(path, "wb") as f:
        f.write(buf.tobytes())


def write_model(folder: str, m: ColmapModel, keep: np.ndarray, xyz: np.ndarray, error: np.ndarray,
                track_keep: np.ndarray) -> None:
    """Writes the model to the (existing, empty or scratch) folder in m's format: cameras and any
    rigs/frames copied, images with the point3D ids of unlinked point2Ds set to -1, points3D of the
    rows `keep` (ascending) with new xyz and error, and their track elements where track_keep."""
    ext = ".txt" if m.format == "text" else ".bin"
    src = m.path
    shutil.copyfile(_file(src, "cameras", ext), _file(folder, "cameras", ext))
    for extra in PASSTHROUGH:
        if os.path.isfile(_file(src, extra, ext)):
            shutil.copyfile(_file(src, extra, ext), _file(folder, extra, ext))
    kept_point = np.zeros(m.num_points, bool)
    kept_point[keep] = True
    point_of = m.track_point_index()
    linked = track_keep & kept_point[point_of]
    p2d_point3d = m.p2d_point3d.copy()
    p2d_point3d[m.track_flat[~linked]] = -1
    # (a point2D listed twice in a track stays linked when one of its elements is)
    p2d_point3d[m.track_flat[linked]] = m.point_ids[point_of[linked]]
    if m.format == "text":
        _write_images_text(_file(folder, "images", ext), m, p2d_point3d)
        _write_points3d_text(_file(folder, "points3D", ext), m, keep, xyz, error, linked)
    else:
        _write_images_bin(_file(folder, "images", ext), m, p2d_point3d)
        _write_points3d_bin(_file(folder, "points3D", ext), m, keep, xyz, error, linked)
