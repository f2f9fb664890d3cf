find_package(GTest REQUIRED)
include(GoogleTest)

set(FISHEYETRI_TEST_SOURCES
  test_main.cpp
  test_camera.cpp
  test_triangulation.cpp
  test_bad_input.cpp
  test_sdp_method.cpp
  test_certificate.cpp
  test_calibration_io.cpp
  test_rays.cpp
  test_algebraic.cpp
  test_params.cpp
  test_triangulate_rays.cpp
  test_synthetic.cpp
  test_models.cpp
  test_camera_models.cpp
  test_lift_domain.cpp
  test_projection_jacobian.cpp
  test_perspective_rmax.cpp
  test_perspective_lift.cpp
  test_batch_lift.cpp
  test_hostile_files.cpp
  test_readers.cpp
  test_read_cameras.cpp
  test_rig_files.cpp
  test_properties.cpp
  test_soundness.cpp
  test_safe_bound.cpp
  test_rigorous_pd.cpp
  test_observations.cpp
  test_consensus.cpp
  test_restart_screen.cpp
  test_angle_test.cpp
  test_rotation.cpp
  test_certificate_weighted.cpp
  test_multiplier_pattern.cpp
  test_certificate_sparse.cpp
  test_certificate_inverse_depth.cpp
  test_inverse_depth_lipschitz.cpp
  test_uncertainty.cpp
  test_certificate_export.cpp
  test_certificate_factored.cpp
  test_certificate_pattern.cpp
  test_per_track_cost.cpp
)
# The files that hold a test with "Thread" in its suite or test name (GoogleTest's filter *Thread*),
# found here at configure time so that a new threaded test cannot be missed: ThreadSanitizer's run
# (scripts/quickstart.sh test) builds these alone (fisheyetri_thread_test), not the whole suite.
set(FISHEYETRI_THREAD_TEST_SOURCES test_main.cpp)
foreach(source IN LISTS FISHEYETRI_TEST_SOURCES)
  file(STRINGS ${source} thread_tests REGEX "^TEST(_F|_P)?\\([^)]*Thread")
  if(thread_tests)
    list(APPEND FISHEYETRI_THREAD_TEST_SOURCES ${source})
  endif()
endforeach()

function(fisheyetri_test_executable name)
  add_executable(${name} ${ARGN})
  # The internal headers (src/) need Eigen; cv::omnidir and calib3d are the references the tests compare with.
  target_link_libraries(${name} PRIVATE fisheyetri GTest::gtest NLopt::nlopt Eigen3::Eigen ${FISHEYETRI_OPENCV_REFERENCE_LIBS})
  # bench/: forward_tracks.hpp (the forward-motion tracks of bench_forward, shared with the tests).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/modules/fisheyetri/src ${PROJECT_SOURCE_DIR}/bench)
  # Fixtures of test_calibration_io.cpp.
  target_compile_definitions(${name} PRIVATE FISHEYETRI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    # Real calibrations beside the repository (../shared/data, not shipped); tests skip without them.
    FISHEYETRI_SHARED_PRESETS_DIR="${PROJECT_SOURCE_DIR}/../shared/data/calibration-presets"
    # The independent certificate checker (test_certificate_export.cpp runs it with python3).
    FISHEYETRI_CERTIFICATE_CHECKER="${CMAKE_CURRENT_SOURCE_DIR}/certificate_checker.py")
endfunction()

fisheyetri_test_executable(fisheyetri_test ${FISHEYETRI_TEST_SOURCES})
gtest_discover_tests(fisheyetri_test DISCOVERY_TIMEOUT 60)
# Built only when asked for (cmake --build ... --target fisheyetri_thread_test); not a ctest test.
fisheyetri_test_executable(fisheyetri_thread_test ${FISHEYETRI_THREAD_TEST_SOURCES})
set_target_properties(fisheyetri_thread_test PROPERTIES EXCLUDE_FROM_ALL ON)

add_subdirectory(sdp)
add_subdirectory(fuzz)
