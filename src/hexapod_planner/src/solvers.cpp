#include "solvers.h"

#include "hexapod_planner/lattice_search.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexapod_planner {
namespace detail {
namespace {
using Clock = std::chrono::steady_clock;

bool inBox(const FootholdProblem& p, const double* x) {
  for (int k = 0; k < p.dimension(); ++k) {
    if (x[k] < p.lower()[k] - 1e-12 || x[k] > p.upper()[k] + 1e-12) return false;
  }
  return true;
}
}  // namespace

// ---------------------------------------------------------------------------------------------- NLopt
NloptSolver::~NloptSolver() {
  if (opt_) nlopt_destroy(opt_);
}

double NloptSolver::objective(unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<NloptSolver*>(data);
  const double f = self->problem_->value(x, grad);
  ++self->evaluations_;
  if (!std::isfinite(f)) {
    self->non_finite_ = true;
    nlopt_force_stop(self->opt_);
    return std::numeric_limits<double>::max();
  }
  // Track the best feasible point ourselves: whatever NLopt returns (roundoff, time limit), it is used.
  if (f < self->best_f_ && inBox(*self->problem_, x)) {
    self->best_f_ = f;
    std::copy(x, x + n, self->best_x_.begin());
  }
  return f;
}

SolverOutcome NloptSolver::solve(const FootholdProblem& problem, const FootholdOptimizerConfig& config,
                                 Eigen::VectorXd& h) {
  const unsigned n = static_cast<unsigned>(problem.dimension());
  if (!opt_ || dimension_ != n) {
    // Building an nlopt_opt costs more than a typical solve: once per dimension only.
    if (opt_) nlopt_destroy(opt_);
    opt_ = nlopt_create(algorithm_, n);
    if (!opt_) return {FootholdStatus::kSolverFailed, "NLopt: nlopt_create failed", 0};
    nlopt_set_min_objective(opt_, &NloptSolver::objective, this);
    dimension_ = n;
    x_.resize(n);
    lower_.resize(n);
    upper_.resize(n);
    best_x_.resize(n);
  }
  // NLopt's default (0) LBFGS storage heuristic made a call cost ~0.4 ms in isolation (NLopt 2.7.1);
  // an explicit size avoids it. Only LBFGS reads it.
  nlopt_set_vector_storage(opt_, static_cast<unsigned>(config.lbfgs_memory));
  nlopt_set_xtol_abs1(opt_, config.x_tolerance);
  nlopt_set_ftol_abs(opt_, config.f_tolerance);
  nlopt_set_maxeval(opt_, config.max_iterations);
  nlopt_set_maxtime(opt_, config.max_time);
  for (unsigned k = 0; k < n; ++k) {
    x_[k] = h[k];
    lower_[k] = problem.lower()[k];
    upper_[k] = problem.upper()[k];
  }
  nlopt_set_lower_bounds(opt_, lower_.data());
  nlopt_set_upper_bounds(opt_, upper_.data());
  problem_ = &problem;
  best_f_ = std::numeric_limits<double>::infinity();
  evaluations_ = 0;
  non_finite_ = false;

  double f = 0.0;
  const nlopt_result res = nlopt_optimize(opt_, x_.data(), &f);
  problem_ = nullptr;
  SolverOutcome out;
  switch (res) {
    case NLOPT_MAXEVAL_REACHED:
      out = {FootholdStatus::kMaxIterations, "NLopt: evaluation limit reached (best point used)", 0};
      break;
    case NLOPT_MAXTIME_REACHED:
      out = {FootholdStatus::kMaxIterations, "NLopt: time limit reached (best point used)", 0};
      break;
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED: out = {FootholdStatus::kOk, "NLopt: converged", 0}; break;
    case NLOPT_FTOL_REACHED: out = {FootholdStatus::kOk, "NLopt: converged (ftol)", 0}; break;
    case NLOPT_XTOL_REACHED: out = {FootholdStatus::kOk, "NLopt: converged (xtol)", 0}; break;
    case NLOPT_ROUNDOFF_LIMITED: out = {FootholdStatus::kOk, "NLopt: converged (roundoff-limited, best point used)", 0}; break;
    case NLOPT_FORCED_STOP:
      out = {FootholdStatus::kSolverFailed, non_finite_ ? "NLopt: non-finite objective" : "NLopt: forced stop", 0};
      break;
    default: out = {FootholdStatus::kSolverFailed, "NLopt: solver error", 0}; break;
  }
  out.iterations = evaluations_;
  if (out.status == FootholdStatus::kSolverFailed) return out;
  if (!std::isfinite(best_f_)) return {FootholdStatus::kSolverFailed, "NLopt: no feasible evaluation", evaluations_};
  for (unsigned k = 0; k < n; ++k) h[k] = best_x_[k];
  return out;
}

// ------------------------------------------------------------------------------- Levenberg-Marquardt
}  // namespace detail

double lmResiduals(const FootholdProblem& problem, const Eigen::MatrixXd& l, double c, const Eigen::VectorXd& x,
                   Eigen::VectorXd& r, Eigen::MatrixXd& jac) {
  const int feet = problem.feet();
  const int n = problem.dimension();
  const double alpha = problem.alpha();
  r.resize(feet + n);
  jac.setZero(feet + n, n);
  for (int i = 0; i < feet; ++i) {
    double gx = 0.0;
    double gy = 0.0;
    const double j = problem.costmap().evaluate(x[2 * i], x[2 * i + 1], &gx, &gy);
    // Terrain residual r_i = sqrt(alpha (J + c)); J >= 0, so the root is real and its slope bounded.
    const double ri = std::sqrt(alpha * (std::max(j, 0.0) + c));
    r[i] = ri;
    jac(i, 2 * i) = alpha * gx / (2.0 * ri);
    jac(i, 2 * i + 1) = alpha * gy / (2.0 * ri);
  }
  // Balance residual L dh with W = L^T L.
  r.tail(n).noalias() = l * (x - problem.hPre());
  jac.bottomRows(n) = l;
  const double value = r.squaredNorm();
  return std::isfinite(value) && jac.allFinite() ? value : std::numeric_limits<double>::quiet_NaN();
}

namespace detail {

SolverOutcome LmSolver::solve(const FootholdProblem& problem, const FootholdOptimizerConfig& config,
                              Eigen::VectorXd& h) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(config.max_time));
  const int n = problem.dimension();
  if (l_feet_ != problem.feet() || l_beta_ != problem.beta() || l_gamma_ != problem.gamma()) {
    Eigen::LLT<Eigen::MatrixXd> llt(problem.W());
    if (llt.info() != Eigen::Success) return {FootholdStatus::kSolverFailed, "LM: W is not positive definite", 0};
    l_ = llt.matrixU();
    l_feet_ = problem.feet();
    l_beta_ = problem.beta();
    l_gamma_ = problem.gamma();
  }
  const double c = config.lm_residual_offset;
  const Eigen::VectorXd& lo = problem.lower();
  const Eigen::VectorXd& up = problem.upper();

  double cost = lmResiduals(problem, l_, c, h, r_, jac_);
  if (!std::isfinite(cost)) return {FootholdStatus::kSolverFailed, "LM: non-finite residuals", 0};
  hess_.noalias() = jac_.transpose() * jac_;
  g_.noalias() = jac_.transpose() * r_;  // = grad f / 2
  double mu = 1e-3 * hess_.diagonal().maxCoeff();
  double nu = 2.0;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free(n);
  for (int it = 1; it <= config.max_iterations; ++it) {
    // Converged when the projected gradient of f = |r|^2 (2 g) vanishes.
    double pg = 0.0;
    for (int k = 0; k < n; ++k) {
      const double moved = std::clamp(h[k] - 2.0 * g_[k], lo[k], up[k]) - h[k];
      pg = std::max(pg, std::abs(moved));
      // Active set: at a bound with the gradient pushing outwards; those variables stay fixed.
      free[k] = !((h[k] <= lo[k] && g_[k] > 0.0) || (h[k] >= up[k] && g_[k] < 0.0));
    }
    if (pg <= config.gradient_tolerance) return {FootholdStatus::kOk, "LM: converged (projected gradient)", it - 1};
    if (Clock::now() > deadline) return {FootholdStatus::kMaxIterations, "LM: time limit reached (best point used)", it - 1};

    // Damped Gauss-Newton step on the free variables: (H_FF + mu diag H_FF) d_F = -g_F (Marquardt scaling).
    Eigen::MatrixXd a = hess_;
    for (int k = 0; k < n; ++k) {
      a(k, k) += mu * hess_(k, k);
      if (!free[k]) {
        a.row(k).setZero();
        a.col(k).setZero();
        a(k, k) = 1.0;
      }
    }
    Eigen::VectorXd rhs = -g_;
    for (int k = 0; k < n; ++k) {
      if (!free[k]) rhs[k] = 0.0;
    }
    step_ = a.ldlt().solve(rhs);
    x_new_ = (h + step_).cwiseMax(lo).cwiseMin(up);  // projection onto the box
    const Eigen::VectorXd d = x_new_ - h;
    if (d.lpNorm<Eigen::Infinity>() < config.x_tolerance) return {FootholdStatus::kOk, "LM: converged (step)", it};
    // Gain ratio against the Gauss-Newton model of |r + J d|^2 along the projected step.
    const double predicted = -(2.0 * g_.dot(d) + d.dot(hess_ * d));
    const double cost_new = lmResiduals(problem, l_, c, x_new_, r_new_, jac_new_);
    if (!std::isfinite(cost_new)) return {FootholdStatus::kSolverFailed, "LM: non-finite residuals", it};
    const double actual = cost - cost_new;
    if (predicted > 0.0 && actual > 0.0) {
      const double rho = actual / predicted;
      h = x_new_;
      cost = cost_new;
      r_.swap(r_new_);
      jac_.swap(jac_new_);
      hess_.noalias() = jac_.transpose() * jac_;
      g_.noalias() = jac_.transpose() * r_;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (actual <= config.f_tolerance) return {FootholdStatus::kOk, "LM: converged (f)", it};
    } else {
      mu *= nu;
      nu *= 2.0;
      if (mu > 1e16) return {FootholdStatus::kOk, "LM: converged (no descent at any damping)", it};
    }
  }
  return {FootholdStatus::kMaxIterations, "LM: iteration limit reached (best point used)", config.max_iterations};
}

}  // namespace detail

// ------------------------------------------------------------------------------------- lattice search
SolverOutcome LatticeSearch::solve(const FootholdProblem& problem, double step, Eigen::VectorXd& h) {
  const int kk = static_cast<int>(std::floor(problem.maxAdjustment() / step + 1e-9));
  const int side = 2 * kk + 1;
  const int feet = problem.feet();
  const double alpha = problem.alpha();
  const double gamma = problem.gamma();
  const double a = problem.beta() + gamma * feet;
  // The separable shortcut of lattice_search.h: per-foot costs, min-plus convolutions, minus the coupling.
  cost_.resize(feet);
  for (int i = 0; i < feet; ++i) {
    cost_[i].resize(static_cast<std::size_t>(side) * side);
    const Eigen::Vector2d start(problem.hPre()[2 * i] - kk * step, problem.hPre()[2 * i + 1] - kk * step);
    problem.costmap().evaluateLattice(start, step, side, side, cost_[i].data());  // J on the lattice
    for (int p = 0; p < side; ++p) {
      const double dx = (p - kk) * step;
      for (int q = 0; q < side; ++q) {
        const double dy = (q - kk) * step;
        double& c = cost_[i][p * side + q];
        c = alpha * c + a * (dx * dx + dy * dy);
      }
    }
  }
  levels_.resize(feet);
  levels_[0] = cost_[0];
  int level_side = side;
  for (int i = 1; i < feet; ++i) {
    const int new_side = level_side + side - 1;
    std::vector<double>& out = levels_[i];
    out.assign(static_cast<std::size_t>(new_side) * new_side, std::numeric_limits<double>::infinity());
    const std::vector<double>& prev = levels_[i - 1];
    const std::vector<double>& ci = cost_[i];
    // out(S + d) = min(out(S + d), prev(S) + c_i(d)): for each offset d, one shifted min over prev
    // (long, branch-free inner loops).
    for (int p = 0; p < side; ++p) {
      for (int q = 0; q < side; ++q) {
        const double c = ci[static_cast<std::size_t>(p) * side + q];
        for (int pa = 0; pa < level_side; ++pa) {
          double* o = &out[static_cast<std::size_t>(pa + p) * new_side + q];
          const double* m = &prev[static_cast<std::size_t>(pa) * level_side];
          for (int pb = 0; pb < level_side; ++pb) o[pb] = std::min(o[pb], m[pb] + c);
        }
      }
    }
    level_side = new_side;
  }
  // Final: subtract the coupling of the summed offset; keep every lattice sum's value for candidates().
  const int offset = feet * kk;
  const std::vector<double>& last = levels_[feet - 1];
  final_.resize(static_cast<std::size_t>(level_side) * level_side);
  std::size_t best_index = 0;
  for (int sa = 0; sa < level_side; ++sa) {
    const double sx = (sa - offset) * step;
    for (int sb = 0; sb < level_side; ++sb) {
      const double sy = (sb - offset) * step;
      const std::size_t idx = static_cast<std::size_t>(sa) * level_side + sb;
      final_[idx] = last[idx] - gamma * (sx * sx + sy * sy);
      if (final_[idx] < final_[best_index]) best_index = idx;
    }
  }
  side_ = side;
  kk_ = kk;
  step_ = step;
  level_side_ = level_side;
  if (!std::isfinite(final_[best_index])) return {FootholdStatus::kSolverFailed, "lattice: non-finite objective", feet * side * side};
  if (!backtrack(problem, static_cast<int>(best_index) / level_side, static_cast<int>(best_index) % level_side, h)) {
    return {FootholdStatus::kSolverFailed, "lattice: backtracking failed", feet * side * side};
  }
  return {FootholdStatus::kOk, "lattice: exhaustive search", feet * side * side};
}

bool LatticeSearch::backtrack(const FootholdProblem& problem, int sa, int sb, Eigen::VectorXd& h) const {
  // Find each foot's offset that realises the stored minimum (recomputed bit-identically).
  const int side = side_, kk = kk_;
  for (int i = problem.feet() - 1; i >= 1; --i) {
    const int prev_side = side + (i - 1) * (side - 1);
    const std::vector<double>& prev = levels_[i - 1];
    const double target = levels_[i][static_cast<std::size_t>(sa) * (prev_side + side - 1) + sb];
    bool found = false;
    for (int p = 0; p < side && !found; ++p) {
      for (int q = 0; q < side && !found; ++q) {
        const int ra = sa - p;
        const int rb = sb - q;
        if (ra < 0 || rb < 0 || ra >= prev_side || rb >= prev_side) continue;
        if (prev[static_cast<std::size_t>(ra) * prev_side + rb] + cost_[i][p * side + q] == target) {
          h[2 * i] = problem.hPre()[2 * i] + (p - kk) * step_;
          h[2 * i + 1] = problem.hPre()[2 * i + 1] + (q - kk) * step_;
          sa = ra;
          sb = rb;
          found = true;
        }
      }
    }
    if (!found) return false;
  }
  h[0] = problem.hPre()[0] + (sa - kk) * step_;
  h[1] = problem.hPre()[1] + (sb - kk) * step_;
  return true;
}

int LatticeSearch::candidates(const FootholdProblem& problem, int k, std::vector<Eigen::VectorXd>& out) {
  // The k best lattice sums S (distinct group shifts), each with its best per-foot split.
  order_.resize(final_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  const int count = std::min<int>(k, static_cast<int>(order_.size()));
  std::partial_sort(order_.begin(), order_.begin() + count, order_.end(),
                    [this](int a, int b) { return final_[a] < final_[b]; });
  out.resize(count);
  int found = 0;
  for (int c = 0; c < count; ++c) {
    out[found] = problem.hPre();
    if (std::isfinite(final_[order_[c]]) &&
        backtrack(problem, order_[c] / level_side_, order_[c] % level_side_, out[found]))
      ++found;
  }
  out.resize(found);
  return found;
}

}  // namespace hexapod_planner
