// Tests of the foothold optimiser (Eq. 9-11) against independent truth: Eq. 10/11 as printed, finite
// differences, exhaustive enumeration (brute force over all combinations), and hand-built maps whose
// optimum direction is known.
#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"
#include "hexapod_planner/synthetic_terrain.h"

#include "compared_solvers.h"
#include "grid_oracle.h"
#include "test_maps.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace hexapod_planner {
namespace {

/// A solver under test: the production pair (SolverType), the benchmark's other NLopt algorithms, and the
/// grid oracle (exhaustive lattice search, exact on its lattice).
struct Backend {
  std::string name;
  bool grid;
  std::function<std::unique_ptr<FootholdSolver>(double grid_step)> make;  ///< grid_step: the oracle's lattice
};
/// The default configuration without a wall-time limit in reach: on a busy machine a solve can be
/// preempted for longer than max_time (5 ms), and the comparisons below are about the optimum, not time
/// (timing is the benchmark's job). Unloaded, no solve comes near 5 ms, so the results are the default's.
FootholdOptimizerConfig untimedConfig() {
  FootholdOptimizerConfig cfg;
  cfg.max_time = 10.0;
  return cfg;
}

std::vector<Backend> backends(bool with_grid = true) {
  std::vector<Backend> all;
  for (const bench::ComparedSolver& s : bench::comparedSolvers())
    all.push_back({s.name, false, [make = s.make](double) { return make(); }});
  if (with_grid) all.push_back({"grid", true, [](double step) { return std::make_unique<test::GridOracle>(step); }});
  return all;
}

/// A step along x at x_step: ground 0 below, 0.12 m above; edge = max |difference| to the 8 neighbours.
struct StepMap {
  GridLayer elevation, edge;
  double x_step;
};
StepMap stepMap() {
  StepMap m;
  const GridGeometry g = test::paperGeometry();
  TerrainBox box;
  box.length = 1.0;
  box.width = 2.0;
  box.center = {1.5, 0.5};  // covers x in [1.0, 2.0]
  m.elevation = makeBoxElevation(g, {box});
  m.edge = edgeMapFromElevation(m.elevation);
  m.x_step = 1.0;
  return m;
}

TEST(WeightMatrix, IsEq10AsPrintedAndEq11Expansion) {
  const double beta = 0.7, gamma = 1.9;
  Eigen::MatrixXd q(6, 6);
  q << 2, 0, -1, 0, -1, 0,  //
      0, 2, 0, -1, 0, -1,   //
      -1, 0, 2, 0, -1, 0,   //
      0, -1, 0, 2, 0, -1,   //
      -1, 0, -1, 0, 2, 0,   //
      0, -1, 0, -1, 0, 2;
  const Eigen::MatrixXd expected = beta * Eigen::MatrixXd::Identity(6, 6) + gamma * q;
  EXPECT_LE((weightMatrix(3, beta, gamma) - expected).cwiseAbs().maxCoeff(), 1e-15);
  std::mt19937 rng(4);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 100; ++k) {
    Eigen::VectorXd dh(6);
    for (int i = 0; i < 6; ++i) dh[i] = n01(rng);
    // Eq. 11 (element indices 0..5 of dh): the pairwise differences of the x's and of the y's.
    const double eq11 = std::pow(dh[0] - dh[2], 2) + std::pow(dh[0] - dh[4], 2) + std::pow(dh[2] - dh[4], 2) +
                        std::pow(dh[1] - dh[3], 2) + std::pow(dh[1] - dh[5], 2) + std::pow(dh[3] - dh[5], 2);
    EXPECT_NEAR(dh.dot(q * dh), eq11, 1e-12);
  }
}

TEST(FootholdProblem, ValueIsEq9AndGradientMatchesFiniteDifferences) {
  const test::StripsMap m = test::stripsMap();
  const NdciCostmap map(m.edge, NdciConfig());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  for (int k = 0; k < 300; ++k) {
    const auto feet = randomTripod(m.edge.geometry(), rng, 0.06);
    Eigen::VectorXd h_pre(6);
    for (int i = 0; i < 3; ++i) h_pre.segment<2>(2 * i) = feet[i].head<2>();
    const FootholdProblem problem(map, h_pre, 1.3, 4.0, 2.5, 0.06);
    Eigen::VectorXd h = h_pre;
    for (int i = 0; i < 6; ++i) h[i] += u(rng);
    // Eq. 9 with the explicit matrix W of Eq. 10.
    const Eigen::VectorXd dh = h - h_pre;
    double expected = dh.dot(weightMatrix(3, 4.0, 2.5) * dh);
    for (int i = 0; i < 3; ++i) expected += 1.3 * map.evaluate(Eigen::Vector2d(h[2 * i], h[2 * i + 1]));
    Eigen::VectorXd grad(6);
    EXPECT_NEAR(problem.value(h.data(), grad.data()), expected, 1e-12);
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd hp = h, hm = h;
      hp[i] += 1e-7;
      hm[i] -= 1e-7;
      const double fd = (problem.value(hp) - problem.value(hm)) / 2e-7;
      EXPECT_NEAR(grad[i], fd, 1e-6 * std::max(1.0, std::abs(fd)));
    }
  }
}

TEST(FootholdProblem, LmResidualFormSquaresToObjectiveAndJacobianIsExact) {
  const test::StripsMap m = test::stripsMap();
  const NdciCostmap map(m.edge, NdciConfig());
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  const double c = 1e-3, alpha = 1.7;
  for (int k = 0; k < 200; ++k) {
    const auto feet = randomTripod(m.edge.geometry(), rng, 0.06);
    Eigen::VectorXd h_pre(6);
    for (int i = 0; i < 3; ++i) h_pre.segment<2>(2 * i) = feet[i].head<2>();
    const FootholdProblem problem(map, h_pre, alpha, 3.0, 1.0, 0.06);
    const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(problem.W()).matrixU();
    EXPECT_LE((l.transpose() * l - problem.W()).cwiseAbs().maxCoeff(), 1e-12);  // W = L^T L
    Eigen::VectorXd h = h_pre;
    for (int i = 0; i < 6; ++i) h[i] += u(rng);
    Eigen::VectorXd r, rp, rm;
    Eigen::MatrixXd jac, dummy;
    EXPECT_NEAR(lmResiduals(problem, l, c, h, r, jac), problem.value(h) + 3 * alpha * c, 1e-12);
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd hp = h, hm = h;
      hp[i] += 1e-7;
      hm[i] -= 1e-7;
      lmResiduals(problem, l, c, hp, rp, dummy);
      lmResiduals(problem, l, c, hm, rm, dummy);
      const Eigen::VectorXd fd = (rp - rm) / 2e-7;
      EXPECT_LE((fd - jac.col(i)).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(SolverNames, RoundTripAndRejectUnknown) {
  for (SolverType t : allSolvers()) EXPECT_EQ(solverFromString(toString(t)), t);
  try {
    solverFromString("newton");
    FAIL() << "no exception";
  } catch (const hexapod_description::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("newton"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("lbfgs"), std::string::npos);
  }
}

TEST(FootholdOptimizerConfig, ValidateNamesParameterValueAndRange) {
  FootholdOptimizerConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  cfg.max_adjustment = -0.2;
  test::expectParameterError([&] { cfg.validate(); }, {"max_adjustment", "-0.2", "(0, 0.5]"});
  cfg = FootholdOptimizerConfig();
  cfg.beta = 0.0;
  EXPECT_THROW(FootholdOptimizer{cfg}, hexapod_description::ParameterError);
  EXPECT_THROW(makeNloptSolver("LD_NO_SUCH_ALGORITHM"), std::invalid_argument);
}

/// config.solver selects the same backend as makeSolver(): bit-identical results on the strips map (no
/// time limit in reach, so a busy machine cannot make the two runs differ).
TEST(FootholdOptimizer, ConfigSolverIsTheProductionBackend) {
  const test::StripsMap m = test::stripsMap();
  const NdciCostmap map(m.edge, NdciConfig());
  for (SolverType type : allSolvers()) {
    FootholdOptimizerConfig cfg = untimedConfig();
    cfg.solver = type;
    FootholdOptimizer by_config(cfg);
    FootholdOptimizer by_backend(cfg, makeSolver(type));
    std::mt19937 rng(5);
    for (int k = 0; k < 100; ++k) {
      const auto feet = randomTripod(m.edge.geometry(), rng, 0.06);
      const FootholdResult a = by_config.solve(map, &m.elevation, feet);
      const FootholdResult b = by_backend.solve(map, &m.elevation, feet);
      EXPECT_EQ(a.cost_after, b.cost_after) << toString(type);
      EXPECT_EQ(a.solver, type);
    }
  }
}

/// For every solver: within the box, never worse than h_pre, status OK or limit, on many strips problems.
TEST(FootholdOptimizer, EverySolverStaysInBoundsAndNeverWorsens) {
  const test::StripsMap m = test::stripsMap();
  const NdciCostmap map(m.edge, NdciConfig());
  for (const Backend& b : backends()) {
    FootholdOptimizer opt(untimedConfig(), b.make(0.0));
    std::mt19937 rng(21);
    int improved = 0;
    for (int k = 0; k < 400; ++k) {
      const auto feet = randomTripod(m.edge.geometry(), rng, 0.0);  // boxes may leave the map
      const FootholdResult res = opt.solve(map, &m.elevation, feet);
      ASSERT_TRUE(res.status == FootholdStatus::kOk || res.status == FootholdStatus::kMaxIterations)
          << b.name << ": " << res.status_text;
      ASSERT_EQ(res.footholds.size(), 3u);
      for (int i = 0; i < 3; ++i) {
        EXPECT_LE((res.footholds[i].head<2>() - feet[i].head<2>()).lpNorm<Eigen::Infinity>(), 0.06 + 1e-12);
        // z from the elevation layer at h* (flat ground 0 or strip top 0.12, interpolated at borders).
        EXPECT_NEAR(res.footholds[i].z(), m.elevation.interpolate(res.footholds[i].head<2>()), 1e-12);
      }
      EXPECT_LE(res.cost_after, res.cost_before + 1e-15) << b.name;
      Eigen::VectorXd h_pre(6);
      for (int i = 0; i < 3; ++i) h_pre.segment<2>(2 * i) = feet[i].head<2>();
      const FootholdProblem problem(map, h_pre, 1.0, 5.0, 2.0, 0.06);
      EXPECT_NEAR(problem.value(res.h), res.cost_after, 1e-12);  // the reported cost is the true f(h*)
      if (res.cost_after < res.cost_before - 1e-6) ++improved;
    }
    EXPECT_GT(improved, 40) << b.name;  // feet near edges are common on the strips map
  }
}

TEST(FootholdOptimizer, MovesAFootOffASingleEdgeInTheExpectedDirection) {
  const StepMap m = stepMap();
  const NdciCostmap map(m.edge, NdciConfig());
  for (const Backend& b : backends()) {
    FootholdOptimizer opt(untimedConfig(), b.make(0.0));
    for (double offset : {-0.012, -0.004, 0.004, 0.012}) {
      // One foot on the edge, near side determined by the offset; expected to leave towards that side.
      const std::vector<Eigen::Vector3d> feet = {{m.x_step + offset, 0.5, 0.0}};
      const FootholdResult res = opt.solve(map, &m.elevation, feet);
      ASSERT_EQ(res.status, FootholdStatus::kOk) << b.name << " " << res.status_text;
      const double dx = res.footholds[0].x() - feet[0].x();
      EXPECT_GT(dx * offset, 0.0) << b.name << " offset " << offset << " dx " << dx;
      EXPECT_GE(std::abs(dx), 0.02) << b.name << " offset " << offset;
      // Along the edge nothing pulls but the quadratic: back to y_pre within the solvers' step tolerance.
      EXPECT_NEAR(res.footholds[0].y(), 0.5, FootholdOptimizerConfig().x_tolerance) << b.name;
      const double j_after = map.evaluate(res.footholds[0].head<2>());
      EXPECT_LT(j_after, 0.1 * map.evaluate(feet[0].head<2>())) << b.name;
      // z: top of the step above it, ground below.
      EXPECT_NEAR(res.footholds[0].z(), offset > 0 ? 0.12 : 0.0, 1e-6) << b.name;
    }
  }
}

TEST(FootholdOptimizer, GammaCouplingMovesTheGroupTogether) {
  const StepMap m = stepMap();
  const NdciCostmap map(m.edge, NdciConfig());
  // Foot 0 on the edge (will move -x); feet 1 and 2 on flat ground far from any edge.
  const std::vector<Eigen::Vector3d> feet = {{m.x_step - 0.006, 0.5, 0.0}, {0.45, 0.2, 0.0}, {0.45, 0.8, 0.0}};
  for (const Backend& b : backends()) {
    FootholdOptimizerConfig cfg = untimedConfig();
    cfg.beta = 1.0;
    cfg.gamma = 0.0;
    const FootholdResult free_feet = FootholdOptimizer(cfg, b.make(0.0)).solve(map, &m.elevation, feet);
    cfg.gamma = 20.0;
    const FootholdResult coupled = FootholdOptimizer(cfg, b.make(0.0)).solve(map, &m.elevation, feet);
    for (const FootholdResult* res : {&free_feet, &coupled}) ASSERT_EQ(res->status, FootholdStatus::kOk) << res->status_text;
    const double d0_free = free_feet.footholds[0].x() - feet[0].x();
    EXPECT_LT(d0_free, -0.02) << b.name;
    for (int i : {1, 2}) {
      // Without coupling a flat foot has no reason to move; with strong coupling it follows foot 0.
      EXPECT_NEAR(free_feet.footholds[i].x(), feet[i].x(), b.grid ? 1e-12 : 1e-4) << b.name;
      const double di = coupled.footholds[i].x() - feet[i].x();
      const double d0 = coupled.footholds[0].x() - feet[0].x();
      EXPECT_LT(di, -0.005) << b.name << " foot " << i;
      EXPECT_GT(di / d0, 0.5) << b.name << " foot " << i << " d0 " << d0 << " di " << di;
    }
  }
}

/// Brute force over all lattice combinations of the feet (independent of the separable shortcut).
double bruteForce(const FootholdProblem& problem, double step, Eigen::VectorXd* best_h) {
  const int feet = problem.feet();
  const int kk = static_cast<int>(std::floor(problem.maxAdjustment() / step + 1e-9));
  const int side = 2 * kk + 1, cells = side * side;
  std::vector<int> idx(feet, 0);
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd h(2 * feet);
  while (true) {
    for (int i = 0; i < feet; ++i) {
      h[2 * i] = problem.hPre()[2 * i] + (idx[i] / side - kk) * step;
      h[2 * i + 1] = problem.hPre()[2 * i + 1] + (idx[i] % side - kk) * step;
    }
    const double f = problem.value(h);
    if (f < best) {
      best = f;
      if (best_h) *best_h = h;
    }
    int i = 0;
    while (i < feet && ++idx[i] == cells) idx[i++] = 0;
    if (i == feet) break;
  }
  return best;
}

/// One free foot near an edge, enumerated at 1 mm over the whole box, against every solver.
/// Returns the fraction of problems on which the solver is within @p tolerance of the enumeration; every
/// problem must also satisfy f_solver <= (1 + relative) f_enum + tolerance.
void compareOneFootWithEnumeration(const test::StripsMap& m, unsigned seed, double relative, double min_rate) {
  const NdciCostmap map(m.edge, NdciConfig());
  std::mt19937 rng(seed);
  const GridGeometry& g = m.edge.geometry();
  std::uniform_real_distribution<double> ux(g.origin.x() + 0.1, g.origin.x() + g.rows * g.resolution - 0.1);
  std::uniform_real_distribution<double> uy(g.origin.y() + 0.1, g.origin.y() + g.cols * g.resolution - 0.1);
  std::vector<std::vector<Eigen::Vector3d>> problems;
  std::vector<double> enumerated;
  while (problems.size() < 60) {
    const std::vector<Eigen::Vector3d> feet = {{ux(rng), uy(rng), 0.0}};
    if (map.evaluate(feet[0].head<2>()) < 1e-3) continue;  // only feet near an edge are interesting
    Eigen::VectorXd h_pre = feet[0].head<2>();
    const FootholdProblem problem(map, h_pre, 1.0, 5.0, 2.0, 0.06);
    problems.push_back(feet);
    enumerated.push_back(bruteForce(problem, 0.001, nullptr));
  }
  // Tolerance: the 1 mm lattice's optimum is at most ~0.7 mm from the continuous one, i.e. worse by at
  // most ~1e-5 (curvature < 100 1/m); a solver agrees if it is not worse than the lattice by 1e-6.
  const double tolerance = 1e-6;
  for (const Backend& b : backends()) {
    FootholdOptimizerConfig cfg = untimedConfig();
    FootholdOptimizer opt(cfg, b.make(0.001));
    int agree = 0;
    for (std::size_t k = 0; k < problems.size(); ++k) {
      const FootholdResult res = opt.solve(map, nullptr, problems[k]);
      EXPECT_LE(res.cost_after, (1.0 + relative) * enumerated[k] + tolerance)
          << b.name << " problem " << k << " at " << problems[k][0].transpose() << ": " << res.status_text;
      if (res.cost_after <= enumerated[k] + tolerance) ++agree;
      if (b.grid) {
        EXPECT_NEAR(res.cost_after, enumerated[k], 1e-12);
      }
    }
    EXPECT_GE(agree, min_rate * problems.size()) << b.name;
  }
}

TEST(FootholdOptimizer, OneFreeFootAgreesWithExhaustiveSearchAt1mmOnGridAlignedEdges) {
  // Grid-aligned strips of different widths and lengths: every solver must match the 1 mm enumeration.
  const GridGeometry g = test::paperGeometry();
  std::vector<TerrainBox> boxes(4);
  boxes[0].center = {0.40, 0.50}; boxes[0].length = 0.20; boxes[0].width = 0.6;
  boxes[1].center = {0.85, 0.30}; boxes[1].length = 0.16; boxes[1].width = 0.4;
  boxes[2].center = {1.30, 0.62}; boxes[2].length = 0.24; boxes[2].width = 0.5;
  boxes[3].center = {1.72, 0.50}; boxes[3].length = 0.20; boxes[3].width = 1.2;
  test::StripsMap m;
  m.elevation = makeBoxElevation(g, boxes);
  m.edge = edgeMapFromElevation(m.elevation);
  compareOneFootWithEnumeration(m, 33, 0.0, 1.0);
}

TEST(FootholdOptimizer, OneFreeFootNearlyAgreesWithExhaustiveSearchAt1mmOnRotatedStrips) {
  // Rotated strips alias into staircase edges whose smoothed cost has shallow ripples: genuine local
  // minima a local solver started at h_pre can miss (measured: 2 of 60 problems, 3-4 % worse). Stated
  // tolerance: >= 90 % agree within 1e-6, none worse than the enumeration by more than 5 %.
  compareOneFootWithEnumeration(test::stripsMap(), 33, 0.05, 0.9);
}

TEST(FootholdOptimizer, ThreeFeetOnACoarseBoxAgreeWithExhaustiveSearch) {
  const test::StripsMap m = test::stripsMap();
  const NdciCostmap map(m.edge, NdciConfig());
  std::mt19937 rng(44);
  // Solvers in their default configuration (local solver + the lattice seed, capped at the box: here
  // {-2, 0, 2} cm). Without the seed, LM from h_pre ended in another basin 13 % worse on one problem.
  const double lim = 0.02, step = 0.005;  // 9 x 9 offsets per foot: 81^3 = 531441 combinations
  int tested = 0;
  while (tested < 12) {
    const auto feet = randomTripod(m.edge.geometry(), rng, lim);
    double on_edge = 0.0;
    for (const auto& p : feet) on_edge += map.evaluate(p.head<2>());
    if (on_edge < 1e-3) continue;
    Eigen::VectorXd h_pre(6);
    for (int i = 0; i < 3; ++i) h_pre.segment<2>(2 * i) = feet[i].head<2>();
    const FootholdProblem problem(map, h_pre, 1.0, 5.0, 2.0, lim);
    Eigen::VectorXd best_h;
    const double enumerated = bruteForce(problem, step, &best_h);
    for (const Backend& b : backends()) {
      FootholdOptimizerConfig cfg = untimedConfig();
      cfg.max_adjustment = lim;
      const FootholdResult res = FootholdOptimizer(cfg, b.make(step)).solve(map, nullptr, feet);
      if (b.grid) {
        // The separable shortcut is exact: same optimum as the brute force.
        EXPECT_NEAR(res.cost_after, enumerated, 1e-12);
        EXPECT_LE((res.h - best_h).cwiseAbs().maxCoeff(), 1e-12);
      } else {
        EXPECT_LE(res.cost_after, enumerated + 1e-6) << b.name << ": " << res.status_text;
      }
    }
    ++tested;
  }
}

TEST(FootholdOptimizer, StationaryStartReturnsAtOnceWithElevationZ) {
  const GridGeometry g = test::paperGeometry();
  const GridLayer flat_edge(g, 0.0f);
  GridLayer elevation(g, 0.05f);
  const NdciCostmap map(flat_edge, NdciConfig());
  const std::vector<Eigen::Vector3d> feet = {{0.5, 0.3, 0.2}, {0.9, 0.5, 0.2}, {0.5, 0.7, 0.2}};
  for (const Backend& b : backends()) {
    FootholdOptimizer opt(untimedConfig(), b.make(0.0));
    const FootholdResult res = opt.solve(map, &elevation, feet);
    EXPECT_EQ(res.status, FootholdStatus::kOk);
    if (!b.grid) {
      EXPECT_EQ(res.iterations, 0) << b.name;
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR((res.footholds[i].head<2>() - feet[i].head<2>()).norm(), 0.0, 1e-15);
      EXPECT_NEAR(res.footholds[i].z(), 0.05, 1e-7);  // z from the elevation, not the request
    }
  }
  // Unknown elevation: z falls back to the preplanned z.
  GridLayer unknown(g, NAN);
  const FootholdResult res = FootholdOptimizer(FootholdOptimizerConfig()).solve(map, &unknown, feet);
  EXPECT_NEAR(res.footholds[0].z(), 0.2, 1e-15);
}

TEST(FootholdOptimizer, FailuresReturnThePreplannedFootholds) {
  const test::StripsMap m = test::stripsMap();
  const NdciCostmap map(m.edge, NdciConfig());
  FootholdOptimizer opt(FootholdOptimizerConfig{});
  const std::vector<Eigen::Vector3d> outside = {{0.5, 0.3, 0.1}, {2.5, 0.5, 0.1}, {0.5, 0.7, 0.1}};
  FootholdResult res = opt.solve(map, &m.elevation, outside);
  EXPECT_EQ(res.status, FootholdStatus::kOutOfMap);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(res.footholds[i], outside[i]);
  const std::vector<Eigen::Vector3d> bad = {{0.5, 0.3, 0.1}, {NAN, 0.5, 0.1}, {0.5, 0.7, 0.1}};
  res = opt.solve(map, &m.elevation, bad);
  EXPECT_EQ(res.status, FootholdStatus::kSolverFailed);
  EXPECT_EQ(res.footholds[0], bad[0]);
  res = opt.solve(map, &m.elevation, {});
  EXPECT_EQ(res.status, FootholdStatus::kSolverFailed);
}

TEST(FootholdOptimizer, IterationLimitKeepsBestFeasiblePoint) {
  const StepMap m = stepMap();
  const NdciCostmap map(m.edge, NdciConfig());
  const std::vector<Eigen::Vector3d> feet = {{m.x_step - 0.006, 0.5, 0.0}};
  for (const Backend& b : backends(false)) {
    FootholdOptimizerConfig cfg = untimedConfig();
    cfg.max_iterations = 2;
    const FootholdResult res = FootholdOptimizer(cfg, b.make(0.0)).solve(map, &m.elevation, feet);
    EXPECT_EQ(res.status, FootholdStatus::kMaxIterations) << b.name << ": " << res.status_text;
    EXPECT_LE(res.cost_after, res.cost_before) << b.name;
    EXPECT_LE(std::abs(res.footholds[0].x() - feet[0].x()), 0.06 + 1e-12);
  }
}

TEST(FootholdOptimizer, TimeLimitKeepsBestFeasiblePoint) {
  const StepMap m = stepMap();
  const NdciCostmap map(m.edge, NdciConfig());
  const std::vector<Eigen::Vector3d> feet = {{m.x_step - 0.006, 0.5, 0.0}, {0.5, 0.3, 0.0}};
  for (const Backend& b : backends(false)) {
    FootholdOptimizerConfig cfg = untimedConfig();
    cfg.max_time = 1e-9;  // expires before the first iteration completes
    const FootholdResult res = FootholdOptimizer(cfg, b.make(0.0)).solve(map, &m.elevation, feet);
    EXPECT_EQ(res.status, FootholdStatus::kMaxIterations) << b.name << ": " << res.status_text;
    EXPECT_LE(res.cost_after, res.cost_before) << b.name;
    for (int i = 0; i < 2; ++i)
      EXPECT_LE((res.footholds[i].head<2>() - feet[i].head<2>()).lpNorm<Eigen::Infinity>(), 0.06 + 1e-12);
  }
}

}  // namespace
}  // namespace hexapod_planner
