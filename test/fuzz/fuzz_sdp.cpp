// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The embedded SDP solver on small decoded problems: documented misuse throws
// std::invalid_argument; anything else ends within the iteration cap with a status that is not
// NOT_RUN, an Info without NaN, a finite solution, and SOLVED only within the tolerance.
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "harness.hpp"
#include "sdp/sdp.hpp"

namespace sdp = cv::fisheyetri::sdp;

namespace fisheyetri_fuzz {

namespace {

// Mostly small multiples of 1/8 (problems with structure), a raw double after a 0xff byte.
double value(Bytes& in) {
    const uint8_t b = in.byte();
    if (b == 0xff) return in.real();
    return static_cast<double>(static_cast<int8_t>(b)) / 8.0;
}

sdp::Entry entry(Bytes& in, const sdp::Problem& pb) {
    const int blocks = pb.lpBlock() + (pb.lpSize > 0 ? 1 : 0);
    sdp::Entry e;
    e.block = in.byte() % blocks;
    const int size = e.block < pb.lpBlock() ? pb.psdBlockSizes[e.block] : pb.lpSize;
    e.row = in.byte() % size;
    e.col = e.block < pb.lpBlock() ? in.byte() % size : e.row;
    e.value = value(in);
    return e;
}

void requireFinite(const Eigen::MatrixXd& m, const char* what) {
    if (!m.allFinite()) throw Violation(std::string("sdp: non-finite ") + what);
}

}  // namespace

void fuzzSdp(const uint8_t* data, size_t size) {
    Bytes in(data, size);
    sdp::Problem pb;
    const int numBlocks = in.byte() % 3;
    for (int j = 0; j < numBlocks; ++j) pb.psdBlockSizes.push_back(1 + in.byte() % 4);
    pb.lpSize = in.byte() % 4;
    if (numBlocks == 0 && pb.lpSize == 0) pb.lpSize = 1;
    const int m = 1 + in.byte() % 6;
    const int nc = in.byte() % 8;
    for (int k = 0; k < nc; ++k) pb.C.push_back(entry(in, pb));
    pb.A.resize(m);
    for (int k = 0; k < m; ++k) {
        const int ne = 1 + in.byte() % 6;
        for (int e = 0; e < ne; ++e) pb.A[k].push_back(entry(in, pb));
    }
    pb.b.resize(m);
    for (int k = 0; k < m; ++k) pb.b[k] = value(in);
    sdp::Settings st;
    const uint8_t flags = in.byte();
    st.maxIterations = 1 + in.byte() % 60;
    st.direction = (flags & 1) ? sdp::Direction::NT : sdp::Direction::HKM;
    st.ntFallback = (flags & 2) == 0;
    st.scaling = (flags & 4) == 0;

    sdp::Solution sol;
    sdp::Info info;
    try {
        info = sdp::solve(pb, st, &sol);
    } catch (const std::invalid_argument&) {
        return;  // documented misuse (e.g. a non-finite value, an empty A_k row pattern)
    }
    if (info.status == sdp::NOT_RUN || info.status < sdp::SOLVED || info.status > sdp::NOT_RUN)
        throw Violation("sdp: bad status " + std::to_string(static_cast<int>(info.status)));
    if (info.iterations < 0 || info.iterations > st.maxIterations)
        throw Violation("sdp: " + std::to_string(info.iterations) + " iterations for a cap of " +
                        std::to_string(st.maxIterations));
    for (double x : {info.primalObjective, info.dualObjective, info.primalResidual, info.dualResidual, info.gap,
                     info.solveTime})
        if (std::isnan(x)) throw Violation("sdp: NaN in Info: " + info.report());
    if (info.status == sdp::SOLVED &&
        !(info.gap <= st.tolerance && info.primalResidual <= st.tolerance && info.dualResidual <= st.tolerance))
        throw Violation("sdp: SOLVED outside the tolerance: " + info.report());
    for (const auto& X : sol.X) requireFinite(X, "X");
    for (const auto& Z : sol.Z) requireFinite(Z, "Z");
    requireFinite(sol.y, "y");
    requireFinite(sol.xLp, "xLp");
    requireFinite(sol.zLp, "zLp");
}

}  // namespace fisheyetri_fuzz
