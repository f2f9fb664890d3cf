// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams as a Python class and as keyword arguments, and SolverInfo: both from their
// field tables (fields.hpp).
#ifndef FISHEYETRI_PYTHON_PARAMS_HPP
#define FISHEYETRI_PYTHON_PARAMS_HPP

#include <string>
#include <vector>

#include "fields.hpp"

namespace fisheyetri_py {

/** The rows of TriangulationParams, in the order of the C++ struct. */
const std::vector<Field<cv::fisheyetri::TriangulationParams>>& paramFields();

/** Settings of an entry point: params= (a TriangulationParams, or None for the defaults), then every
 * other keyword, a TriangulationParams field by its C++ name, overriding that field. A wrong type
 * or an unknown keyword raises fisheyetri.error naming it; values are checked by the C++ call. */
cv::fisheyetri::TriangulationParams paramsOf(const py::kwargs& kwargs, const char* where);

/** "params: TriangulationParams | None = None, method: int = METHOD_AUTO, ...": the typed keywords. */
std::string paramsSignature();

/** One documentation line per field: name, type, meaning, default. */
std::string paramsDoc();

/** The settings paragraph of the entry points' docstrings: params= and the fields as keywords, then
 * paramsDoc(). */
std::string settingsDoc();

/** The classes TriangulationParams and SolverInfo. */
void bindParams(py::module_& m);

}  // namespace fisheyetri_py

#endif
