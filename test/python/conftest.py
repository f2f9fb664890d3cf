# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Shared fixtures of the Python binding tests, and the end-of-run report of which independent
references ran.

The strongest references are optional packages or a built harness (Clarabel and scipy, the cv2
contrib module, mypy, pycolmap), and a test whose reference is missing skips. So that a plain ``pytest``
run cannot drop them silently, the run ends with one line per reference: how many of its tests
passed, failed or skipped (with the first skip reason). With FISHEYETRI_REQUIRE_REFERENCES=1 (set by
``scripts/quickstart.sh test``, so CI) the run fails unless every reference's tests ran.

A test names its reference with ``@pytest.mark.reference("cv2")`` (keys in REFERENCES; a test that calls
``pytest.importorskip`` on a reference's package itself is counted as that reference's without the
marker); a module whose every test needs one (and which skips at import without it) is listed there by
file name instead.
"""

import inspect
import os
import re
import signal
from collections import Counter

import numpy as np
import pytest

import fisheyetri as ft

# A shell without job control starts background commands with SIGINT ignored, and Python then
# leaves it ignored: Ctrl-C would be a no-op for this process and for the programs it starts
# (found when `bash .ci/run &` failed the four interrupt tests). The tests of Ctrl-C assume a
# user's terminal, so the run restores Python's usual handler (children exec'd from here then
# start with SIGINT at its default again).
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

# The references: (key, name, modules). A test uses reference `key` when it is marked
# @pytest.mark.reference("key") or lies in one of `modules` (files whose every test needs it, and
# which skip at import without it: a module-level skip yields no test to carry a marker, so the
# module itself is the reference's).
REFERENCES = (
    ("clarabel", "Clarabel cross-check of the embedded SDP solver", ("test_sdp_clarabel.py",)),
    ("cv2", "cv2.omnidir / cv2.FileStorage parity", ()),
    ("mypy", "mypy stubs and stubtest", ("test_stubs_generated.py",)),
    ("pycolmap", "pycolmap (COLMAP's cameras.txt and projections)", ("test_retriangulate.py",)),
    ("atheris", "atheris's byte decoder (the CLI fuzz target's corpus replayed)", ()),
)
_NAMES = {key: name for key, name, _ in REFERENCES}
_MODULES = {module: name for _, name, modules in REFERENCES for module in modules}

_outcomes = {name: Counter() for _, name, _ in REFERENCES}
_skip_reasons = {}
_marked = {}  # node id -> reference name, for the marked tests of the session


def pytest_configure(config):
    config.addinivalue_line("markers", "reference(key): the test checks against an independent reference "
                            "(one of " + ", ".join(_NAMES) + "); its outcome goes in the end-of-run report")


_IMPORTORSKIP = re.compile(r"importorskip\(\s*[\"'](\w+)")


def _imported_reference(item):
    """The reference whose package the test function itself imports with pytest.importorskip (so
    that a new test is counted even before it is marked), or None."""
    try:
        source = inspect.getsource(item.obj)
    except (AttributeError, OSError, TypeError):
        return None
    for package in _IMPORTORSKIP.findall(source):
        if package in _NAMES:
            return _NAMES[package]
    return None


def pytest_collection_modifyitems(config, items):
    for item in items:
        marker = item.get_closest_marker("reference")
        if marker is None:
            name = _imported_reference(item)
            if name is not None:
                _marked[item.nodeid] = name
            continue
        key = marker.args[0] if marker.args else None
        if key not in _NAMES:
            raise pytest.UsageError(f"{item.nodeid}: unknown reference {key!r} (known: {', '.join(_NAMES)})")
        _marked[item.nodeid] = _NAMES[key]


def _reference_of(nodeid):
    if nodeid in _marked:
        return _marked[nodeid]
    module = nodeid.split("::", 1)[0].rsplit("/", 1)[-1]
    return _MODULES.get(module)


def _skip_reason(report):
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2]).removeprefix("Skipped: ")
    return str(longrepr)


def pytest_collectreport(report):
    # A module that skips at import (pytest.importorskip at module level) never yields tests.
    name = _reference_of(report.nodeid)
    if name is not None and report.skipped:
        _outcomes[name]["skipped"] += 1
        _skip_reasons.setdefault(name, _skip_reason(report))


def pytest_runtest_logreport(report):
    name = _reference_of(report.nodeid)
    if name is None:
        return
    if report.skipped:
        _outcomes[name]["skipped"] += 1
        _skip_reasons.setdefault(name, _skip_reason(report))
    elif report.failed:
        _outcomes[name]["failed"] += 1
    elif report.when == "call":
        _outcomes[name]["passed"] += 1


def _missing():
    return [name for _, name, _ in REFERENCES if _outcomes[name]["skipped"] or not _outcomes[name]["passed"]]


def pytest_terminal_summary(terminalreporter):
    terminalreporter.section("independent references")
    for _, name, _ in REFERENCES:
        c = _outcomes[name]
        if not sum(c.values()):
            line = "NOT RUN (no test selected)"
        else:
            line = f"{c['passed']} passed, {c['failed']} failed, {c['skipped']} skipped"
            if c["skipped"]:
                line += f" ({_skip_reasons[name]})"
        mark = "ran" if name not in _missing() else "INCOMPLETE"
        terminalreporter.write_line(f"{mark:>10}  {name}: {line}")


def pytest_sessionfinish(session):
    if os.environ.get("FISHEYETRI_REQUIRE_REFERENCES") == "1" and _missing() and session.exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20140707)


@pytest.fixture
def fisheye() -> ft.Camera:
    """A camera with distortion, skew, xi > 1 (FOV beyond 180 degrees) and a general pose."""
    K = np.array([[310.0, 1.5, 640.0], [0.0, 305.0, 480.0], [0.0, 0.0, 1.0]])
    return ft.Camera(K=K, D=[-0.05, 0.01, 0.001, -0.002], xi=1.3, R=[0.1, -0.2, 0.3], t=[1.0, 2.0, -0.5])
