// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Replays every file of test/fuzz/corpus/<target>/ through its harness: the seeds and every
// minimized reproducer of a past finding are regression tests of the ordinary (and sanitizer) build.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness.hpp"

namespace fs = std::filesystem;

namespace {

class FuzzCorpus : public ::testing::TestWithParam<size_t> {};

std::vector<fs::path> corpusFiles(const std::string& target) {
    std::vector<fs::path> files;
    const fs::path dir = fs::path(FISHEYETRI_FUZZ_CORPUS_DIR) / target;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

TEST_P(FuzzCorpus, EveryFileKeepsTheContract) {
    const fisheyetri_fuzz::Target& t = fisheyetri_fuzz::kTargets[GetParam()];
    const std::vector<fs::path> files = corpusFiles(t.name);
    ASSERT_FALSE(files.empty()) << "no corpus in test/fuzz/corpus/" << t.name;
    for (const fs::path& f : files) {
        std::ifstream in(f, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        try {
            t.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
        } catch (const std::exception& e) {
            ADD_FAILURE() << t.name << ": " << f.filename().string() << ": " << e.what();
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, ::testing::Range<size_t>(0, fisheyetri_fuzz::kNumTargets),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                             return std::string(fisheyetri_fuzz::kTargets[info.param].name);
                         });
