# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Smoke test of an installed wheel, run by scripts/quickstart.sh test in a fresh venv with
`python -I` from outside the repository (nothing of the build tree on sys.path):

    python -I test/wheel/smoke_test.py REPO_ROOT

It imports the package, triangulates a certified point, reads one calibration file per reader
library (yaml-cpp, nlohmann-json, tinyxml2) and checks that every shared library the extension
loaded for OpenCV, NLopt, yaml-cpp and tinyxml2 is the wheel's own copy, not the system's."""

import sys
import sysconfig
from pathlib import Path

import numpy as np

import fisheyetri as ft

root = Path(sys.argv[1]).resolve()
package = Path(ft.__file__).resolve().parent
site = Path(sysconfig.get_paths()["platlib"]).resolve()
assert package == site / "fisheyetri", f"fisheyetri imported from {package}, not from the venv's {site}"
assert not any(Path(p or ".").resolve() in (root, root / "python") for p in sys.path), sys.path

# One certified point from two fisheye cameras (xi > 1: beyond 180 degrees).
K = np.array([[400.0, 0, 320], [0, 400, 240], [0, 0, 1]])
cams = [ft.Camera(K, np.zeros(4), 1.2), ft.Camera(K, np.zeros(4), 1.2, R=np.array([0, 0.1, 0]), t=np.array([-1.0, 0, 0]))]
X = np.array([0.3, -0.2, 4.0])
uv = np.vstack([ft.projectPoints(X.reshape(1, 3), c).reshape(2) for c in cams])
r = ft.triangulate(cams, uv)
assert r.status == ft.STATUS_OK and r.exact, ft.statusToString(r.status)
assert np.linalg.norm(r.point - X) < 1e-9, r.point

# The readers: Kalibr (yaml-cpp), basalt (nlohmann-json), cv::omnidir XML (tinyxml2).
data = root / "test" / "data"
assert len(ft.readKalibrCamchain(str(data / "kalibr_ds_rig.yaml"))) == 2
assert len(ft.readBasaltCalibration(str(data / "basalt_kb4.json"))) >= 1
assert len(ft.readOmnidirCalibration(str(data / "omnidir_rig.xml"))) >= 1
try:
    ft.triangulate(cams[:1], uv[:1])
    raise AssertionError("one view was accepted")
except ft.error:
    pass

# Every loaded copy of the libraries that were grafted into the wheel comes from the wheel.
grafted = ("libopencv_core", "libnlopt", "libyaml-cpp", "libtinyxml2")
loaded = {line.split()[-1] for line in Path("/proc/self/maps").read_text().splitlines() if ".so" in line}
mine = sorted(p for p in loaded if any(Path(p).name.startswith(g) for g in grafted))
assert mine, "none of the grafted libraries is loaded"
outside = [p for p in mine if not p.startswith(str(package.parent))]
assert not outside, f"system copies loaded: {outside}"
print(f"wheel smoke test: fisheyetri {ft.__version__} from {package}; {len(mine)} grafted libraries "
      f"loaded from the wheel; point error {np.linalg.norm(r.point - X):.2g}")
