// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams and SolverInfo from their field tables (see params.hpp).
#include "params.hpp"

#include "opencv2/fisheyetri/params_table.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::SolverInfo;
using ft::TriangulationParams;

namespace {

using P = TriangulationParams;

std::string showMethod(int method) {
    const std::string name = ft::methodToString(method);
    return name == "UNKNOWN" ? std::to_string(method) : "METHOD_" + name;
}

/** A field's value as Python source: METHOD_* by name, floats as repr() writes them. */
std::string showField(const P& p, const Field<P>& f) {
    if (std::string(f.name) == "method") return showMethod(p.method);
    return py::repr(getField(p, f)).cast<std::string>();
}

/** "  " + `text`, broken at spaces into lines of at most 100 characters continued with 4 spaces. */
std::string wrapped(const std::string& text) {
    const size_t width = 100;
    std::string out, line = " ";
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find(' ', start);
        if (end == std::string::npos) end = text.size();
        const std::string word = text.substr(start, end - start);
        if (line.size() > 4 && line.size() + 1 + word.size() > width) {
            out += line + "\n";
            line = "   ";
        }
        line += " " + word;
        start = end + 1;
    }
    return out + line + "\n";
}

/** The settings table's row named `name` (every paramFields() row has one). */
const ft::ParamField* findRow(const std::string& name) {
    for (const auto& f : ft::triangulationParamFields())
        if (f.name == name) return &f;
    return nullptr;
}

/** A settings table row as a dict (fisheyetri.triangulationParamFields()). */
py::dict rowDict(const ft::ParamField& f) {
    const P defaults;
    py::dict d;
    d["name"] = f.name;
    d["type"] = f.typeName();
    const bool ranged = !f.isEnum() && f.typeName() != "bool";
    d["low"] = ranged ? py::object(py::float_(f.low.value)) : py::object(py::none());
    d["high"] = ranged ? py::object(py::float_(f.high.value)) : py::object(py::none());
    d["lowText"] = ranged ? f.low.text : std::string();
    d["highText"] = ranged ? f.high.text : std::string();
    d["lowOpen"] = ranged && f.low.open;
    d["highOpen"] = ranged && f.high.open;
    py::list choices;
    for (const auto& c : f.choices) choices.append(py::make_tuple(c.name, c.value, c.doc));
    d["choices"] = choices;
    d["unit"] = f.unit;
    d["rangeNote"] = f.rangeNote;
    d["range"] = f.rangeText();
    d["default"] = getField(defaults, *findField(paramFields(), f.name));
    d["defaultText"] = f.valueText(defaults);
    d["doc"] = f.doc;
    d["defaultDoc"] = f.defaultDoc;
    d["rangeDoc"] = f.rangeDoc;
    return d;
}

}  // namespace

/** A row's Python documentation: its meaning, then its range (an enum's choices are in its meaning). */
static std::string pythonDoc(const ft::ParamField& f) {
    if (f.isEnum()) {
        std::string s = f.doc + ": ";
        for (size_t i = 0; i < f.choices.size(); ++i)
            s += (i == 0 ? "" : i + 1 == f.choices.size() ? " or " : ", ") + f.choices[i].name + " (" +
                 f.choices[i].doc + ")";
        return s;
    }
    const std::string range = f.rangeText();
    return f.doc + (range.empty() ? "" : ", " + range);
}

const std::vector<Field<P>>& paramFields() {
    // Derived from the settings table (opencv2/fisheyetri/params_table.hpp): one row there is one
    // field here, with its docstring.
    static const std::vector<std::string> docs = [] {
        std::vector<std::string> d;
        for (const auto& f : ft::triangulationParamFields()) d.push_back(pythonDoc(f));
        return d;
    }();
    static const std::vector<Field<P>> table = [] {
        std::vector<Field<P>> t;
        const auto& rows = ft::triangulationParamFields();
        for (size_t i = 0; i < rows.size(); ++i)
            std::visit([&](auto member) { t.push_back({rows[i].name.c_str(), member, docs[i].c_str()}); },
                       rows[i].member);
        return t;
    }();
    return table;
}

const std::vector<Field<SolverInfo>>& solverFields() {
    static const std::vector<Field<SolverInfo>> table = {
        {"status", &SolverInfo::status, "the solver's status code; -1 = not run"},
        {"statusName", &SolverInfo::statusName, "the status by name ('NOT_RUN', ...)"},
        {"iterations", &SolverInfo::iterations, "interior-point iterations"},
        {"primalObjective", &SolverInfo::primalObjective, "scaled units of the relaxation"},
        {"dualObjective", &SolverInfo::dualObjective, "scaled units of the relaxation"},
        {"primalResidual", &SolverInfo::primalResidual, "the solver's primal residual"},
        {"dualResidual", &SolverInfo::dualResidual, "the solver's dual residual"},
        {"gap", &SolverInfo::gap, "the solver's duality gap"},
        {"solveTime", &SolverInfo::solveTime, "seconds"},
    };
    return table;
}

TriangulationParams paramsOf(const py::kwargs& kwargs, const char* where) {
    P p;
    // The keys compared in place (no Python string made or converted for "params", the common
    // keyword): params= first, then the fields, in the order given, each overriding params'.
    const auto isParams = [](PyObject* key) { return PyUnicode_Check(key) && PyUnicode_CompareWithASCIIString(key, "params") == 0; };
    PyObject *key, *value;
    Py_ssize_t pos = 0;
    bool others = false;
    while (PyDict_Next(kwargs.ptr(), &pos, &key, &value)) {
        if (!isParams(key)) {
            others = true;
            continue;
        }
        py::handle given(value);
        if (!given.is_none()) {
            py::detail::make_caster<P> caster;
            if (!caster.load(given, false))
                fail(where, "params must be a fisheyetri.TriangulationParams or None, got " + typeName(given));
            p = py::detail::cast_op<const P&>(caster);
        }
    }
    if (!others) return p;
    for (const auto& item : kwargs) {
        if (isParams(item.first.ptr())) continue;
        const std::string key = py::str(item.first);
        const Field<P>* f = findField(paramFields(), key);
        if (!f)
            fail(where, "unknown keyword argument '" + key + "' (the settings are: params, " + fieldNames(paramFields()) + ")");
        setField(p, *f, item.second, where);
    }
    return p;
}

std::string paramsSignature() {
    const P defaults;
    std::string s = "params: TriangulationParams | None = None";
    for (const auto& f : paramFields()) s += ", " + std::string(f.name) + ": " + typeName(f.member) + " = " + showField(defaults, f);
    return s;
}

std::string paramsDoc() {
    const P defaults;
    std::string s;
    for (const auto& f : paramFields())
        s += wrapped(std::string(f.name) + " (" + typeName(f.member) + ", default " + showField(defaults, f) +
                     "): " + f.doc + ".");
    return s;
}

std::string settingsDoc() {
    return "Settings: params= a TriangulationParams (None: the defaults), and any of its fields as a keyword,\n"
           "which overrides that field of params:\n" +
           paramsDoc();
}

namespace {

// TriangulationParams(**fields): keyword arguments only, each a field, checked for its type.
P paramsFromKeywords(const py::args& args, const py::kwargs& kwargs) {
    const char* where = "TriangulationParams";
    if (!args.empty())
        fail(where, "takes keyword arguments only (got " + std::to_string(args.size()) + " positional)");
    P p;
    for (const auto& item : kwargs) {
        const std::string key = py::str(item.first);
        const Field<P>* f = findField(paramFields(), key);
        if (!f) fail(where, "unknown field '" + key + "' (the fields are: " + fieldNames(paramFields()) + ")");
        setField(p, *f, item.second, where);
    }
    return p;
}

// SolverInfo: the SDP solver's report, read-only, from its field table.
void bindSolverInfo(py::module_& m) {
    py::class_<SolverInfo> solver(m, "SolverInfo",
                                  "What the embedded SDP solver reported (METHOD_SDP); status -1 when it did not run.");
    for (const auto& f : solverFields())
        solver.def_property_readonly(
            f.name, [f](const SolverInfo& s) { return getField(s, f); },
            (std::string(f.name) + " -> " + typeName(f.member) + ": " + f.doc + ".").c_str());
    solver.def("__repr__", [](const SolverInfo& s) {
        return "fisheyetri.SolverInfo(status=" + s.statusName + ", iterations=" + std::to_string(s.iterations) +
               ", gap=" + py::repr(py::float_(s.gap)).cast<std::string>() + ")";
    });
}

// triangulationParamFields(): the settings table as dicts.
void bindParamTable(py::module_& m) {
    m.def(
        "triangulationParamFields",
        [] {
            py::list rows;
            for (const auto& f : ft::triangulationParamFields()) rows.append(rowDict(f));
            return rows;
        },
        "triangulationParamFields() -> list[dict[str, Any]]\n\n"
        "The settings table, one dict per TriangulationParams field in the struct's order (the C++\n"
        "triangulationParamFields()): name, type ('int', 'float', 'bool'), low / high (float, None for an\n"
        "enum or a bool), lowText / highText, lowOpen / highOpen (an open end is excluded), choices (an\n"
        "enum's (name, value, doc) triples), unit, rangeNote, range (as check()'s messages write it), default,\n"
        "defaultText, doc, defaultDoc, rangeDoc. TriangulationParams.check(), the docstrings, the CLI's\n"
        "options and doc/settings.md all come from it.");
}

// TriangulationParams: the class and its keyword constructor.
py::class_<P> bindParamsClass(py::module_& m) {
    py::class_<P> cls(m, "TriangulationParams",
                      ("Settings of triangulate(), triangulateRays() and triangulatePoints() (the C++ TriangulationParams).\n\n"
                       "Every field is a keyword of the constructor and a read-write attribute; a value of the wrong\n"
                       "type raises fisheyetri.error at once, a value out of range when check() or an entry point\n"
                       "runs. Instances compare equal field by field, pickle and copy. Fields:\n" +
                       paramsDoc())
                          .c_str());
    cls.def(py::init(&paramsFromKeywords),
            ("TriangulationParams(*, " + paramsSignature().substr(paramsSignature().find(", ") + 2) + ")\n\n" +
             "Settings from keywords; the fields not given keep the C++ defaults.")
                .c_str());
    return cls;
}

// TriangulationParams' fields as read-write attributes, each documented with its default.
void bindParamsAttributes(py::class_<P>& cls) {
    for (const auto& f : paramFields()) {
        const ft::ParamField& row = *findRow(f.name);
        const std::string doc = std::string(f.name) + " -> " + typeName(f.member) + ": " + f.doc + " (default " +
                                (row.isEnum() ? row.valueText(P()) : showField(P(), f)) + (row.defaultDoc.empty() ? "" : ": " + row.defaultDoc) + ").";
        cls.def_property(
            f.name, py::cpp_function([f](const P& p) { return getField(p, f); }),
            py::cpp_function([f](P& p, py::handle v) { setField(p, f, v, "TriangulationParams"); }), doc.c_str());
    }
}

// TriangulationParams as a value: check(), repr, equality field by field, pickling, no hash.
void bindParamsValue(py::class_<P>& cls) {
    cls.def(
           "check", [](const P& p) { p.check("TriangulationParams.check"); },
           "check(self) -> None\n\n"
           "Raises fisheyetri.error naming the first field out of its range (as every entry point does).")
        .def("__repr__",
             [](const P& p) {
                 std::string s;
                 for (const auto& f : paramFields()) s += (s.empty() ? "" : ", ") + std::string(f.name) + "=" + showField(p, f);
                 return "fisheyetri.TriangulationParams(" + s + ")";
             })
        .def(
            "__eq__",
            [](const P& a, py::handle b) {
                if (!py::isinstance<P>(b)) return false;
                const P& other = b.cast<const P&>();
                for (const auto& f : paramFields())
                    if (!getField(a, f).equal(getField(other, f))) return false;
                return true;
            },
            py::is_operator(), "__eq__(self, other: object) -> bool")
        .def(
            "__ne__",
            [](const P& a, py::handle b) { return !py::cast(a).equal(b); }, py::is_operator(),
            "__ne__(self, other: object) -> bool")
        .def(py::pickle([](const P& p) { return stateOf(p, paramFields()); },
                        [](const py::dict& state) {
                            P p;
                            restoreFields(p, paramFields(), state, "TriangulationParams.__setstate__");
                            return p;
                        }));
    cls.attr("__hash__") = py::none();
}

}  // namespace

void bindParams(py::module_& m) {
    bindSolverInfo(m);
    bindParamTable(m);
    py::class_<P> cls = bindParamsClass(m);
    bindParamsAttributes(cls);
    bindParamsValue(cls);
}

}  // namespace fisheyetri_py
