// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Boundary checks: InputArray -> plain vectors, with errors that name the argument.
#ifndef FISHEYETRI_SRC_INPUT_HPP
#define FISHEYETRI_SRC_INPUT_HPP

#include <string>
#include <vector>

#include <opencv2/core.hpp>


namespace cv {
namespace fisheyetri {
namespace detail {

/** N points of `dims` coordinates from (N, dims), (N, 1, dims), (1, N, dims) or a dims-channel
 * vector/Mat of CV_32F or CV_64F; throws StsBadArg naming `where` and `name` otherwise. */
std::vector<double> readPoints(InputArray array, int dims, const char* where, const char* name);

/** The same into *out (its capacity is reused: no allocation once it is large enough). */
void readPoints(InputArray array, int dims, const char* where, const char* name, std::vector<double>* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
