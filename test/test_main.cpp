// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include <gtest/gtest.h>

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
