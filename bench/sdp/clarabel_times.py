# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Solve SDP text files (test/sdp/sdp_text_format.hpp) with Clarabel; print one JSON line each.

Usage: python clarabel_times.py [--repeat N] FILE...

The dual form  max b^T y  s.t.  C - sum_k y_k A_k in PSD x R^n_+  is given to Clarabel with the
PSD cone in its scaled svec convention (upper triangle column by column, off-diagonal entries
times sqrt(2)). Clarabel runs with its default settings; "solve_time" is Clarabel's own reported
solve time (median over the repeats), which excludes Python-side problem construction;
"cpu_time" is the process CPU time of the solve() call (median), which does not count the time
slices of other processes on a shared machine.
"""

import json
import statistics
import time
import sys

import numpy as np
import scipy.sparse as sparse
import clarabel


def read_problem(path):
    tok = open(path).read().split()
    pos = 0

    def take():
        nonlocal pos
        pos += 1
        return tok[pos - 1]

    assert take() == "fisheyetri-sdp" and take() == "1"
    assert take() == "psd"
    sizes = [int(take()) for _ in range(int(take()))]
    assert take() == "lp"
    lp = int(take())
    assert take() == "m"
    m = int(take())
    assert take() == "b"
    b = np.array([float(take()) for _ in range(m)])

    def entries():
        return [(int(take()), int(take()), int(take()), float(take())) for _ in range(int(take()))]

    assert take() == "c"
    C = entries()
    A = []
    for k in range(m):
        assert take() == "a" and int(take()) == k
        A.append(entries())
    return sizes, lp, C, A, b


def build(sizes, lp, C, A, b):
    """Clarabel data (P, q, G, h, cones) of the dual form."""
    offsets, cones, row = [], [], 0
    lp_offset = 0
    if lp:
        row += lp
        cones.append(clarabel.NonnegativeConeT(lp))
    for n in sizes:
        offsets.append(row)
        row += n * (n + 1) // 2
        cones.append(clarabel.PSDTriangleConeT(n))
    s2 = np.sqrt(2.0)

    def position(blk, r, c):
        if blk == len(sizes):
            return lp_offset + r, 1.0
        r, c = min(r, c), max(r, c)
        return offsets[blk] + c * (c + 1) // 2 + r, (1.0 if r == c else s2)

    h = np.zeros(row)
    for blk, r, c, v in C:
        p, s = position(blk, r, c)
        h[p] += v * s
    rows, cols, vals = [], [], []
    for k, entries in enumerate(A):
        for blk, r, c, v in entries:
            p, s = position(blk, r, c)
            rows.append(p)
            cols.append(k)
            vals.append(v * s)
    m = len(b)
    G = sparse.csc_matrix((vals, (rows, cols)), shape=(row, m))
    G.sum_duplicates()
    return sparse.csc_matrix((m, m)), -b, G, h, cones


def main(argv):
    repeat = 1
    files = []
    i = 0
    while i < len(argv):
        if argv[i] == "--repeat":
            repeat = int(argv[i + 1])
            i += 2
        else:
            files.append(argv[i])
            i += 1
    for path in files:
        P, q, G, h, cones = build(*read_problem(path))
        times, cpu = [], []
        for _ in range(repeat):
            settings = clarabel.DefaultSettings()
            settings.verbose = False
            solver = clarabel.DefaultSolver(P, q, G, h, cones, settings)
            t0 = time.process_time()
            sol = solver.solve()
            cpu.append(time.process_time() - t0)
            times.append(sol.solve_time)
        print(json.dumps({"file": path, "status": str(sol.status), "dual_objective": -sol.obj_val,
                          "iterations": sol.iterations, "solve_time": statistics.median(times),
                          "cpu_time": statistics.median(cpu)}),
              flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
