# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The inverse-depth certificate exported from Python (kind 5, fisheyetri.CERTIFICATE_INVERSE_DEPTH
in C++; opencv2/fisheyetri/certificate.hpp (I1)-(I6)): forward motion on an exactly straight path,
where no Lagrangian multipliers prove the point, gives a kind-5 certificate with its proof;
verifyCertificate accepts it, a tampered proof is rejected, it survives pickling, and the
independent checker (test/certificate_checker.py) accepts its JSON line."""
import json
import pickle

import numpy as np
import pytest

import fisheyetri as ft
from independent_checker import checker_lines



def straight_track(seed, n):
    """n centres on a straight line along z (baseline 1), a point 30-60 baselines ahead and off the
    line, bearings with 1e-4 rad of noise."""
    rng = np.random.default_rng(seed)
    centers = np.zeros((n, 3))
    centers[:, 2] = np.linspace(0.0, 1.0, n)
    X = np.array([rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(30, 60)])
    b = X - centers + 1e-4 * np.linalg.norm(X) * rng.standard_normal((n, 3))
    return centers, b / np.linalg.norm(b, axis=1, keepdims=True)


def inverse_depth_certificates(count):
    out = []
    for seed in range(count):
        centers, bearings = straight_track(seed, 4 + seed % 6)
        r = ft.triangulateRays(centers, bearings, exportCertificates=True)
        if r.exact and r.certificate is not None and r.certificate.kind == ft.CERTIFICATE_INVERSE_DEPTH:
            out.append((r, r.certificate))
    return out


def test_straight_path_points_export_an_inverse_depth_certificate_that_verifies():
    certs = inverse_depth_certificates(12)
    assert len(certs) >= 6, "the inverse-depth certificate should prove most points of a straight path"
    for r, c in certs:
        assert r.certifiedBy == 2
        assert c.proof.ndim == 1 and c.proof.size >= 18 + 7 + 6
        assert c.mu.size == 0 and c.l.size == 0
        check = ft.verifyCertificate(c)
        assert check, check.reason
        assert check.lowerBound == c.lowerBound
        assert c.lowerBound <= r.residual
        back = pickle.loads(pickle.dumps(c))
        assert back == c and ft.verifyCertificate(back)


def test_a_tampered_inverse_depth_proof_or_bound_is_rejected():
    r, c = inverse_depth_certificates(12)[0]
    t = pickle.loads(pickle.dumps(c))
    proof = t.proof
    proof[18 + 18] *= 4.0  # the first ellipsoid step's lambda
    t.proof = proof
    check = ft.verifyCertificate(t)
    assert not check and "proof" in check.reason
    t = pickle.loads(pickle.dumps(c))
    t.lowerBound = r.residual * (1 + 1e-6) + 1e-12
    check = ft.verifyCertificate(t)
    assert not check and "lowerBound" in check.reason


def test_the_independent_checker_accepts_the_exported_json_and_rejects_a_tampered_line(tmp_path):
    certs = inverse_depth_certificates(8)[:3]
    assert certs
    lines = []
    for _, c in certs:
        rec = {f: (getattr(c, f).tolist() if hasattr(getattr(c, f), "tolist") else getattr(c, f))
               for f in ("kind", "centers", "bearings", "point", "mu", "l", "tau", "lowerBound", "proof")}
        lines.append(rec)
        bad = dict(rec)
        bad["proof"] = list(rec["proof"])
        bad["proof"][-1] = bad["proof"][-2]  # the last bisection box made flat: Z is not covered
        lines.append(bad)
    path = tmp_path / "certs.jsonl"
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))
    verdicts = [v for v in checker_lines(path) if v]
    assert verdicts[0::2] == ["accept"] * len(certs)
    assert all(v.startswith("reject") for v in verdicts[1::2]), verdicts
