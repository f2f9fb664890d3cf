// TriangulationParams from keyword arguments, and the SDP solver report of a result, for the
// C++ API with or without METHOD_SDP's fields (detected at compile time, so these bindings build
// on both sides of the SDP merge and expose its settings as soon as the library has them).
#ifndef FISHEYETRI_PYTHON_PARAMS_HPP
#define FISHEYETRI_PYTHON_PARAMS_HPP

#include <string>
#include <vector>

#include "convert.hpp"

namespace fisheyetri_py {

/** Settings from keywords (every TriangulationParams field by its C++ name; the others keep the
 * C++ defaults); an unknown keyword raises fisheyetri.error naming it. */
cv::fisheyetri::TriangulationParams paramsOf(const py::kwargs& kwargs, const char* where);

/** "method=1, minDistanceRel=1e-06, ...": the keywords with their C++ defaults. */
std::string paramsSignature();

/** One documentation line per keyword. */
std::string paramsDoc();

/** The keyword names, in order. */
std::vector<std::string> paramNames();

/** Adds the class SolverInfo and TriangulationResult.solver when the library reports them. */
void bindSolverInfo(py::module_& m, py::class_<cv::fisheyetri::TriangulationResult>& result);

/** The solver report for pickling (None when the library has none), and its inverse. */
py::object solverState(const cv::fisheyetri::TriangulationResult& r);
void restoreSolver(cv::fisheyetri::TriangulationResult& r, py::handle state);

}  // namespace fisheyetri_py

#endif
