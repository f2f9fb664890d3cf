// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate soundness against the independent reference (independent_reference.hpp): no point
// METHOD_AUTO certifies is beaten by it, and no finite lower bound lies above what it found.
// FISHEYETRI_SOUNDNESS_SCENES and FISHEYETRI_SOUNDNESS_FIRST (environment) select the scenes of
// the stratified sequence (default 0..799, the CI sample); scripts/soundness_run.sh runs 10^5
// and records the result in doc/soundness_record.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "independent_reference.hpp"
#include "opencv2/fisheyetri.hpp"
#include "soundness_scenes.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::ReferenceCriterion;
using fisheyetri_test::ReferenceMinimum;
using fisheyetri_test::SceneDistribution;
using fisheyetri_test::SoundnessScene;

namespace {

Eigen::Vector3d eigen(const cv::Vec3d& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

int envInt(const char* name, int fallback) {
    const char* e = std::getenv(name);
    return e ? std::max(0, std::atoi(e)) : fallback;
}

/** Scene k of the stratified sequence: its stratum, weighted to where false certificates were
 * found (of every 8 scenes: 2 base, 3 far and low parallax, 2 with outlier views, 1 with many
 * views), drawn with seed k (a base scene k is scene k of the base distribution). */
const SceneDistribution& stratumOf(int k, int* index) {
    static const std::vector<SceneDistribution> strata = fisheyetri_test::soundnessStrata();
    static const int table[8] = {0, 1, 1, 1, 2, 2, 3, 0};
    *index = table[k % 8];
    return strata[*index];
}

/** The comparison of one scene. Certified means f - f_lower <= certRelTol f (1e-5) with f_lower a
 * valid bound: a feasible point lower by more than that (twice, plus round-off of the two
 * evaluations of f) contradicts it. A finite lower bound must not exceed the reference's minimum
 * by more than 1e-9 f plus twice the two objectives' disagreement at the library's point (the
 * lens model's round-off in the bearings the library lifts from the pixels, against the
 * generator's: below 1e-10 f in the CI sample, up to 8.1e-9 f (scene 29154) in the first 10^5
 * run, far points with tiny residuals). */
struct Verdict {
    bool certified = false, falseCertificate = false, boundAbove = false, referenceAtOptimum = false,
         referenceLower = false;
    double disagreement = 0.0;  //!< |f_reference(point) - result.residual| / max(f, 1e-300)
};

Verdict judge(const ft::TriangulationResult& r, const ReferenceCriterion& crit, const ReferenceMinimum& ref) {
    Verdict v;
    const double f = crit.value(eigen(r.point));
    v.disagreement = std::abs(f - r.residual) / std::max(f, 1e-300);
    const double tol = (2e-5 + 2.0 * v.disagreement) * f + 1e-13;
    v.certified = r.exact;
    v.referenceLower = ref.value < f - tol;
    if (r.exact) {
        v.falseCertificate = v.referenceLower || !crit.feasible(eigen(r.point));
        v.referenceAtOptimum = ref.value <= f + tol;
    }
    if (std::isfinite(r.residualLowerBound))
        v.boundAbove = r.residualLowerBound > ref.value + (1e-9 + 2.0 * v.disagreement) * ref.value + 1e-15;
    return v;
}

struct Tally {
    int scenes = 0, certified = 0, falseCertificates = 0, boundsAbove = 0, referenceAtOptimum = 0, referenceLower = 0;
    double worstDisagreement = 0.0;
    void add(const Verdict& v) {
        ++scenes;
        certified += v.certified;
        falseCertificates += v.falseCertificate;
        boundsAbove += v.boundAbove;
        referenceAtOptimum += v.referenceAtOptimum;
        referenceLower += v.referenceLower;
        worstDisagreement = std::max(worstDisagreement, v.disagreement);
    }
    void print(const char* name) const {
        std::printf("[ soundness ] %-18s %6d scenes, %6d certified, %d false certificates, %d bounds above the "
                    "reference, reference at the certified optimum on %d, below the (uncertified) point on %d, "
                    "worst |f_ref - f| / f %.1e\n",
                    name, scenes, certified, falseCertificates, boundsAbove, referenceAtOptimum, referenceLower,
                    worstDisagreement);
        // One machine-readable line per stratum (scripts/soundness_run.sh sums them).
        std::string key(name);
        std::replace(key.begin(), key.end(), ' ', '_');
        std::replace(key.begin(), key.end(), ',', '_');
        std::printf("[ soundness-record ] %s %d %d %d %d %d %d %.3g\n", key.c_str(), scenes, certified, falseCertificates,
                    boundsAbove, referenceAtOptimum, referenceLower, worstDisagreement);
    }
};

/** Runs the scene and the reference; reports a contradiction with its scene number. */
Verdict checkScene(int k, const SoundnessScene& s, const char* stratum) {
    const ft::TriangulationResult r = ft::triangulate(s.cameras, s.pixels);
    const ReferenceCriterion crit(s.centers, s.bearings);
    fisheyetri_test::ReferenceSearch search;
    search.seed = static_cast<uint64_t>(k) + 1;
    const ReferenceMinimum ref = fisheyetri_test::referenceMinimum(crit, search);
    const Verdict v = judge(r, crit, ref);
    EXPECT_FALSE(v.falseCertificate) << "scene " << k << " (" << stratum << ", n = " << s.cameras.size()
                                     << "): certified f = " << r.residual << " (by " << r.certifiedBy
                                     << ") but the independent reference found f = " << ref.value;
    EXPECT_FALSE(v.boundAbove) << "scene " << k << " (" << stratum << "): lower bound " << r.residualLowerBound
                               << " above the independent reference's f = " << ref.value;
    // The two objectives agree (a larger disagreement would be a bug in the lifting or in f).
    EXPECT_LE(std::abs(crit.value(eigen(r.point)) - r.residual), 1e-7 * r.residual + 1e-18)
        << "scene " << k << ": the library's f and the reference's f disagree";
    return v;
}

}  // namespace

TEST(Soundness, NoCertifiedPointIsBeatenByTheIndependentReference) {
    const int first = envInt("FISHEYETRI_SOUNDNESS_FIRST", 0), count = std::max(1, envInt("FISHEYETRI_SOUNDNESS_SCENES", 800));
    const auto start = std::chrono::steady_clock::now();
    std::vector<Tally> strata(fisheyetri_test::soundnessStrata().size());
    Tally all;
    for (int k = first; k < first + count; ++k) {
        int index = 0;
        const SceneDistribution& d = stratumOf(k, &index);
        SoundnessScene s;
        if (!fisheyetri_test::makeSoundnessScene(static_cast<uint64_t>(k), d, &s)) continue;
        const Verdict v = checkScene(k, s, d.name);
        strata[index].add(v);
        all.add(v);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ soundness ] scenes %d..%d of the stratified sequence, %.1f s\n", first, first + count - 1, seconds);
    for (size_t i = 0; i < strata.size(); ++i) strata[i].print(fisheyetri_test::soundnessStrata()[i].name);
    all.print("all");
    // The reference is not vacuous: it reaches the certified optimum (to the certificate's
    // tolerance) on nearly every certified scene, and most scenes are certified.
    EXPECT_GE(all.referenceAtOptimum, 0.99 * all.certified);
    EXPECT_GT(all.certified, all.scenes / 2);
}

// Forward motion (issue 28): many views along a nearly or exactly straight path, little
// parallax; the inverse-depth certificate proves most of these. A stratum of its own, so that the
// stratified sequence above (and its scene numbers) is unchanged.
TEST(Soundness, ForwardMotionHasNoFalseCertificate) {
    const int count = std::max(1, envInt("FISHEYETRI_SOUNDNESS_FORWARD_SCENES", 60));
    Tally tally;
    for (int k = 0; k < count; ++k) {
        SoundnessScene s;
        if (!fisheyetri_test::makeForwardSoundnessScene(static_cast<uint64_t>(k), &s)) continue;
        const Verdict v = checkScene(k, s, "forward motion");
        tally.add(v);
    }
    tally.print("forward motion");
    EXPECT_GE(tally.scenes, count / 2);
    EXPECT_GE(tally.referenceAtOptimum, 0.99 * tally.certified);
    EXPECT_GT(tally.certified, tally.scenes * 9 / 10);
}

// The scenes of the long runs that were falsely certified before the safe-bound fix (n = 3, the
// point ~2.5e4 rig radii away): the independent reference finds a point below the library's there
// (so it would have caught them), and they are not certified now.
TEST(Soundness, TheIndependentReferenceBeatsThePointsOnceFalselyCertified) {
    const SceneDistribution base;
    for (int k : {8352, 11669}) {
        SoundnessScene s;
        ASSERT_TRUE(fisheyetri_test::makeSoundnessScene(static_cast<uint64_t>(k), base, &s));
        ASSERT_EQ(3u, s.cameras.size());
        const ft::TriangulationResult r = ft::triangulate(s.cameras, s.pixels);
        const ReferenceCriterion crit(s.centers, s.bearings);
        const ReferenceMinimum ref = fisheyetri_test::referenceMinimum(crit);
        const double f = crit.value(eigen(r.point));
        EXPECT_LT(ref.value, f * (1.0 - 2e-5)) << "scene " << k;
        checkScene(k, s, base.name);
        EXPECT_FALSE(r.exact) << "scene " << k;
    }
}

// A measurement, not a test (run it by name): the certified share of METHOD_AUTO (no consensus:
// maxAngularError 0, the default) and of METHOD_SDP on scenes with outlier views, per view count:
// the soundness generator's outlier stratum with n fixed and two outlier draws (so one or two
// outlier views, off by up to 60 degrees). doc/proofs.md gives the figures before and after the
// distance bounds of a centre close to the point (moment_relaxation.hpp, distanceBounds()).
//   build/test/fisheyetri_test --gtest_also_run_disabled_tests --gtest_filter='Soundness.DISABLED_CertifiedShareWithOutlierViews'
TEST(Soundness, DISABLED_CertifiedShareWithOutlierViews) {
    const int perCell = 200;
    for (int n : {3, 4, 5, 6, 8}) {
        fisheyetri_test::SceneDistribution d = fisheyetri_test::soundnessStrata()[2];
        d.nLo = d.nHi = n;
        int scenes = 0, autoCertified = 0, autoBySdp = 0, sdpCertified = 0;
        for (uint64_t k = 0; scenes < perCell && k < 10u * perCell; ++k) {
            fisheyetri_test::SoundnessScene s;
            if (!fisheyetri_test::makeSoundnessScene(k, d, &s)) continue;
            ++scenes;
            ft::TriangulationParams automatic, sdpOnly;
            sdpOnly.method = ft::METHOD_SDP;
            const ft::TriangulationResult a = ft::triangulate(s.cameras, s.pixels, automatic);
            const ft::TriangulationResult b = ft::triangulate(s.cameras, s.pixels, sdpOnly);
            autoCertified += a.exact;
            autoBySdp += a.exact && a.certifiedBy == 3;
            sdpCertified += b.exact;
        }
        std::printf("[ outlier views ] n %d: %d scenes, METHOD_AUTO certified %d (%.1f%%, %d by the SDP step), "
                    "METHOD_SDP certified %d (%.1f%%)\n",
                    n, scenes, autoCertified, 100.0 * autoCertified / scenes, autoBySdp, sdpCertified,
                    100.0 * sdpCertified / scenes);
    }
}
