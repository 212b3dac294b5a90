/**
 * @file lattice_search.h
 * @brief Exact minimisation of Eq. 9 over a lattice of the box (the continuous solvers' global seed).
 *
 * f = sum_i [alpha J(h_i) + (beta + gamma n)|dh_i|^2] - gamma |sum_i dh_i|^2: the feet couple only through
 * the sum of their offsets, so the minimum over all (side^2)^n lattice combinations is the minimum over
 * the lattice sums S of (min-plus convolution of the per-foot costs)(S) - gamma |S|^2. Exact, O(n side^4)
 * instead of side^(2n). No ROS in this header.
 */
#pragma once

#include "hexapod_planner/foothold_optimizer.h"

#include <Eigen/Core>

#include <vector>

namespace hexapod_planner {

/// Lattice search over the box h_pre +- dh_lim with spacing `step` (offsets k * step, |k| <= dh_lim / step).
/// Built once, reused across searches (not thread-safe).
class LatticeSearch {
 public:
  /**
   * @brief The lattice point of least f, written to @p h (size 2n).
   * @param step lattice spacing [m] > 0
   * @return kOk, or kSolverFailed if every lattice value is non-finite; iterations = lattice points per foot * n
   */
  SolverOutcome solve(const FootholdProblem& problem, double step, Eigen::VectorXd& h);
  /// After solve() on @p problem: the lattice points of the @p k best lattice sums (distinct group
  /// shifts), best first. Returns how many were written to @p out.
  int candidates(const FootholdProblem& problem, int k, std::vector<Eigen::VectorXd>& out);

 private:
  bool backtrack(const FootholdProblem& problem, int sa, int sb, Eigen::VectorXd& h) const;
  std::vector<std::vector<double>> cost_;    // per foot: c_i over the (2K+1)^2 lattice
  std::vector<std::vector<double>> levels_;  // min-plus partial sums
  std::vector<double> final_;                // f over the lattice sums S
  std::vector<int> order_;
  int side_ = 0, kk_ = 0, level_side_ = 0;
  double step_ = 0.0;
};

}  // namespace hexapod_planner
