# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""``fisheyetri triangulate --certificates-json PATH`` (fisheyetri.cli_certificates): the JSON
Lines file holds the certificate of every point certified by certificate 1, bit for bit those of
the Python API; the independent checker (test/certificate_checker.py, exact rational arithmetic
from the header's inequalities, no library code) accepts every line and rejects tampered ones.

Held-out tracks: seed 9103, which no other suite uses."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import io as ftio
from independent_checker import checker_lines
from test_cli import no_temporaries, ring_rig, run, synthetic_tracks, write_obs

SEED = 9103


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("certificates")
    cams = ring_rig(n=5)
    rig = tmp / "rig.yml"
    ft.writeOmnidirCalibration(rig, cams)
    _, tracks = synthetic_tracks(cams, P=50, noise=0.5, seed=SEED)
    obs = write_obs(tmp / "obs.csv", tracks, [f"p{k}" for k in range(len(tracks))])
    path = tmp / "certificates.jsonl"
    rc = cli.main(["triangulate", "--cameras", str(rig), "--observations", str(obs), "--out", str(tmp / "points.ply"),
                      "--csv", str(tmp / "points.csv"), "--certificates-json", str(path), "--no-progress", "-q"])
    assert rc == 0
    assert no_temporaries(tmp) == []
    with open(tmp / "points.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return cams, tmp, obs, path, rows


def test_every_point_certified_by_certificate_1_has_one_line_equal_to_the_api_certificate(written):
    _, tmp, obs, path, rows = written
    cams, _ = cli.read_cameras(str(tmp / "rig.yml"))  # the rig as the CLI read it (the file rounds it)
    lines = path.read_text().splitlines()
    records = [json.loads(line) for line in lines]
    certified = [r["point_id"] for r in rows if r["certified_by"] == "1"]
    assert len(certified) >= 40
    assert [r["point_id"] for r in records] == certified  # one line per such point, in point order
    observations = ftio.read_observation_list(str(obs), len(cams))
    batch = ft.triangulateObservations(cams, observations.point_index, observations.camera_index, observations.uv,
                                       exportCertificates=True)
    api = {label: c for label, c in zip(observations.point_ids, batch.certificates) if c is not None}
    for rec in records:
        c = ft.Certificate(**{k: v for k, v in rec.items() if k != "point_id"})
        assert c == api[rec["point_id"]], rec["point_id"]  # exact doubles through the text
        assert ft.verifyCertificate(c)


def test_the_independent_checker_accepts_every_line_and_rejects_tampered_ones(written):
    _, tmp, _, path, _ = written
    verdicts = checker_lines(path)
    lines = path.read_text().splitlines()
    assert len(verdicts) == len(lines) >= 40
    assert verdicts == ["accept"] * len(lines), [v for v in verdicts if v != "accept"][:3]
    tampered = []
    for line in lines:
        rec = json.loads(line)
        for field, value in (("lowerBound", rec["lowerBound"] * (1 + 1e-6) + 1e-12), ("tau", 2.0),
                             ("mu", [rec["mu"][0] - 0.5] + rec["mu"][1:])):
            t = dict(rec)
            t[field] = value
            tampered.append(t)
    bad = tmp / "tampered.jsonl"
    bad.write_text("".join(json.dumps(t) + "\n" for t in tampered))
    verdicts = checker_lines(bad)
    assert len(verdicts) == len(tampered)
    assert all(v.startswith("reject") for v in verdicts), [v for v in verdicts if not v.startswith("reject")][:3]
    for t in tampered:  # and the library agrees
        assert not ft.verifyCertificate(ft.Certificate(**{k: v for k, v in t.items() if k != "point_id"}))


def test_certificates_json_must_be_another_file_than_the_outputs(written, capsys):
    cams, tmp, obs, _, _ = written
    out = tmp / "again.ply"
    rc, _, err = run(["triangulate", "--cameras", tmp / "rig.yml", "--observations", obs, "--out", out,
                      "--certificates-json", out, "--no-progress", "-q"], capsys)
    assert rc == 1 and "--certificates-json is the same file" in err
    assert not out.exists()
