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
  src/synthetic.cpp
  src/sdp_method.cpp
  src/relaxation/monomials.cpp
  src/relaxation/moment_relaxation.cpp
  src/calibration_files.cpp
  src/calibration_io.cpp
  src/storage_tree.cpp
  src/omnidir_io.cpp
)

# Calibration file readers: Kalibr YAML and basalt JSON (src/calibration_io.cpp), and the
# cv::FileStorage text formats of cv::omnidir files (src/storage_tree.cpp: YAML, JSON, XML).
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
