#include "hexapod_control/qp_solver.h"

#include <hexapod_description/validation.h>

#include <eiquadprog/eiquadprog-fast.hpp>
#include <nlopt.hpp>

#include <stdexcept>

namespace hexapod_control {
namespace {

class EiquadprogSolver : public QpSolver {
 public:
  bool solve(const QpProblem& qp, Eigen::VectorXd& x) override {
    const auto n = static_cast<size_t>(qp.H.rows());
    const auto m = static_cast<size_t>(qp.C.rows());
    if (n != n_ || m != m_) {
      solver_.reset(n, 0, m);
      ce_.resize(0, n);
      ce0_.resize(0);
      n_ = n;
      m_ = m;
    }
    x.resize(static_cast<Eigen::Index>(n));
    const auto status = solver_.solve_quadprog(qp.H, qp.g, ce_, ce0_, qp.C, qp.c0, x);
    return status == eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL && x.allFinite();
  }
  std::string name() const override { return "eiquadprog"; }

 private:
  eiquadprog::solvers::EiquadprogFast solver_;
  Eigen::MatrixXd ce_;
  Eigen::VectorXd ce0_;
  size_t n_ = 0, m_ = 0;
};

class NloptSlsqpSolver : public QpSolver {
 public:
  NloptSlsqpSolver(double xtol, int max_eval) : xtol_(xtol), max_eval_(max_eval) {}
  bool solve(const QpProblem& qp, Eigen::VectorXd& x) override {
    const unsigned n = static_cast<unsigned>(qp.H.rows());
    const unsigned m = static_cast<unsigned>(qp.C.rows());
    // SLSQP is sensitive to scaling: solve for y = x / s with the objective normalised to O(1).
    double s = 1.0;
    if (x.size() == static_cast<Eigen::Index>(n) && x.allFinite() && x.cwiseAbs().maxCoeff() > 1e-9)
      s = x.cwiseAbs().maxCoeff();
    const double k = 1.0 / std::max(1e-12, s * s * qp.H.diagonal().cwiseAbs().maxCoeff());
    QpProblem sc;
    sc.H = k * s * s * qp.H;
    sc.g = k * s * qp.g;
    sc.C = qp.C;
    sc.c0 = qp.c0 / s;
    nlopt::opt opt(nlopt::LD_SLSQP, n);
    opt.set_min_objective(&NloptSlsqpSolver::objective, &sc);
    if (m > 0) opt.add_inequality_mconstraint(&NloptSlsqpSolver::constraints, &sc, std::vector<double>(m, 1e-12));
    opt.set_xtol_rel(xtol_);
    opt.set_ftol_rel(1e-15);
    opt.set_maxeval(max_eval_);
    std::vector<double> v(n, 0.0);
    if (x.size() == static_cast<Eigen::Index>(n) && x.allFinite())
      for (unsigned j = 0; j < n; ++j) v[j] = x[j] / s;
    double f = 0;
    try {
      const nlopt::result r = opt.optimize(v, f);
      if (r < 0 && r != nlopt::ROUNDOFF_LIMITED) return false;
    } catch (const nlopt::roundoff_limited&) {
      // v holds the best point found; accepted below if feasible (common near the optimum of a QP)
    } catch (const std::exception&) {
      return false;
    }
    x = s * Eigen::Map<Eigen::VectorXd>(v.data(), n);
    if (!x.allFinite()) return false;
    return m == 0 || (qp.C * x + qp.c0).minCoeff() > -1e-6;
  }
  std::string name() const override { return "nlopt_slsqp"; }

 private:
  static double objective(unsigned n, const double* xp, double* grad, void* data) {
    const auto& qp = *static_cast<const QpProblem*>(data);
    Eigen::Map<const Eigen::VectorXd> x(xp, n);
    const Eigen::VectorXd hx = qp.H * x;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = hx + qp.g;
    return 0.5 * x.dot(hx) + qp.g.dot(x);
  }
  // NLopt wants c(x) <= 0: c = -(C x + c0).
  static void constraints(unsigned m, double* result, unsigned n, const double* xp, double* grad, void* data) {
    const auto& qp = *static_cast<const QpProblem*>(data);
    Eigen::Map<const Eigen::VectorXd> x(xp, n);
    Eigen::Map<Eigen::VectorXd>(result, m) = -(qp.C * x + qp.c0);
    if (grad) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) = -qp.C;
  }
  double xtol_;
  int max_eval_;
};

}  // namespace

std::unique_ptr<QpSolver> makeEiquadprogSolver() { return std::make_unique<EiquadprogSolver>(); }
std::unique_ptr<QpSolver> makeNloptSlsqpSolver(double xtol_rel, int max_eval) {
  return std::make_unique<NloptSlsqpSolver>(xtol_rel, max_eval);
}
std::unique_ptr<QpSolver> makeQpSolver(const std::string& name) {
  if (name == "eiquadprog") return makeEiquadprogSolver();
  if (name == "nlopt_slsqp") return makeNloptSlsqpSolver();
  hexapod_description::validation::requireOneOf("cbc.solver", name, {"eiquadprog", "nlopt_slsqp"});
  return nullptr;  // not reached
}

}  // namespace hexapod_control
