// Keyword arguments -> TriangulationParams, and the optional SolverInfo (see params.hpp).
#include "params.hpp"

#include <cstdio>
#include <type_traits>
#include <utility>

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::TriangulationParams;
using ft::TriangulationResult;

namespace {

// METHOD_SDP's settings (TriangulationParams) and report (TriangulationResult::solver).
template <typename P, typename = void>
struct HasSdpParams : std::false_type {};
template <typename P>
struct HasSdpParams<P, std::void_t<decltype(std::declval<P&>().sdpSparse), decltype(std::declval<P&>().certRelTol),
                                   decltype(std::declval<P&>().certAbsTol), decltype(std::declval<P&>().sdpMaxIterations)>>
    : std::true_type {};

template <typename R, typename = void>
struct HasSolverInfo : std::false_type {};
template <typename R>
struct HasSolverInfo<R, std::void_t<decltype(std::declval<R&>().solver.statusName),
                                    decltype(std::declval<R&>().solver.primalObjective),
                                    decltype(std::declval<R&>().solver.dualObjective),
                                    decltype(std::declval<R&>().solver.primalResidual),
                                    decltype(std::declval<R&>().solver.dualResidual),
                                    decltype(std::declval<R&>().solver.gap),
                                    decltype(std::declval<R&>().solver.solveTime),
                                    decltype(std::declval<R&>().solver.iterations),
                                    decltype(std::declval<R&>().solver.status)>> : std::true_type {};

template <typename P>
struct Field {
    const char* name;
    const char* doc;
    void (*set)(P&, py::handle, const char*);
    std::string (*show)(const P&);
};

std::string showDouble(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
}

template <typename P = TriangulationParams>
std::vector<Field<P>> fields() {
    std::vector<Field<P>> f = {
        {"method", "METHOD_ALGEBRAIC, METHOD_LOCAL or METHOD_SDP",
         [](P& p, py::handle v, const char* w) { p.method = asInt(v, w, "method"); },
         [](const P& p) { return std::string(p.method == ft::METHOD_LOCAL ? "METHOD_LOCAL" : p.method == ft::METHOD_SDP ? "METHOD_SDP" : "METHOD_ALGEBRAIC"); }},
        {"minDistanceRel", "the papers' eps: minimal distance from every centre, relative to the rig's size",
         [](P& p, py::handle v, const char* w) { p.minDistanceRel = asDouble(v, w, "minDistanceRel"); },
         [](const P& p) { return showDouble(p.minDistanceRel); }},
        {"maxDistanceRel", "the papers' rho: maximal distance from the rig, relative to its size",
         [](P& p, py::handle v, const char* w) { p.maxDistanceRel = asDouble(v, w, "maxDistanceRel"); },
         [](const P& p) { return showDouble(p.maxDistanceRel); }},
        {"degenerateTol", "lambda_min / lambda_max of the normal matrix below which the rays count as parallel",
         [](P& p, py::handle v, const char* w) { p.degenerateTol = asDouble(v, w, "degenerateTol"); },
         [](const P& p) { return showDouble(p.degenerateTol); }},
        {"localXtolRel", "relative x tolerance of the local solver",
         [](P& p, py::handle v, const char* w) { p.localXtolRel = asDouble(v, w, "localXtolRel"); },
         [](const P& p) { return showDouble(p.localXtolRel); }},
        {"localMaxIterations", "evaluation cap of the local solver",
         [](P& p, py::handle v, const char* w) { p.localMaxIterations = asInt(v, w, "localMaxIterations"); },
         [](const P& p) { return std::to_string(p.localMaxIterations); }},
    };
    if constexpr (HasSdpParams<P>::value) {
        f.push_back({"sdpSparse", "METHOD_SDP: the correlatively sparse relaxation instead of the dense one",
                     [](P& p, py::handle v, const char* w) { p.sdpSparse = asBool(v, w, "sdpSparse"); },
                     [](const P& p) { return std::string(p.sdpSparse ? "True" : "False"); }});
        f.push_back({"certRelTol", "METHOD_SDP: certified when f - f_lower <= max(certRelTol * f, certAbsTol)",
                     [](P& p, py::handle v, const char* w) { p.certRelTol = asDouble(v, w, "certRelTol"); },
                     [](const P& p) { return showDouble(p.certRelTol); }});
        f.push_back({"certAbsTol", "METHOD_SDP: see certRelTol",
                     [](P& p, py::handle v, const char* w) { p.certAbsTol = asDouble(v, w, "certAbsTol"); },
                     [](const P& p) { return showDouble(p.certAbsTol); }});
        f.push_back({"sdpMaxIterations", "METHOD_SDP: interior-point iteration cap",
                     [](P& p, py::handle v, const char* w) { p.sdpMaxIterations = asInt(v, w, "sdpMaxIterations"); },
                     [](const P& p) { return std::to_string(p.sdpMaxIterations); }});
    }
    return f;
}

template <typename R>
void bindSolverInfoImpl(py::module_& m, py::class_<R>& result) {
    if constexpr (HasSolverInfo<R>::value) {
        using S = std::decay_t<decltype(std::declval<R&>().solver)>;
        py::class_<S>(m, "SolverInfo", "What the embedded SDP solver reported (METHOD_SDP); status -1 when it did not run.")
            .def_readonly("status", &S::status, "status -> int: the solver's status code; -1 = not run.")
            .def_readonly("statusName", &S::statusName, "statusName -> str: the status by name ('NOT_RUN', ...).")
            .def_readonly("iterations", &S::iterations, "iterations -> int: interior-point iterations.")
            .def_readonly("primalObjective", &S::primalObjective, "primalObjective -> float (scaled units).")
            .def_readonly("dualObjective", &S::dualObjective, "dualObjective -> float (scaled units).")
            .def_readonly("primalResidual", &S::primalResidual, "primalResidual -> float.")
            .def_readonly("dualResidual", &S::dualResidual, "dualResidual -> float.")
            .def_readonly("gap", &S::gap, "gap -> float: the solver's duality gap.")
            .def_readonly("solveTime", &S::solveTime, "solveTime -> float: seconds.")
            .def("__repr__", [](const S& s) {
                return "fisheyetri.SolverInfo(status=" + std::string(s.statusName) + ", iterations=" +
                       std::to_string(s.iterations) + ", gap=" + showDouble(s.gap) + ")";
            });
        result.def_property_readonly("solver", [](const R& r) { return r.solver; },
                                     "solver -> SolverInfo: the SDP solver's report (METHOD_SDP).");
    } else {
        (void)m;
        (void)result;
    }
}

template <typename R>
py::object solverStateImpl(const R& r) {
    if constexpr (HasSolverInfo<R>::value) {
        const auto& s = r.solver;
        return py::make_tuple(s.status, s.statusName, s.iterations, s.primalObjective, s.dualObjective,
                              s.primalResidual, s.dualResidual, s.gap, s.solveTime);
    } else {
        (void)r;
        return py::none();
    }
}

template <typename R>
void restoreSolverImpl(R& r, py::handle state) {
    if constexpr (HasSolverInfo<R>::value) {
        const char* where = "TriangulationResult.__setstate__";
        if (state.is_none()) return;
        py::tuple t = state.cast<py::tuple>();
        if (t.size() != 9) fail(where, "solver state must be a 9-tuple");
        auto& s = r.solver;
        s.status = asInt(t[0], where, "solver.status");
        s.statusName = py::str(t[1]);
        s.iterations = asInt(t[2], where, "solver.iterations");
        s.primalObjective = asDouble(t[3], where, "solver.primalObjective");
        s.dualObjective = asDouble(t[4], where, "solver.dualObjective");
        s.primalResidual = asDouble(t[5], where, "solver.primalResidual");
        s.dualResidual = asDouble(t[6], where, "solver.dualResidual");
        s.gap = asDouble(t[7], where, "solver.gap");
        s.solveTime = asDouble(t[8], where, "solver.solveTime");
    } else {
        (void)r;
        (void)state;
    }
}

}  // namespace

TriangulationParams paramsOf(const py::kwargs& kwargs, const char* where) {
    static const std::vector<Field<TriangulationParams>> table = fields();
    TriangulationParams p;
    for (const auto& item : kwargs) {
        const std::string key = py::str(item.first);
        const Field<TriangulationParams>* field = nullptr;
        for (const auto& f : table)
            if (key == f.name) field = &f;
        if (!field) {
            std::string known;
            for (const auto& f : table) known += (known.empty() ? "" : ", ") + std::string(f.name);
            fail(where, "unknown keyword argument '" + key + "' (the settings are: " + known + ")");
        }
        field->set(p, item.second, where);
    }
    return p;
}

std::string paramsSignature() {
    const TriangulationParams defaults;
    std::string s;
    for (const auto& f : fields()) s += (s.empty() ? "" : ", ") + std::string(f.name) + "=" + f.show(defaults);
    return s;
}

std::string paramsDoc() {
    const TriangulationParams defaults;
    std::string s;
    for (const auto& f : fields()) s += std::string(f.name) + ": " + f.doc + " (default " + f.show(defaults) + ").\n";
    return s;
}

std::vector<std::string> paramNames() {
    std::vector<std::string> names;
    for (const auto& f : fields()) names.emplace_back(f.name);
    return names;
}

void bindSolverInfo(py::module_& m, py::class_<TriangulationResult>& result) { bindSolverInfoImpl(m, result); }

py::object solverState(const TriangulationResult& r) { return solverStateImpl(r); }

void restoreSolver(TriangulationResult& r, py::handle state) { restoreSolverImpl(r, state); }

}  // namespace fisheyetri_py
