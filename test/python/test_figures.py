"""samples/python/figures.py on a tiny setting: every PNG is written and is a non-trivial PNG."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "samples" / "python" / "figures.py"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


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


def test_visible_region_boundary_is_the_inscribed_ellipse_for_the_protocol():
    """xi = 0.5, K of the protocol, rays 90 degrees off axis: normalized radius 1 / xi = 2, so
    u = 600 + 600 cos(phi), v = 400 + 400 sin(phi) (the ellipse inscribed in the 1200 x 800 image)."""
    pytest.importorskip("matplotlib")
    import math

    import numpy as np

    import fisheyetri as ft
    from fisheyetri import plots

    cam = ft.Camera(K=plots.PAPER_K, xi=0.5, R=[0.3, -0.2, 0.1], t=[5.0, -2.0, 1.0])
    b = plots.visible_region_boundary(cam, math.pi / 2, samples=73)
    phi = np.linspace(0, 2 * math.pi, 73)
    np.testing.assert_allclose(b[:, 0], 600 + 600 * np.cos(phi), atol=1e-8)
    np.testing.assert_allclose(b[:, 1], 400 + 400 * np.sin(phi), atol=1e-8)
