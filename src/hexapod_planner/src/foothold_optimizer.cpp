#include "hexapod_planner/foothold_optimizer.h"

#include "hexapod_planner/lattice_search.h"
#include "solvers.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hexapod_planner {
namespace {

struct SolverName {
  SolverType type;
  const char* name;
};
constexpr SolverName kSolverNames[] = {{SolverType::kLbfgs, "lbfgs"}, {SolverType::kLm, "lm"}};

}  // namespace

const std::vector<SolverType>& allSolvers() {
  static const std::vector<SolverType> all = {SolverType::kLbfgs, SolverType::kLm};
  return all;
}

std::string toString(SolverType type) {
  for (const SolverName& s : kSolverNames) {
    if (s.type == type) return s.name;
  }
  return "unknown";
}

SolverType solverFromString(const std::string& name) {
  std::vector<std::string> names;
  for (const SolverName& s : kSolverNames) {
    if (name == s.name) return s.type;
    names.emplace_back(s.name);
  }
  hexapod_description::validation::requireOneOf("solver", name, names);  // throws: name is none of them
  return SolverType::kLbfgs;
}

void FootholdOptimizerConfig::validate(const std::string& prefix) const {
  namespace v = hexapod_description::validation;
  v::requireRangeOpenLow(prefix + "alpha", alpha, 0.0, 1e3);
  v::requireRangeOpenLow(prefix + "beta", beta, 0.0, 1e4, "1/m");
  v::requireRange(prefix + "gamma", gamma, 0.0, 1e4, "1/m");
  v::requireRangeOpenLow(prefix + "max_adjustment", max_adjustment, 0.0, 0.5, "m");
  v::requireRange(prefix + "max_iterations", max_iterations, 1, 100000);
  v::requireRangeOpenLow(prefix + "max_time", max_time, 0.0, 10.0, "s");
  v::requireRangeOpenLow(prefix + "x_tolerance", x_tolerance, 0.0, 1e-2, "m");
  v::requireRange(prefix + "f_tolerance", f_tolerance, 0.0, 1e-2, "m");
  v::requireRange(prefix + "gradient_tolerance", gradient_tolerance, 0.0, 1e-2);
  v::requireRangeOpenLow(prefix + "lm_residual_offset", lm_residual_offset, 0.0, 1.0, "m");
  v::requireRange(prefix + "seed_margin", seed_margin, 0.0, 10.0, "m");
  v::requireRange(prefix + "seed_separation", seed_separation, 0.0, 10.0, "lattice steps");
  v::requireRange(prefix + "seed_candidates", seed_candidates, 1, 50);
  v::requireRange(prefix + "lbfgs_memory", lbfgs_memory, 1, 100);
  if (!(std::isfinite(seed_step) && seed_step <= 0.1))
    throw hexapod_description::ParameterError(prefix + "seed_step", v::toText(seed_step),
                                              "(-inf, 0.1] m (0: off, < 0: map resolution)");
  if (toString(solver) == "unknown")
    throw hexapod_description::ParameterError(prefix + "solver", v::toText(static_cast<int>(solver)), "a SolverType");
}

Eigen::MatrixXd weightMatrix(int feet, double beta, double gamma) {
  const int n = 2 * feet;
  Eigen::MatrixXd w = beta * Eigen::MatrixXd::Identity(n, n);  // beta D
  for (int i = 0; i < feet; ++i) {
    for (int j = 0; j < feet; ++j) {
      const double q = (i == j) ? double(feet - 1) : -1.0;  // Eq. 10: 2 on the diagonal, -1 off, per axis
      w(2 * i, 2 * j) += gamma * q;
      w(2 * i + 1, 2 * j + 1) += gamma * q;
    }
  }
  return w;
}

FootholdProblem::FootholdProblem(const NdciCostmap& costmap, const Eigen::VectorXd& h_pre, double alpha,
                                 double beta, double gamma, double max_adjustment)
    : costmap_(costmap),
      h_pre_(h_pre),
      lower_(h_pre.array() - max_adjustment),
      upper_(h_pre.array() + max_adjustment),
      w_(weightMatrix(static_cast<int>(h_pre.size() / 2), beta, gamma)),
      alpha_(alpha),
      beta_(beta),
      gamma_(gamma),
      max_adjustment_(max_adjustment) {}

double FootholdProblem::value(const double* h, double* gradient) const {
  const int n = feet();
  // dh^T W dh = beta sum|dh_i|^2 + gamma (n sum|dh_i|^2 - |sum dh_i|^2)   (Eq. 10-11, per axis)
  double f = 0.0;
  double sum_sq = 0.0;
  double sx = 0.0;
  double sy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dx = h[2 * i] - h_pre_[2 * i];
    const double dy = h[2 * i + 1] - h_pre_[2 * i + 1];
    sum_sq += dx * dx + dy * dy;
    sx += dx;
    sy += dy;
    if (gradient) {
      double gx = 0.0;
      double gy = 0.0;
      f += alpha_ * costmap_.evaluate(h[2 * i], h[2 * i + 1], &gx, &gy);
      gradient[2 * i] = alpha_ * gx;
      gradient[2 * i + 1] = alpha_ * gy;
    } else {
      f += alpha_ * costmap_.evaluate(h[2 * i], h[2 * i + 1], nullptr, nullptr);
    }
  }
  const double a = beta_ + gamma_ * n;
  f += a * sum_sq - gamma_ * (sx * sx + sy * sy);
  if (gradient) {
    for (int i = 0; i < n; ++i) {
      gradient[2 * i] += 2.0 * (a * (h[2 * i] - h_pre_[2 * i]) - gamma_ * sx);
      gradient[2 * i + 1] += 2.0 * (a * (h[2 * i + 1] - h_pre_[2 * i + 1]) - gamma_ * sy);
    }
  }
  return f;
}

std::unique_ptr<FootholdSolver> makeSolver(SolverType type) {
  switch (type) {
    case SolverType::kLbfgs: return std::make_unique<detail::NloptSolver>(NLOPT_LD_LBFGS);
    case SolverType::kLm: return std::make_unique<detail::LmSolver>();
  }
  throw std::invalid_argument("makeSolver: unknown SolverType");
}

std::unique_ptr<FootholdSolver> makeNloptSolver(const std::string& algorithm) {
  const nlopt_algorithm a = nlopt_algorithm_from_string(algorithm.c_str());
  if (static_cast<int>(a) < 0) throw std::invalid_argument("makeNloptSolver: unknown NLopt algorithm '" + algorithm + "'");
  return std::make_unique<detail::NloptSolver>(a);
}

FootholdOptimizer::FootholdOptimizer(const FootholdOptimizerConfig& config)
    : FootholdOptimizer(config, (config.validate(), makeSolver(config.solver))) {}

FootholdOptimizer::FootholdOptimizer(const FootholdOptimizerConfig& config, std::unique_ptr<FootholdSolver> solver)
    : config_(config), solver_(std::move(solver)) {
  config_.validate();
  if (!solver_) throw std::invalid_argument("FootholdOptimizer: null solver");
  if (!solver_->searchesWholeBox() && config_.seed_step != 0.0) seed_solver_ = std::make_unique<LatticeSearch>();
}

FootholdOptimizer::~FootholdOptimizer() = default;

FootholdResult FootholdOptimizer::solve(const NdciCostmap& costmap, const GridLayer* elevation,
                                        const std::vector<Eigen::Vector3d>& preplanned, double max_adjustment) {
  const auto t0 = std::chrono::steady_clock::now();
  FootholdResult result;
  result.solver = config_.solver;
  result.preplanned = preplanned;
  result.footholds = preplanned;
  const int n = static_cast<int>(preplanned.size());
  auto finish = [&](FootholdStatus status, const char* text) {
    result.status = status;
    result.status_text = text;
    result.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  Eigen::VectorXd h_pre(2 * n);
  for (int i = 0; i < n; ++i) h_pre.segment<2>(2 * i) = preplanned[i].head<2>();
  result.h = h_pre;
  if (n == 0) return finish(FootholdStatus::kSolverFailed, "no footholds in the request");
  const double lim = max_adjustment > 0.0 ? max_adjustment : config_.max_adjustment;
  if (!(lim <= 0.5) || !std::isfinite(lim)) return finish(FootholdStatus::kSolverFailed, "max_adjustment outside (0, 0.5] m");
  for (const Eigen::Vector3d& p : preplanned) {
    if (!p.head<2>().allFinite()) return finish(FootholdStatus::kSolverFailed, "non-finite preplanned foothold");
  }
  for (const Eigen::Vector3d& p : preplanned) {
    if (!costmap.geometry().contains(p.head<2>())) {
      return finish(FootholdStatus::kOutOfMap, "a preplanned foothold lies outside the map");
    }
  }

  const FootholdProblem problem(costmap, h_pre, config_.alpha, config_.beta, config_.gamma, lim);
  Eigen::VectorXd grad(2 * n);
  const double f0 = problem.value(h_pre.data(), grad.data());
  result.cost_before = f0;
  result.cost_after = f0;
  if (!std::isfinite(f0) || !grad.allFinite()) return finish(FootholdStatus::kSolverFailed, "non-finite objective at h_pre");

  SolverOutcome outcome;
  Eigen::VectorXd h = h_pre;
  // At h_pre the quadratic term is zero, so f0 = alpha * sum_i J(h_pre,i).
  const bool zero_cost = f0 <= 0.0;
  const bool stationary = grad.lpNorm<Eigen::Infinity>() <= config_.gradient_tolerance;
  const bool global = solver_->searchesWholeBox();
  if (!global && (zero_cost || (stationary && !seed_solver_))) {
    // J >= 0 and the quadratic >= 0: with J(h_pre) = 0 the start is the global optimum. A stationary
    // start (h_pre is interior, so the projected gradient is the gradient) gives a local solver nothing.
    outcome = {FootholdStatus::kOk, "start already stationary", 0};
  } else {
    try {
      if (!stationary || global) outcome = solver_->solve(problem, config_, h);
      else outcome = {FootholdStatus::kOk, "start already stationary", 0};
      if (seed_solver_ && (outcome.status == FootholdStatus::kOk || outcome.status == FootholdStatus::kMaxIterations)) {
        const double f_local = problem.value(h);
        const Eigen::VectorXd h_local = h;
        Eigen::VectorXd seed = h_pre;
        // The lattice never gets coarser than the box: at least {-lim, 0, +lim} per axis.
        const double seed_step = std::min(config_.seed_step > 0.0 ? config_.seed_step : costmap.geometry().resolution, lim);
        const SolverOutcome seeded = seed_solver_->solve(problem, seed_step, seed);
        outcome.iterations += seeded.iterations;
        if (seeded.status == FootholdStatus::kOk) {
          // One candidate: polish from the lattice optimum only if it beats the local optimum (another
          // basin). Several: polish from each of the best lattice sums; keep whichever point is best.
          if (config_.seed_candidates > 1) {
            seed_solver_->candidates(problem, config_.seed_candidates, seeds_);
          } else {
            seeds_.clear();
            if (problem.value(seed) < f_local) seeds_.push_back(seed);
          }
          double f_best = f_local;
          for (const Eigen::VectorXd& start : seeds_) {
            const double f_start = problem.value(start);  // once per candidate: the checks below reuse it
            // A lattice point much worse than the best point so far is unlikely to sit in a better basin.
            if (config_.seed_candidates > 1 && f_start > f_best + config_.seed_margin) continue;
            // A candidate close to the local optimum and not better than it most likely lies in its basin.
            if (config_.seed_candidates > 1 && f_start >= f_best &&
                (start - h_local).lpNorm<Eigen::Infinity>() < config_.seed_separation * seed_step)
              continue;
            // max_time bounds the whole solve: each polish gets what is left.
            FootholdOptimizerConfig polish_config = config_;
            polish_config.max_time =
                config_.max_time - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (polish_config.max_time <= 0.0) {
              outcome.status = FootholdStatus::kMaxIterations;
              outcome.text = "time limit reached while polishing seeds (best point used)";
              break;
            }
            Eigen::VectorXd polished = start;
            const SolverOutcome second = solver_->solve(problem, polish_config, polished);
            outcome.iterations += second.iterations;
            const bool usable = second.status == FootholdStatus::kOk || second.status == FootholdStatus::kMaxIterations;
            const double f_polished = usable ? problem.value(polished) : std::numeric_limits<double>::infinity();
            const bool take_polished = f_polished < f_start;
            const double f_candidate = take_polished ? f_polished : f_start;
            if (f_candidate < f_best) {
              f_best = f_candidate;
              h = take_polished ? polished : start;
              if (usable) outcome.text = second.text;
              if (second.status == FootholdStatus::kMaxIterations) outcome.status = second.status;
            }
          }
        }
      }
    } catch (const std::exception&) {
      outcome = {FootholdStatus::kSolverFailed, "solver threw an exception", 0};
    }
  }
  result.iterations = outcome.iterations;
  if (outcome.status != FootholdStatus::kOk && outcome.status != FootholdStatus::kMaxIterations) {
    return finish(outcome.status, outcome.text);
  }
  if (h.size() != 2 * n || !h.allFinite()) return finish(FootholdStatus::kSolverFailed, "solver returned non-finite footholds");
  // Remove round-off outside the box (a solver may land 1 ulp out), then verify.
  h = h.cwiseMax(problem.lower()).cwiseMin(problem.upper());
  const double f1 = problem.value(h);
  if (!std::isfinite(f1)) return finish(FootholdStatus::kSolverFailed, "non-finite objective at the solution");
  if (f1 > f0) {
    // Never worse than h_pre: keep the preplanned footholds (not a failure: h_pre is feasible).
    return finish(outcome.status, "no improvement over h_pre");
  }
  result.h = h;
  result.cost_after = f1;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d hi = h.segment<2>(2 * i);
    const double z = elevation ? elevation->interpolate(hi) : std::numeric_limits<double>::quiet_NaN();
    result.footholds[i] = {hi.x(), hi.y(), std::isfinite(z) ? z : preplanned[i].z()};
  }
  return finish(outcome.status, outcome.text);
}

}  // namespace hexapod_planner
