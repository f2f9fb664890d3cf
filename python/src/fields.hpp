// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Field tables: one row per field of a C++ struct (name, member pointer, documentation), from which
// the bindings derive attribute access, keyword parsing, documentation and the pickle state.
#ifndef FISHEYETRI_PYTHON_FIELDS_HPP
#define FISHEYETRI_PYTHON_FIELDS_HPP

#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "convert.hpp"

namespace fisheyetri_py {

/** Version of every pickle state {"version": kStateVersion, "fields": {name: value}}. Version 1
 * was a positional tuple (TriangulationResult, TriangulationBatch), which they still load. */
constexpr int kStateVersion = 2;

/** A member of T, by its C++ type. */
/** Fixed-size double vectors and matrices (cv::Vec, cv::Matx): numpy arrays of shape (n,) or (m, n). */
template <typename V>
struct MatxShape {
    static constexpr bool value = false;
};
template <int n>
struct MatxShape<cv::Vec<double, n>> {
    static constexpr bool value = true;
    static std::vector<py::ssize_t> shape() { return {n}; }
    static constexpr int size = n;
};
template <int m, int n>
struct MatxShape<cv::Matx<double, m, n>> {
    static constexpr bool value = true;
    static std::vector<py::ssize_t> shape() { return {m, n}; }
    static constexpr int size = m * n;
};

/** "(3,)", "(3, 3)": a shape as Python writes it. */
inline std::string shapeText(const std::vector<py::ssize_t>& shape) {
    std::string s = "(";
    for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

template <typename T>
using Member = std::variant<int T::*, double T::*, bool T::*, std::string T::*, cv::Vec2d T::*, cv::Vec3d T::*, cv::Matx33d T::*,
                            std::vector<double> T::*, std::vector<int> T::*, std::vector<bool> T::*,
                            cv::fisheyetri::SolverInfo T::*>;

template <typename T>
struct Field;

/** The rows of SolverInfo (a nested state of TriangulationResult; defined in params.cpp). */
const std::vector<Field<cv::fisheyetri::SolverInfo>>& solverFields();

template <typename T>
struct Field {
    const char* name;
    Member<T> member;
    const char* doc;  // what the field means, without its type (added from the member's type)
};

template <typename T>
py::dict stateOf(const T& obj, const std::vector<Field<T>>& table);
template <typename T>
void restoreFields(T& obj, const std::vector<Field<T>>& table, const py::dict& state, const char* where);

/** The Python type of a member, as documentation: "int", "float", "ndarray (n,) float64", ... */
template <typename T>
std::string typeName(const Member<T>& m) {
    return std::visit(
        [](auto member) -> std::string {
            using V = std::decay_t<decltype(std::declval<T&>().*member)>;
            if constexpr (std::is_same_v<V, int>) return "int";
            if constexpr (std::is_same_v<V, double>) return "float";
            if constexpr (std::is_same_v<V, bool>) return "bool";
            if constexpr (std::is_same_v<V, std::string>) return "str";
            if constexpr (MatxShape<V>::value) return "ndarray " + shapeText(MatxShape<V>::shape()) + " float64";
            if constexpr (std::is_same_v<V, std::vector<double>>) return "ndarray (n,) float64";
            if constexpr (std::is_same_v<V, std::vector<int>>) return "ndarray (n,) int32";
            if constexpr (std::is_same_v<V, std::vector<bool>>) return "ndarray (n,) bool";
            return "SolverInfo";
        },
        m);
}

/** The attribute value: numpy arrays for vectors (fresh copies), Python scalars otherwise. */
template <typename T>
py::object getField(const T& obj, const Field<T>& f) {
    return std::visit(
        [&](auto member) -> py::object {
            const auto& v = obj.*member;
            using V = std::decay_t<decltype(v)>;
            if constexpr (MatxShape<V>::value) {
                return doubleArray(MatxShape<V>::shape(), v.val);
            } else if constexpr (std::is_same_v<V, std::vector<double>>) {
                return doubleArray({static_cast<py::ssize_t>(v.size())}, v.data());
            } else if constexpr (std::is_same_v<V, std::vector<int>>) {
                return intArray({static_cast<py::ssize_t>(v.size())}, v.data());
            } else if constexpr (std::is_same_v<V, std::vector<bool>>) {
                py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
                for (size_t i = 0; i < v.size(); ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = v[i];
                return a;
            } else {
                return py::cast(v);
            }
        },
        f.member);
}

/** The pickle value: plain Python objects (lists for vectors). */
template <typename T>
py::object stateOfField(const T& obj, const Field<T>& f) {
    return std::visit(
        [&](auto member) -> py::object {
            const auto& v = obj.*member;
            using V = std::decay_t<decltype(v)>;
            if constexpr (MatxShape<V>::value) {
                py::tuple t(MatxShape<V>::size);
                for (int i = 0; i < MatxShape<V>::size; ++i) t[i] = v.val[i];
                return std::move(t);
            }
            else if constexpr (std::is_same_v<V, cv::fisheyetri::SolverInfo>)
                return stateOf(v, solverFields());
            else
                return py::cast(v);
        },
        f.member);
}

/** Sets a field from a Python value with the type checks of convert.hpp (fisheyetri.error naming
 * the field on a wrong type: a float for an int, a string for a number, ...). */
template <typename T>
void setField(T& obj, const Field<T>& f, py::handle value, const char* where) {
    std::visit(
        [&](auto member) {
            auto& v = obj.*member;
            using V = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<V, int>) {
                v = asInt(value, where, f.name);
            } else if constexpr (std::is_same_v<V, double>) {
                v = asDouble(value, where, f.name);
            } else if constexpr (std::is_same_v<V, bool>) {
                v = asBool(value, where, f.name);
            } else if constexpr (std::is_same_v<V, std::string>) {
                if (!py::isinstance<py::str>(value)) fail(where, std::string(f.name) + " must be a str");
                v = value.cast<std::string>();
            } else if constexpr (MatxShape<V>::value) {
                const std::vector<double> p = vectorOf(value, MatxShape<V>::size, where, f.name);
                for (int i = 0; i < MatxShape<V>::size; ++i) v.val[i] = p[i];
            } else if constexpr (std::is_same_v<V, std::vector<double>>) {
                v.clear();
                for (py::handle x : value) v.push_back(asDouble(x, where, f.name));
            } else if constexpr (std::is_same_v<V, std::vector<int>>) {
                v.clear();
                for (py::handle x : value) v.push_back(asInt(x, where, f.name));
            } else if constexpr (std::is_same_v<V, std::vector<bool>>) {
                v.clear();
                for (py::handle x : value) v.push_back(asBool(x, where, f.name));
            } else {
                if (!py::isinstance<py::dict>(value)) fail(where, std::string(f.name) + " state must be a dict");
                restoreFields(v, solverFields(), py::reinterpret_borrow<py::dict>(value), where);
            }
        },
        f.member);
}

/** The row named `name`, or nullptr. */
template <typename T>
const Field<T>* findField(const std::vector<Field<T>>& table, const std::string& name) {
    for (const auto& f : table)
        if (name == f.name) return &f;
    return nullptr;
}

/** "a, b, c": the names of a table, for error messages. */
template <typename T>
std::string fieldNames(const std::vector<Field<T>>& table) {
    std::string s;
    for (const auto& f : table) s += (s.empty() ? "" : ", ") + std::string(f.name);
    return s;
}

/** {"version": kStateVersion, "fields": {name: value}} of every row. */
template <typename T>
py::dict stateOf(const T& obj, const std::vector<Field<T>>& table) {
    py::dict fields;
    for (const auto& f : table) fields[f.name] = stateOfField(obj, f);
    py::dict state;
    state["version"] = kStateVersion;
    state["fields"] = fields;
    return state;
}

/** The "fields" dict of a versioned state, after checking its version; fields missing from the
 * state keep their defaults, an unknown one raises fisheyetri.error. */
template <typename T>
void restoreFields(T& obj, const std::vector<Field<T>>& table, const py::dict& state, const char* where) {
    if (!state.contains("version") || !state.contains("fields"))
        fail(where, "state must be a dict with the keys 'version' and 'fields'");
    const int version = asInt(state["version"], where, "version");
    if (version != kStateVersion)
        fail(where, "state version " + std::to_string(version) + " is not supported (this fisheyetri reads version " +
                        std::to_string(kStateVersion) + ")");
    py::handle fields = state["fields"];
    if (!py::isinstance<py::dict>(fields)) fail(where, "state['fields'] must be a dict");
    for (const auto& item : py::reinterpret_borrow<py::dict>(fields)) {
        const std::string key = py::str(item.first);
        const Field<T>* f = findField(table, key);
        if (!f) fail(where, "unknown field '" + key + "' in the state (the fields are: " + fieldNames(table) + ")");
        setField(obj, *f, item.second, where);
    }
}

}  // namespace fisheyetri_py

#endif
