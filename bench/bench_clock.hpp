// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The clock of the benchmarks: this thread's CPU time (the machine may be shared, and the time
// other processes are scheduled in is not ours), and a per-call timer built on it.
#ifndef FISHEYETRI_BENCH_CLOCK_HPP
#define FISHEYETRI_BENCH_CLOCK_HPP

#include <ctime>

/** CPU seconds used so far by the calling thread (CLOCK_THREAD_CPUTIME_ID). */
inline double cpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/** CPU seconds per call of body(i) over i = 0..count-1, the sweep repeated until minSeconds have
 * passed (at least once). */
template <class F>
double cpuSecondsPerCall(int count, double minSeconds, F body) {
    long calls = 0;
    const double t0 = cpuSeconds();
    double elapsed = 0.0;
    do {
        for (int i = 0; i < count; ++i) body(i);
        calls += count;
        elapsed = cpuSeconds() - t0;
    } while (elapsed < minSeconds);
    return elapsed / calls;
}

#endif
