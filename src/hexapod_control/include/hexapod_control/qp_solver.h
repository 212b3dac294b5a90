// Small dense QP solvers behind one interface, for the CBC (Eq. 19):
//   min 1/2 x^T H x + g^T x   s.t.  C x + c0 >= 0.
#pragma once

#include <Eigen/Dense>

#include <memory>
#include <string>

namespace hexapod_control {

struct QpProblem {
  Eigen::MatrixXd H;   ///< n x n, symmetric positive definite
  Eigen::VectorXd g;   ///< n
  Eigen::MatrixXd C;   ///< m x n
  Eigen::VectorXd c0;  ///< m
};

class QpSolver {
 public:
  virtual ~QpSolver() = default;
  /// Solves the problem; x is the solution on success. Returns false on infeasibility or failure.
  virtual bool solve(const QpProblem& qp, Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
};

/// Goldfarb-Idnani dual active set (eiquadprog, LGPL-3, dynamically linked). Exact, ~1 us here.
std::unique_ptr<QpSolver> makeEiquadprogSolver();
/// NLopt's LD_SLSQP, a general NLP solver; slower, used as the independent cross-check.
std::unique_ptr<QpSolver> makeNloptSlsqpSolver(double xtol_rel = 1e-10, int max_eval = 2000);
/// "eiquadprog" or "nlopt_slsqp"; throws hexapod_description::ParameterError (cbc.solver) otherwise.
std::unique_ptr<QpSolver> makeQpSolver(const std::string& name);

}  // namespace hexapod_control
