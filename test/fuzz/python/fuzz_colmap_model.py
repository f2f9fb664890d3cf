# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""atheris target: fisheyetri.colmap_model.read_model on arbitrary bytes. The input's first byte
picks the format (even: text, odd: binary); the rest is split at each b"\\n@@\\n" into the
cameras, images and points3D files of one model folder (missing parts: empty files). The
contract: a ColmapModel whose flat arrays match its counts and whose tracks point at existing
point2Ds, or an InputError on one line naming a file of the folder.
    python test/fuzz/python/fuzz_colmap_model.py CORPUS_DIR [libFuzzer flags]"""

import os
import sys
import tempfile

import atheris

with atheris.instrument_imports():
    import numpy as np
    from fisheyetri import colmap_model
    from fisheyetri.io import InputError

FOLDER = os.path.join(tempfile.gettempdir(), f"fisheyetri_fuzz_colmap_{os.getpid()}")
SEPARATOR = b"\n@@\n"


def test_one_input(data: bytes) -> None:
    binary = bool(data[0] & 1) if data else False
    parts = (data[1:].split(SEPARATOR, 2) + [b"", b""])[:3]
    ext = ".bin" if binary else ".txt"
    os.makedirs(FOLDER, exist_ok=True)
    for name in ("cameras", "images", "points3D"):
        other = os.path.join(FOLDER, name + (".txt" if binary else ".bin"))
        if os.path.exists(other):
            os.remove(other)
    for name, part in zip(("cameras", "images", "points3D"), parts):
        with open(os.path.join(FOLDER, name + ext), "wb") as f:
            f.write(part)
    try:
        m = colmap_model.read_model(FOLDER, "binary" if binary else "text")
    except InputError as e:
        msg = str(e)
        if FOLDER not in msg or "\n" in msg:
            raise AssertionError(f"bad message: {msg!r}")
        return
    n_img, n_pts = m.num_images, m.num_points
    if len(m.p2d_start) != n_img + 1 or m.p2d_start[-1] != len(m.p2d_xy) or len(m.p2d_point3d) != len(m.p2d_xy):
        raise AssertionError("point2D arrays do not match the image count")
    if len(m.track_start) != n_pts + 1 or m.track_start[-1] != len(m.track_image) or len(m.track_p2d) != len(m.track_image):
        raise AssertionError("track arrays do not match the point count")
    if m.xyz.shape != (n_pts, 3) or m.qvec.shape != (n_img, 4) or m.tvec.shape != (n_img, 3):
        raise AssertionError("pose or point arrays have the wrong shape")
    if len(m.track_flat) != len(m.track_image) or np.any(m.track_flat < 0) or np.any(m.track_flat >= len(m.p2d_xy)):
        raise AssertionError("a track element points outside the point2Ds")


if __name__ == "__main__":
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()
