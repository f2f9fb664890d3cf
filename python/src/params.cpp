// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams and SolverInfo from their field tables (see params.hpp).
#include "params.hpp"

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

}  // namespace

const std::vector<Field<P>>& paramFields() {
    static const std::vector<Field<P>> table = {
        {"method", &P::method,
         "METHOD_AUTO (certified optimum at close to the algebraic method's speed), METHOD_SDP (the SOS/LMI "
         "relaxation with its exactness test), METHOD_LOCAL (constrained local solver) or METHOD_ALGEBRAIC "
         "(linear least squares)"},
        {"minDistanceRel", &P::minDistanceRel,
         "the papers' eps: minimal distance from every centre, relative to the rig's size, in [0, 1e-2)"},
        {"maxDistanceRel", &P::maxDistanceRel,
         "the papers' rho: maximal distance from the rig, relative to its size, in [10, 1e12]"},
        {"degenerateTol", &P::degenerateTol,
         "lambda_min / lambda_max of the normal matrix below which the rays count as parallel, in [0, 1)"},
        {"localXtolRel", &P::localXtolRel, "relative x tolerance of the local solver, in [1e-16, 1e-2]"},
        {"localMaxIterations", &P::localMaxIterations, "evaluation cap of the local solver, in [1, 100000]"},
        {"sdpSparse", &P::sdpSparse, "METHOD_SDP: the correlatively sparse relaxation instead of the dense one"},
        {"certRelTol", &P::certRelTol,
         "METHOD_SDP: certified when f - f_lower <= max(certRelTol * f, certAbsTol), in [0, 1]"},
        {"certAbsTol", &P::certAbsTol, "METHOD_SDP: see certRelTol, in [0, 1]"},
        {"sdpMaxIterations", &P::sdpMaxIterations, "METHOD_SDP: interior-point iteration cap, in [1, 1000]"},
        {"sdpTolerance", &P::sdpTolerance,
         "METHOD_SDP: the solver's relative gap / infeasibility tolerance, in [1e-12, 1e-3]"},
        {"maxAngularError", &P::maxAngularError,
         "outlier views: the angular threshold (radians) of the inlier set (inlierRule), in [0, pi/2); "
         "0 = outlier handling off"},
        {"minTriangulationAngle", &P::minTriangulationAngle,
         "an OK point whose largest angle between two inlier rays is below this (radians) is STATUS_LOW_PARALLAX, "
         "in [0, pi)"},
        {"consensusMaxProofViews", &P::consensusMaxProofViews,
         "outlier views: prove the inlier set maximal for tracks of up to this many views, in [0, 64] (default 16)"},
        {"inlierRule", &P::inlierRule,
         "outlier views: INLIERS_AT_POINT_MSAC (the default: INLIERS_AT_POINT restarted without each of its views, "
         "the fixed point of lowest sum_i min(theta_i^2, tau^2)), INLIERS_AT_POINT (the views within "
         "maxAngularError of the returned point, iterated from the maximum consensus; consensusProven only when no "
         "view of it was dropped) or INLIERS_MAX_CONSENSUS (the proof-first rule: the largest set of views some "
         "point sees within maxAngularError, proven maximal)"},
        {"pixelSigma", &P::pixelSigma,
         "uncertainty: standard deviation of each pixel coordinate (pixels), in (0, 1e4] (default 1.0)"},
        {"angularSigma", &P::angularSigma,
         "uncertainty, triangulateRays: standard deviation of each bearing's angle per tangent direction (radians), "
         "in (0, 0.5] (default 1e-3)"},
        {"confidence", &P::confidence,
         "level of the confidence region distanceInterval bounds, in [0.5, 0.999999] (default 0.95)"},
        {"uncertainty", &P::uncertainty,
         "which uncertainty fields to compute, UNCERTAINTY_* bit flags in [0, 7] (default UNCERTAINTY_COVARIANCE | "
         "UNCERTAINTY_FAR_INTERVAL: the interval only for far points)"},
    };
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
    if (kwargs.contains("params")) {
        py::handle given = kwargs["params"];
        if (!given.is_none()) {
            if (!py::isinstance<P>(given))
                fail(where, "params must be a fisheyetri.TriangulationParams or None, got " +
                                py::str(py::type::of(given).attr("__name__")).cast<std::string>());
            p = given.cast<P>();
        }
    }
    for (const auto& item : kwargs) {
        const std::string key = py::str(item.first);
        if (key == "params") continue;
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

void bindParams(py::module_& m) {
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

    py::class_<P> cls(m, "TriangulationParams",
                      ("Settings of triangulate(), triangulateRays() and triangulatePoints() (the C++ TriangulationParams).\n\n"
                       "Every field is a keyword of the constructor and a read-write attribute; a value of the wrong\n"
                       "type raises fisheyetri.error at once, a value out of range when check() or an entry point\n"
                       "runs. Instances compare equal field by field, pickle and copy. Fields:\n" +
                       paramsDoc())
                          .c_str());
    cls.def(py::init([](const py::args& args, const py::kwargs& kwargs) {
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
            }),
            ("TriangulationParams(*, " + paramsSignature().substr(paramsSignature().find(", ") + 2) + ")\n\n" +
             "Settings from keywords; the fields not given keep the C++ defaults.")
                .c_str());
    for (const auto& f : paramFields()) {
        const std::string doc = std::string(f.name) + " -> " + typeName(f.member) + ": " + f.doc + " (default " +
                                showField(P(), f) + ").";
        cls.def_property(
            f.name, py::cpp_function([f](const P& p) { return getField(p, f); }),
            py::cpp_function([f](P& p, py::handle v) { setField(p, f, v, "TriangulationParams"); }), doc.c_str());
    }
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

}  // namespace fisheyetri_py
