# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""fisheyetri.dask on a distributed.LocalCluster of two worker processes: the result equals the
single-process call (skipped when the extra fisheyetri[dask] is not installed)."""

import subprocess
import sys

import numpy as np
import pytest

import fisheyetri as ft

dd = pytest.importorskip("dask.dataframe")
distributed = pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")


def test_import_fisheyetri_does_not_import_dask():
    r = subprocess.run([sys.executable, "-c", "import sys, fisheyetri; print('dask' in sys.modules)"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == "False", r.stdout + r.stderr


def observations(P=600, V=6, seed=2):
    inst = ft.makeSyntheticInstance(numCameras=V, seed=seed, imageNoise=1.0, calibrationError=0.5)
    rng = np.random.default_rng(seed)
    X = np.asarray(inst.point) + rng.uniform(-3, 3, size=(P, 3))
    rows = []
    for v, cam in enumerate(inst.trueCameras):
        uv = ft.projectPoints(X, cam).reshape(-1, 2) + rng.uniform(-1, 1, size=(P, 2))
        seen = np.isfinite(uv[:, 0]) & (rng.uniform(size=P) < 0.7)
        p = np.flatnonzero(seen)
        rows.append(pd.DataFrame({"point_id": 3 * p + 1, "camera_id": v, "u": uv[p, 0], "v": uv[p, 1]}))
    frame = pd.concat(rows).sample(frac=1.0, random_state=0).reset_index(drop=True)
    return inst.cameras, frame


def test_local_cluster_of_two_processes_equals_the_single_process_call():
    import fisheyetri.dask as ftd

    cams, frame = observations()
    ref = ft.triangulateObservations(cams, frame["point_id"].to_numpy(), frame["camera_id"].to_numpy(),
                                     frame[["u", "v"]].to_numpy(), method=ft.METHOD_AUTO)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        obs = dd.from_pandas(frame, npartitions=5)
        got = ftd.triangulate_observations(cams, obs, npartitions=4, method=ft.METHOD_AUTO)
        assert list(got.columns) == list(ftd.OUTPUT_COLUMNS)
        out = got.compute().sort_values("point_id").reset_index(drop=True)
        assert len(client.scheduler_info()["workers"]) == 2
    assert np.array_equal(out["point_id"].to_numpy(), ref.pointIndices)
    X = np.asarray(ref.points)
    for k, name in enumerate("xyz"):
        assert np.array_equal(out[name].to_numpy(), X[:, k], equal_nan=True), name
    for name, attr in (("status", "status"), ("exact", "exact"), ("cost", "cost"), ("bound", "bound"),
                       ("num_inliers", "numInliers")):
        assert np.array_equal(out[name].to_numpy(), np.asarray(getattr(ref, attr)), equal_nan=True), name
    assert out["exact"].mean() > 0.5
