// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Python <-> C++ conversions at the binding boundary: numpy arrays and scalars in, checked
// once, with errors raised as cv::Exception (fisheyetri.error) naming the function and argument.
#ifndef FISHEYETRI_PYTHON_CONVERT_HPP
#define FISHEYETRI_PYTHON_CONVERT_HPP

#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri.hpp"

namespace fisheyetri_py {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/** Throws cv::Exception(StsBadArg) with message "<where>: <what>" (the module's only error path). */
[[noreturn]] void fail(const char* where, const std::string& what);

/** Sets fisheyetri.error from e as the module's exception translator does (the caller then throws
 * py::error_already_set, e.g. after adding an attribute to the error). */
void raiseError(const cv::Exception& e);

/** A C-contiguous float64 copy (or view) of a real numeric array-like: float, int or uint dtypes,
 * any order, read-only allowed; anything else (bool, complex, object, ragged lists) fails. */
DoubleArray asDoubleArray(py::handle obj, const char* where, const char* name);

/** The name of obj's type ("str", "NoneType", "ndarray") for error messages. */
std::string typeName(py::handle obj);

/** "(3, 1, 2)" for error messages. */
std::string shapeString(const py::array& a);

/** N points of `dims` coordinates from (N, dims), (N, 1, dims) or (1, N, dims) (the cv2 layouts) as an
 * owned N x dims CV_64F Mat. */
cv::Mat pointsMat(py::handle obj, int dims, const char* where, const char* name);

/** Exactly `count` numbers from a vector-like array (any shape with at most one dimension != 1). */
std::vector<double> vectorOf(py::handle obj, size_t count, const char* where, const char* name);

/** Scalars: a real number, an integer (no floats), a non-negative 64-bit integer, a flag (bool or 0/1). */
double asDouble(py::handle obj, const char* where, const char* name);
int asInt(py::handle obj, const char* where, const char* name);
uint64_t asUInt64(py::handle obj, const char* where, const char* name);
bool asBool(py::handle obj, const char* where, const char* name);

/** The cameras of a sequence (list, tuple, any iterable) of fisheyetri.Camera, copied. */
std::vector<cv::fisheyetri::Camera> camerasOf(py::handle obj, const char* where, const char* name);

/** The memory this process may use (bytes): the physical memory, or the address-space limit when
 * lower (the entry points' MemoryError before a batch that cannot fit). */
double memoryBudgetBytes();

/** New numpy arrays from C++ data. */
py::array_t<double> doubleArray(const std::vector<py::ssize_t>& shape, const double* data);
py::array_t<int32_t> intArray(const std::vector<py::ssize_t>& shape, const int* data);
py::array_t<double> vec3Array(const cv::Vec3d& v);
py::array_t<double> matx33Array(const cv::Matx33d& m);

/** The bindings of each header, called by the module definition. */
void bindCamera(py::module_& m);
void bindTriangulation(py::module_& m);
void bindObservations(py::module_& m);
void bindSynthetic(py::module_& m);
void bindCalibration(py::module_& m);
/** After bindTriangulation and bindObservations: Certificate, verifyCertificate and the results' certificates. */
void bindCertificate(py::module_& m);

/** A certificate's pickle state (plain lists), back, and the attribute value (None for kind 0). */
py::object certificateState(const cv::fisheyetri::Certificate& c);
cv::fisheyetri::Certificate certificateFromState(py::handle state, const char* where);
py::object certificateOrNone(const cv::fisheyetri::Certificate& c);

}  // namespace fisheyetri_py

#endif
