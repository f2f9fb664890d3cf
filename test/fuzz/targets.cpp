// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The table of fuzz targets (targets.def).
#include "harness.hpp"

namespace fisheyetri_fuzz {

const Target kTargets[] = {
#define FISHEYETRI_FUZZ_TARGET(name, function) {#name, &function},
#include "targets.def"
#undef FISHEYETRI_FUZZ_TARGET
};
const size_t kNumTargets = sizeof(kTargets) / sizeof(kTargets[0]);

}  // namespace fisheyetri_fuzz
