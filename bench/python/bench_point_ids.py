# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""fisheyetri.io._integer_ids (the PLY writer's point ids) against the per-id loop it replaced, in one
run (prints figures; not a test): CPU ms for N ids as decimal str (the observation readers' labels),
as an int64 array, and as str whose last one is not an id.

Usage: python bench/python/bench_point_ids.py [N ...]   (default 10000 1000000)
"""

from __future__ import annotations

import sys
import time

import numpy as np

from fisheyetri import io as ftio


def per_id_loop(point_ids):
    """The previous _integer_ids: int(str(p)) for each id in a list comprehension."""
    if point_ids is None or len(point_ids) == 0:
        return None
    try:
        ids = np.array([int(str(p)) for p in point_ids], dtype=np.int64)
    except (ValueError, OverflowError):
        return None
    if ids.min() < -(2**31) or ids.max() >= 2**31:
        return None
    return ids


def cpu_ms(f, arg):
    t0 = time.process_time()
    r = f(arg)
    return 1e3 * (time.process_time() - t0), r


def main() -> None:
    sizes = [int(a) for a in sys.argv[1:]] or [10_000, 1_000_000]
    print(f"{'N':>9} {'ids':24s} {'loop ms':>9} {'now ms':>9} {'ratio':>7}")
    for n in sizes:
        for kind, ids in [("decimal str", [str(i) for i in range(n)]), ("int64 array", np.arange(n)),
                          ("str, last not an id", [str(i) for i in range(n - 1)] + ["x"])]:
            t_loop, a = cpu_ms(per_id_loop, ids)
            t_now, b = cpu_ms(ftio._integer_ids, ids)
            assert (a is None and b is None) or np.array_equal(a, b)
            print(f"{n:>9} {kind:24s} {t_loop:9.1f} {t_now:9.1f} {t_loop / max(t_now, 1e-6):6.1f}x")


if __name__ == "__main__":
    main()
