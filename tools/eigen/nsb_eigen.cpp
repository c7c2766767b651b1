/*
 * nsb_eigen.cpp - the paper's method, naively in Eigen (nsb_eigen.hpp).
 */
#include "nsb_eigen.hpp"
#include <algorithm>

namespace nsb_eigen
{

/* g(s) of reference §2: 0 at or below tol, 1/s from eps, Chiaverini's
 * filtering in between. */
static double gain_of(double s, const damping &d)
{
    if (s <= d.tol) return 0.0;
    if (s >= d.eps) return 1.0 / s;
    const double r = s / d.eps;
    const double lambda2 = (1.0 - r * r) * d.lambda_max * d.lambda_max;
    return s / (s * s + lambda2);
}

Eigen::MatrixXd damped_pinv(const Eigen::MatrixXd &A, const damping &d)
{
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd &s = svd.singularValues();
    Eigen::VectorXd g(s.size());
    for (Eigen::Index i = 0; i < s.size(); ++i) g(i) = gain_of(s(i), d);
    return svd.matrixV() * g.asDiagonal() * svd.matrixU().transpose();
}

/* Reference §3.2 with h = 0 and no previous side. */
static int side_of(const task &t)
{
    if (t.sigma >= t.amax) return 1;
    if (t.sigma <= t.amin) return -1;
    return 0;
}

static Eigen::VectorXd reference_of(const task &t, int side)
{
    if (!t.set_based) return t.gain * t.error;
    Eigen::VectorXd r(1);
    r(0) = side > 0 ? t.gain * std::min(0.0, t.amax - t.sigma)
                    : t.gain * std::max(0.0, t.amin - t.sigma);
    return r;
}

/* Eq. (14): q = sum_t N(J_<t) J_t^+ ref_t over the candidate's tasks, each
 * N(J_<t) = I - J_<t^+ J_<t from the stack of the tasks above (eq. 15). */
static Eigen::VectorXd candidate_velocity(const std::vector<const task *> &list,
                                          const std::vector<Eigen::VectorXd> &refs, int n,
                                          const damping &d)
{
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd stack(0, n);
    for (size_t l = 0; l < list.size(); ++l) {
        Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n);
        if (stack.rows() > 0) N -= damped_pinv(stack, d) * stack;
        qdot += N * (damped_pinv(list[l]->J, d) * refs[l]);
        Eigen::MatrixXd grown(stack.rows() + list[l]->J.rows(), n);
        grown << stack, list[l]->J;
        stack = grown;
    }
    return qdot;
}

result step(const std::vector<task> &tasks, int n, const damping &d, double vtol)
{
    std::vector<int> side(tasks.size(), 0);
    std::vector<size_t> active;
    for (size_t t = 0; t < tasks.size(); ++t) {
        if (!tasks[t].set_based) continue;
        side[t] = side_of(tasks[t]);
        if (side[t] != 0) active.push_back(t);
    }
    const unsigned count = 1u << active.size();
    result best{Eigen::VectorXd::Zero(n), 0, (int)count};
    unsigned best_violations = 0;
    double best_norm2 = -1.0;
    for (unsigned mask = 0; mask < count; ++mask) {
        std::vector<const task *> list;
        std::vector<Eigen::VectorXd> refs;
        for (size_t t = 0, a = 0; t < tasks.size(); ++t) {
            bool in = !tasks[t].set_based;
            if (side[t] != 0) in = ((mask >> a++) & 1u) != 0;
            if (!in) continue;
            list.push_back(&tasks[t]);
            refs.push_back(reference_of(tasks[t], side[t]));
        }
        const Eigen::VectorXd qdot = candidate_velocity(list, refs, n, d);
        /* reference §5: violations as a key whose top bit is the first
         * active task, then the largest norm, then the smallest mask */
        unsigned violations = 0;
        for (size_t i = 0; i < active.size(); ++i) {
            const task &t = tasks[active[i]];
            const double rate = (t.J * qdot)(0);
            if (!(side[active[i]] * rate <= vtol)) violations |= 1u << (active.size() - 1 - i);
        }
        const double norm2 = qdot.squaredNorm();
        if (best_norm2 < 0 || violations < best_violations ||
            (violations == best_violations && norm2 > best_norm2)) {
            best.qdot = qdot;
            best.mask = mask;
            best_violations = violations;
            best_norm2 = norm2;
        }
    }
    return best;
}

} // namespace nsb_eigen
