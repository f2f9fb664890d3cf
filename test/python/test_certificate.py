# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Exported certificates in Python (doc/certificates.md): TriangulationResult.certificate,
fisheyetri.Certificate, fisheyetri.verifyCertificate and the batches' per-point lists.

Held-out instances: seed 9102, which no other suite uses."""

import copy
import pickle

import numpy as np
import pytest

import fisheyetri as ft

SEED = 9102
FIELDS = ("kind", "centers", "bearings", "point", "mu", "l", "tau", "lowerBound")


def held_out(count, **settings):
    for k in range(count):
        yield ft.makeSyntheticInstance(index=k, numCameras=2 + k % 5, imageNoise=0.5 + k % 3, seed=SEED, **settings)


@pytest.fixture(scope="module")
def certified():
    """(instance, result) of the held-out points certified by certificate 1, with the export on."""
    out = []
    for inst in held_out(40):
        r = ft.triangulate(inst.cameras, inst.imagePoints, exportCertificates=True)
        if r.certifiedBy == 1:
            out.append((inst, r))
    assert len(out) >= 20, len(out)
    return out


def test_a_point_certified_by_certificate_1_carries_a_certificate_that_verifies(certified):
    for inst, r in certified:
        c = r.certificate
        assert isinstance(c, ft.Certificate)
        n = len(inst.cameras)
        assert c.kind == 1
        assert c.centers.shape == (n, 3) and c.bearings.shape == (n, 3) and c.point.shape == (3,)
        assert c.mu.shape == (n,) and c.l.shape == (n, n) and c.centers.dtype == np.float64
        np.testing.assert_array_equal(c.l, c.l.T)
        assert not np.any(np.diag(c.l))
        np.testing.assert_array_equal(c.point, r.point)
        np.testing.assert_array_equal(c.centers, [cam.center for cam in inst.cameras])
        np.testing.assert_allclose(np.linalg.norm(c.bearings, axis=1), 1.0, atol=1e-15)
        assert c.tau > 0
        assert c.lowerBound <= r.residual and r.residual - c.lowerBound <= 1e-9 * r.residual + 1e-15
        v = ft.verifyCertificate(c)
        assert v and v.valid and v.reason == "", v
        assert v.lowerBound == c.lowerBound


def test_no_certificate_without_the_setting_and_kind_3_from_the_sdp_step():
    seen_other = 0
    for inst in held_out(40):
        assert ft.triangulate(inst.cameras, inst.imagePoints).certificate is None
        r = ft.triangulate(inst.cameras, inst.imagePoints, exportCertificates=True, method=ft.METHOD_SDP)
        if not r.exact or r.residualLowerBound <= 0:
            assert r.certificate is None  # not certified, or by the bound 0 (no stage's data)
            continue
        assert r.certificate.kind == 3  # the SDP step's certificate (test_certificate_sdp.py)
        assert ft.verifyCertificate(r.certificate)
        seen_other += 1
    assert seen_other > 0


@pytest.mark.parametrize(
    "tamper, reason",
    [
        (lambda c: setattr(c, "lowerBound", c.lowerBound * (1 + 1e-6) + 1e-12), "lowerBound"),
        (lambda c: setattr(c, "tau", 2.0), "tau"),
        (lambda c: setattr(c, "tau", 0.0), "tau <= 0"),
        (lambda c: setattr(c, "mu", c.mu - np.eye(len(c.mu))[0] * 0.5), "mu_0"),
        (lambda c: setattr(c, "l", c.l + np.eye(len(c.mu))), "l is not"),
        (lambda c: setattr(c, "bearings", c.bearings[:-1]), "sizes"),
        (lambda c: setattr(c, "bearings", 2.0 * c.bearings), "not unit"),
        (lambda c: setattr(c, "point", [np.nan, 0.0, 0.0]), "point"),
        (lambda c: setattr(c, "kind", 0), "kind 0"),
        (lambda c: setattr(c, "kind", 7), "kind 7"),
    ],
)
def test_a_tampered_certificate_is_rejected_with_its_reason(certified, tamper, reason):
    for _, r in certified[:5]:
        c = r.certificate
        tamper(c)
        v = ft.verifyCertificate(c)
        assert not v and not v.valid
        assert reason in v.reason, v.reason
        assert ft.verifyCertificate(r.certificate), "the result's certificate is a copy, unchanged"


def test_certificate_round_trips_through_pickle_copy_and_its_fields(certified):
    inst, r = certified[0]
    c = r.certificate
    for back in (pickle.loads(pickle.dumps(c)), copy.deepcopy(c), ft.Certificate(**{f: getattr(c, f) for f in FIELDS})):
        assert back == c
        assert ft.verifyCertificate(back)
    back = pickle.loads(pickle.dumps(r))
    assert back.certificate == c
    assert pickle.loads(pickle.dumps(ft.triangulate(inst.cameras, inst.imagePoints))).certificate is None
    other = copy.copy(c)
    other.tau = c.tau / 2
    assert other != c
    assert ft.Certificate().kind == 0 and not ft.verifyCertificate(ft.Certificate())
    assert "views=" in repr(c) and "reason=" in repr(ft.verifyCertificate(ft.Certificate()))


def test_certificate_fields_are_checked_at_the_boundary():
    with pytest.raises(ft.error, match="centers must have shape"):
        ft.Certificate(centers=np.zeros((3, 2)))
    with pytest.raises(ft.error, match="l must have shape"):
        ft.Certificate(l=np.zeros((2, 3)))
    with pytest.raises(ft.error, match="unknown field 'taus'"):
        ft.Certificate(taus=1.0)
    with pytest.raises(ft.error, match="tau must be a real number"):
        ft.Certificate().tau = "1"
    with pytest.raises(TypeError):
        ft.verifyCertificate({"kind": 1})


def test_triangulate_points_returns_the_certificates_aligned_with_the_tracks():
    rig = ft.makeSyntheticInstance(index=0, numCameras=4, imageNoise=1.0, seed=SEED + 1)
    pts = rig.point + np.random.default_rng(SEED).normal(scale=0.5, size=(30, 3))
    uv = np.stack([ft.projectPoints(pts, cam) for cam in rig.cameras], axis=1) + np.random.default_rng(SEED + 1).uniform(-1.0, 1.0, size=(30, 4, 2))
    uv[3, 1:] = np.nan  # a track seen once: no point, no certificate
    b = ft.triangulatePoints(rig.cameras, uv, exportCertificates=True)
    assert len(b.certificates) == 30
    assert b.certificates[3] is None
    n_cert = 0
    for p in range(30):
        one = ft.triangulate(rig.cameras, uv[p], exportCertificates=True) if p != 3 else None
        c = b.certificates[p]
        if p == 3:
            continue
        assert (c is None) == (one.certifiedBy != 1)
        if c is not None:
            assert c == one.certificate and ft.verifyCertificate(c)
            n_cert += 1
    assert n_cert >= 20
    assert pickle.loads(pickle.dumps(b)).certificates == b.certificates
    assert ft.triangulatePoints(rig.cameras, uv).certificates == [None] * 30


def test_triangulate_observations_returns_the_certificates_aligned_with_the_point_indices():
    rig = ft.makeSyntheticInstance(index=1, numCameras=3, imageNoise=1.0, seed=SEED + 1)
    pts = rig.point + np.random.default_rng(SEED + 2).normal(scale=0.5, size=(20, 3))
    uv_all = [ft.projectPoints(pts, cam) for cam in rig.cameras]
    rows = [(10 * p + 5, v, uv_all[v][p]) for p in range(20) for v in range(3)]
    rows = rows[::-1]  # any row order
    rows = [r for r in rows if not (r[0] == 15 and r[1] > 0)]  # point 15 seen once
    pid = np.array([r[0] for r in rows])
    cid = np.array([r[1] for r in rows], dtype=np.int32)
    uv = np.array([r[2] for r in rows]) + np.random.default_rng(SEED + 3).uniform(-1.0, 1.0, size=(len(rows), 2))
    b = ft.triangulateObservations(rig.cameras, pid, cid, uv, exportCertificates=True)
    assert len(b.certificates) == len(b) == 20
    assert b.certificates[1] is None  # pointIndices[1] == 15
    n_cert = 0
    for p, index in enumerate(b.pointIndices):
        mine = np.flatnonzero(pid == index)
        mine = mine[np.argsort(cid[mine])]
        if len(mine) < 2:
            continue
        one = ft.triangulate([rig.cameras[v] for v in cid[mine]], uv[mine], exportCertificates=True)
        c = b.certificates[p]
        assert (c is None) == (one.certifiedBy != 1), p
        assert b.certifiedBy[p] == one.certifiedBy
        if c is not None:
            assert c == one.certificate and ft.verifyCertificate(c)
            n_cert += 1
    assert n_cert >= 12
    assert pickle.loads(pickle.dumps(b)).certificates == b.certificates
    assert ft.triangulateObservations(rig.cameras, pid, cid, uv).certificates == [None] * 20


def test_a_convexity_certificate_of_the_same_data_verifies_and_the_independent_checker_agrees(certified, tmp_path):
    """Kind 2 (certificate.hpp (K1)-(K4)) from the data of the certified points: the library's
    recomputed bound is accepted by it and by test/certificate_checker.py; raised above f, rejected."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    records, expected = [], []
    for _, r in certified[:12]:
        c = r.certificate
        k2 = ft.Certificate(kind=2, centers=c.centers, bearings=c.bearings, point=c.point, lowerBound=-1e300)
        v = ft.verifyCertificate(k2)
        if not v:  # no convexity region at this point (a larger residual)
            assert "no bound follows" in v.reason, v.reason
            continue
        assert v.lowerBound <= r.residual
        for lower, ok in ((v.lowerBound, True), (r.residual * (1 + 1e-6) + 1e-12, False)):
            k2.lowerBound = lower
            assert bool(ft.verifyCertificate(k2)) == ok
            records.append({f: (getattr(k2, f).tolist() if f in ("centers", "bearings", "point", "mu", "l") else getattr(k2, f))
                            for f in ("kind", "centers", "bearings", "point", "mu", "l", "tau", "lowerBound")})
            expected.append("accept" if ok else "reject")
    assert len(records) >= 8
    path = tmp_path / "k2.jsonl"
    path.write_text("".join(json.dumps(rec) + "\n" for rec in records))
    checker = Path(__file__).resolve().parent.parent / "certificate_checker.py"
    out = subprocess.run([sys.executable, str(checker), str(path)], capture_output=True, text=True, check=True)
    assert [v.split()[0] for v in out.stdout.splitlines()] == expected, out.stdout


def test_with_outlier_handling_the_certificate_covers_the_inlier_views():
    """maxAngularError > 0 with one outlier camera (seed 9104): the certificate's centres are
    those of the inlier views, and it verifies. Measured: 30 of 30 exact points exported, 28 of
    them on a strict inlier subset."""
    on_subset = 0
    for k in range(30):
        inst = ft.makeSyntheticInstance(index=k, numCameras=5, imageNoise=0.5, seed=9104, outlier=True)
        r = ft.triangulate(inst.cameras, inst.imagePoints, exportCertificates=True, maxAngularError=np.radians(2.0))
        assert (r.certificate is not None) == (r.certifiedBy in (1, 2))
        if r.certificate is None:
            continue
        inliers = np.flatnonzero(r.inliers)
        np.testing.assert_array_equal(r.certificate.centers, [inst.cameras[i].center for i in inliers])
        assert ft.verifyCertificate(r.certificate)
        on_subset += len(inliers) < 5
    assert on_subset >= 20
