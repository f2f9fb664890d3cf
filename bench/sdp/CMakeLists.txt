# Benchmark of the embedded SDP solver on moment relaxations shaped like the triangulation ones.
add_executable(fisheyetri_bench_sdp bench_sdp.cpp moment_problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../test/sdp/sdp_text_format.cpp)
target_include_directories(fisheyetri_bench_sdp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../test/sdp)
target_link_libraries(fisheyetri_bench_sdp PRIVATE fisheyetri_sdp)
target_compile_options(fisheyetri_bench_sdp PRIVATE -Wall -Wextra)
