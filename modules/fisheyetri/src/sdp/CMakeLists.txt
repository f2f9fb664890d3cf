# Embedded dense SDP solver (primal-dual interior point on Eigen).
add_library(fisheyetri_sdp STATIC
  problem.cpp
  workspace.cpp
  kernels.cpp
  direction.cpp
  solver.cpp
  settings.cpp
)
target_include_directories(fisheyetri_sdp
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Its headers are internal (not installed): Eigen is a build-time dependency of whoever includes them.
target_link_libraries(fisheyetri_sdp PUBLIC $<BUILD_INTERFACE:Eigen3::Eigen>)
set_target_properties(fisheyetri_sdp PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(fisheyetri_sdp PRIVATE -Wall -Wextra)
