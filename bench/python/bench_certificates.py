#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The cost of exportCertificates (doc/certificates.md): triangulatePoints on P tracks of one
4-view rig (seed 9106, 1 px noise), one thread, CPU time with the export off and on, interleaved
three times (the best of each; the ratio is the figure), then verifyCertificate on every one;
then 3000 held-out METHOD_AUTO points (seed 9105, n 3..10, 0.1 / 0.5 / 2 px) counted by
(certifiedBy, exported kind), every certificate verified.

    python bench/python/bench_certificates.py [P]
"""
import sys
import time

import numpy as np

import fisheyetri as ft


def main() -> None:
    P = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    rig = ft.makeSyntheticInstance(index=0, numCameras=4, imageNoise=1.0, seed=9106)
    pts = rig.point + np.random.default_rng(1).normal(scale=0.5, size=(P, 3))
    uv = np.stack([ft.projectPoints(pts, c) for c in rig.cameras], axis=1)
    uv = uv + np.random.default_rng(2).uniform(-1.0, 1.0, size=uv.shape)
    ft.setNumThreads(1)
    seconds = {False: [], True: []}
    batch = None
    for _ in range(3):
        for on in (False, True):
            t = time.process_time()
            batch = ft.triangulatePoints(rig.cameras, uv, exportCertificates=on)
            seconds[on].append(time.process_time() - t)
    certificates = [c for c in batch.certificates if c is not None]
    off, on = min(seconds[False]), min(seconds[True])
    print(f"{P} tracks, 4 views: export off {1e6 * off / P:.2f} us/point, on {1e6 * on / P:.2f} us/point "
          f"(ratio {on / off:.2f}); {len(certificates)} certificates")
    t = time.process_time()
    valid = sum(bool(ft.verifyCertificate(c)) for c in certificates)
    print(f"verifyCertificate: {valid} of {len(certificates)} valid, {1e6 * (time.process_time() - t) / max(1, len(certificates)):.2f} "
          "us each (Python call included)")

    counts: dict = {}
    verified = 0
    for k in range(3000):
        inst = ft.makeSyntheticInstance(index=k, numCameras=3 + k % 8, imageNoise=[0.1, 0.5, 2.0][k % 3], seed=9105)
        r = ft.triangulate(inst.cameras, inst.imagePoints, exportCertificates=True)
        key = (r.certifiedBy, None if r.certificate is None else r.certificate.kind)
        counts[key] = counts.get(key, 0) + 1
        verified += r.certificate is not None and bool(ft.verifyCertificate(r.certificate))
    print(f"3000 held-out AUTO points, (certifiedBy, kind): {dict(sorted(counts.items(), key=str))}; {verified} verified")


if __name__ == "__main__":
    main()
