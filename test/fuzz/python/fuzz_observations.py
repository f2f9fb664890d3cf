# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""atheris target: fisheyetri.io.read_observations on arbitrary bytes. The contract: an
Observations whose tracks match its counts, or an InputError (one line naming the file).
    python test/fuzz/python/fuzz_observations.py CORPUS_DIR [libFuzzer flags]"""

import os
import sys
import tempfile

import atheris

with atheris.instrument_imports():
    import numpy as np
    from fisheyetri import io as ftio

PATH = os.path.join(tempfile.gettempdir(), f"fisheyetri_fuzz_obs_{os.getpid()}.csv")


def test_one_input(data: bytes) -> None:
    cameras = 1 + (data[0] % 4 if data else 0)
    with open(PATH, "wb") as f:
        f.write(data[1:])
    try:
        obs = ftio.read_observations(PATH, cameras)
    except ftio.InputError as e:
        msg = str(e)
        if PATH not in msg or "\n" in msg:
            raise AssertionError(f"bad message: {msg!r}")
        return
    seen = np.isfinite(obs.tracks[..., 0])
    if obs.tracks.shape != (len(obs.point_ids), cameras, 2) or int(seen.sum()) != obs.num_observations:
        raise AssertionError("tracks do not match the counts")
    if not np.all(np.isfinite(obs.tracks[seen])):
        raise AssertionError("a seen pixel is not finite")


if __name__ == "__main__":
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()
