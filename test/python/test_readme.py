# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The README's examples marked `<!-- tested: NAME -->` run as written from the repository root:
the Python block in this process, the command-line block in bash with this environment's
`fisheyetri` first on PATH; the C++ block is samples/readme_example.cpp verbatim (ctest runs that
program as ReadmeCppExample)."""

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def _blocks():
    text = README.read_text()
    return {name: (lang, body) for name, lang, body in
            re.findall(r"<!-- tested: ([\w-]+) -->\n```(\w+)\n(.*?)```", text, re.S)}


def test_readme_has_a_tested_cpp_python_and_cli_block():
    assert {lang for lang, _ in _blocks().values()} == {"cpp", "python", "sh"}


def test_readme_cpp_block_is_the_sample_ctest_runs():
    lang, body = _blocks()["readme-cpp"]
    assert body == (ROOT / "samples" / "readme_example.cpp").read_text()


def test_readme_python_block_runs_as_written(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    _, body = _blocks()["readme-python"]
    exec(compile(body, f"{README}:readme-python", "exec"), {"__name__": "readme"})
    out = capsys.readouterr().out
    assert out.startswith("['OK', 'OK'] [ True  True] [[ 0.4  -0.3   1.2 ]\n [-1.06  1.06 -0.26]]"), out
    # The outlier view (camera 0 of the instance) is left out and the consensus proven.
    assert out.splitlines()[-1] == "OK True [False  True  True  True  True  True] True", out


def test_readme_cli_block_runs_as_written():
    _, body = _blocks()["readme-cli"]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    for out in ("readme_points.ply", "readme_points.csv"):
        (ROOT / "build" / out).unlink(missing_ok=True)
    run = subprocess.run(["bash", "-euo", "pipefail", "-c", body], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "DOUBLE_SPHERE" in run.stdout
    rows = (ROOT / "build" / "readme_points.csv").read_text().splitlines()
    assert len(rows) == 7 and rows[0].startswith("point_id"), rows
    assert sum("OUTSIDE_VALID_REGION" in r for r in rows) == 1, rows


def test_api_page_names_every_public_python_name():
    import fisheyetri as ft

    api = (ROOT / "doc" / "api.md").read_text()
    missing = [name for name in ft.__all__ if not re.search(rf"`[^`]*\b{re.escape(name)}\b", api)]
    assert not missing, missing


def test_api_page_names_every_public_cpp_function_type_and_enumerator():
    headers = (ROOT / "modules" / "fisheyetri" / "include" / "opencv2" / "fisheyetri").glob("*.hpp")
    text = "\n".join(h.read_text() for h in headers)
    names = set(re.findall(r"CV_EXPORTS\s+(?:[\w:<>, ]+?[\s*&]+)?(\w+)\s*[({]", text))
    # Definitions only: a forward declaration ("struct X;", e.g. detail::CameraAccess) names no public type.
    names |= set(re.findall(r"^(?:enum|struct|class)\s+(?:CV_EXPORTS\s+)?(\w+)(?!\s*;)\b", text, re.M))
    names |= set(re.findall(r"^typedef .*\b(\w+);\s*$", text, re.M))
    names |= set(re.findall(r"^constexpr \w+ (\w+) =", text, re.M))
    names |= set(re.findall(r"^\s+((?:LIFT|MODEL|METHOD|STATUS|INLIERS|ROTATION)_\w+)\s*=", text, re.M))
    assert {"triangulate", "Camera", "ObservationBatch", "STATUS_NO_CONSENSUS", "readCameras"} <= names
    api = (ROOT / "doc" / "api.md").read_text()
    missing = sorted(n for n in names if not re.search(rf"\b{n}\b", api))
    assert not missing, missing
