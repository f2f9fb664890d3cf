# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Check that retriangulate_model gives, bit for bit, the results of a reference version of it (the
function as it is at a git revision, by default main before its batch CPU work, 80c368c).

Two modes, both exit 1 on any difference:
- models: for each COLMAP model folder given, retriangulate_model and the reference's, with several
  settings (repeated_images best / first, the three inlier rules, maxAngularError 2 and 0 degrees,
  a minimum triangulation angle, export_certificates), every field of the result compared
  byte for byte (the arrays' dtype, shape and bytes; the certificates by pickle), except the timings
  seconds_triangulate, seconds_repeated and the record column solver_solve_time (of which only
  which points have one, > 0, is compared);
- --tests: the retriangulation tests (test/python/test_retriangulate*.py) run with every
  retriangulate_model call of theirs (the CLI's included) compared with the reference's on the same
  arguments, so that each synthetic model those tests build is checked too.

    build/venv/bin/python bench/python/retriangulate_same.py /work/models/softmurata+BundleAdjustment \
        /work/models/upupupupupupupupup+splatam --tests
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import os
import pickle
import shlex
import subprocess
import sys
import tempfile
from typing import Any, Dict, List

import numpy as np

import fisheyetri as ft
from fisheyetri import colmap_model as cm
from fisheyetri import retriangulate as rt

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TIMINGS = ("seconds_triangulate", "seconds_repeated")
TIMED_COLUMNS = ("solver_solve_time",)  # the SDP's solve time (seconds): the clock, not the result


def load_reference(rev: str):
    """The module python/fisheyetri/retriangulate.py at git revision `rev`, as fisheyetri._retriangulate_reference
    (its relative imports resolve to today's package)."""
    src = subprocess.run(["git", "-C", ROOT, "show", f"{rev}:python/fisheyetri/retriangulate.py"], check=True,
                         capture_output=True, text=True).stdout
    path = os.path.join(tempfile.mkdtemp(prefix="rt_reference_"), "retriangulate_reference.py")
    with open(path, "w") as f:
        f.write(src)
    spec = importlib.util.spec_from_file_location("fisheyetri._retriangulate_reference", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.dtype == b.dtype and a.shape == b.shape and np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes()
    if isinstance(a, float) and isinstance(b, float):
        return np.float64(a).tobytes() == np.float64(b).tobytes()
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if a is None or b is None:
        return a is b
    if isinstance(a, (int, str, bool)):
        return type(a) is type(b) and a == b
    return pickle.dumps(a) == pickle.dumps(b)  # a Certificate


def differences(new: Any, ref: Any) -> List[str]:
    """The fields of two RetriangulationResults that differ (timings aside); 'columns[c]' for a record column."""
    out = []
    for f in dataclasses.fields(ref):
        if f.name in TIMINGS:
            continue
        a, b = getattr(new, f.name), getattr(ref, f.name)
        if f.name == "columns" and isinstance(a, dict) and isinstance(b, dict):
            out += [f"columns[{c}]" for c in sorted(set(a) | set(b))
                    if c not in TIMED_COLUMNS and (c not in a or c not in b or not _same(a[c], b[c]))]
            if any(c in a and c in b and (np.asarray(a[c]) > 0).tolist() != (np.asarray(b[c]) > 0).tolist() for c in TIMED_COLUMNS):
                out.append("which points have an SDP solve time")
        elif not _same(a, b):
            out.append(f.name)
    return out


SETTINGS: List[Dict[str, Any]] = [
    {},
    {"repeated_images": "first"},
    {"inlier_rule": int(ft.INLIERS_AT_POINT)},
    {"inlier_rule": int(ft.INLIERS_MAX_CONSENSUS)},
    {"max_angular_error_deg": 0.0},
    {"min_triangulation_angle_deg": 2.0},
    {"export_certificates": True},
]


def check_models(ref, dirs: List[str], method: int) -> int:
    bad = 0
    for d in dirs:
        model = cm.read_model(d)
        for s in SETTINGS:
            diff = differences(rt.retriangulate_model(model, method, **s), ref.retriangulate_model(model, method, **s))
            bad += bool(diff)
            print(f"{os.path.basename(d.rstrip('/'))} {s or 'defaults'}: " + ("same" if not diff else "DIFFERENT: " + ", ".join(diff)))
    return bad


def check_tests(ref, pytest_args: List[str]) -> int:
    """The retriangulation tests, each retriangulate_model call compared with the reference's."""
    import pytest

    calls, bad = [0], []
    current = rt.retriangulate_model
    real_solve = ft.triangulateObservations

    def compared(model, method, *args, **kwargs):
        new = current(model, method, *args, **kwargs)
        # The reference without the caller's progress callback and on the real solve (a test may
        # record the solve's calls: the reference's must not count).
        kw = dict(kwargs, progress=None) if "progress" in kwargs else kwargs
        a = list(args)
        if len(a) >= 3:
            a[2] = None
        patched, ft.triangulateObservations = ft.triangulateObservations, real_solve
        try:
            old = ref.retriangulate_model(model, method, *a, **kw)
        finally:
            ft.triangulateObservations = patched
        calls[0] += 1
        diff = differences(new, old)
        if diff:
            bad.append(diff)
            print(f"\nDIFFERENT from the reference: {', '.join(diff)}")
        return new

    rt.retriangulate_model = compared
    try:
        code = pytest.main(["-q", "-p", "no:cacheprovider", os.path.join(ROOT, "test/python/test_retriangulate.py"),
                            os.path.join(ROOT, "test/python/test_retriangulate_certificates.py")] + pytest_args)
    finally:
        rt.retriangulate_model = current
    print(f"tests: {calls[0]} retriangulate_model calls compared, {len(bad)} different; pytest exit {int(code)}")
    return len(bad) + (int(code) != 0) + (calls[0] == 0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="*", help="COLMAP model folders")
    ap.add_argument("--reference", default="80c368c", help="git revision of the reference retriangulate.py")
    ap.add_argument("--method", default="AUTO", help="METHOD_* name (default AUTO)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--tests", action="store_true", help="also run the retriangulation tests, every call compared")
    ap.add_argument("--pytest-args", default="", help="more pytest arguments, one string (e.g. '-k repeated')")
    a = ap.parse_args()
    ref = load_reference(a.reference)
    ft.setNumThreads(a.threads)
    bad = check_models(ref, a.models, int(getattr(ft, "METHOD_" + a.method.upper())))
    if a.tests:
        bad += check_tests(ref, shlex.split(a.pytest_args))
    print("all the same" if not bad else f"{bad} difference(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
