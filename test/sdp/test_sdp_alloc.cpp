// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Heap allocations per solve after the workspace is sized must be zero. Eigen allocates with
// std::malloc and operator new ends in malloc too, so the glibc malloc family is interposed here
// (forwarding to __libc_*) and counted; hence a test program of its own.
#include "sdp_test_problems.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <functional>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> gAllocations{0};
// While counting, FISHEYETRI_SDP_ALLOC_TRAP=1 aborts at the first allocation (run under gdb to
// see who allocates).
std::atomic<bool> gTrap{false};
inline void count() {
    ++gAllocations;
    if (gTrap.load()) __builtin_trap();
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
    count();
    return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t n) {
    count();
    return __libc_calloc(a, n);
}
void* realloc(void* p, std::size_t n) {
    count();
    return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
    count();
    return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
    count();
    return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
    count();
    *out = __libc_memalign(a, n);
    return *out ? 0 : 12;
}
void free(void* p) { __libc_free(p); }
}

namespace {

using namespace sdptest;

long allocationsDuring(const std::function<void()>& f) {
    static const bool trap = std::getenv("FISHEYETRI_SDP_ALLOC_TRAP") != nullptr;
    const long before = gAllocations.load();
    gTrap = trap;
    f();
    gTrap = false;
    return gAllocations.load() - before;
}

TEST(SdpWorkspace, HundredSameShapedSolvesAllocateNothing) {
    PlantedSpec spec = strictSpec({9, 6}, 25, 1);
    spec.lpSize = 4;
    spec.lpPositiveX = 2;
    spec.lpPositiveZ = 2;
    // One structure and one set of A values; b and C differ (new planted pair per seed).
    std::vector<sdp::Problem> problems;
    problems.push_back(planted(spec).problem);
    for (unsigned seed = 2; seed <= 100; ++seed) {
        spec.seed = seed;
        problems.push_back(planted(spec, &problems[0].A).problem);
    }
    sdp::Workspace ws;
    sdp::Solution sol;
    sdp::Settings st;
    sdp::solve(problems[0], st, ws, &sol);  // sizes the workspace and the solution
    int solved = 0;
    const long n = allocationsDuring([&] {
        for (const sdp::Problem& pb : problems)
            solved += sdp::solve(pb, st, ws, &sol).status == sdp::SOLVED ? 1 : 0;
    });
    EXPECT_EQ(n, 0) << "heap allocations in 100 solves";
    EXPECT_EQ(solved, 100);
}

TEST(SdpWorkspace, NtDirectionAllocatesNothingEither) {
    const Planted p = planted(strictSpec({12, 5}, 30, 3));
    sdp::Workspace ws;
    sdp::Solution sol;
    sdp::Settings st;
    st.direction = sdp::Direction::NT;
    sdp::solve(p.problem, st, ws, &sol);
    const long n = allocationsDuring([&] { sdp::solve(p.problem, st, ws, &sol); });
    EXPECT_EQ(n, 0);
}

TEST(SdpWorkspace, FirstSolveWithoutWorkspaceDoesAllocate) {
    // Guards the counter itself: an unsized workspace must allocate.
    const Planted p = planted(strictSpec({6}, 8, 2));
    sdp::Workspace ws;
    const long n = allocationsDuring([&] { sdp::solve(p.problem, sdp::Settings(), ws, nullptr); });
    EXPECT_GT(n, 0);
}

}  // namespace
