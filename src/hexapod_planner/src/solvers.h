// Internal: the solver backends behind FootholdSolver (not installed).
#pragma once

#include "hexapod_planner/foothold_optimizer.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <nlopt.h>

#include <chrono>
#include <memory>
#include <vector>

namespace hexapod_planner {
namespace detail {

/// NLopt gradient-based algorithm with box bounds, through NLopt's C API: the C++ wrapper reports
/// NLOPT_ROUNDOFF_LIMITED (LBFGS's usual exit) as an exception, and throwing cost ~10 us per solve here.
/// The nlopt_opt object is built once per dimension.
class NloptSolver : public FootholdSolver {
 public:
  explicit NloptSolver(nlopt_algorithm algorithm) : algorithm_(algorithm) {}
  ~NloptSolver() override;
  NloptSolver(const NloptSolver&) = delete;
  NloptSolver& operator=(const NloptSolver&) = delete;
  SolverOutcome solve(const FootholdProblem& problem, const FootholdOptimizerConfig& config,
                      Eigen::VectorXd& h) override;

 private:
  static double objective(unsigned n, const double* x, double* grad, void* data);
  nlopt_algorithm algorithm_;
  nlopt_opt opt_ = nullptr;
  unsigned dimension_ = 0;
  std::vector<double> x_, lower_, upper_, best_x_;
  const FootholdProblem* problem_ = nullptr;
  double best_f_ = 0.0;
  int evaluations_ = 0;
  bool non_finite_ = false;
};

/// Projected Levenberg-Marquardt on the residual form of Eq. 9 (see docs/planner.md).
class LmSolver : public FootholdSolver {
 public:
  SolverOutcome solve(const FootholdProblem& problem, const FootholdOptimizerConfig& config,
                      Eigen::VectorXd& h) override;

 private:
  Eigen::MatrixXd l_;  // W = L^T L (upper-triangular Cholesky factor)
  int l_feet_ = -1;
  double l_beta_ = 0.0, l_gamma_ = 0.0;
  Eigen::VectorXd r_, r_new_, g_, x_new_, step_;
  Eigen::MatrixXd jac_, jac_new_, hess_;
};

}  // namespace detail
}  // namespace hexapod_planner
