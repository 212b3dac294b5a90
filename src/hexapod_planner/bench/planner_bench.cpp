// Benchmark of the planner core: NDCI query time, one full solve per solver, the lattice
// search baseline at map resolution and at 1 cm, objective gaps against the best found by any method,
// and the fraction of nominal feet on an edge before/after. Own timing loop (steady_clock), prints
// percentiles as `BENCH <name> key=value ...` lines for `make bench`.
//
// Map: 100 x 50 cells of 2 cm with the paper's irregular strips (0.2 m wide, 0.12 m high, Section 6);
// edge layer = max |height difference| to the 8 neighbours. Problems: random tripods (nominal stance of
// the launch convention, random body position, yaw +-0.3 rad, random group), every box inside the map.
// Methods: each continuous solver of bench/compared_solvers.h (the production lbfgs and lm, NLopt's slsqp,
// mma, ccsaq) purely local from h_pre (seed off) and "<solver>_seeded" with the default seeding, the grid
// oracle of the tests (test/grid_oracle.h) at 2 cm and 1 cm, "default" (FootholdOptimizerConfig{}) and
// "fast" (the default with one seed candidate, INFO only).
// Usage: hexapod_planner_bench [problems=10000]. Exploration knobs (environment, not used by make bench):
// BENCH_SIGMA (cells), BENCH_MAX_YAW (rad), BENCH_SEED (seed_step of the defaults / _seeded),
// BENCH_CANDIDATES, BENCH_SEEDED_CANDIDATES, BENCH_MARGIN, BENCH_SEPARATION, BENCH_XTOL, BENCH_FTOL.
#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"
#include "hexapod_planner/synthetic_terrain.h"

#include "compared_solvers.h"
#include "grid_oracle.h"

#include <hexapod_description/statistics.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace hexapod_planner;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kEdgeThreshold = 0.02;  // [m] J above this = "on an edge" (~ within 3 cm of a 0.12 m step)
constexpr double kOptimalTolerance = 1e-6;

using hexapod_description::percentile;

struct Method {
  std::string name;
  FootholdOptimizerConfig config;
  std::function<std::unique_ptr<FootholdSolver>()> make;  ///< the backend; empty: config.solver
  std::vector<double> time_us, cost;
  std::vector<std::vector<Eigen::Vector3d>> footholds;
};

}  // namespace

int main(int argc, char** argv) {
  const int problems = argc > 1 ? std::max(100, std::atoi(argv[1])) : 10000;
  GridGeometry g;
  g.resolution = 0.02;
  g.rows = 100;
  g.cols = 50;
  const GridLayer elevation = makeBoxElevation(g, makeStrips(g, 7, std::getenv("BENCH_MAX_YAW") ? std::atof(std::getenv("BENCH_MAX_YAW")) : 0.25));
  const GridLayer edge = edgeMapFromElevation(elevation);
  NdciConfig ndci;
  if (std::getenv("BENCH_SIGMA")) ndci.sigma_x_cells = ndci.sigma_y_cells = std::atof(std::getenv("BENCH_SIGMA"));
  const NdciCostmap costmap(edge, ndci);
  FootholdOptimizerConfig defaults;
  if (std::getenv("BENCH_XTOL")) defaults.x_tolerance = std::atof(std::getenv("BENCH_XTOL"));
  if (std::getenv("BENCH_CANDIDATES")) defaults.seed_candidates = std::atoi(std::getenv("BENCH_CANDIDATES"));
  if (std::getenv("BENCH_SEPARATION")) defaults.seed_separation = std::atof(std::getenv("BENCH_SEPARATION"));
  if (std::getenv("BENCH_MARGIN")) defaults.seed_margin = std::atof(std::getenv("BENCH_MARGIN"));
  if (std::getenv("BENCH_FTOL")) defaults.f_tolerance = std::atof(std::getenv("BENCH_FTOL"));

  // ------------------------------------------------------------------ one J + grad J query
  {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> ux(0.0, g.rows * g.resolution), uy(0.0, g.cols * g.resolution);
    constexpr int kBatch = 16;
    std::vector<Eigen::Vector2d> pts(200000);
    for (auto& p : pts) p = {ux(rng), uy(rng)};
    std::vector<double> ns;
    double sink = 0.0;
    for (int rep = 0; rep < 2; ++rep) {  // first pass warms caches
      ns.clear();
      for (std::size_t k = 0; k + kBatch <= pts.size(); k += kBatch) {
        const auto t0 = Clock::now();
        for (int b = 0; b < kBatch; ++b) {
          double gx, gy;
          sink += costmap.evaluate(pts[k + b].x(), pts[k + b].y(), &gx, &gy) + gx + gy;
        }
        ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / kBatch);
      }
    }
    std::printf("BENCH planner.query median_ns=%.1f p99_ns=%.1f\n", percentile(ns, 0.5), percentile(ns, 0.99));
    std::printf("INFO query: %zu batches of %d random points (time per query = batch time / %d), sink %.3f\n", ns.size(),
                kBatch, kBatch, sink);
  }

  // ------------------------------------------------------------------ problems
  std::vector<std::vector<Eigen::Vector3d>> requests;
  {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> ux(0.0, g.rows * g.resolution), uy(0.0, g.cols * g.resolution);
    std::uniform_real_distribution<double> uyaw(-0.3, 0.3);
    const double m = defaults.max_adjustment;
    while (static_cast<int>(requests.size()) < problems) requests.push_back(randomTripod(g, rng, m));
  }

  std::vector<Method> methods;
  for (const bench::ComparedSolver& solver : bench::comparedSolvers()) {
    Method local{solver.name, defaults, solver.make, {}, {}, {}};
    local.config.seed_step = 0.0;  // purely local from h_pre
    methods.push_back(local);
    Method seeded{solver.name + "_seeded", defaults, solver.make, {}, {}, {}};  // + the default lattice seed
    if (seeded.config.seed_step == 0.0) seeded.config.seed_step = 0.04;
    seeded.config.seed_candidates = defaults.seed_candidates;  // the default seeding, whatever the knobs
    if (std::getenv("BENCH_SEEDED_CANDIDATES")) seeded.config.seed_candidates = std::atoi(std::getenv("BENCH_SEEDED_CANDIDATES"));
    if (std::getenv("BENCH_SEED")) seeded.config.seed_step = std::atof(std::getenv("BENCH_SEED"));  // + lattice seed
    methods.push_back(seeded);
  }
  for (const auto& [name, step] : {std::pair<const char*, double>{"grid.map_resolution", g.resolution}, {"grid.1cm", 0.01}})
    methods.push_back({name, defaults, [step = step] { return std::make_unique<test::GridOracle>(step); }, {}, {}, {}});
  Method fast{"fast", defaults, {}, {}, {}, {}};  // the default with a single seed candidate
  fast.config.seed_candidates = 1;
  methods.push_back(fast);
  Method def{"default", defaults, {}, {}, {}, {}};
  methods.push_back(def);

  int failures = 0;
  for (Method& method : methods) {
    const auto optimizer = method.make ? std::make_unique<FootholdOptimizer>(method.config, method.make())
                                       : std::make_unique<FootholdOptimizer>(method.config);
    FootholdOptimizer& opt = *optimizer;
    for (int k = 0; k < 200; ++k) opt.solve(costmap, &elevation, requests[k]);  // warm-up
    for (const auto& feet : requests) {
      const auto t0 = Clock::now();
      const FootholdResult res = opt.solve(costmap, &elevation, feet);
      method.time_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      method.cost.push_back(res.cost_after);
      method.footholds.push_back(res.footholds);
      if (res.status != FootholdStatus::kOk && res.status != FootholdStatus::kMaxIterations) ++failures;
    }
  }

  std::vector<double> best(requests.size(), 1e300);
  for (const Method& m : methods)
    for (std::size_t k = 0; k < requests.size(); ++k) best[k] = std::min(best[k], m.cost[k]);
  double best_sum = 0.0;
  for (double b : best) best_sum += b;

  auto stats = [&](const Method& m, double* gap, double* rate) {
    double sum = 0.0;
    int optimal = 0;
    for (std::size_t k = 0; k < requests.size(); ++k) {
      sum += m.cost[k] - best[k];
      if (m.cost[k] <= best[k] + kOptimalTolerance) ++optimal;
    }
    *gap = sum / best_sum;
    *rate = double(optimal) / requests.size();
  };
  for (const Method& m : methods) {
    double gap, rate;
    stats(m, &gap, &rate);
    int within1 = 0, within5 = 0;
    for (std::size_t k = 0; k < requests.size(); ++k) {
      within1 += m.cost[k] <= best[k] * 1.01 + kOptimalTolerance;
      within5 += m.cost[k] <= best[k] * 1.05 + kOptimalTolerance;
    }
    std::printf("INFO planner.%s within_1pct=%.4f within_5pct=%.4f\n", m.name.c_str(), double(within1) / requests.size(),
                double(within5) / requests.size());
    if (m.name.rfind("grid.", 0) == 0) {
      std::printf("BENCH planner.%s median_us=%.2f gap=%.5f\n", m.name.c_str(), percentile(m.time_us, 0.5), gap);
      std::printf("INFO planner.%s p99_us=%.2f optimal_rate=%.4f\n", m.name.c_str(), percentile(m.time_us, 0.99), rate);
    } else if (m.name == "fast") {
      std::printf("INFO planner.solve.fast (default with seed_candidates 1) median_us=%.2f p99_us=%.2f gap=%.5f optimal_rate=%.4f\n",
                  percentile(m.time_us, 0.5), percentile(m.time_us, 0.99), gap, rate);
    } else {
      std::printf("BENCH planner.solve.%s median_us=%.2f p99_us=%.2f gap=%.5f optimal_rate=%.4f\n", m.name.c_str(),
                  percentile(m.time_us, 0.5), percentile(m.time_us, 0.99), gap, rate);
    }
  }

  // Feet on an edge (J above the threshold) at the nominal footholds and after the default solver.
  const Method& chosen = methods.back();
  int before = 0, after = 0, total = 0, moving = 0;
  std::vector<double> moving_us;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    bool any = false;
    for (std::size_t i = 0; i < requests[k].size(); ++i) {
      const double jb = costmap.evaluate(requests[k][i].head<2>());
      before += jb > kEdgeThreshold;
      after += costmap.evaluate(chosen.footholds[k][i].head<2>()) > kEdgeThreshold;
      any = any || jb > 0.0;
      ++total;
    }
    if (any) {
      ++moving;
      moving_us.push_back(chosen.time_us[k]);
    }
  }
  std::printf("BENCH planner.edge_feet before=%.4f after=%.4f\n", double(before) / total, double(after) / total);
  std::printf("INFO default solver = %s (seed_step %.3f, seed_candidates %d); %d problems, %d with a foot where J > 0 (default: median %.2f us, "
              "p99 %.2f us on those); mean best objective %.6f; edge threshold J > %.3f m; failures %d\n",
              toString(defaults.solver).c_str(), defaults.seed_step, defaults.seed_candidates, problems, moving, percentile(moving_us, 0.5),
              percentile(moving_us, 0.99), best_sum / requests.size(), kEdgeThreshold, failures);
  return 0;
}
