# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Whether a call releases the GIL: a Python thread spins while the call runs and records the
longest stretch in which it could not run. A call that holds the GIL stops it for the whole call
(a few switch intervals at the call's edges aside, so a count of its turns is not enough: it
still ran ~50000 times around a 3.6 s GIL-holding sorted()); one that releases it (in chunks,
as triangulatePoints does) stops it only for scheduler slices and the re-acquisitions."""

import sys
import threading
import time

# A call of at least this length is long enough to observe: its stall would be well above the
# scheduler's slices even on a loaded machine.
MIN_SECONDS = 0.2


def spin_during(call):
    """(longest stall, count, seconds): the longest stretch of the call in which a spinning Python
    thread did not run, how often it ran during the call, and the call's length."""
    ticks = [0]
    last_tick = [0.0]
    max_gap = [0.0]
    window = [None]
    done = threading.Event()

    def spin():
        last = time.perf_counter()
        while not done.is_set():
            t = time.perf_counter()
            start = window[0]
            if start is not None and t - max(last, start) > max_gap[0]:
                max_gap[0] = t - max(last, start)
            last = last_tick[0] = t
            ticks[0] += 1

    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    worker = threading.Thread(target=spin)
    worker.start()
    try:
        time.sleep(0.01)
        before = ticks[0]
        window[0] = start = time.perf_counter()
        call()
        end = time.perf_counter()
        after = ticks[0]
        window[0] = None
        gap = max(max_gap[0], end - max(last_tick[0], start))
    finally:
        done.set()
        worker.join()
        sys.setswitchinterval(old)
    return gap, after - before, end - start


def spin_during_long_call(make_call, size, max_size):
    """Grows `size` (make_call(size) returns the call) until one call lasts MIN_SECONDS, then
    returns spin_during's (stall, count, seconds) of that call and the size. Fails, rather than
    skips, when max_size is still too short: the claim would be untested."""
    while True:
        gap, count, elapsed = spin_during(make_call(size))
        if elapsed >= MIN_SECONDS:
            return gap, count, elapsed, size
        assert size < max_size, f"a call on {size} items took {elapsed:.3f} s < {MIN_SECONDS} s: too short to observe"
        size = min(max_size, max(2 * size, int(size * 1.5 * MIN_SECONDS / max(elapsed, 1e-6))))
