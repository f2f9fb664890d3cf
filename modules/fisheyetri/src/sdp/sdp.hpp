// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_SDP_HPP
#define OPENCV_FISHEYETRI_SDP_HPP

/**
 * @file sdp.hpp
 * @brief Embedded primal-dual interior-point solver for small dense block-diagonal
 *        semidefinite programs (used by the moment relaxation of the triangulation).
 *
 * The solver treats the standard primal-dual pair
 * \f[
 *   (P)\quad \min_X \langle C, X\rangle \;\; \text{s.t.}\;\; \langle A_k, X\rangle = b_k,\;
 *   k = 1..m,\;\; X \succeq 0,
 * \f]
 * \f[
 *   (D)\quad \max_{y, Z} b^T y \;\; \text{s.t.}\;\; \sum_k y_k A_k + Z = C,\;\; Z \succeq 0,
 * \f]
 * where \f$X = \mathrm{diag}(X_1, \dots, X_B, \mathrm{diag}(x_{lp}))\f$ has PSD blocks
 * \f$X_j\f$ and one nonnegative diagonal ("LP") block \f$x_{lp} \ge 0\f$; \f$Z\f$ has the same
 * blocks; \f$y\f$ is free. A moment relaxation is written in the (D) form with y = the moments.
 *
 * Method: infeasible primal-dual path following with the HKM direction
 * (Helmberg-Rendl-Vanderbei-Wolkowicz 1996; Kojima-Shindoh-Hara 1997; Monteiro 1997) or the
 * NT direction (Nesterov-Todd 1997, Todd-Toh-Tutuncu 1998), Mehrotra predictor-corrector with
 * one Cholesky factorization of the Schur complement per iteration, exact step lengths from the
 * eigenvalues of \f$L^{-1}\Delta X L^{-T}\f$, and infeasibility detection by certificate tests
 * on the iterates (Borchers 1999, CSDP).
 *
 * Typical use (many problems of one shape, no allocation after the first solve):
 * @code
 *   cv::fisheyetri::sdp::Workspace ws;          // sized lazily by the first solve
 *   cv::fisheyetri::sdp::Settings settings;
 *   cv::fisheyetri::sdp::Solution sol;
 *   for (auto& pb : problems) {
 *       cv::fisheyetri::sdp::Info info = cv::fisheyetri::sdp::solve(pb, settings, ws, &sol);
 *       if (info.status == cv::fisheyetri::sdp::SOLVED) use(sol.y);
 *   }
 * @endcode
 */

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace cv {
namespace fisheyetri {
namespace sdp {

/**
 * @brief One stored entry of a symmetric block-diagonal matrix (C or one A_k).
 *
 * `block` in [0, B) addresses PSD block `block`; `block == B` (see Problem::lpBlock()) addresses
 * the LP block, where only diagonal entries (row == col) are allowed. For a PSD block, (row, col)
 * and (col, row) denote the same pair of symmetric entries: give each off-diagonal pair once
 * (either triangle); its value is placed at both positions. Repeated entries are summed.
 */
struct Entry {
    int block = 0;      ///< block index, see above
    int row = 0;        ///< row inside the block, 0-based
    int col = 0;        ///< column inside the block, 0-based
    double value = 0.0; ///< value (at (row, col) and at (col, row))
};

/**
 * @brief Problem data of the block-diagonal SDP pair (P)/(D) above, stored sparse.
 *
 * Structure = block sizes, m, and the positions (block, row, col) of the entries of every A_k,
 * in the order given. The values of A_k, all of b, and all of C (positions and values) may
 * change between solves that share one Workspace; a change of structure makes the next solve
 * re-size the workspace (which allocates).
 */
struct Problem {
    std::vector<int> psdBlockSizes;     ///< sizes of the PSD blocks X_1..X_B (each >= 1)
    int lpSize = 0;                     ///< number of nonnegative scalar variables (LP block), >= 0
    std::vector<Entry> C;               ///< objective matrix C (sparse, see Entry)
    std::vector<std::vector<Entry>> A;  ///< A[k] = entries of constraint matrix A_k, k = 0..m-1
    Eigen::VectorXd b;                  ///< right-hand side, size m

    /** @brief Number of equality constraints m = A.size(). */
    int numConstraints() const { return static_cast<int>(A.size()); }
    /** @brief Block index that addresses the LP block: psdBlockSizes.size(). */
    int lpBlock() const { return static_cast<int>(psdBlockSizes.size()); }
};

/** @brief Search direction of the interior-point method. */
enum class Direction {
    HKM, ///< Helmberg-Rendl-Vanderbei-Wolkowicz / Kojima-Shindoh-Hara / Monteiro direction
    NT   ///< Nesterov-Todd direction
};

/** @brief Outcome of a solve. */
enum Status {
    SOLVED,             ///< gap and infeasibilities below Settings::tolerance
    SOLVED_INACCURATE,  ///< progress stalled (or the cap was hit) with all measures of the best iterate below Settings::inaccurateTolerance
    PRIMAL_INFEASIBLE,  ///< (P) infeasible: Solution holds a certificate (y, Z) with A^T y + Z ~ 0, Z psd, b^T y = 1
    DUAL_INFEASIBLE,    ///< (D) infeasible: Solution holds a certificate X with A(X) ~ 0, X psd, <C, X> = -1
    MAX_ITERATIONS,     ///< Settings::maxIterations reached without meeting any tolerance; Solution holds the best iterate
    NUMERICAL_ERROR,    ///< breakdown (stall above inaccurateTolerance, failed factorization, non-finite values); Solution holds the best finite iterate (zeros if none is finite)
    NOT_RUN             ///< solve() has not been run
};

/** @brief Name of a status, e.g. "SOLVED". */
const char* toString(Status status);

/** @brief Solver settings; every field documents its default. */
struct Settings {
    /** Iteration cap. Default 100. */
    int maxIterations = 100;
    /** Stopping tolerance on the relative gap |p - d| / (1 + |p| + |d|) and the relative
     *  infeasibilities ||b - A(X)|| / (1 + ||b||), ||C - Z - A^T y||_F / (1 + ||C||_F) (measured in
     *  the user's units). Default 1e-9. */
    double tolerance = 1e-9;
    /** Level accepted as SOLVED_INACCURATE when progress stalls or the cap is hit. Default 1e-6. */
    double inaccurateTolerance = 1e-6;
    /** Tolerance of the infeasibility certificate tests (normalized residual of the certificate).
     *  Default 1e-8. */
    double infeasibilityTolerance = 1e-8;
    /** Search direction. Default Direction::HKM. */
    Direction direction = Direction::HKM;
    /** With Direction::HKM: when progress stalls short of the tolerance, solve again from the
     *  start with the NT direction (once, within the same iteration cap) and keep the best
     *  iterate of both runs; NT is often more accurate near ill-conditioned optima. Default true. */
    bool ntFallback = true;
    /** Largest fraction-to-boundary factor, in (0, 1): each step is tau times the maximal step,
     *  tau = min(stepFraction, 0.9 + 0.09 min(predictor step lengths)). Default 0.99. */
    double stepFraction = 0.99;
    /** Exponent of the Mehrotra centering heuristic sigma = (mu_aff / mu)^e, in [1, 4]. Default 3. */
    double centeringExponent = 3.0;
    /** Row-scale A/b and scale b and C before solving (results are unscaled). Default true. */
    bool scaling = true;
    /** Relative ridge added to the Schur complement before its Cholesky factorization: each
     *  diagonal entry M_ii becomes M_ii (1 + delta); raised x10 (from 1e-16 if 0, up to 1e-4)
     *  when the factorization fails. Relative to each entry, not to max_i M_ii: the Schur
     *  complement's diagonal spans many orders of magnitude near the optimum (it grows like
     *  1/mu), and a ridge above its small entries is not removed by the iterative refinement.
     *  Default 1e-15. */
    double schurRegularization = 1e-15;
    /** Stop as stalled when both step lengths stay below this. Default 1e-9. */
    double minStep = 1e-9;
    /** Print one line per iteration to stderr (for diagnosis). Default false. */
    bool verbose = false;

    /**
     * @brief Check the settings.
     * @param why if not null and the settings are invalid, receives a message saying which field is
     *        wrong and what it must be.
     * @return true if the settings are usable.
     */
    bool isValid(std::string* why = nullptr) const;
};

/** @brief What a solve reports. Objectives, residuals and gap refer to the user's (unscaled) data. */
/** Never NaN: a figure that cannot be computed (the data overflow doubles even at the initial
 * point; status NUMERICAL_ERROR) is +infinity (primalObjective, residuals, gap) or -infinity
 * (dualObjective). */
struct Info {
    Status status = NOT_RUN;      ///< outcome
    int iterations = 0;           ///< interior-point iterations done
    double primalObjective = 0.0; ///< <C, X>
    double dualObjective = 0.0;   ///< b^T y
    double primalResidual = 0.0;  ///< ||b - A(X)||_2 / (1 + ||b||_2)
    double dualResidual = 0.0;    ///< ||C - Z - A^T y||_F / (1 + ||C||_F)
    double gap = 0.0;             ///< |<C,X> - b^T y| / (1 + |<C,X>| + |b^T y|)
    double solveTime = 0.0;       ///< wall time of the solve in seconds (including a re-setup)
    /** @brief One line: status, iterations, objectives, residuals, gap, time. */
    std::string report() const;
};

/** @brief Primal and dual solution (or certificate, see Status). */
struct Solution {
    std::vector<Eigen::MatrixXd> X; ///< primal PSD blocks X_1..X_B (dense, symmetric)
    Eigen::VectorXd xLp;            ///< primal LP block (size lpSize)
    Eigen::VectorXd y;              ///< dual multipliers (size m)
    std::vector<Eigen::MatrixXd> Z; ///< dual slack PSD blocks (dense, symmetric)
    Eigen::VectorXd zLp;            ///< dual slack LP block (size lpSize)
};

/**
 * @brief Reusable solver memory, sized for one problem structure.
 *
 * All per-solve memory lives here; after setup() (or the first solve()) solves of problems with
 * the same structure (see Problem) allocate nothing. Not thread-safe: use one per thread.
 */
class Workspace {
public:
    Workspace();
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;

    /**
     * @brief Size the workspace for the structure of @p problem (allocates).
     * @throws std::invalid_argument if the problem is inconsistent (see solve()).
     */
    void setup(const Problem& problem);
    /** @brief True if the workspace is sized for the structure of @p problem (O(nnz), no allocation). */
    bool matches(const Problem& problem) const;
    /** @brief True once setup() has run. */
    bool isSetUp() const;

    struct Impl;  ///< private
private:
    std::unique_ptr<Impl> impl_;
    friend Info solve(const Problem&, const Settings&, Workspace&, Solution*);
};

/**
 * @brief Solve the SDP pair (P)/(D).
 * @param problem  data; checked on every call.
 * @param settings solver settings; must satisfy Settings::isValid().
 * @param workspace memory; re-sized (allocating) only if it does not match the problem structure.
 * @param solution if not null, receives X, xLp, y, Z, zLp (resized only when the shape changes).
 * @return Info with the status; numerical outcomes are reported there, never thrown.
 * @throws std::invalid_argument on misuse: invalid settings, m == 0, a block size < 1,
 *         lpSize < 0, b.size() != m, an entry outside its block, an off-diagonal LP entry,
 *         or a non-finite value.
 */
Info solve(const Problem& problem, const Settings& settings, Workspace& workspace,
           Solution* solution);

/** @brief Convenience overload with a temporary workspace (allocates on every call). */
Info solve(const Problem& problem, const Settings& settings, Solution* solution);

}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv

#endif  // OPENCV_FISHEYETRI_SDP_HPP
