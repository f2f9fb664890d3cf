// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Settings validation, misuse errors, workspace reuse and the report line.
#include "sdp_test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

using namespace sdptest;

std::string thrownMessage(const sdp::Problem& pb, const sdp::Settings& st = sdp::Settings()) {
    try {
        sdp::solve(pb, st, nullptr);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(SdpSettings, DefaultsAreValidAndDocumentedValues) {
    sdp::Settings st;
    std::string why = "unchanged";
    EXPECT_TRUE(st.isValid(&why));
    EXPECT_TRUE(why.empty());
    EXPECT_EQ(st.maxIterations, 100);
    EXPECT_EQ(st.tolerance, 1e-9);
    EXPECT_EQ(st.inaccurateTolerance, 1e-6);
    EXPECT_EQ(st.direction, sdp::Direction::HKM);
}

TEST(SdpSettings, InvalidFieldsAreRejectedWithTheFieldName) {
    struct Case {
        void (*mutate)(sdp::Settings&);
        const char* field;
    };
    const Case cases[] = {
        {[](sdp::Settings& s) { s.maxIterations = 0; }, "maxIterations"},
        {[](sdp::Settings& s) { s.tolerance = 0.0; }, "tolerance"},
        {[](sdp::Settings& s) { s.tolerance = std::nan(""); }, "tolerance"},
        {[](sdp::Settings& s) { s.inaccurateTolerance = 1e-12; }, "inaccurateTolerance"},
        {[](sdp::Settings& s) { s.infeasibilityTolerance = -1.0; }, "infeasibilityTolerance"},
        {[](sdp::Settings& s) { s.stepFraction = 1.0; }, "stepFraction"},
        {[](sdp::Settings& s) { s.centeringExponent = 0.5; }, "centeringExponent"},
        {[](sdp::Settings& s) { s.schurRegularization = 1.0; }, "schurRegularization"},
        {[](sdp::Settings& s) { s.minStep = 0.0; }, "minStep"},
    };
    for (const Case& c : cases) {
        sdp::Settings st;
        c.mutate(st);
        std::string why;
        EXPECT_FALSE(st.isValid(&why)) << c.field;
        EXPECT_NE(why.find(c.field), std::string::npos) << why;
        EXPECT_FALSE(st.isValid(nullptr));
        const std::string msg = thrownMessage(maxCut(3, cycleEdges(3)), st);
        EXPECT_NE(msg.find(c.field), std::string::npos) << msg;
    }
}

TEST(SdpSolver, BadInputThrowsWithActionableMessage) {
    const sdp::Problem good = maxCut(4, cycleEdges(4));
    struct Case {
        void (*mutate)(sdp::Problem&);
        const char* expect;
    };
    const Case cases[] = {
        {[](sdp::Problem& p) { p.b.resize(2); }, "b has size 2"},
        {[](sdp::Problem& p) { p.A.clear(); p.b.resize(0); }, "no constraints"},
        {[](sdp::Problem& p) { p.psdBlockSizes = {0}; }, "psdBlockSizes[0] = 0"},
        {[](sdp::Problem& p) { p.lpSize = -1; }, "lpSize = -1"},
        {[](sdp::Problem& p) { p.A[1][0].row = 7; }, "A[1] entry 0 at (7, 1) is outside block 0"},
        {[](sdp::Problem& p) { p.A[2][0].block = 3; }, "A[2] entry 0 has block 3"},
        {[](sdp::Problem& p) { p.C[0].value = std::numeric_limits<double>::infinity(); },
         "C entry 0 has a non-finite value"},
        {[](sdp::Problem& p) { p.b[3] = std::nan(""); }, "b[3] is not finite"},
        {[](sdp::Problem& p) {
             p.lpSize = 2;
             p.A[0].push_back({1, 0, 1, 1.0});
         },
         "off the diagonal of the LP block"},
    };
    for (const Case& c : cases) {
        sdp::Problem pb = good;
        c.mutate(pb);
        const std::string msg = thrownMessage(pb);
        EXPECT_NE(msg.find(c.expect), std::string::npos) << "got: '" << msg << "'";
    }
}

TEST(SdpSolver, WorkspaceReuseGivesIdenticalResults) {
    sdp::Workspace shared;
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const Planted p = planted(strictSpec({7, 5}, 20, seed));
        sdp::Solution a, b;
        const sdp::Info ia = sdp::solve(p.problem, sdp::Settings(), shared, &a);
        const sdp::Info ib = sdp::solve(p.problem, sdp::Settings(), &b);  // fresh workspace
        EXPECT_EQ(ia.status, ib.status);
        EXPECT_EQ(ia.iterations, ib.iterations);
        EXPECT_EQ(ia.primalObjective, ib.primalObjective);
        EXPECT_EQ(ia.dualObjective, ib.dualObjective);
        EXPECT_EQ(a.y, b.y);
        EXPECT_EQ(a.X[0], b.X[0]);
        EXPECT_EQ(a.Z[1], b.Z[1]);
    }
}

TEST(SdpSolver, WorkspaceFollowsAChangeOfStructure) {
    sdp::Workspace ws;
    ws.setup(maxCut(5, cycleEdges(5)));
    EXPECT_TRUE(ws.isSetUp());
    EXPECT_TRUE(ws.matches(maxCut(5, cycleEdges(5))));
    EXPECT_FALSE(ws.matches(maxCut(3, cycleEdges(3))));
    const sdp::Info info = sdp::solve(maxCut(3, cycleEdges(3)), sdp::Settings(), ws, nullptr);
    EXPECT_EQ(info.status, sdp::SOLVED);
    EXPECT_NEAR(info.primalObjective, -2.25, 1e-7);
    EXPECT_TRUE(ws.matches(maxCut(3, cycleEdges(3))));
}

TEST(SdpSolver, ScalingOffGivesTheSameOptimum) {
    const Planted p = planted(strictSpec({6, 6}, 15, 11));
    sdp::Settings st;
    st.scaling = false;
    const sdp::Info info = sdp::solve(p.problem, st, nullptr);
    ASSERT_EQ(info.status, sdp::SOLVED) << info.report();
    EXPECT_NEAR(info.primalObjective, p.optimum, 1e-7 * (1 + std::abs(p.optimum)));
}

TEST(SdpSolver, BadlyScaledDataIsSolvedThroughScaling) {
    Planted p = planted(strictSpec({6, 4}, 12, 4));
    for (auto& Ak : p.problem.A)
        for (auto& e : Ak) e.value *= 1e4;
    p.problem.b *= 1e4 * 1e3;  // X scaled by 1e3
    for (auto& e : p.problem.C) e.value *= 1e-2;
    const sdp::Info info = sdp::solve(p.problem, sdp::Settings(), nullptr);
    ASSERT_EQ(info.status, sdp::SOLVED) << info.report();
    const double expected = p.optimum * 1e3 * 1e-2;
    EXPECT_NEAR(info.primalObjective, expected, 1e-7 * (1 + std::abs(expected)));
}

TEST(SdpInfo, ReportAndStatusNamesAreReadable) {
    EXPECT_STREQ(sdp::toString(sdp::SOLVED), "SOLVED");
    EXPECT_STREQ(sdp::toString(sdp::SOLVED_INACCURATE), "SOLVED_INACCURATE");
    EXPECT_STREQ(sdp::toString(sdp::PRIMAL_INFEASIBLE), "PRIMAL_INFEASIBLE");
    EXPECT_STREQ(sdp::toString(sdp::DUAL_INFEASIBLE), "DUAL_INFEASIBLE");
    EXPECT_STREQ(sdp::toString(sdp::MAX_ITERATIONS), "MAX_ITERATIONS");
    EXPECT_STREQ(sdp::toString(sdp::NUMERICAL_ERROR), "NUMERICAL_ERROR");
    EXPECT_STREQ(sdp::toString(sdp::NOT_RUN), "NOT_RUN");
    const sdp::Info info = sdp::solve(maxCut(5, cycleEdges(5)), sdp::Settings(), nullptr);
    const std::string line = info.report();
    EXPECT_EQ(line.rfind("SOLVED in ", 0), 0u) << line;
    EXPECT_EQ(line.find('\n'), std::string::npos);
    EXPECT_EQ(sdp::Info().status, sdp::NOT_RUN);
}

}  // namespace
