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
  test_angle_test.cpp
  test_rotation.cpp
  test_certificate_weighted.cpp
  test_certificate_inverse_depth.cpp
  test_uncertainty.cpp
  test_certificate_export.cpp
  test_certificate_factored.cpp
)
add_executable(fisheyetri_test ${FISHEYETRI_TEST_SOURCES})
# The internal headers (src/) need Eigen; cv::omnidir and calib3d are the references the tests compare with.
target_link_libraries(fisheyetri_test PRIVATE fisheyetri GTest::gtest NLopt::nlopt Eigen3::Eigen ${FISHEYETRI_OPENCV_REFERENCE_LIBS})
# bench/: forward_tracks.hpp (the forward-motion tracks of bench_forward, shared with the tests).
target_include_directories(fisheyetri_test PRIVATE ${PROJECT_SOURCE_DIR}/modules/fisheyetri/src ${PROJECT_SOURCE_DIR}/bench)
# Fixtures of test_calibration_io.cpp.
target_compile_definitions(fisheyetri_test PRIVATE FISHEYETRI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  # Real calibrations beside the repository (../shared/data, not shipped); tests skip without them.
  FISHEYETRI_SHARED_PRESETS_DIR="${PROJECT_SOURCE_DIR}/../shared/data/calibration-presets"
  # The independent certificate checker (test_certificate_export.cpp runs it with python3).
  FISHEYETRI_CERTIFICATE_CHECKER="${CMAKE_CURRENT_SOURCE_DIR}/certificate_checker.py")
gtest_discover_tests(fisheyetri_test DISCOVERY_TIMEOUT 60)

add_subdirectory(sdp)
add_subdirectory(fuzz)
