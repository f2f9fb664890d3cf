// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The one group loop behind triangulate, triangulatePoints and triangulateObservations: groups of
// observation rows (one group per point), each lifted and triangulated (triangulateGroup) into a
// per-thread scratch result, then handed to a sink that lays it out (an array of results, or
// struct-of-arrays). triangulate() is one group of n rows on its own result.
#ifndef FISHEYETRI_SRC_BATCH_CORE_HPP
#define FISHEYETRI_SRC_BATCH_CORE_HPP

#include <cstdint>
#include <vector>

#include "opencv2/fisheyetri/camera.hpp"
#include "opencv2/fisheyetri/result.hpp"

#include "params.hpp"
#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Validates every camera; on failure validates again with its index in the message. */
void checkCameras(const std::vector<Camera>& cameras, const char* where);

/** The cameras of a group loop and each one's world rotation R^T and centre -R^T t (by
 * Camera::R_world_from_cam and Camera::center, so the rays are those of every other entry point).
 * A batch computes them once per camera (precompute, the default: a camera serves many rows);
 * triangulate() (one group, each camera serving one row) computes them per row and stores
 * nothing. A Camera already holds its model in prepared form (its parameter array and derived
 * limit, read as they are by every lift and projection), so nothing else is prepared. */
struct PreparedCameras {
    explicit PreparedCameras(const std::vector<Camera>& cameras, bool precompute = true);
    PreparedCameras(const PreparedCameras&) = delete;
    PreparedCameras& operator=(const PreparedCameras&) = delete;
    const std::vector<Camera>& cameras;
    /** R^T b: camera c's bearing b in the world frame. */
    Vec3d toWorld(int c, const Vec3d& b) const {
        return precomputed_ ? R_world_from_cam_[c] * b : cameras[c].R_world_from_cam() * b;
    }
    /** Camera c's centre in the world frame. */
    Vec3d center(int c) const { return precomputed_ ? centers_[c] : cameras[c].center(); }

private:
    bool precomputed_;
    std::vector<Matx33d> R_world_from_cam_;
    std::vector<Vec3d> centers_;
};

/** Observation rows grouped by point: group g holds the rows order[offsets[g]], ...,
 * order[offsets[g + 1] - 1] (the rows offsets[g] .. offsets[g + 1] - 1 when order is null). */
struct ObservationGroups {
    const int32_t* cameraIndices = nullptr;  //!< per row, in [0, V)
    const double* imagePoints = nullptr;     //!< per row, u v
    const int64_t* offsets = nullptr;        //!< count + 1 entries
    const int64_t* order = nullptr;          //!< the rows in group order, or null (identity)
    int64_t count = 0;                       //!< groups
    int64_t row(int64_t g, int j) const { return order ? order[offsets[g] + j] : offsets[g] + j; }
    int size(int64_t g) const { return static_cast<int>(offsets[g + 1] - offsets[g]); }
};

/** Group g (its rows in group order) into *seen: lift each row's pixel with its camera, the
 * per-point solve (solvePoint) on the rays that lift, and every row's reprojection error. Writes
 * every field of *seen: viewStatus and inliers over the k rows; angularErrors and
 * reprojectionErrors over the k rows when there is a point, else empty (fewer than two rows:
 * STATUS_DEGENERATE; a pixel that does not lift without outlier handling:
 * STATUS_OUTSIDE_VALID_REGION; degenerate rays). `rays` is the caller's scratch buffer. */
void triangulateGroup(const PreparedCameras& cameras, const ObservationGroups& groups, int64_t g,
                      const TriangulationParams& params, const SolverOptions& options, const char* where, Rays* rays,
                      TriangulationResult* seen);

/** The same with the rows' lifts given (liftStatus[j], and the camera-frame bearing liftBearings[j]
 * where it is LIFT_OK, for the group's rows in group order, as Camera::liftPixel gives them): the
 * same result, without lifting again. */
void triangulateGroup(const PreparedCameras& cameras, const ObservationGroups& groups, int64_t g,
                      const TriangulationParams& params, const SolverOptions& options, const char* where, Rays* rays,
                      TriangulationResult* seen, const int* liftStatus, const Vec3d* liftBearings);

/** Receives each group's result, from the worker thread that computed it; groups are disjoint,
 * so a sink writing only group g's slots needs no lock. `seen` is triangulateGroup's result:
 * the point's scalars and per-row arrays over the group's rows in group order (angularErrors and
 * reprojectionErrors empty when there is no point). It is the thread's scratch result, reset by
 * the next group: the sink may take its vectors (swap) instead of copying them. */
class GroupSink {
public:
    virtual ~GroupSink() = default;
    virtual void store(int64_t g, const ObservationGroups& groups, TriangulationResult& seen) = 0;
};

/** Triangulates groups [begin, end) on getNumThreads() threads: per group, triangulateGroup().
 * Every group is independent, so any thread count gives the same results. */
void triangulateGroups(const PreparedCameras& cameras, const ObservationGroups& groups, int64_t begin, int64_t end,
                       const TriangulationParams& params, const SolverOptions& options, const char* where,
                       GroupSink* sink);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
