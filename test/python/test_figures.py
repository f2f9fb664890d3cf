# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""samples/python/figures.py on a tiny setting: every PNG is written and is a non-trivial PNG; the
samples' Python modules (samples/python) and the package's drawing helper fisheyetri.plots."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples" / "python"
SCRIPT = SAMPLES / "figures.py"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
if str(SAMPLES) not in sys.path:
    sys.path.insert(0, str(SAMPLES))


def test_figures_script_writes_every_png(tmp_path):
    pytest.importorskip("matplotlib")
    r = subprocess.run(
        [sys.executable, str(SCRIPT), "--out-dir", str(tmp_path), "--systems", "2", "--count", "6",
         "--wadham-points", "60"],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr
    for name in ("fig1a_synthetic_systems.png", "fig1b_image_projections.png", "fig2_wadham.png", "hist_errors.png"):
        png = tmp_path / name
        assert png.exists(), r.stdout
        data = png.read_bytes()
        assert data[:8] == PNG_MAGIC and len(data) > 10_000, name
    assert "Wadham" in r.stdout and "synthetic protocol" in r.stdout
    for name in ("SDP", "LOCAL", "ALGEBRAIC", "AUTO"):  # --methods all: every method, METHOD_AUTO included
        assert r.stdout.count(f"  {name} ") == 2, (name, r.stdout)


def test_figures_script_rejects_an_unknown_method(tmp_path):
    r = subprocess.run([sys.executable, str(SCRIPT), "--out-dir", str(tmp_path), "--methods", "local,bogus"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "unknown method 'BOGUS'" in r.stderr, r.stderr


def test_sample_method_parser_knows_every_method_and_auto_is_method_auto():
    from sample_util import method_code, parse_methods

    assert parse_methods("all") == ["SDP", "LOCAL", "ALGEBRAIC", "AUTO"]
    assert parse_methods(" auto,Local ") == ["AUTO", "LOCAL"]
    assert method_code("auto") == ft.METHOD_AUTO and method_code("sdp") == ft.METHOD_SDP
    with pytest.raises(ValueError, match="unknown method 'NOPE'"):
        parse_methods("sdp,nope")


def test_wadham_protocol_corrupts_the_cameras_with_perturb_calibration():
    """The numpy protocol's cameras are fisheyetri.perturbCalibration's (the C++ sample's trial 0),
    and its AUTO points are certified on the first tracks."""
    from wadham_protocol import wadham_experiment

    res = wadham_experiment(str(ROOT / "data" / "vgg-wadham-college"), methods=("AUTO", "ALGEBRAIC"), max_points=40)
    assert res.truth.shape == (40, 3) and set(res.estimates) == {"AUTO", "ALGEBRAIC"}
    assert np.all(res.status["AUTO"] == ft.STATUS_OK)
    # TAC corruption (0.2 %): the errors are small against the ~10-unit scene but not zero.
    assert 0.0 < float(np.mean(res.errors["AUTO"])) < 1.0
    assert res.cameras == ft.perturbCalibration(res.generalized, 0.2, seed=2014, perturbSkew=True)
    assert all(c != g for c, g in zip(res.cameras, res.generalized))


def test_visible_region_boundary_is_the_inscribed_ellipse_for_the_protocol():
    """xi = 0.5, K of the protocol, rays 90 degrees off axis: normalized radius 1 / xi = 2, so
    u = 600 + 600 cos(phi), v = 400 + 400 sin(phi) (the ellipse inscribed in the 1200 x 800 image)."""
    from fisheyetri import plots  # numpy only: no matplotlib needed

    K = np.array([[300.0, 0.0, 600.0], [0.0, 200.0, 400.0], [0.0, 0.0, 1.0]])
    cam = ft.Camera(K=K, xi=0.5, R=[0.3, -0.2, 0.1], t=[5.0, -2.0, 1.0])
    b = plots.visible_region_boundary(cam, math.pi / 2, samples=73)
    phi = np.linspace(0, 2 * math.pi, 73)
    np.testing.assert_allclose(b[:, 0], 600 + 600 * np.cos(phi), atol=1e-8)
    np.testing.assert_allclose(b[:, 1], 400 + 400 * np.sin(phi), atol=1e-8)
