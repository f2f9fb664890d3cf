# Tests of the embedded SDP solver (GoogleTest) and the file harness used by the pytest.
add_executable(fisheyetri_sdp_test
  test_sdp_known_optima.cpp
  test_sdp_planted.cpp
  test_sdp_status.cpp
  test_sdp_api.cpp
)
target_link_libraries(fisheyetri_sdp_test PRIVATE fisheyetri_sdp GTest::gtest GTest::gtest_main)
target_compile_options(fisheyetri_sdp_test PRIVATE -Wall -Wextra)
gtest_discover_tests(fisheyetri_sdp_test DISCOVERY_TIMEOUT 60)

# Counts heap allocations with a global operator new, so it is a program of its own (not under
# sanitizers: their allocator replaces operator new, and the count would not be ours).
if(NOT FISHEYETRI_SANITIZE)
  add_executable(fisheyetri_sdp_alloc_test test_sdp_alloc.cpp)
  target_link_libraries(fisheyetri_sdp_alloc_test PRIVATE fisheyetri_sdp GTest::gtest GTest::gtest_main)
  target_compile_options(fisheyetri_sdp_alloc_test PRIVATE -Wall -Wextra)
  gtest_discover_tests(fisheyetri_sdp_alloc_test DISCOVERY_TIMEOUT 60)
endif()

# Reads an SDP from a text file and prints the result as JSON (used by test/python).
add_executable(fisheyetri_sdp_solve_file sdp_solve_file.cpp sdp_text_format.cpp)
target_link_libraries(fisheyetri_sdp_solve_file PRIVATE fisheyetri_sdp)
target_compile_options(fisheyetri_sdp_solve_file PRIVATE -Wall -Wextra)
