// Test oracle (also used by the benchmark): exhaustive search of Eq. 9 over a lattice of the box, as a
// FootholdSolver. Exact on its lattice (the separable shortcut of LatticeSearch, checked against brute
// force in foothold_optimizer_test), so the continuous production solvers are compared against it.
#pragma once

#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/lattice_search.h"

namespace hexapod_planner {
namespace test {

class GridOracle : public FootholdSolver {
 public:
  /// @param step lattice spacing [m]; <= 0: the map resolution
  explicit GridOracle(double step = 0.0) : step_(step) {}
  SolverOutcome solve(const FootholdProblem& problem, const FootholdOptimizerConfig&, Eigen::VectorXd& h) override {
    const double step = step_ > 0.0 ? step_ : problem.costmap().geometry().resolution;
    const SolverOutcome out = lattice_.solve(problem, step, h);
    return out.status == FootholdStatus::kOk ? SolverOutcome{FootholdStatus::kOk, "grid: exhaustive lattice search", out.iterations}
                                             : out;
  }
  bool searchesWholeBox() const override { return true; }

 private:
  double step_;
  LatticeSearch lattice_;
};

}  // namespace test
}  // namespace hexapod_planner
