# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The Python fuzz targets' corpora (test/fuzz/corpus/py_*/: every finding with its fix, and the
seeds) replayed through the targets' own harness functions (test/fuzz/python/fuzz_*.py,
test_one_input), so that a test run without the fuzz step still checks each finding against the
target's contract. The harnesses are imported with atheris's instrumentation turned off; the CLI
target decodes its bytes with atheris's FuzzedDataProvider, so its files need atheris (the
``fuzz`` extra; a reference of the end-of-run report, required by the quickstart's test mode)."""

import contextlib
import importlib.util
import sys
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "test" / "fuzz" / "corpus"
HARNESSES = ROOT / "test" / "fuzz" / "python"
NEEDS_ATHERIS = {"py_cli_args"}  # targets that decode with atheris.FuzzedDataProvider

try:
    import atheris as _atheris
except ImportError:
    _atheris = None

_loaded = {}


def harness(target):
    """The module test/fuzz/python/fuzz_<name>.py of target py_<name>, imported once."""
    if target in _loaded:
        return _loaded[target]
    stub = types.ModuleType("atheris")
    stub.instrument_imports = contextlib.nullcontext  # replay, not coverage: no instrumentation
    if _atheris is not None:
        stub.FuzzedDataProvider = _atheris.FuzzedDataProvider
    name = target.removeprefix("py_")
    spec = importlib.util.spec_from_file_location(f"fisheyetri_fuzz_{name}", HARNESSES / f"fuzz_{name}.py")
    module = importlib.util.module_from_spec(spec)
    saved = sys.modules.get("atheris")
    sys.modules["atheris"] = stub
    try:
        spec.loader.exec_module(module)
    finally:
        if saved is None:
            del sys.modules["atheris"]
        else:
            sys.modules["atheris"] = saved
    _loaded[target] = module
    return module


def corpus_files():
    cases = []
    for folder in sorted(CORPUS.glob("py_*")):
        marks = [pytest.mark.reference("atheris")] if folder.name in NEEDS_ATHERIS else []
        for path in sorted(folder.iterdir()):
            cases.append(pytest.param(folder.name, path, id=f"{folder.name}/{path.name}", marks=marks))
    return cases


def test_every_python_target_has_a_harness_and_a_corpus():
    targets = {p.name for p in CORPUS.glob("py_*")}
    harnesses = {"py_" + p.stem.removeprefix("fuzz_") for p in HARNESSES.glob("fuzz_*.py")}
    assert targets == harnesses, f"corpora {sorted(targets)} and harnesses {sorted(harnesses)} differ"
    findings = [p for t in targets for p in (CORPUS / t).glob("finding_*")]
    assert len(findings) >= 3, findings  # the three fixed findings of 2026-12-22 at least


@pytest.mark.parametrize("target,path", corpus_files())
def test_corpus_file_keeps_the_target_contract(target, path):
    if target in NEEDS_ATHERIS and _atheris is None:
        pytest.skip("atheris is not installed (pip install '.[fuzz]'): its FuzzedDataProvider decodes these bytes")
    harness(target).test_one_input(path.read_bytes())  # raises on a broken contract
