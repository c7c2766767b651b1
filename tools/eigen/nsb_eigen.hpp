/*
 * nsb_eigen.hpp - the paper's method written naively with Eigen, the way a
 * user of Eigen would first write it, as an independent implementation to
 * compare sbik against (make bench-eigen; a development bench, not part of
 * the library): every candidate's velocity by eq. (14) with each level's
 * projector from the SVD of the stacked Jacobian of eq. (15) (what
 * SBIK_METHOD_REFERENCE defines, reference §4), the damped pseudoinverse of
 * reference §2 from Eigen's JacobiSVD, and the selection of reference §5.
 * Dynamic-size matrices throughout: the stacks grow level by level.
 */
#ifndef SBIK_NSB_EIGEN_HPP
#define SBIK_NSB_EIGEN_HPP

#include <vector>
#include <Eigen/Dense>

namespace nsb_eigen
{

/* Reference §2's damping law: tol <= eps, lambda_max >= 0. */
struct damping {
    double eps, lambda_max, tol;
};

/* One task in priority order (reference §3). An equality task: J (m x n),
 * error and gain, reference gain * error (no feed-forward). A set-based
 * task: one row J, value sigma, bounds and thresholds, gain (h = 0 and no
 * previous side: the paper's activation rule). */
struct task {
    bool set_based;
    Eigen::MatrixXd J;
    Eigen::VectorXd error;
    double sigma, amin, amax, gain;
};

struct result {
    Eigen::VectorXd qdot;
    unsigned mask;  /* chosen candidate over the active set-based tasks */
    int candidates; /* 2^(active set-based tasks) */
};

/* A^+ = V diag(g(s)) U^T with Eigen's JacobiSVD (thin U and V). */
Eigen::MatrixXd damped_pinv(const Eigen::MatrixXd &A, const damping &d);

/* One step of the paper's algorithm (every candidate enumerated, eq. 14
 * with stacked projectors, the selection of reference §5); vtol is the
 * validity slack of reference §3.2. */
result step(const std::vector<task> &tasks, int n, const damping &d, double vtol);

} // namespace nsb_eigen

#endif /* SBIK_NSB_EIGEN_HPP */
