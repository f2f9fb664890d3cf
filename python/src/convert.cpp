// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Boundary conversions for the bindings (see convert.hpp).
#include "convert.hpp"

#include <algorithm>
#include <climits>
#include <cstring>
#include <sstream>

#include <sys/resource.h>
#include <unistd.h>

namespace fisheyetri_py {

void fail(const char* where, const std::string& what) {
    throw cv::Exception(cv::Error::StsBadArg, std::string(where) + ": " + what, where, __FILE__, __LINE__);
}

DoubleArray asDoubleArray(py::handle obj, const char* where, const char* name) {
    // Already a C-contiguous native float64 ndarray (the usual input): itself, without the two
    // conversions below (which would return it unchanged).
    if (DoubleArray::check_(obj)) return py::reinterpret_borrow<DoubleArray>(obj);
    if (obj.is_none()) fail(where, std::string(name) + " must be a numeric array, not None");
    py::array any = py::array::ensure(obj);  // ragged or non-numeric input gives a null handle
    if (!any) fail(where, std::string(name) + " must be a numeric array (ragged or non-numeric input)");
    const char kind = any.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        fail(where, std::string(name) + " must have a real numeric dtype (float or int), got dtype " +
                        std::string(py::str(any.dtype())));
    DoubleArray out = DoubleArray::ensure(any);
    if (!out) {
        PyErr_Clear();
        fail(where, std::string(name) + " cannot be converted to float64");
    }
    return out;
}

std::string shapeString(const py::array& a) {
    std::ostringstream s;
    s << "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
    if (a.ndim() == 1) s << ",";
    s << ")";
    return s.str();
}

cv::Mat pointsMat(py::handle obj, int dims, const char* where, const char* name) {
    DoubleArray a = asDoubleArray(obj, where, name);
    const bool flat = a.ndim() == 2 && a.shape(1) == dims;
    const bool nested = a.ndim() == 3 && (a.shape(1) == 1 || a.shape(0) == 1) && a.shape(2) == dims;
    if (!flat && !nested) {
        std::ostringstream s;
        s << name << " must have shape (N, " << dims << ") or (N, 1, " << dims << "), got shape " << shapeString(a);
        fail(where, s.str());
    }
    const py::ssize_t n = a.size() / dims;
    if (n > INT_MAX) fail(where, std::string(name) + " has too many points");
    cv::Mat m(static_cast<int>(n), dims, CV_64F);
    if (n > 0) std::memcpy(m.ptr<double>(), a.data(), sizeof(double) * static_cast<size_t>(n) * dims);
    return m;
}

std::vector<double> vectorOf(py::handle obj, size_t count, const char* where, const char* name) {
    DoubleArray a = asDoubleArray(obj, where, name);
    py::ssize_t longDims = 0;
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
        if (a.shape(i) != 1) ++longDims;
    if (static_cast<size_t>(a.size()) != count || longDims > 1 || a.ndim() == 0) {
        std::ostringstream s;
        s << name << " must be a vector of " << count << " elements, got shape " << shapeString(a);
        fail(where, s.str());
    }
    return std::vector<double>(a.data(), a.data() + count);
}

double memoryBudgetBytes() {
    double budget = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
    struct rlimit limit;
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
        budget = std::min(budget, static_cast<double>(limit.rlim_cur));
    return budget;
}

std::string typeName(py::handle obj) { return py::str(py::type::of(obj).attr("__name__")); }

double asDouble(py::handle obj, const char* where, const char* name) {
    if (!obj.is_none() && !PyUnicode_Check(obj.ptr()) && !PyBytes_Check(obj.ptr())) {
        const double v = PyFloat_AsDouble(obj.ptr());
        if (!(v == -1.0 && PyErr_Occurred())) return v;
        PyErr_Clear();
    }
    fail(where, std::string(name) + " must be a real number, got " + typeName(obj));
}

static long long asLongLong(py::handle obj, const char* where, const char* name) {
    PyObject* index = obj.is_none() ? nullptr : PyNumber_Index(obj.ptr());
    if (!index) {
        PyErr_Clear();
        fail(where, std::string(name) + " must be an integer, got " + typeName(obj));
    }
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(index, &overflow);
    Py_DECREF(index);
    if (overflow != 0 || (v == -1 && PyErr_Occurred())) {
        PyErr_Clear();
        fail(where, std::string(name) + " is out of range");
    }
    return v;
}

int asInt(py::handle obj, const char* where, const char* name) {
    const long long v = asLongLong(obj, where, name);
    if (v < INT_MIN || v > INT_MAX) fail(where, std::string(name) + " is out of range");
    return static_cast<int>(v);
}

uint64_t asUInt64(py::handle obj, const char* where, const char* name) {
    PyObject* index = obj.is_none() ? nullptr : PyNumber_Index(obj.ptr());
    if (!index) {
        PyErr_Clear();
        fail(where, std::string(name) + " must be an integer, got " + typeName(obj));
    }
    const unsigned long long v = PyLong_AsUnsignedLongLong(index);
    Py_DECREF(index);
    if (v == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
        PyErr_Clear();
        fail(where, std::string(name) + " must be an integer in [0, 2**64)");
    }
    return static_cast<uint64_t>(v);
}

bool asBool(py::handle obj, const char* where, const char* name) {
    // True/False, numpy.bool_, or the integers 0 and 1: a string or an array is a mistake, not a flag.
    if (PyBool_Check(obj.ptr())) return obj.ptr() == Py_True;
    const std::string type = typeName(obj);
    if (type == "bool_" || type == "bool") {
        const int v = PyObject_IsTrue(obj.ptr());
        if (v >= 0) return v != 0;
        PyErr_Clear();
    }
    if (!PyFloat_Check(obj.ptr())) {
        if (PyObject* index = PyNumber_Index(obj.ptr())) {
            const long long v = PyLong_AsLongLong(index);
            Py_DECREF(index);
            if (v == 0 || v == 1) return v == 1;
        }
        PyErr_Clear();
    }
    fail(where, std::string(name) + " must be True or False, got " + std::string(py::str(py::repr(obj))).substr(0, 40));
}

std::vector<cv::fisheyetri::Camera> camerasOf(py::handle obj, const char* where, const char* name) {
    using cv::fisheyetri::Camera;
    PyObject* o = obj.ptr();
    const bool listOrTuple = PyList_CheckExact(o) || PyTuple_CheckExact(o);
    if (!listOrTuple && (py::isinstance<Camera>(obj) || PyUnicode_Check(o) || PyBytes_Check(o) || obj.is_none() ||
                         !py::hasattr(obj, "__iter__")))
        fail(where, std::string(name) + " must be a sequence of fisheyetri.Camera");
    // One caster for all items (the type is looked up once, not twice per item).
    py::detail::make_caster<Camera> caster;
    std::vector<Camera> cameras;
    const auto add = [&](py::handle item, size_t i) {
        if (!caster.load(item, false))
            fail(where, std::string(name) + "[" + std::to_string(i) + "] is not a fisheyetri.Camera (got " +
                            typeName(item) + ")");
        cameras.push_back(py::detail::cast_op<const Camera&>(caster));
    };
    if (listOrTuple) {  // its items directly, without the iterator protocol
        const Py_ssize_t n = PySequence_Fast_GET_SIZE(o);
        cameras.reserve(static_cast<size_t>(n));
        PyObject** items = PySequence_Fast_ITEMS(o);
        for (Py_ssize_t i = 0; i < n; ++i) add(items[i], static_cast<size_t>(i));
    } else {
        size_t i = 0;
        for (py::handle item : obj) add(item, i++);
    }
    return cameras;
}

py::array_t<double> doubleArray(const std::vector<py::ssize_t>& shape, const double* data) {
    py::array_t<double> a(shape);
    if (a.size() > 0) std::memcpy(a.mutable_data(), data, sizeof(double) * static_cast<size_t>(a.size()));
    return a;
}

py::array_t<int32_t> intArray(const std::vector<py::ssize_t>& shape, const int* data) {
    static_assert(sizeof(int) == sizeof(int32_t), "int must be 32-bit");
    py::array_t<int32_t> a(shape);
    if (a.size() > 0) std::memcpy(a.mutable_data(), data, sizeof(int32_t) * static_cast<size_t>(a.size()));
    return a;
}

py::array_t<double> vec3Array(const cv::Vec3d& v) { return doubleArray({3}, v.val); }

py::array_t<double> matx33Array(const cv::Matx33d& m) { return doubleArray({3, 3}, m.val); }

}  // namespace fisheyetri_py
