# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""``fisheyetri retriangulate --certificates-json PATH``: the JSON Lines of the written model's
certified points (doc/certificates.md), one line per written point with a certificate in
points3D's order, its point the written XYZ bit for bit; every line verifies with
fisheyetri.verifyCertificate and with the independent checker (test/certificate_checker.py), and
tampered lines are rejected by both. The model: the retriangulate tests' synthetic COLMAP model
(colmap_scene.py, 300 points, seed 3)."""

import csv
import json
import sys
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import colmap_model as cm

sys.path.insert(0, str(Path(__file__).resolve().parent))
from independent_checker import CHECKER, checker_lines  # noqa: E402
from colmap_scene import make_scene, with_repeated_images, write_text_model  # noqa: E402



def run(argv, capsys):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def model_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("model_txt")
    write_text_model(make_scene(num_points=300, seed=3), str(d))
    return d


@pytest.fixture(scope="module")
def written(model_dir, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("recert")
    out, path = tmp / "out", tmp / "certificates.jsonl"
    code = cli.main(["retriangulate", "--colmap-model", str(model_dir), "--out", str(out), "--certificates-json",
                     str(path), "--threads", "2", "-q"])
    assert code == 0
    return out, path


def test_every_written_certified_point_has_one_line_in_points3d_order_with_the_written_xyz(written):
    out, path = written
    records = [json.loads(line) for line in path.read_text().splitlines()]
    model = cm.read_model(str(out))
    xyz = {int(i): model.xyz[k] for k, i in enumerate(model.point_ids)}
    with open(out / "certificates.csv", newline="") as f:
        rows = {int(r["point3D_id"]): r for r in csv.DictReader(f)}
    ids = [r["point_id"] for r in records]
    written_order = [int(i) for i in model.point_ids]
    assert ids == [i for i in written_order if i in set(ids)]  # a subsequence of points3D, in its order
    # Every written point certified by certificate 1 (either multipliers) has a line of kind 1 or 4;
    # a point certified by certificate 2 carries the convexity region (kind 2) or the inverse-depth
    # certificate (kind 5).
    by1 = [i for i in written_order if rows[i]["exact"] == "1" and rows[i]["certified_by"] == "1"]
    kinds = {r["point_id"]: r["kind"] for r in records}
    assert set(by1) <= set(kinds), sorted(set(by1) - set(kinds))[:5]
    assert {kinds[i] for i in by1} <= {1, 4}
    by2 = [i for i in written_order if rows[i]["exact"] == "1" and rows[i]["certified_by"] == "2"]
    assert {kinds[i] for i in by2 if i in kinds} <= {2, 5}
    assert all(rows[i]["exact"] == "1" for i in ids)
    assert len(records) >= 100, len(records)
    for rec in records:
        assert rec["point"] == [float(v) for v in xyz[rec["point_id"]]], rec["point_id"]  # the written XYZ
        c = ft.Certificate(**{k: v for k, v in rec.items() if k != "point_id"})
        check = ft.verifyCertificate(c)
        assert check, (rec["point_id"], check.reason)
    print("retriangulate --certificates-json: %d lines of %d written points, kinds %s"
          % (len(records), len(written_order), {k: list(kinds.values()).count(k) for k in set(kinds.values())}))


def test_both_checkers_accept_every_line_and_reject_tampered_ones(written, tmp_path):
    _, path = written
    lines = path.read_text().splitlines()
    assert checker_lines(path) == ["accept"] * len(lines)
    tampered = []
    for line in lines[:40]:
        rec = json.loads(line)
        t = dict(rec, lowerBound=rec["lowerBound"] * (1 + 1e-6) + 1e-12)  # above f at the point
        tampered.append(t)
        p = np.array(rec["point"]) + 0.1 * (np.array(rec["point"]) - np.array(rec["centers"][0]))
        tampered.append(dict(rec, point=p.tolist()))  # moved by 10% of its distance from the first centre
    bad = tmp_path / "tampered.jsonl"
    bad.write_text("".join(json.dumps(t) + "\n" for t in tampered))
    verdicts = checker_lines(bad)
    assert len(verdicts) == len(tampered)
    for t, v in zip(tampered, verdicts):
        library = ft.verifyCertificate(ft.Certificate(**{k: x for k, x in t.items() if k != "point_id"}))
        assert not library and v != "accept", (t["point_id"], v, library.reason)


def test_a_file_inside_the_output_folder_goes_with_the_model_and_a_model_file_name_is_refused(model_dir, tmp_path,
                                                                                               capsys):
    out = tmp_path / "out"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(model_dir), "--out", str(out),
                             "--certificates-json", str(out / "certificates.jsonl"), "--threads", "2"], capsys)
    assert code == 0, err
    assert (out / "certificates.jsonl").exists() and (out / "points3D.txt").exists()
    assert "JSON Lines" in stdout
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no scratch left
    out2 = tmp_path / "out2"
    code, _, err = run(["retriangulate", "--colmap-model", str(model_dir), "--out", str(out2),
                        "--certificates-json", str(out2 / "points3D.txt")], capsys)
    assert code == 1
    assert "--certificates-json is the same file as another output" in err
    assert not out2.exists()


def test_without_the_option_nothing_is_kept(model_dir):
    from fisheyetri import retriangulate

    m = cm.read_model(str(model_dir))
    r = retriangulate.retriangulate_model(m, ft.METHOD_AUTO)
    assert r.certificates is None
    r = retriangulate.retriangulate_model(m, ft.METHOD_AUTO, export_certificates=True)
    assert len(r.certificates) == m.num_points
    assert all(c is None or bool(ft.verifyCertificate(c)) for c in r.certificates)


def forward_track(k, n=14):
    """A camera moving forward (centres on a line, wobbling by 0.2% of the path), the point ahead,
    bearings with ~1e-3 rad of noise: where certificate 1 is proven by the weighted multipliers."""
    rng = np.random.default_rng(9402 + k)
    t = np.linspace(0.0, 1.0, n)
    centers = np.stack([0.002 * np.sin(7 * t + k), 0.002 * np.cos(5 * t + 2 * k), t], axis=1)
    X = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 10)])
    w = X - centers + rng.normal(scale=1e-3, size=centers.shape) * np.linalg.norm(X - centers, axis=1)[:, None]
    return centers, w / np.linalg.norm(w, axis=1)[:, None]


def test_forward_motion_points_come_as_the_weighted_kind_and_both_checkers_agree_on_them(tmp_path):
    certs = []
    for k in range(30):
        C, W = forward_track(k)
        r = ft.triangulateRays(C, W, exportCertificates=True)
        if r.certificate is not None and r.certificate.kind == ft.CERTIFICATE_WEIGHTED:
            assert r.certifiedBy == 1
            certs.append(r.certificate)
    assert ft.CERTIFICATE_WEIGHTED == 4
    assert len(certs) >= 10, len(certs)
    records = []
    for c in certs:
        rec = {name: (getattr(c, name).tolist() if hasattr(getattr(c, name), "tolist") else getattr(c, name))
               for name in ("kind", "centers", "bearings", "point", "mu", "l", "tau", "lowerBound")}
        records.append((rec, True))
        records.append((dict(rec, lowerBound=rec["lowerBound"] * (1 + 1e-6) + 1e-12), False))
        records.append((dict(rec, l=(np.array(rec["l"]) * 3.0).tolist()), False))
    path = tmp_path / "forward.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r, _ in records))
    verdicts = checker_lines(path)
    for (rec, valid), v in zip(records, verdicts):
        library = ft.verifyCertificate(ft.Certificate(**rec))
        assert bool(library) == valid and (v == "accept") == valid, (v, library.reason)


def test_a_kind_2_line_reads_back_into_a_certificate():
    """Kind 2's mu and l are empty: the JSON line holds [] for both, which reads back (shape (0,))."""
    c = ft.Certificate(kind=2, centers=np.eye(3), bearings=np.eye(3), point=[1.0, 2.0, 3.0], lowerBound=0.0)
    rec = json.loads(json.dumps({"mu": c.mu.tolist(), "l": c.l.tolist()}))
    assert rec == {"mu": [], "l": []}
    back = ft.Certificate(kind=2, centers=np.eye(3), bearings=np.eye(3), point=[1.0, 2.0, 3.0], lowerBound=0.0, **rec)
    assert back == c


def test_points_solved_twice_for_a_repeated_image_carry_the_certificate_of_the_written_solve(tmp_path, capsys):
    """A repeated image whose second observation fits (colmap_scene.with_repeated_images): the point is
    solved again and keeps the second solve; its line is that solve's certificate (the written XYZ)."""
    dup, pairs = with_repeated_images(make_scene(num_points=300, seed=3), bad_first=True)
    d, out, path = tmp_path / "dup", tmp_path / "out", tmp_path / "c.jsonl"
    write_text_model(dup, str(d))
    code, stdout, err = run(["retriangulate", "--colmap-model", str(d), "--out", str(out), "--certificates-json", str(path),
                             "--threads", "2"], capsys)
    assert code == 0, err
    rline = [s for s in stdout.splitlines() if s.strip().startswith("repeated images decided")][0]
    assert int(rline.split("; ")[1].split()[0]) >= 20, rline  # that many kept the later observation
    model = cm.read_model(str(out))
    xyz = {int(i): model.xyz[k] for k, i in enumerate(model.point_ids)}
    records = [json.loads(line) for line in path.read_text().splitlines()]
    assert len(records) >= 100
    for rec in records:
        assert rec["point"] == [float(v) for v in xyz[rec["point_id"]]], rec["point_id"]
        assert ft.verifyCertificate(ft.Certificate(**{k: v for k, v in rec.items() if k != "point_id"}))


def test_the_scaled_kind_1_checker_agrees_with_the_exact_ldlt_one_on_small_tracks(written):
    """check_lagrangian_scaled (integer arithmetic, cheap exact positive-definiteness tests; what
    check() runs for kinds 1 and 4) against check_lagrangian_exact (exact rational LDL^T of the
    3n x 3n matrix) on the lines of up to 6 views, valid and tampered."""
    sys.path.insert(0, str(CHECKER.parent))
    import certificate_checker as cc

    _, path = written
    records = [json.loads(line) for line in path.read_text().splitlines()]
    small = [r for r in records if len(r["centers"]) <= 6][:40]
    assert len(small) >= 20
    cases = c1 = 0
    for rec in small:
        # tau between lambda_min(L) and the smallest diagonal entry: (C2) passes (a larger tau only
        # raises B) and (C1) decides, where the tests of the two checkers differ.
        dmin = 1 + min(rec["mu"])
        taus = [dict(rec, tau=dmin * f) for f in (0.5, 0.8, 0.95, 0.999)]
        for t in [rec, dict(rec, lowerBound=rec["lowerBound"] * (1 + 1e-6) + 1e-12), dict(rec, tau=2.0),
                  dict(rec, mu=[rec["mu"][0] - 0.5] + rec["mu"][1:])] + taus:
            a, b = cc.check_lagrangian_scaled(t), cc.check_lagrangian_exact(t)
            assert (a == "accept") == (b == "accept"), (rec["point_id"], t["tau"], a, b)
            cases += 1
            c1 += "not positive definite" in b
    assert cases == 8 * len(small)
    assert c1 >= 10, c1  # that many decided by (C1) alone
