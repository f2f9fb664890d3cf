// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Boundary checks shared by the public functions.
#include "input.hpp"

#include <algorithm>

namespace cv {
namespace fisheyetri {
namespace detail {

std::vector<double> readPoints(InputArray array, int dims, const char* where, const char* name) {
    std::vector<double> out;
    readPoints(array, dims, where, name, &out);
    return out;
}

void readPoints(InputArray array, int dims, const char* where, const char* name, std::vector<double>* result) {
    std::vector<double>& out = *result;
    out.clear();
    if (array.empty()) return;
    Mat m = array.getMat();
    const int depth = m.depth();
    if (depth != CV_32F && depth != CV_64F)
        CV_Error(Error::StsBadArg, format("%s: %s must be CV_32F or CV_64F (got depth %d)", where, name, depth));
    Mat flat;
    if (m.channels() == dims && (m.rows == 1 || m.cols == 1) && m.dims <= 2) {
        flat = m.reshape(1, static_cast<int>(m.total()));
    } else if (m.channels() == 1 && m.dims == 2 && m.cols == dims) {
        flat = m;
    } else if (m.channels() == 1 && m.dims == 3 && (m.size[1] == 1 || m.size[0] == 1) && m.size[2] == dims) {
        flat = m.reshape(1, static_cast<int>(m.total() / dims));
    } else {
        CV_Error(Error::StsBadArg,
                 format("%s: %s must hold N points of %d coordinates, as (N, %d), (N, 1, %d) or a "
                        "%d-channel vector (got %d x %d with %d channels)",
                        where, name, dims, dims, dims, dims, m.rows, m.cols, m.channels()));
    }
    out.resize(flat.total());
    if (flat.depth() == CV_64F && flat.isContinuous()) {  // the common case: no conversion, no copy
        const double* p = flat.ptr<double>();
        std::copy(p, p + out.size(), out.begin());
        return;
    }
    Mat asDouble;
    flat.convertTo(asDouble, CV_64F);
    for (int r = 0; r < asDouble.rows; ++r)
        for (int c = 0; c < dims; ++c) out[static_cast<size_t>(r) * dims + c] = asDouble.at<double>(r, c);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
