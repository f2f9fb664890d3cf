# Fuzz harnesses (targets.def): a library used by the libFuzzer programs (FISHEYETRI_FUZZ, clang)
# and by test_fuzz_corpus, which replays every corpus file in the ordinary test build.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/targets.def)
add_library(fisheyetri_fuzz_harness STATIC
  targets.cpp
  fuzz_readers.cpp
  fuzz_triangulate.cpp
  triangulate_input.cpp
  fuzz_sdp.cpp
)
target_include_directories(fisheyetri_fuzz_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fisheyetri_fuzz_harness PUBLIC fisheyetri fisheyetri_sdp Eigen3::Eigen)
target_compile_options(fisheyetri_fuzz_harness PRIVATE -Wall -Wextra)

if(FISHEYETRI_FUZZ)
  file(STRINGS targets.def fuzz_lines REGEX "^FISHEYETRI_FUZZ_TARGET\\(")
  foreach(line IN LISTS fuzz_lines)
    string(REGEX REPLACE "^FISHEYETRI_FUZZ_TARGET\\(([A-Za-z0-9_]+),.*" "\\1" name "${line}")
    add_executable(fuzz_${name} fuzz_main.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE FISHEYETRI_FUZZ_NAME="${name}")
    target_link_libraries(fuzz_${name} PRIVATE fisheyetri_fuzz_harness)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(FISHEYETRI_BUILD_TESTS)
  add_executable(fisheyetri_fuzz_corpus_test test_fuzz_corpus.cpp)
  target_link_libraries(fisheyetri_fuzz_corpus_test PRIVATE fisheyetri_fuzz_harness GTest::gtest GTest::gtest_main)
  target_compile_definitions(fisheyetri_fuzz_corpus_test PRIVATE
    FISHEYETRI_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
  gtest_discover_tests(fisheyetri_fuzz_corpus_test DISCOVERY_TIMEOUT 60)
  # Writes the generated seeds (triangulate, sdp, omnidir xml/json) into corpus/: run by hand.
  add_executable(fisheyetri_fuzz_make_corpus make_corpus.cpp)
  target_link_libraries(fisheyetri_fuzz_make_corpus PRIVATE fisheyetri_fuzz_harness)
endif()
