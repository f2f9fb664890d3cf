# The pybind11 extension fisheyetri._core, built by scikit-build-core (pip install .) or by a
# plain CMake build with -DFISHEYETRI_BUILD_PYTHON=ON.
find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)

# Prefer the pybind11 of the interpreter's environment (PyPI, the build requirement); fall back
# to any pybind11 CMake finds (Debian's pybind11-dev).
if(NOT pybind11_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _fisheyetri_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _fisheyetri_pybind11_rc ERROR_QUIET)
  if(_fisheyetri_pybind11_rc EQUAL 0 AND EXISTS "${_fisheyetri_pybind11_dir}")
    set(pybind11_DIR "${_fisheyetri_pybind11_dir}")
  endif()
endif()
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(_core
  src/module.cpp
  src/convert.cpp
  src/camera_bindings.cpp
  src/params.cpp
  src/triangulation_bindings.cpp
  src/observations_bindings.cpp
  src/synthetic_bindings.cpp
  src/calibration_bindings.cpp
  src/certificate_bindings.cpp
)
target_link_libraries(_core PRIVATE fisheyetri)
target_compile_definitions(_core PRIVATE FISHEYETRI_VERSION_STRING="${PROJECT_VERSION}")
target_compile_options(_core PRIVATE -Wall -Wextra)

if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION fisheyetri)
else()
  # A plain CMake build lays out the package in the build tree: PYTHONPATH=<build>/python works.
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/fisheyetri")
  foreach(_file __init__.py _core.pyi py.typed cli.py io.py plots.py dask.py)  # configure_file: copied again when edited
    configure_file("fisheyetri/${_file}" "${CMAKE_CURRENT_BINARY_DIR}/fisheyetri/${_file}" COPYONLY)
  endforeach()
endif()
