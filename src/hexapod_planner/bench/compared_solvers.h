// The continuous solvers the benchmark compares (and foothold_optimizer_test checks against the grid
// oracle): the production pair of SolverType, and NLopt's other gradient-based box-constrained algorithms
// through the core's NLopt backend. Only the production pair is selectable in the nodelet.
#pragma once

#include "hexapod_planner/foothold_optimizer.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hexapod_planner {
namespace bench {

struct ComparedSolver {
  std::string name;                                      ///< the BENCH line's name: lbfgs, slsqp, mma, ccsaq, lm
  std::function<std::unique_ptr<FootholdSolver>()> make;  ///< a fresh backend
};

inline std::vector<ComparedSolver> comparedSolvers() {
  auto production = [](SolverType t) { return ComparedSolver{toString(t), [t] { return makeSolver(t); }}; };
  auto nlopt = [](const char* name, const char* algorithm) {
    return ComparedSolver{name, [algorithm] { return makeNloptSolver(algorithm); }};
  };
  return {production(SolverType::kLbfgs), nlopt("slsqp", "LD_SLSQP"), nlopt("mma", "LD_MMA"),
          nlopt("ccsaq", "LD_CCSAQ"), production(SolverType::kLm)};
}

}  // namespace bench
}  // namespace hexapod_planner
