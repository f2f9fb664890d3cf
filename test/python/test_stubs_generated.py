# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The committed stub python/fisheyetri/_core.pyi is what scripts/generate_stubs.py makes from the
module (stubtest, in test_bindings.py, then checks it against the runtime)."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
HERE = Path(__file__).resolve().parent
SCRIPT = ROOT / "scripts" / "generate_stubs.py"


def test_committed_stub_is_the_generated_one():
    if not SCRIPT.exists():
        pytest.skip("not run from the source tree")
    out = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-5000:] + out.stderr


def test_generator_rejects_an_untyped_docstring_signature():
    sys.path.insert(0, str(SCRIPT.parent))
    try:
        import generate_stubs
    finally:
        sys.path.pop(0)
    assert generate_stubs.stub_def("f(x: int, *, k: float = 1e-06) -> int", "f", False) == \
        "def f(x: int, *, k: float=1e-06) -> int: ..."
    assert generate_stubs.stub_def("g(a: ArrayLike, m: int = METHOD_AUTO) -> NDArray[float64]", "g", True) == \
        "def g(self, a: _Array, m: int=...) -> _F64: ..."
    with pytest.raises(generate_stubs.StubError, match="not fully typed"):
        generate_stubs.stub_def("f(x, y: int) -> int", "f", False)
    with pytest.raises(generate_stubs.StubError, match="not valid Python"):
        generate_stubs.stub_def("f(x: int) -> uv | (uv, status", "f", False)


def run_mypy(path):
    pytest.importorskip("mypy")
    pytest.importorskip("typing_extensions")
    import os

    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir", os.devnull,
         "--python-executable", sys.executable, str(path)],
        capture_output=True, text=True, timeout=600,
    )


def test_stub_accepts_typed_params_and_rays_usage():
    out = run_mypy(HERE / "typed_params_usage.py")
    assert out.returncode == 0, out.stdout + out.stderr


def test_stub_rejects_params_misuse():
    path = HERE / "typed_params_misuse.py"
    out = run_mypy(path)
    expected = {i + 1 for i, line in enumerate(path.read_text().splitlines()) if "# E:" in line}
    flagged = {int(line.split(":")[1]) for line in out.stdout.splitlines() if ": error:" in line}
    assert out.returncode == 1 and expected <= flagged, out.stdout
