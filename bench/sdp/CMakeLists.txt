# Benchmark of the embedded SDP solver on moment relaxations shaped like the triangulation ones.
# It prints figures; it is not a test. Clarabel (Python: numpy, scipy, clarabel) is the baseline.
add_executable(fisheyetri_bench_sdp
  bench_sdp.cpp
  moment_problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../test/sdp/sdp_text_format.cpp)
target_include_directories(fisheyetri_bench_sdp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../test/sdp)
target_link_libraries(fisheyetri_bench_sdp PRIVATE fisheyetri_sdp)
target_compile_options(fisheyetri_bench_sdp PRIVATE -Wall -Wextra)
target_compile_definitions(fisheyetri_bench_sdp PRIVATE
  FISHEYETRI_SDP_CLARABEL_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/clarabel_times.py")
