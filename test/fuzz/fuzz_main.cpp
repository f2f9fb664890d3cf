// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// libFuzzer entry of one target of targets.def (chosen at compile time by FISHEYETRI_FUZZ_NAME).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <opencv2/core/utility.hpp>

#include "harness.hpp"

namespace {

fisheyetri_fuzz::Harness harness() {
    static fisheyetri_fuzz::Harness h = [] {
        for (size_t i = 0; i < fisheyetri_fuzz::kNumTargets; ++i)
            if (std::strcmp(fisheyetri_fuzz::kTargets[i].name, FISHEYETRI_FUZZ_NAME) == 0)
                return fisheyetri_fuzz::kTargets[i].run;
        std::abort();
    }();
    return h;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    cv::redirectError([](int, const char*, const char*, const char*, int, void*) { return 0; });  // no stderr spam
    cv::setNumThreads(1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        harness()(data, size);
    } catch (const fisheyetri_fuzz::Violation& v) {
        std::fprintf(stderr, "fisheyetri_fuzz %s: contract violation: %s\n", FISHEYETRI_FUZZ_NAME, v.what());
        std::abort();
    }
    return 0;
}
