# Inside OpenCV's own build, as an opencv_contrib module (cmake -DOPENCV_EXTRA_MODULES_PATH=<repo>/modules
# ... <opencv>): ocv_define_module globs include/ and src/ (recursively: the SDP solver too) and links
# opencv_core; the other dependencies are probed here, and without any of them the module is
# disabled, as contrib modules do with theirs.
if(COMMAND ocv_define_module)
  set(the_description "Certified triangulation in calibrated cameras of 13 central lens models")
  find_package(Eigen3 3.3 QUIET NO_MODULE)
  find_package(NLopt QUIET)
  find_package(yaml-cpp QUIET)
  find_package(nlohmann_json 3 QUIET)
  find_package(tinyxml2 QUIET)
  foreach(_fisheyetri_dep Eigen3 NLopt yaml-cpp nlohmann_json tinyxml2)
    if(NOT ${_fisheyetri_dep}_FOUND)
      message(STATUS "fisheyetri: ${_fisheyetri_dep} not found; the module is disabled")
      ocv_module_disable(fisheyetri)
    endif()
  endforeach()
  ocv_define_module(fisheyetri opencv_core)
  # C++17 (OpenCV 4 builds its modules as C++11) and the internal headers (src/, e.g. "sdp/sdp.hpp").
  set_target_properties(${the_module} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_include_directories(${the_module} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src)
  ocv_target_link_libraries(${the_module} PRIVATE NLopt::nlopt yaml-cpp tinyxml2::tinyxml2
                            nlohmann_json::nlohmann_json Eigen3::Eigen)
  return()
endif()

include(GNUInstallDirs)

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
  src/uncertainty/bearing_noise.cpp
  src/uncertainty/point_covariance.cpp
  src/uncertainty/lifted_lanes.cpp
  src/uncertainty/distance_interval.cpp
  src/uncertainty/describe_uncertainty.cpp
  src/batch_core.cpp
  src/observations_batch.cpp
  src/tracks_batch.cpp
  src/params.cpp
  src/params_table.cpp
  src/problem.cpp
  src/point_core.cpp
  src/solve_point.cpp
  src/auto_method.cpp
  src/algebraic.cpp
  src/rays.cpp
  src/lift_pixels.cpp
  src/local_refine.cpp
  src/gauss_newton.cpp
  src/certificate.cpp
  src/certificate_pattern.cpp
  src/skyline_cholesky.cpp
  src/certificate_export.cpp
  src/rotation.cpp
  src/certificate_weighted.cpp
  src/multiplier_pattern.cpp
  src/certificate_sparse.cpp
  src/certificate_inverse_depth.cpp
  src/rigorous_pd.cpp
  src/synthetic.cpp
  src/sdp_method.cpp
  src/consensus/cone_barrier.cpp
  src/consensus/cone_feasibility.cpp
  src/consensus/consensus.cpp
  src/consensus/restart_screen.cpp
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
  src/io/vins_fusion.cpp
  src/io/read_cameras.cpp
  src/io/storage_tree.cpp
  src/io/omnidir_io.cpp
)

# Calibration file readers (src/io/): Kalibr and camodocal YAML (yaml-cpp), basalt JSON (nlohmann-json),
# and the cv::FileStorage text formats of cv::omnidir files (src/io/storage_tree.cpp: YAML, JSON, XML with
# tinyxml2; src/io/omnidir_io.cpp).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyxml2 REQUIRED)

add_library(fisheyetri ${FISHEYETRI_SOURCES})
add_library(fisheyetri::fisheyetri ALIAS fisheyetri)
target_include_directories(fisheyetri
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Public: OpenCV's core module only (the headers use cv::Mat, cv::Matx, cv::InputArray). Private:
# the rest; the header-only ones (Eigen, nlohmann-json) are build-time only, so an installed
# static library asks its users for NLopt, yaml-cpp and tinyxml2 alone (cmake/fisheyetriConfig.cmake.in).
target_link_libraries(fisheyetri
  PUBLIC  opencv_core
  PRIVATE NLopt::nlopt fisheyetri_sdp yaml-cpp tinyxml2::tinyxml2
          $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
set_target_properties(fisheyetri PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_options(fisheyetri PRIVATE -Wall -Wextra)
# The fuzz build's instrumentation runs ~40x slower than Release and libFuzzer's timeout is 10 s
# per input (of up to 4 points): its per-point SDP work budget is 1e8, 1/25 of the default (issue 15
# item 5; about 20 ms of Release CPU, so under a second instrumented).
if(FISHEYETRI_FUZZ)
  set_source_files_properties(src/sdp_method.cpp PROPERTIES COMPILE_DEFINITIONS FISHEYETRI_SDP_WORK_BUDGET=1e8)
endif()
