/**
 * @file foothold_optimizer.h
 * @brief Bounded foothold optimisation of one tripod step (paper Section 4.2, Eq. 9-11).
 *
 *   h* = argmin_h  f(h) = alpha * sum_i J(h_i) + (h - h_pre)^T W (h - h_pre),      (Eq. 9)
 *        s.t.  -dh_lim <= h - h_pre <= dh_lim (per axis),
 *   W = beta D + gamma Q,  D = I,  Q = (n I_n - 1 1^T) (x) I_2                          (Eq. 10)
 *
 * with h = [h_0^T h_1^T ...]^T the horizontal footholds of the swinging group in the request's order
 * (Eq. 6). For n = 3 feet Q is exactly the 6x6 matrix printed as Eq. 10, and dh^T Q dh is the sum of
 * the squared pairwise differences of Eq. 11. Two production solvers sit behind one interface
 * (SolverType): NLopt's bounded LBFGS with a lattice seed (the default) and a projected Levenberg-Marquardt
 * (the paper's method); docs/planner.md gives each one's role. Other backends (the benchmark's extra NLopt
 * algorithms, the tests' grid oracle) plug in through FootholdSolver. No ROS in this header.
 */
#pragma once

#include "hexapod_planner/ndci_costmap.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hexapod_planner {

class LatticeSearch;

/// The production solvers (names as accepted by solverFromString()).
enum class SolverType {
  kLbfgs,   ///< "lbfgs": NLopt LD_LBFGS (bounded low-storage BFGS) + lattice seed: the default
  kLm,      ///< "lm":    projected Levenberg-Marquardt in residual form (the paper's method) + lattice seed
};

/// All solver types, in the order above.
const std::vector<SolverType>& allSolvers();
/// "lbfgs", "lm".
std::string toString(SolverType type);
/// Inverse of toString(); throws hexapod_description::ParameterError ("solver = ...") listing the names.
SolverType solverFromString(const std::string& name);

/// Outcome codes; numerically identical to hexapod_msgs/FootholdPlan's STATUS_* constants.
enum class FootholdStatus : std::uint8_t {
  kOk = 0,             ///< converged, or the start was already stationary
  kMaxIterations = 1,  ///< iteration or time limit: the best feasible point found (never worse than h_pre)
  kNoMap = 2,          ///< no (fresh) map: footholds = preplanned (set by the caller, e.g. the nodelet)
  kSolverFailed = 3,   ///< solver error or non-finite values: footholds = preplanned
  kOutOfMap = 4,       ///< a preplanned foothold lies outside the map: footholds = preplanned
};

/// Parameters of FootholdOptimizer (defaults documented; validate() checks the ranges).
struct FootholdOptimizerConfig {
  double alpha = 1.0;   ///< weight of the terrain cost sum_i J(h_i) in Eq. 9 [-], allowed (0, 1e3]
  double beta = 5.0;    ///< weight of D (distance to h_pre) in Eq. 10 [1/m], allowed (0, 1e4]
  double gamma = 2.0;   ///< weight of Q (group moves together) in Eq. 10 [1/m], allowed [0, 1e4]
  double max_adjustment = 0.06;  ///< dh_lim of Eq. 9 per axis [m], allowed (0, 0.5]; 0.03 m is too tight for a 0.12 m strip edge
  SolverType solver = SolverType::kLbfgs;  ///< chosen from the benchmark (docs/planner.md)
  int max_iterations = 200;  ///< objective evaluations (NLopt) / iterations (LM), allowed [1, 100000]
  double max_time = 0.005;   ///< wall-time limit of one solve [s], allowed (0, 10]
  /// Absolute step tolerance [m], allowed (0, 1e-2]. 10 um: far below the foot radius and the map's
  /// resolution; tighter (1e-7) cost LBFGS 15 % more time and LM 30 % with no change in the optimum.
  double x_tolerance = 1e-5;
  double f_tolerance = 1e-10; ///< absolute objective-change tolerance [m], allowed [0, 1e-2]
  /// The start is stationary (solve returns at once) if |projected grad f(h_pre)|_inf <= this [m/m].
  /// Allowed [0, 1e-2].
  double gradient_tolerance = 1e-10;
  /// LM residual offset c [m]: the terrain residual is r_i = sqrt(alpha (J(h_i) + c)), which keeps its
  /// Jacobian bounded where J = 0 (c only adds a constant to f). Allowed (0, 1].
  double lm_residual_offset = 1e-3;
  /// Number of stored gradient pairs of LD_LBFGS, allowed [1, 100]. Set explicitly: NLopt's default
  /// heuristic cost ~0.4 ms per call.
  int lbfgs_memory = 10;
  /// Globalisation of the continuous solvers: also search the box on a lattice of this step [m] (exact,
  /// separable, see LatticeSearch) and, if its best point beats the local optimum found from h_pre,
  /// polish from there too. Catches the other side of an edge, which a local solver started at h_pre
  /// cannot see. The step is capped at dh_lim (>= 3 x 3 points per foot). 0 disables; < 0: the map resolution. Allowed (-inf, 0.1] m. Default 0.04 m (two 2 cm
  /// cells, a 3 x 3 lattice per foot at dh_lim = 0.06 m): in the benchmark it cut LBFGS's mean gap from
  /// 4 % to 1.8 % for ~2 us median (docs/planner.md); the map resolution (7 x 7) gains a little more for 2x the time.
  double seed_step = 0.04;
  /// Starts taken from the seed lattice, allowed [1, 50]: 1 = polish from the lattice optimum only when
  /// it beats the local optimum; k > 1 = polish from each of the k best lattice sums (distinct group
  /// shifts) and keep the best point.
  /// Default 3 (with seed_separation 1.5): in the benchmark 1 candidate gave 96.4 % optimal at 12 us
  /// median, 3 gave 99.2 % at 14 us (docs/planner.md, section 5).
  int seed_candidates = 3;
  /// With seed_candidates > 1, a candidate is polished only if its lattice value is below the best
  /// objective so far plus this margin [m], allowed [0, 10]. Default 1 m = every candidate (a 0.01 m
  /// margin halved the extra time but lost a third of the extra optimal solves).
  double seed_margin = 1.0;
  /// With seed_candidates > 1, a candidate whose every coordinate is within this many lattice steps of
  /// the local optimum from h_pre is skipped (same basin), allowed [0, 10].
  double seed_separation = 1.5;

  /// Throws hexapod_description::ParameterError naming the parameter (`prefix` + field name), its value and
  /// the allowed range.
  void validate(const std::string& prefix = "") const;
};

/// The answer for one step.
struct FootholdResult {
  std::vector<Eigen::Vector3d> footholds;   ///< p*_i [m]: (h*_i, z from the elevation at h*_i, else preplanned z)
  std::vector<Eigen::Vector3d> preplanned;  ///< p_pre,i [m], echoed
  Eigen::VectorXd h;                        ///< h* (2n) [m]
  double cost_before = 0.0;                 ///< f(h_pre) [m]
  double cost_after = 0.0;                  ///< f(h*) [m]
  int iterations = 0;                       ///< solver iterations (NLopt: objective evaluations)
  FootholdStatus status = FootholdStatus::kSolverFailed;
  std::string status_text;
  SolverType solver = SolverType::kLbfgs;
  double solve_time = 0.0;                  ///< wall time of solve() [s]
};

/**
 * @brief The objective of Eq. 9 for one request (terrain costmap, h_pre, W, box). Cheap to build.
 */
class FootholdProblem {
 public:
  FootholdProblem(const NdciCostmap& costmap, const Eigen::VectorXd& h_pre, double alpha, double beta,
                  double gamma, double max_adjustment);
  int dimension() const { return static_cast<int>(h_pre_.size()); }
  int feet() const { return dimension() / 2; }
  /// f(h) of Eq. 9 [m]; if @p gradient is not null it receives grad f (size 2n).
  double value(const double* h, double* gradient) const;
  double value(const Eigen::VectorXd& h) const { return value(h.data(), nullptr); }
  const NdciCostmap& costmap() const { return costmap_; }
  const Eigen::VectorXd& hPre() const { return h_pre_; }
  const Eigen::MatrixXd& W() const { return w_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  double gamma() const { return gamma_; }
  double maxAdjustment() const { return max_adjustment_; }

 private:
  const NdciCostmap& costmap_;
  Eigen::VectorXd h_pre_, lower_, upper_;
  Eigen::MatrixXd w_;
  double alpha_, beta_, gamma_, max_adjustment_;
};

/// W = beta D + gamma Q of Eq. 10 for @p feet feet (2 feet x 2 axes); Eq. 10 verbatim for feet = 3.
Eigen::MatrixXd weightMatrix(int feet, double beta, double gamma);

/**
 * @brief Residual form of Eq. 9 used by the Levenberg-Marquardt solver.
 *
 * r(h) = [ sqrt(alpha (J(h_i) + c)) for each foot i ;  L (h - h_pre) ] with W = L^T L, so that
 * |r(h)|^2 = f(h) + n alpha c (a constant shift: same minimiser). The Jacobian is analytic:
 * dr_i/dh_i = alpha grad J(h_i) / (2 r_i), and the lower block is L.
 * @param l upper-triangular factor with W = L^T L (2n x 2n)
 * @param c residual offset [m] > 0 (FootholdOptimizerConfig::lm_residual_offset)
 * @return |r|^2, NaN if any value is not finite
 */
double lmResiduals(const FootholdProblem& problem, const Eigen::MatrixXd& l, double c, const Eigen::VectorXd& h,
                   Eigen::VectorXd& r, Eigen::MatrixXd& jacobian);

/// What a backend reports; the optimizer turns it into a FootholdResult.
struct SolverOutcome {
  FootholdStatus status = FootholdStatus::kSolverFailed;
  const char* text = "not run";
  int iterations = 0;
};

/// One solver behind the common interface. Built once, reused across solves (not thread-safe).
class FootholdSolver {
 public:
  virtual ~FootholdSolver() = default;
  /// Minimise problem.value over the box starting from (and returning in) @p h, which is h_pre on entry.
  virtual SolverOutcome solve(const FootholdProblem& problem, const FootholdOptimizerConfig& config,
                              Eigen::VectorXd& h) = 0;
  /// True for a solver that searches the whole box itself (the tests' grid oracle): FootholdOptimizer then
  /// runs it even from a stationary start and adds no lattice seed.
  virtual bool searchesWholeBox() const { return false; }
};

/// Factory for the backend of @p type.
std::unique_ptr<FootholdSolver> makeSolver(SolverType type);

/// The NLopt backend with any gradient-based, box-constrained NLopt algorithm by its NLopt name
/// ("LD_LBFGS" is SolverType::kLbfgs; the benchmark compares "LD_SLSQP", "LD_MMA", "LD_CCSAQ").
/// Throws std::invalid_argument for an unknown name.
std::unique_ptr<FootholdSolver> makeNloptSolver(const std::string& algorithm);

/**
 * @brief Solves Eq. 9 for one swing group with the configured solver.
 *
 * Guarantees: the result is within the box, finite and never worse than h_pre (else the preplanned
 * footholds are returned with status kSolverFailed). A start with J(h_pre,i) = 0 for every foot is the
 * global optimum (f >= 0 = f(h_pre)) and returns at once; so does a stationary start without seeding.
 * Not thread-safe (the solver objects are reused); use one instance per thread.
 */
class FootholdOptimizer {
 public:
  /// @throws hexapod_description::ParameterError if @p config is invalid.
  explicit FootholdOptimizer(const FootholdOptimizerConfig& config);
  /// Runs @p solver instead of config.solver, with the same guarantees and seeding (the benchmark's
  /// comparisons, the tests' oracle). @throws hexapod_description::ParameterError if @p config is invalid.
  FootholdOptimizer(const FootholdOptimizerConfig& config, std::unique_ptr<FootholdSolver> solver);
  ~FootholdOptimizer();

  /**
   * @param costmap NDCI costmap of the edge layer
   * @param elevation elevation layer for z (may be null: z = preplanned z)
   * @param preplanned p_pre,i of the swinging feet [m] (any number >= 1; 3 for a tripod)
   * @param max_adjustment dh_lim [m] for this step; <= 0: config().max_adjustment
   */
  FootholdResult solve(const NdciCostmap& costmap, const GridLayer* elevation,
                       const std::vector<Eigen::Vector3d>& preplanned, double max_adjustment = 0.0);

  const FootholdOptimizerConfig& config() const { return config_; }

 private:
  FootholdOptimizerConfig config_;
  std::unique_ptr<FootholdSolver> solver_;
  std::unique_ptr<LatticeSearch> seed_solver_;  // lattice search for the global seed (null if disabled)
  std::vector<Eigen::VectorXd> seeds_;
};

}  // namespace hexapod_planner
