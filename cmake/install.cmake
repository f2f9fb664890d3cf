# Install rules of the C++ library (included by the top-level CMakeLists.txt):
#   cmake --install build --prefix PREFIX
# puts libfisheyetri, the public headers (include/opencv2/fisheyetri*), the CMake package
# (lib/cmake/fisheyetri: find_package(fisheyetri CONFIG) -> fisheyetri::fisheyetri) and
# lib/pkgconfig/fisheyetri.pc under PREFIX. test/install_consumer builds against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FISHEYETRI_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/fisheyetri")
get_target_property(_fisheyetri_type fisheyetri TYPE)
set(_fisheyetri_targets fisheyetri)
if(_fisheyetri_type STREQUAL "STATIC_LIBRARY")
  # A static library carries its private link dependencies: the embedded SDP solver's archive
  # is installed beside it (fisheyetri::fisheyetri_sdp, link only), and the config file finds
  # NLopt, yaml-cpp and tinyxml2.
  set(_fisheyetri_targets fisheyetri fisheyetri_sdp)
  set(FISHEYETRI_STATIC ON)
else()
  set(FISHEYETRI_STATIC OFF)
endif()

install(TARGETS ${_fisheyetri_targets} EXPORT fisheyetriTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/modules/fisheyetri/include/opencv2
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT fisheyetriTargets NAMESPACE fisheyetri:: DESTINATION ${FISHEYETRI_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fisheyetriConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fisheyetriConfig.cmake INSTALL_DESTINATION ${FISHEYETRI_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fisheyetriConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fisheyetriConfig.cmake ${PROJECT_BINARY_DIR}/fisheyetriConfigVersion.cmake
        DESTINATION ${FISHEYETRI_CMAKE_DIR})

# pkg-config: `pkg-config --cflags --libs fisheyetri` (add --static for the static library).
if(FISHEYETRI_STATIC)
  set(FISHEYETRI_PC_LIBS_PRIVATE "-lfisheyetri_sdp")
  set(FISHEYETRI_PC_REQUIRES_PRIVATE "nlopt yaml-cpp tinyxml2")
else()
  set(FISHEYETRI_PC_LIBS_PRIVATE "")
  set(FISHEYETRI_PC_REQUIRES_PRIVATE "")
endif()
# Relocatable: the prefix is found from the .pc file's place, so cmake --install --prefix X works.
file(RELATIVE_PATH FISHEYETRI_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" FISHEYETRI_PC_TO_PREFIX "${FISHEYETRI_PC_TO_PREFIX}")
# OpenCV core only: opencv4.pc would link every OpenCV module into the user's program.
get_target_property(_fisheyetri_cv_core opencv_core LOCATION)
get_filename_component(FISHEYETRI_PC_OPENCV_LIBDIR "${_fisheyetri_cv_core}" DIRECTORY)
list(GET OpenCV_INCLUDE_DIRS 0 FISHEYETRI_PC_OPENCV_INCLUDEDIR)
configure_file(${PROJECT_SOURCE_DIR}/cmake/fisheyetri.pc.in ${PROJECT_BINARY_DIR}/fisheyetri.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/fisheyetri.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
