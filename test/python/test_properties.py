# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Property tests (hypothesis): the observations CSV reader and the CLI's argument handling on
generated input never fail other than as documented, and concurrent calls from several Python
threads on shared cameras give the serial results."""

import os
import threading
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import io as ftio

EXAMPLES = int(os.environ.get("FISHEYETRI_HYPOTHESIS_EXAMPLES", "300"))
FAST = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

# CSV cells: the values a reader sees in real files, plus hostile ones.
cell = st.one_of(
    st.integers(-3, 5).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["", " ", "nan", "inf", "-inf", "1e999", "0x10", "1_000", "\x00", "é", '"', "'", "#"]),
    st.text(max_size=8),
)
row = st.lists(cell, min_size=0, max_size=6).map(lambda cells: ",".join(cells))
header = st.one_of(st.just("point_id,camera_id,u,v"), st.just("u,v,camera_id,point_id,extra"), row)
csv_text = st.tuples(header, st.lists(row, max_size=12), st.sampled_from(["\n", "\r\n", "\r"])).map(
    lambda t: t[2].join([t[0], *t[1]]))


def check_observations(path: Path, cameras: int) -> None:
    try:
        obs = ftio.read_observations(str(path), cameras)
    except ftio.InputError as e:
        assert str(path) in str(e) and "\n" not in str(e)
        return
    assert obs.tracks.shape == (len(obs.point_ids), cameras, 2)
    seen = np.isfinite(obs.tracks[..., 0])
    assert seen.sum() == obs.num_observations > 0
    assert np.all(np.isfinite(obs.tracks[seen]))
    assert sum(obs.per_camera) == obs.num_observations


@FAST
@given(text=csv_text, cameras=st.integers(1, 4))
def test_observation_reader_returns_tracks_or_input_error_on_generated_csv(tmp_path, text, cameras):
    p = tmp_path / "obs.csv"
    p.write_text(text, encoding="utf-8", errors="surrogatepass")
    check_observations(p, cameras)


@FAST
@given(data=st.binary(max_size=512), cameras=st.integers(1, 4))
def test_observation_reader_returns_tracks_or_input_error_on_bytes(tmp_path, data, cameras):
    p = tmp_path / "obs.csv"
    p.write_bytes(data)
    check_observations(p, cameras)


@pytest.fixture(scope="module")
def small_job(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_args")
    inst = ft.makeSyntheticInstance(numCameras=3, seed=5, imageNoise=0.5)
    ft.writeOmnidirCalibration(str(d / "rig.yml"), inst.cameras)
    uv = np.asarray(inst.imagePoints)
    (d / "obs.csv").write_text("point_id,camera_id,u,v\n" + "".join(f"p,{v},{uv[v, 0]},{uv[v, 1]}\n" for v in range(3)))
    (d / "bad.csv").write_text("point_id,camera_id,u,v\n0,5,1,1\n")
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from colmap_scene import make_scene, write_text_model

    write_text_model(make_scene(num_points=30, seed=2), str(d / "model"))  # for retriangulate
    return d


def argv_strategy(d: Path):
    files = st.sampled_from([str(d / "rig.yml"), str(d / "obs.csv"), str(d / "bad.csv"), str(d / "missing"), str(d),
                             str(d / "out.ply"), str(d / "out.csv"), str(d / "out.txt"), str(d / "model"), str(d / "out_model"),
                             "", "-", "--"])
    values = st.one_of(files, st.sampled_from(["auto", "sdp", "local", "algebraic", "ply", "csv", "colmap", "kalibr",
                                               "basalt", "omnidir", "0", "1", "-3", "99999999999999999999", "x"]))
    options = st.sampled_from(["--cameras", "--observations", "--out", "--format", "--csv", "--method", "--threads",
                               "--camera-format", "--progress", "--no-progress", "--quiet", "-q", "--version", "-h",
                               "--colmap-model", "--max-angular-error", "--bogus"])
    token = st.one_of(options, values)
    command = st.sampled_from(["triangulate", "cameras", "retriangulate", "other"])
    return st.tuples(command, st.lists(token, max_size=12)).map(lambda t: [t[0], *t[1]])


def test_cli_argument_handling_exits_with_a_documented_code(small_job, capsys):
    @settings(max_examples=EXAMPLES, deadline=None)
    @given(argv=argv_strategy(small_job))
    def run(argv):
        try:
            rc = cli.main(argv)
        except SystemExit as e:  # argparse: usage errors (2), --help / --version (0)
            assert e.code in (0, 2), (argv, e.code)
        else:
            assert rc in (0, 1), (argv, rc)
            err = capsys.readouterr().err
            if rc == 1:
                assert len(err.strip().splitlines()) == 1 and err.startswith("fisheyetri: error: "), (argv, err)
        capsys.readouterr()
        left = [p.name for p in small_job.iterdir() if p.name.endswith(".tmp")]
        assert left == [], (argv, left)

    run()


def test_threads_calling_triangulate_and_batches_on_shared_cameras_match_serial_calls():
    inst = ft.makeSyntheticInstance(numCameras=5, seed=11, imageNoise=1.0)
    cams = inst.cameras
    base = np.asarray(inst.imagePoints)
    tracks = np.stack([base + 0.02 * k for k in range(200)])
    serial_one = [ft.triangulate(cams, t) for t in tracks[:50]]
    serial_batch = ft.triangulatePoints(cams, tracks)
    got = {}

    def work(k):
        if k % 2 == 0:
            got[k] = [ft.triangulate(cams, t) for t in tracks[:50]]
        else:
            got[k] = ft.triangulatePoints(cams, tracks)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k, res in got.items():
        if k % 2 == 0:
            assert [r.status for r in res] == [r.status for r in serial_one]
            assert np.array_equal(np.array([r.point for r in res]), np.array([r.point for r in serial_one]))
        else:
            assert np.array_equal(res.points, serial_batch.points, equal_nan=True)
            assert np.array_equal(res.status, serial_batch.status)
            assert np.array_equal(res.exact, serial_batch.exact)
