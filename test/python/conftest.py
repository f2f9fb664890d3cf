# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Shared fixtures of the Python binding tests, and the end-of-run report of which independent
references ran.

The strongest references are optional packages or a built harness (Clarabel and scipy, the cv2
contrib module, mypy, pycolmap), and a test whose reference is missing skips. So that a plain ``pytest``
run cannot drop them silently, the run ends with one line per reference: how many of its tests
passed, failed or skipped (with the first skip reason). With FISHEYETRI_REQUIRE_REFERENCES=1 the
run fails unless every reference's tests ran.
"""

import os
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

# (reference, predicate on a test's node id); the node id names the file and the test.
REFERENCES = (
    ("Clarabel cross-check of the embedded SDP solver", lambda nodeid: "test_sdp_clarabel.py" in nodeid),
    ("cv2.omnidir / cv2.FileStorage parity", lambda nodeid: "cv2" in nodeid),
    ("mypy stubs and stubtest", lambda nodeid: "test_stub" in nodeid),
    ("pycolmap (COLMAP's cameras.txt and projections)", lambda nodeid: "pycolmap" in nodeid),
)

_outcomes = {name: Counter() for name, _ in REFERENCES}
_skip_reasons = {}


def _reference_of(nodeid):
    for name, matches in REFERENCES:
        if matches(nodeid):
            return name
    return None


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
    return [name for name, _ in REFERENCES if _outcomes[name]["skipped"] or not _outcomes[name]["passed"]]


def pytest_terminal_summary(terminalreporter):
    terminalreporter.section("independent references")
    for name, _ in REFERENCES:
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
