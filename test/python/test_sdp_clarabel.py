# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Cross-check of the embedded SDP solver against Clarabel on random feasible SDPs.

The C++ harness (target ``fisheyetri_sdp_solve_file``) is found through the environment
variable ``FISHEYETRI_SDP_HARNESS``; without it the tests are skipped.

Each problem has a few PSD blocks of sizes 6..40 (sometimes an LP block), random sparse A_k,
b = A(X0) for a random X0 > 0 and C = A^T y0 + Z0 for a random Z0 > 0, so (P) and (D) are both
strictly feasible and their common optimal value is attained. Clarabel solves the dual form
    max b^T y  s.t.  C - sum_k y_k A_k in PSD x R^n_+
with the PSD cone in Clarabel's scaled "svec" convention: the upper triangle taken column by
column, off-diagonal entries multiplied by sqrt(2).
"""

import json
import multiprocessing
import os
import subprocess

import numpy as np
import pytest

clarabel = pytest.importorskip("clarabel")
sparse = pytest.importorskip("scipy.sparse")

NUM_PROBLEMS = 200
SEED = 20261213
REL_TOL = 1e-7
# Clarabel's own stopping tolerance: 1e-10, and 1e-9 for the few problems where it ends
# AlmostSolved at 1e-10 (which ones depends on its version: 0.9-0.10 on one, 0.11 on two of the
# 200). Either is at least 100 times tighter than REL_TOL, the agreement the tests ask for.
CLARABEL_TOL = 1e-10
CLARABEL_RETRY_TOL = 1e-9
MAX_RETRIES = 5


def harness_path():
    path = os.environ.get("FISHEYETRI_SDP_HARNESS")
    if not path:
        pytest.skip("set FISHEYETRI_SDP_HARNESS to the fisheyetri_sdp_solve_file executable "
                    "(built from test/sdp) to run the Clarabel cross-check")
    if not os.access(path, os.X_OK):
        pytest.fail(f"FISHEYETRI_SDP_HARNESS={path} is not an executable file")
    return path


def random_problem(rng):
    """One strictly feasible random SDP as (psd sizes, lp size, C blocks, A list, b)."""
    nblocks = int(rng.integers(1, 4))
    # Sizes 6..40, most of them small (Clarabel's PSD cone costs grow fast with the size).
    sizes = [int(6 + np.floor(35 * rng.random() ** 3)) for _ in range(nblocks)]
    if rng.random() < 0.05:
        sizes[0] = 40
    lp = int(rng.integers(0, 6)) if rng.random() < 0.3 else 0
    total = sum(n * (n + 1) // 2 for n in sizes) + lp
    m = int(min(rng.integers(10, 70), total // 2))
    layout = sizes + ([lp] if lp else [])
    A = []
    for _ in range(m):
        entries = []
        for blk, n in enumerate(layout):
            is_lp = lp and blk == len(sizes)
            for _ in range(int(rng.integers(0 if len(layout) > 1 else 1, 5))):
                r = int(rng.integers(0, n))
                c = r if is_lp else int(rng.integers(0, n))
                entries.append((blk, min(r, c), max(r, c), float(rng.normal())))
        if not entries:
            entries.append((0, 0, 0, 1.0))
        A.append(entries)

    def random_pd(n):
        w = rng.normal(size=(n, n))
        return w @ w.T / n + 0.1 * np.eye(n)

    X0 = [random_pd(n) for n in sizes]
    Z0 = [random_pd(n) for n in sizes]
    x0 = rng.uniform(0.5, 2.0, size=lp)
    z0 = rng.uniform(0.5, 2.0, size=lp)
    y0 = rng.normal(size=m)
    b = np.zeros(m)
    C = [z.copy() for z in Z0]
    clp = z0.copy()
    for k, entries in enumerate(A):
        for blk, r, c, v in entries:
            if blk == len(sizes):
                b[k] += v * x0[r]
                clp[r] += y0[k] * v
            else:
                b[k] += (1.0 if r == c else 2.0) * v * X0[blk][r, c]
                C[blk][r, c] += y0[k] * v
                if r != c:
                    C[blk][c, r] += y0[k] * v
    return sizes, lp, C, clp, A, b


def write_problem(path, problem):
    sizes, lp, C, clp, A, b = problem
    lines = ["fisheyetri-sdp 1", "psd %d %s" % (len(sizes), " ".join(map(str, sizes))),
             "lp %d" % lp, "m %d" % len(b), "b " + " ".join("%.17g" % v for v in b)]
    centries = []
    for blk, Cj in enumerate(C):
        n = Cj.shape[0]
        for r in range(n):
            for c in range(r, n):
                if Cj[r, c] != 0.0:
                    centries.append((blk, r, c, Cj[r, c]))
    for i, v in enumerate(clp):
        if v != 0.0:
            centries.append((len(sizes), i, i, v))
    lines.append("c %d" % len(centries))
    lines += ["%d %d %d %.17g" % e for e in centries]
    for k, entries in enumerate(A):
        lines.append("a %d %d" % (k, len(entries)))
        lines += ["%d %d %d %.17g" % e for e in entries]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def svec_index(n):
    """Map (r, c), r <= c, to the position in Clarabel's column-wise upper-triangle svec."""
    index = {}
    pos = 0
    for c in range(n):
        for r in range(c + 1):
            index[(r, c)] = pos
            pos += 1
    return index


def clarabel_solve(problem, tol=CLARABEL_TOL):
    """Solve the dual form with Clarabel to `tol`; returns (status, b^T y, solve time in seconds)."""
    sizes, lp, C, clp, A, b = problem
    m = len(b)
    offsets, cones, row = [], [], 0
    if lp:
        lp_offset = row
        row += lp
        cones.append(clarabel.NonnegativeConeT(lp))
    for n in sizes:
        offsets.append(row)
        row += n * (n + 1) // 2
        cones.append(clarabel.PSDTriangleConeT(n))
    rows, cols, vals = [], [], []
    h = np.zeros(row)
    s2 = np.sqrt(2.0)
    for blk, n in enumerate(sizes):
        idx = svec_index(n)
        for c in range(n):
            for r in range(c + 1):
                h[offsets[blk] + idx[(r, c)]] = C[blk][r, c] * (1.0 if r == c else s2)
    if lp:
        h[lp_offset:lp_offset + lp] = clp
    for k, entries in enumerate(A):
        acc = {}
        for blk, r, c, v in entries:
            if blk == len(sizes):
                key = lp_offset + r
                scale = 1.0
            else:
                key = offsets[blk] + svec_index(sizes[blk])[(r, c)]
                scale = 1.0 if r == c else s2
            acc[key] = acc.get(key, 0.0) + v * scale
        for key, v in acc.items():
            rows.append(key)
            cols.append(k)
            vals.append(v)
    G = sparse.csc_matrix((vals, (rows, cols)), shape=(row, m))
    P = sparse.csc_matrix((m, m))
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = tol
    settings.tol_gap_rel = tol
    settings.tol_feas = tol
    settings.max_iter = 200
    solver = clarabel.DefaultSolver(P, -b, G, h, cones, settings)
    sol = solver.solve()
    return str(sol.status), -sol.obj_val, sol.solve_time


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    harness = harness_path()
    rng = np.random.default_rng(SEED)
    folder = tmp_path_factory.mktemp("sdp")
    problems, files = [], []
    for i in range(NUM_PROBLEMS):
        problem = random_problem(rng)
        path = str(folder / ("random_%03d.txt" % i))
        write_problem(path, problem)
        problems.append(problem)
        files.append(path)
    out = subprocess.run([harness] + files, capture_output=True, text=True, timeout=600)
    ours = [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    assert len(ours) == NUM_PROBLEMS, out.stderr
    # Clarabel takes most of the time: use both cores.
    with multiprocessing.Pool(2) as pool:
        theirs = pool.map(clarabel_solve, problems, chunksize=4)
    retried = [i for i, r in enumerate(theirs) if r[0] != "Solved"]
    for i in retried:
        theirs[i] = clarabel_solve(problems[i], CLARABEL_RETRY_TOL)
    return problems, ours, theirs, retried


@pytest.mark.parametrize("index", range(NUM_PROBLEMS))
def test_random_feasible_sdp_optimum_matches_clarabel(results, index):
    problems, ours, theirs, _ = results
    mine = ours[index]
    status, value, _ = theirs[index]
    assert status == "Solved", f"Clarabel did not solve problem {index}: {status}"
    # SOLVED_INACCURATE is allowed (a few percent of these random problems stall between 1e-9
    # and 1e-7 in relative gap); the objectives must still agree with Clarabel's to REL_TOL.
    assert mine["status"] in ("SOLVED", "SOLVED_INACCURATE"), mine
    scale = max(1.0, abs(value))
    assert abs(mine["primal_objective"] - value) <= REL_TOL * scale, (mine, value)
    assert abs(mine["dual_objective"] - value) <= REL_TOL * scale, (mine, value)


def test_clarabel_needs_its_looser_tolerance_on_few_problems(results):
    retried = results[3]
    assert len(retried) <= MAX_RETRIES, f"Clarabel ended AlmostSolved at {CLARABEL_TOL} on problems {retried}"


def test_most_random_problems_reach_full_accuracy(results):
    _, ours, _, _ = results
    solved = sum(1 for r in ours if r["status"] == "SOLVED")
    assert solved >= 0.9 * NUM_PROBLEMS, f"only {solved} of {NUM_PROBLEMS} reached SOLVED"


def test_problem_family_covers_the_requested_shapes(results):
    problems = results[0]
    sizes = [n for p in problems for n in p[0]]
    assert min(sizes) == 6 and max(sizes) == 40
    assert any(p[1] > 0 for p in problems)
    assert any(len(p[0]) >= 3 for p in problems)
