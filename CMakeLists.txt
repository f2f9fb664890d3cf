cmake_minimum_required(VERSION 3.18)
project(fisheyetri VERSION 0.1.0 LANGUAGES CXX)

# Standalone build of the fisheyetri module (OpenCV-contrib style layout).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FISHEYETRI_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FISHEYETRI_BUILD_SAMPLES "Build the sample programs" ON)
option(FISHEYETRI_BUILD_BENCH "Build the benchmark programs" ON)
option(FISHEYETRI_BUILD_PYTHON "Build the pybind11 extension" OFF)
# -march=native for every target (Eigen's vectorization then uses AVX2/AVX-512 where the build
# machine has them: about 2x on the SDP solver's Cholesky). Off by default: the binaries would
# not run on older CPUs. Applied to the whole build, never to one target: Eigen's alignment
# (EIGEN_MAX_ALIGN_BYTES) depends on the instruction set, and objects passed between libraries
# built with different settings would be allocated and freed with different alignments.
option(FISHEYETRI_NATIVE "Compile for the build machine's CPU (-march=native); not portable" OFF)
if(FISHEYETRI_NATIVE)
  add_compile_options(-march=native)
endif()

# Sanitizers for every target, in a build directory of their own (scripts/quickstart.sh test
# builds the GoogleTest suites with "address,undefined"; "thread" for the threaded batch tests).
# Findings abort the test (-fno-sanitize-recover=all), so they fail CI. Debug information is line
# tables only (-g1): the sanitizers' stack traces keep file and line, and the compile of the test
# suites takes about 30% less than with -g (test_certificate_weighted.cpp under ASan: 12-14 s of
# CPU against 17-18 s).
set(FISHEYETRI_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (e.g. address,undefined or thread); empty = none")
if(FISHEYETRI_SANITIZE)
  add_compile_options(-fsanitize=${FISHEYETRI_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${FISHEYETRI_SANITIZE})
endif()
# libFuzzer targets (test/fuzz, clang only): the library is built with coverage instrumentation.
option(FISHEYETRI_FUZZ "Build the libFuzzer targets of test/fuzz (needs clang: CMAKE_CXX_COMPILER=clang++)" OFF)
if(FISHEYETRI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FISHEYETRI_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library needs OpenCV's core module only. The tests and samples compare with cv::omnidir
# (ccalib) and cv::calibrateCamera's model (calib3d): references, not dependencies of the library.
if(FISHEYETRI_BUILD_TESTS OR FISHEYETRI_BUILD_SAMPLES OR FISHEYETRI_BUILD_BENCH)
  find_package(OpenCV REQUIRED COMPONENTS core calib3d ccalib)
  set(FISHEYETRI_OPENCV_REFERENCE_LIBS opencv_calib3d opencv_ccalib)
else()
  find_package(OpenCV REQUIRED COMPONENTS core)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)

add_subdirectory(modules/fisheyetri)

if(FISHEYETRI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(FISHEYETRI_FUZZ AND NOT FISHEYETRI_BUILD_TESTS)
  add_subdirectory(test/fuzz)  # else test/CMakeLists.txt adds it
endif()
if(FISHEYETRI_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(FISHEYETRI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FISHEYETRI_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# cmake --install: the library, its headers, fisheyetriConfig.cmake (find_package(fisheyetri CONFIG)
# gives fisheyetri::fisheyetri) and fisheyetri.pc. Not in a wheel build (the wheel holds the
# extension only).
option(FISHEYETRI_INSTALL "Generate the install rules of the C++ library" ON)
if(FISHEYETRI_INSTALL AND NOT SKBUILD)
  include(cmake/install.cmake)
endif()
