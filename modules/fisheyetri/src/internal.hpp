// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The one internal header the benchmarks and studies (bench/) include: the ray-level core below
// the public API, to time its steps one by one. Not installed and not stable; the public API is
// opencv2/fisheyetri.hpp.
#ifndef FISHEYETRI_SRC_INTERNAL_HPP
#define FISHEYETRI_SRC_INTERNAL_HPP

#include "algebraic.hpp"                 // solveAlgebraic: the linear estimate
#include "auto_method.hpp"               // METHOD_AUTO's steps and AutoStats
#include "certificate.hpp"               // certificate 1 (Lagrangian) and 2 (convexity region)
#include "certificate_inverse_depth.hpp" // the inverse-depth certificate (near-straight paths)
#include "certificate_sparse.hpp"        // the same restricted to a sparse pattern of view pairs
#include "certificate_weighted.hpp"      // certificate 1 with baseline-weighted multipliers
#include "consensus/consensus.hpp"       // the maximum consensus search and its proof
#include "consensus/robust_point.hpp"    // one point with outlier views (what triangulateRays runs per track)
#include "gauss_newton.hpp"              // the safeguarded Newton / Gauss-Newton local solve
#include "lift_pixels.hpp"               // pixels -> world rays
#include "local_refine.hpp"              // NLopt's constrained local solve
#include "multiplier_pattern.hpp"        // band b + k hubs patterns of view pairs
#include "params.hpp"                    // solverOptionsOf: the solvers' options of TriangulationParams
#include "problem.hpp"                   // PointProblem, Estimate, classify
#include "rays.hpp"                      // the criterion f, its gradient and Hessian
#include "sdp_method.hpp"                // METHOD_SDP: the moment relaxations on the embedded solver
#include "uncertainty/bearing_noise.hpp"         // each view's bearing noise (lift Jacobians)
#include "uncertainty/describe_uncertainty.hpp"  // the result's covariance, interval, direction
#include "uncertainty/distance_interval.hpp"     // the distance interval
#include "uncertainty/point_covariance.hpp"      // the first-order covariance

#endif
