# The embedded SDP solver: its own target (Eigen only), see src/sdp/CMakeLists.txt.
add_subdirectory(src/sdp)

# The fisheyetri library. Sources are listed explicitly, one concept per file.
set(FISHEYETRI_SOURCES
  src/camera.cpp
  src/input.cpp
  src/models/models.cpp
  src/models/unified.cpp
  src/models/ucm.cpp
  src/models/eucm.cpp
  src/models/double_sphere.cpp
  src/models/kannala_brandt.cpp
  src/models/fov.cpp
  src/models/perspective.cpp
  src/models/equirectangular.cpp
  src/triangulation.cpp
  src/batch_core.cpp
  src/observation_batch.cpp
  src/params.cpp
  src/problem.cpp
  src/solve_point.cpp
  src/auto_method.cpp
  src/algebraic.cpp
  src/rays.cpp
  src/observations.cpp
  src/local_refine.cpp
  src/gauss_newton.cpp
  src/certificate.cpp
  src/rigorous_pd.cpp
  src/synthetic.cpp
  src/sdp_method.cpp
  src/consensus/cone_barrier.cpp
  src/consensus/cone_feasibility.cpp
  src/consensus/consensus.cpp
  src/consensus/robust_point.cpp
  src/relaxation/monomials.cpp
  src/relaxation/moment_relaxation.cpp
  src/relaxation/safe_bound.cpp
  src/io/file_checks.cpp
  src/io/yaml_util.cpp
  src/io/kalibr.cpp
  src/io/basalt.cpp
  src/io/colmap_cameras.cpp
  src/io/camodocal.cpp
  src/io/read_cameras.cpp
  src/storage_tree.cpp
  src/omnidir_io.cpp
)

# Calibration file readers (src/io/): Kalibr and camodocal YAML (yaml-cpp), basalt JSON (nlohmann-json),
# and the cv::FileStorage text formats of cv::omnidir files (src/storage_tree.cpp: YAML, JSON, XML with
# tinyxml2; src/omnidir_io.cpp).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyxml2 REQUIRED)

add_library(fisheyetri ${FISHEYETRI_SOURCES})
add_library(fisheyetri::fisheyetri ALIAS fisheyetri)
target_include_directories(fisheyetri
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fisheyetri
  PUBLIC  ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE NLopt::nlopt fisheyetri_sdp yaml-cpp nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
target_compile_options(fisheyetri PRIVATE -Wall -Wextra)
# The fuzz build's instrumentation runs ~40x slower than Release and libFuzzer's timeout is 10 s
# per input (of up to 4 points): its per-point SDP work budget is 1e8, 1/25 of the default (issue 15
# item 5; about 20 ms of Release CPU, so under a second instrumented).
if(FISHEYETRI_FUZZ)
  set_source_files_properties(src/sdp_method.cpp PROPERTIES COMPILE_DEFINITIONS FISHEYETRI_SDP_WORK_BUDGET=1e8)
endif()
