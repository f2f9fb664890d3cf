# Benchmark programs: they print figures, they do not pass or fail.
add_executable(sdp_method_study sdp_method_study.cpp)
target_link_libraries(sdp_method_study PRIVATE fisheyetri)
target_include_directories(sdp_method_study PRIVATE ${PROJECT_SOURCE_DIR}/modules/fisheyetri/src)
add_executable(bench_auto bench_auto.cpp)
target_link_libraries(bench_auto PRIVATE fisheyetri)
target_include_directories(bench_auto PRIVATE ${PROJECT_SOURCE_DIR}/modules/fisheyetri/src)
add_subdirectory(sdp)
