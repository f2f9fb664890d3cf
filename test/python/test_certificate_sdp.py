# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The SDP step's certificate (kind 3, CERTIFICATE_SDP in certificate.hpp) through Python: METHOD_SDP
with exportCertificates=True gives a kind-3 Certificate with its proof, verifyCertificate accepts it
with the exported bound, it survives pickling and the CLI's JSON Lines writer bit for bit, tampered
copies are rejected, and the independent checker's exact bound lies within 1e-6 of the exported one
(held-out: seed 9303, n 3..5, 1 px)."""
import io
import json
import pickle
from pathlib import Path

import fisheyetri as ft
from fisheyetri import cli_certificates
from independent_checker import checker_lines

KIND_SDP = 3  # the C++ header's CERTIFICATE_SDP; fisheyetri.CERTIFICATE_SDP must be the same (test below)


def _sdp_certificates(count=8):
    out = []
    for k in range(count):
        inst = ft.makeSyntheticInstance(numCameras=3 + k % 3, imageNoise=1.0, seed=9303, index=k)
        r = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP, exportCertificates=True)
        if r.exact:
            out.append((r, r.certificate))
    return out


def test_sdp_points_export_kind_3_that_verify_with_their_bound():
    pairs = _sdp_certificates()
    assert len(pairs) >= 6
    for r, c in pairs:
        assert c is not None and c.kind == KIND_SDP
        assert c.lowerBound == r.residualLowerBound
        assert c.proof.ndim == 1 and c.proof[0] == 2.0 and c.proof[1] == len(c.centers)
        check = ft.verifyCertificate(c)
        assert check, check.reason
        assert check.lowerBound == c.lowerBound
        assert ft.verifyCertificate(pickle.loads(pickle.dumps(c)))


def test_tampered_sdp_certificates_are_rejected_with_their_reason():
    _, c = _sdp_certificates(1)[0]
    raised = ft.Certificate(kind=KIND_SDP, centers=c.centers, bearings=c.bearings, point=c.point,
                            lowerBound=c.lowerBound * (1 + 1e-9), proof=c.proof)
    check = ft.verifyCertificate(raised)
    assert not check and "above the proven" in check.reason
    truncated = ft.Certificate(kind=KIND_SDP, centers=c.centers, bearings=c.bearings, point=c.point,
                               lowerBound=c.lowerBound, proof=c.proof[:-1])
    check = ft.verifyCertificate(truncated)
    assert not check and "malformed" in check.reason


def test_json_lines_round_trip_and_the_independent_checker(tmp_path):
    pairs = _sdp_certificates()
    certs = [c for _, c in pairs]
    buf = io.StringIO()
    cli_certificates.write_jsonl(buf, [str(k) for k in range(len(certs))], certs)
    lines = buf.getvalue().splitlines()
    assert len(lines) == len(certs)
    back = [ft.Certificate(**{k: v for k, v in json.loads(line).items() if k != "point_id"}) for line in lines]
    assert all(b == c for b, c in zip(back, certs))
    path = tmp_path / "sdp.jsonl"
    path.write_text(buf.getvalue())
    rows = checker_lines(path, "--bounds")
    assert len(rows) == len(certs)
    for row, c in zip(rows, certs):
        proven = float(row.rsplit("\t", 1)[1])
        # The exact relaxation's bound sits below the library's floating-point one by its
        # coefficients' rounding (doc/certificates.md): within 1e-6, so it certifies the point too.
        assert c.lowerBound - proven <= 1e-6 * c.lowerBound, row


def test_the_kind_constants_are_the_header_s_kinds():
    """fisheyetri.CERTIFICATE_SDP, CERTIFICATE_WEIGHTED and CERTIFICATE_INVERSE_DEPTH are the
    Certificate.kind values the exports write (certificate.hpp: 3, 4 and 5)."""
    assert (ft.CERTIFICATE_SDP, ft.CERTIFICATE_WEIGHTED, ft.CERTIFICATE_INVERSE_DEPTH) == (KIND_SDP, 4, 5)
