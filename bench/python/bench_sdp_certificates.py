# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Cost of the SDP step's certificate export (kind 3): METHOD_SDP on 60 protocol points (seed 9304,
n 3..6, 1 px) with exportCertificates off and on, best of three interleaved runs of CPU time, then
verifyCertificate per certificate and the proofs' sizes. Run: python bench/python/bench_sdp_certificates.py"""
import time, fisheyetri as ft
insts = [ft.makeSyntheticInstance(numCameras=3 + k % 4, imageNoise=1.0, seed=9304, index=k) for k in range(60)]
def run(export):
    t = time.process_time()
    for i in insts:
        ft.triangulate(i.cameras, i.imagePoints, method=ft.METHOD_SDP, exportCertificates=export)
    return time.process_time() - t
best = {False: 1e9, True: 1e9}
for _ in range(3):
    for e in (False, True):
        best[e] = min(best[e], run(e))
cs = [ft.triangulate(i.cameras, i.imagePoints, method=ft.METHOD_SDP, exportCertificates=True).certificate for i in insts]
cs = [c for c in cs if c is not None]
t = time.process_time(); ok = sum(bool(ft.verifyCertificate(c)) for c in cs); tv = time.process_time() - t
print("METHOD_SDP, 60 points n 3..6: export off %.2f ms/point, on %.2f ms/point, ratio %.3f; %d exported, %d verified, verify %.2f ms each; proof %d..%d numbers"
      % (1e3 * best[False] / 60, 1e3 * best[True] / 60, best[True] / best[False], len(cs), ok, 1e3 * tv / len(cs), min(len(c.proof) for c in cs), max(len(c.proof) for c in cs)))
