// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// fisheyetri._core: the module, its exception class (fisheyetri.error) and constants.
#include "convert.hpp"

#ifndef FISHEYETRI_VERSION_STRING
#define FISHEYETRI_VERSION_STRING "0.0.0"
#endif

namespace py = pybind11;
namespace ft = cv::fisheyetri;

namespace {

// Owned by the module (as its attribute "error"); also kept here for the translator.
PyObject* g_error = nullptr;

}  // namespace

namespace fisheyetri_py {

// cv::Exception -> fisheyetri.error: str(e) is the message alone (e.err, without OpenCV's version,
// the build path and the raising function, which the attributes code, func, file, line and what
// carry; msg is the full C++ message, as cv2.error's).
/** Text of a C++ string as a Python str: UTF-8, with bytes that are not (a file's raw content
 * quoted in a message) as backslash escapes, so that raising the error never fails itself. */
py::str text(const std::string& s) {
    PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "backslashreplace");
    if (!o) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

void raiseError(const cv::Exception& e) {
    py::object cls = py::reinterpret_borrow<py::object>(g_error);
    std::string clean = e.err;
    while (!clean.empty() && (clean.back() == '\n' || clean.back() == ' ')) clean.pop_back();
    // OpenCV prefixes every line of a multi-line message with "> " (cv::Exception::formatMessage; a
    // file name may hold a newline): the message as raised, without them.
    if (clean.find('\n') != std::string::npos && clean.compare(0, 2, "> ") == 0) {
        std::string raised;
        for (size_t at = 0;;) {
            if (clean.compare(at, 2, "> ") == 0) at += 2;
            const size_t end = clean.find('\n', at);
            raised.append(clean, at, end == std::string::npos ? std::string::npos : end + 1 - at);
            if (end == std::string::npos) break;
            at = end + 1;
        }
        clean = raised;
    }
    py::object instance = cls(text(clean));
    instance.attr("what") = text(e.what());
    instance.attr("code") = e.code;
    instance.attr("err") = text(e.err);
    instance.attr("func") = text(e.func);
    instance.attr("file") = text(e.file);
    instance.attr("line") = e.line;
    instance.attr("msg") = text(e.msg);
    PyErr_SetObject(g_error, instance.ptr());
}

namespace {

// fisheyetri.error: the exception class, its instance attributes as annotations, the translator of
// cv::Exception.
void bindError(py::module_& m) {
    g_error = PyErr_NewExceptionWithDoc(
        "fisheyetri.error",
        "Raised on misuse of a fisheyetri function (the C++ cv::Exception).\n\n"
        "str(e) and e.err are the message alone, one line (it names the function and the argument or\n"
        "file at fault); e.msg and e.what the full C++ message (OpenCV's version, the source location);\n"
        "e.code the cv::Error code, e.func, e.file and e.line where it was raised.",
        PyExc_Exception, nullptr);
    if (!g_error) throw py::error_already_set();
    m.attr("error") = py::reinterpret_borrow<py::object>(g_error);
    // The instance attributes set by raiseError, as annotations (read by scripts/generate_stubs.py).
    py::dict errorFields;
    for (const char* name : {"err", "func", "file", "msg", "what"}) errorFields[name] = "str";
    for (const char* name : {"code", "line"}) errorFields[name] = "int";
    m.attr("error").attr("__annotations__") = errorFields;
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const cv::Exception& e) {
            fisheyetri_py::raiseError(e);
        }
    });
}

// The integer codes of the enums, as module constants.
void bindConstants(py::module_& m) {
#define FT_CONSTANT(name) m.attr(#name) = static_cast<int>(ft::name)
    FT_CONSTANT(LIFT_OK); FT_CONSTANT(LIFT_OUTSIDE_MODEL); FT_CONSTANT(LIFT_NOT_CONVERGED);
    FT_CONSTANT(LIFT_OUTSIDE_IMAGE); FT_CONSTANT(LIFT_NOT_FINITE); FT_CONSTANT(LIFT_NOT_OBSERVED);
    FT_CONSTANT(METHOD_ALGEBRAIC); FT_CONSTANT(METHOD_LOCAL); FT_CONSTANT(METHOD_SDP); FT_CONSTANT(METHOD_AUTO);
    FT_CONSTANT(INLIERS_MAX_CONSENSUS); FT_CONSTANT(INLIERS_AT_POINT); FT_CONSTANT(INLIERS_AT_POINT_MSAC);
    FT_CONSTANT(STATUS_OK); FT_CONSTANT(STATUS_DEGENERATE); FT_CONSTANT(STATUS_BEHIND_CAMERA);
    FT_CONSTANT(STATUS_OUTSIDE_VALID_REGION); FT_CONSTANT(STATUS_NOT_CERTIFIED);
    FT_CONSTANT(STATUS_NOT_CONVERGED); FT_CONSTANT(STATUS_LOW_PARALLAX); FT_CONSTANT(STATUS_NO_CONSENSUS);
    FT_CONSTANT(STATUS_AT_INFINITY);
    FT_CONSTANT(UNCERTAINTY_NONE); FT_CONSTANT(UNCERTAINTY_COVARIANCE); FT_CONSTANT(UNCERTAINTY_INTERVAL);
    FT_CONSTANT(UNCERTAINTY_ALL); FT_CONSTANT(UNCERTAINTY_FAR_INTERVAL);
    FT_CONSTANT(ROTATION_ENTRIES_REORTHONORMALIZED); FT_CONSTANT(ROTATION_ANGLES);
#undef FT_CONSTANT
}

// statusToString, methodToString.
void bindCodeNames(py::module_& m) {
    m.def(
        "statusToString",
        [](py::handle status) { return std::string(ft::statusToString(asInt(status, "statusToString", "status"))); },
        py::arg("status"),
        "statusToString(status: int) -> str\n\n"
        "Name of a STATUS_* code: 'OK', 'DEGENERATE', 'BEHIND_CAMERA', 'OUTSIDE_VALID_REGION',\n"
        "'NOT_CERTIFIED', 'NOT_CONVERGED', 'LOW_PARALLAX', 'NO_CONSENSUS', 'AT_INFINITY'; 'UNKNOWN' for any other\n"
        "integer.");
    m.def(
        "methodToString",
        [](py::handle method) { return std::string(ft::methodToString(asInt(method, "methodToString", "method"))); },
        py::arg("method"),
        "methodToString(method: int) -> str\n\n"
        "Name of a METHOD_* code: 'ALGEBRAIC', 'LOCAL', 'SDP', 'AUTO'; 'UNKNOWN' for any other integer.");
}

}  // namespace

}  // namespace fisheyetri_py

PYBIND11_MODULE(_core, m) {
    // Every docstring starts with its own typed signature (as in cv2); see _core.pyi.
    py::options options;
    options.disable_function_signatures();
    m.doc() =
        "fisheyetri._core: certified triangulation in generalized (unified-model) cameras.\n\n"
        "Use the package `fisheyetri`, which re-exports everything here.";
    fisheyetri_py::bindError(m);
    m.attr("__version__") = FISHEYETRI_VERSION_STRING;
    fisheyetri_py::bindConstants(m);
    fisheyetri_py::bindCodeNames(m);
    // The bindings of each header, one line each.
    fisheyetri_py::bindCamera(m);
    fisheyetri_py::bindTriangulation(m);
    fisheyetri_py::bindObservations(m);
    fisheyetri_py::bindSynthetic(m);
    fisheyetri_py::bindCalibration(m);
    fisheyetri_py::bindCertificate(m);  // adds to the result classes bound above
}
