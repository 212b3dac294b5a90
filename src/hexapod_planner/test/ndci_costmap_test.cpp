// Tests of the NDCI costmap (Eq. 1-2) against independent truth: central finite differences, a naive
// all-cells evaluation of the normalised Eq. 1 written from the formula, the closed form of the 1-cell
// kernel, partition of unity, and continuity across cell and support boundaries.
#include "hexapod_planner/ndci_costmap.h"

#include "test_maps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace hexapod_planner {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

GridGeometry smallGeometry() {
  GridGeometry g;
  g.resolution = 0.02;
  g.origin = {-0.13, 0.41};
  g.rows = 30;
  g.cols = 20;
  return g;
}

/// Random edge values in [0, 0.15] m with ~10 % NaN cells.
GridLayer randomEdgeLayer(const GridGeometry& g, unsigned seed, double nan_fraction = 0.1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(0.0, 0.15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridLayer layer(g, 0.0f);
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) layer.at(i, j) = u(rng) < nan_fraction ? NAN : float(value(rng));
  return layer;
}

/// Eq. 1 normalised, written directly from the formula over every cell of the map plus a wide ring of
/// outside (unknown) cells; no recurrences, no padding tricks.
double naiveJ(const GridLayer& layer, const NdciConfig& cfg, const Eigen::Vector2d& p) {
  const GridGeometry& g = layer.geometry();
  const double sx = cfg.sigma_x_cells * g.resolution;
  const double sy = cfg.sigma_y_cells * g.resolution;
  const int ring = 30;
  double num = 0.0, den = 0.0;
  for (int i = -ring; i < g.rows + ring; ++i) {
    for (int j = -ring; j < g.cols + ring; ++j) {
      const Eigen::Vector2d c = g.cellCenter(i, j);
      const double dx = p.x() - c.x();
      const double dy = p.y() - c.y();
      if (std::abs(dx) >= sx || std::abs(dy) >= sy) continue;
      const double w = std::pow(std::cos(M_PI * dx / (2 * sx)) * std::cos(M_PI * dy / (2 * sy)), 2);
      double d = cfg.unknown_cost;
      if (i >= 0 && j >= 0 && i < g.rows && j < g.cols && std::isfinite(layer.at(i, j))) d = layer.at(i, j);
      num += d * w;
      den += w;
    }
  }
  return num / den;
}

/// Points: uniform over the map and a 4-cell ring outside it, points within 1e-6..1e-3 m of a cell
/// border, points near the map border, and points next to NaN cells.
std::vector<Eigen::Vector2d> testPoints(const GridLayer& layer, int count, unsigned seed) {
  const GridGeometry& g = layer.geometry();
  const double r = g.resolution;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(g.origin.x() - 4 * r, g.origin.x() + (g.rows + 4) * r);
  std::uniform_real_distribution<double> uy(g.origin.y() - 4 * r, g.origin.y() + (g.cols + 4) * r);
  std::uniform_real_distribution<double> small(1e-6, 1e-3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector2d> nan_cells;
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j)
      if (!std::isfinite(layer.at(i, j))) nan_cells.push_back(g.cellCenter(i, j));
  auto snap = [&](double v, double origin) {  // move v to within 1e-6..1e-3 m of the nearest cell border
    const double border = origin + std::round((v - origin) / r) * r;
    return border + (u(rng) < 0.5 ? -1 : 1) * small(rng);
  };
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < count; ++k) {
    Eigen::Vector2d p(ux(rng), uy(rng));
    switch (k % 5) {
      case 1: p.x() = snap(p.x(), g.origin.x()); break;
      case 2: p.x() = snap(p.x(), g.origin.x()); p.y() = snap(p.y(), g.origin.y()); break;
      case 3:  // near the map border
        p.x() = g.origin.x() + (u(rng) < 0.5 ? 0.0 : g.rows * r) + (u(rng) - 0.5) * 4 * r;
        break;
      case 4:
        if (!nan_cells.empty()) p = nan_cells[rng() % nan_cells.size()] + Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5) * 2 * r;
        break;
      default: break;
    }
    pts.push_back(p);
  }
  return pts;
}

TEST(NdciCostmap, GradientMatchesCentralFiniteDifferences) {
  const GridLayer layer = randomEdgeLayer(smallGeometry(), 7);
  int checked = 0;
  for (double sigma : {1.0, 1.5, 2.0, 2.7}) {
    NdciConfig cfg;
    cfg.sigma_x_cells = sigma;
    cfg.sigma_y_cells = sigma == 2.7 ? 1.3 : sigma;  // anisotropic, non-integer: normalisation matters
    cfg.unknown_cost = 0.1;
    const NdciCostmap map(layer, cfg);
    // J is C^1 but its second derivative jumps where a kernel's support ends (cos^2 has curvature at
    // +-pi/2): a central difference straddling such a line errs by up to h * jump / 4 ~ 20 h, so h is
    // kept small (round-off ~ 1e-16 * J / h stays ~1e-9).
    const double h = 1e-8;
    double worst = 0.0;
    for (const Eigen::Vector2d& p : testPoints(layer, 3000, 11 + unsigned(sigma * 10))) {
      Eigen::Vector2d grad;
      map.evaluate(p, &grad);
      const double fdx = (map.evaluate(p + Eigen::Vector2d(h, 0)) - map.evaluate(p - Eigen::Vector2d(h, 0))) / (2 * h);
      const double fdy = (map.evaluate(p + Eigen::Vector2d(0, h)) - map.evaluate(p - Eigen::Vector2d(0, h))) / (2 * h);
      // Relative error, with |grad| floored at 1 m/m (typical slopes here are 1-10 m/m).
      const double scale = std::max(grad.lpNorm<Eigen::Infinity>(), 1.0);
      const double err = std::max(std::abs(fdx - grad.x()), std::abs(fdy - grad.y())) / scale;
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-6) << "sigma " << sigma << " at " << p.transpose() << " grad " << grad.transpose()
                           << " fd " << fdx << " " << fdy;
      ++checked;
    }
    RecordProperty("worst_relative_error_sigma_" + std::to_string(sigma), std::to_string(worst));
  }
  EXPECT_GE(checked, 10000);
}

TEST(NdciCostmap, MatchesNaiveNormalisedEq1) {
  const GridLayer layer = randomEdgeLayer(smallGeometry(), 3);
  for (double sigma : {1.0, 1.6, 2.0, 3.0}) {
    NdciConfig cfg;
    cfg.sigma_x_cells = sigma;
    cfg.sigma_y_cells = sigma + 0.5;
    const NdciCostmap map(layer, cfg);
    for (const Eigen::Vector2d& p : testPoints(layer, 400, 5)) {
      EXPECT_NEAR(map.evaluate(p), naiveJ(layer, cfg, p), 1e-12) << "sigma " << sigma << " at " << p.transpose();
    }
  }
}

TEST(NdciCostmap, OneCellKernelIsSinSquaredInterpolation) {
  // With sigma = one cell, along x between the centres of cells i and i+1 (equal along y):
  // J = d0 + (d1 - d0) sin^2(pi t / 2), t in [0, 1] (closed form; zero slope at centres).
  GridGeometry g = smallGeometry();
  GridLayer layer(g, 0.0f);
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) layer.at(i, j) = 0.01f * float(i % 7);
  NdciConfig cfg;
  cfg.sigma_x_cells = 1.0;
  cfg.sigma_y_cells = 1.0;
  const NdciCostmap map(layer, cfg);
  for (int i = 2; i < g.rows - 3; ++i) {
    for (double t : {0.0, 0.1, 0.25, 0.5, 0.77, 0.99}) {
      const Eigen::Vector2d p = g.cellCenter(i, 7) + Eigen::Vector2d(t * g.resolution, 0.3 * g.resolution);
      const double d0 = layer.at(i, 7), d1 = layer.at(i + 1, 7);
      Eigen::Vector2d grad;
      EXPECT_NEAR(map.evaluate(p, &grad), d0 + (d1 - d0) * std::pow(std::sin(M_PI * t / 2), 2), 1e-12);
      EXPECT_NEAR(grad.x(), (d1 - d0) * M_PI / (2 * g.resolution) * std::sin(M_PI * t), 1e-9);
      EXPECT_NEAR(grad.y(), 0.0, 1e-9);
    }
  }
}

TEST(NdciCostmap, PartitionOfUnityOnConstantMap) {
  const GridGeometry g = smallGeometry();
  const GridLayer layer(g, 0.07f);
  std::mt19937 rng(2);
  for (double sigma : {1.0, 1.25, 2.0, 2.5, 3.0, 4.7}) {
    NdciConfig cfg;
    cfg.sigma_x_cells = sigma;
    cfg.sigma_y_cells = std::max(1.0, sigma - 0.4);
    cfg.unknown_cost = 0.5;  // different from the constant: only the inside is tested
    const NdciCostmap map(layer, cfg);
    const double mx = cfg.sigma_x_cells * g.resolution, my = cfg.sigma_y_cells * g.resolution;
    // Every point whose support lies inside the map: the centre lattice shrunk by sigma.
    std::uniform_real_distribution<double> ux(g.origin.x() + 0.5 * g.resolution + mx, g.origin.x() + (g.rows - 0.5) * g.resolution - mx);
    std::uniform_real_distribution<double> uy(g.origin.y() + 0.5 * g.resolution + my, g.origin.y() + (g.cols - 0.5) * g.resolution - my);
    for (int k = 0; k < 2000; ++k) {
      Eigen::Vector2d grad;
      const Eigen::Vector2d p(ux(rng), uy(rng));
      EXPECT_NEAR(map.evaluate(p, &grad), 0.07f, 1e-9) << "sigma " << sigma;
      EXPECT_NEAR(grad.norm(), 0.0, 1e-7) << "sigma " << sigma;
    }
    // And on the whole plane when unknown cells cost the same constant.
    cfg.unknown_cost = double(0.07f);
    const NdciCostmap everywhere(layer, cfg);
    for (const Eigen::Vector2d& p : testPoints(layer, 500, 4)) EXPECT_NEAR(everywhere.evaluate(p), 0.07f, 1e-9);
  }
}

TEST(NdciCostmap, ContinuousAcrossCellAndSupportBoundaries) {
  const GridLayer layer = randomEdgeLayer(smallGeometry(), 9);
  const GridGeometry& g = layer.geometry();
  for (double sigma : {1.0, 1.5, 2.0}) {
    NdciConfig cfg;
    cfg.sigma_x_cells = sigma;
    cfg.sigma_y_cells = sigma;
    const NdciCostmap map(layer, cfg);
    const double eps = 1e-9;
    // Across every cell border x = origin + k r, and every support border x = centre +- sigma r.
    for (int k = -3; k <= g.rows + 3; ++k) {
      for (double shift : {0.0, 0.5 + sigma, 0.5 - sigma}) {
        const double xb = g.origin.x() + (k + shift) * g.resolution;
        for (double y : {g.origin.y() + 0.113, g.origin.y() + 0.2017, g.origin.y() + 0.3333}) {
          Eigen::Vector2d ga, gb;
          const double ja = map.evaluate(Eigen::Vector2d(xb - eps, y), &ga);
          const double jb = map.evaluate(Eigen::Vector2d(xb + eps, y), &gb);
          EXPECT_NEAR(ja, jb, 1e-7) << "J jumps at x = " << xb;
          EXPECT_NEAR((ga - gb).norm(), 0.0, 1e-4) << "grad J jumps at x = " << xb;
        }
      }
    }
    // Fine line scan along y across many cells: consecutive samples differ by at most the slope bound
    // times the step (value), and the gradient changes by at most a curvature bound times the step.
    const double step = 1e-5;
    Eigen::Vector2d prev_grad;
    double prev = map.evaluate(Eigen::Vector2d(g.origin.x() + 0.2345, g.origin.y() - 0.05), &prev_grad);
    for (double y = g.origin.y() - 0.05 + step; y < g.origin.y() + g.cols * g.resolution + 0.05; y += step) {
      Eigen::Vector2d grad;
      const double j = map.evaluate(Eigen::Vector2d(g.origin.x() + 0.2345, y), &grad);
      EXPECT_LE(std::abs(j - prev), 20.0 * step) << "J jump at y = " << y;            // |grad| < 20 m/m
      EXPECT_LE((grad - prev_grad).norm(), 5e3 * step) << "grad jump at y = " << y;  // |hess| < 5e3 1/m
      prev = j;
      prev_grad = grad;
    }
  }
}

TEST(NdciCostmap, LatticeEvaluationEqualsPointwise) {
  const GridLayer layer = randomEdgeLayer(smallGeometry(), 12);
  const GridGeometry& g = layer.geometry();
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> ux(g.origin.x() - 0.3, g.origin.x() + g.rows * g.resolution + 0.1);
  std::uniform_real_distribution<double> uy(g.origin.y() - 0.3, g.origin.y() + g.cols * g.resolution + 0.1);
  for (double sigma : {1.0, 2.0, 2.5}) {
    NdciConfig cfg;
    cfg.sigma_x_cells = sigma;
    cfg.sigma_y_cells = sigma + 0.3;
    const NdciCostmap map(layer, cfg);
    for (double step : {0.001, 0.005, 0.01, 0.02, 0.03}) {
      for (int k = 0; k < 20; ++k) {  // includes lattices reaching far outside the map (pointwise path)
        const Eigen::Vector2d start(ux(rng), uy(rng));
        const int nx = 1 + int(rng() % 13), ny = 1 + int(rng() % 13);
        std::vector<double> out(nx * ny);
        map.evaluateLattice(start, step, nx, ny, out.data());
        for (int a = 0; a < nx; ++a)
          for (int b = 0; b < ny; ++b)
            ASSERT_NEAR(out[a * ny + b], map.evaluate(start + Eigen::Vector2d(a * step, b * step)), 1e-14)
                << "sigma " << sigma << " step " << step;
      }
    }
  }
}

TEST(NdciCostmap, UnknownCellsAreNotSafe) {
  GridGeometry g = smallGeometry();
  GridLayer layer(g, 0.0f);
  layer.at(10, 10) = NAN;
  NdciConfig cfg;
  cfg.unknown_cost = 0.2;
  const NdciCostmap map(layer, cfg);
  EXPECT_NEAR(map.evaluate(g.cellCenter(10, 10)), 0.2 / 4.0, 1e-12);  // sigma 2: the centre weight is 1/4 of 4
  EXPECT_NEAR(map.evaluate(g.cellCenter(20, 10)), 0.0, 1e-12);
  // Outside the map everything is unknown.
  EXPECT_NEAR(map.evaluate(g.cellCenter(-10, 5)), 0.2, 1e-12);
  EXPECT_NEAR(map.evaluate(g.cellCenter(5, g.cols + 20)), 0.2, 1e-12);
  EXPECT_TRUE(std::isnan(map.evaluate(Eigen::Vector2d(kNaN, 0.0))));
}

TEST(NdciConfig, ValidateNamesParameterValueAndRange) {
  NdciConfig cfg;
  cfg.sigma_x_cells = 0.5;
  test::expectParameterError([&] { cfg.validate(); }, {"sigma_x_cells", "0.5", "[1, 10]"});
  cfg = NdciConfig();
  cfg.unknown_cost = -1.0;
  EXPECT_THROW(cfg.validate(), hexapod_description::ParameterError);
  EXPECT_NO_THROW(NdciConfig().validate());
}

TEST(InterpolateHeight, BilinearExactOnPlanesAndNanAware) {
  const GridGeometry g = smallGeometry();
  GridLayer plane(g, 0.0f);
  auto height = [](const Eigen::Vector2d& p) { return 0.3 * p.x() - 0.2 * p.y() + 0.05; };
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) plane.at(i, j) = float(height(g.cellCenter(i, j)));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(g.origin.x() + 0.5 * g.resolution, g.origin.x() + (g.rows - 0.5) * g.resolution);
  std::uniform_real_distribution<double> uy(g.origin.y() + 0.5 * g.resolution, g.origin.y() + (g.cols - 0.5) * g.resolution);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    EXPECT_NEAR(plane.interpolate(p), height(p), 1e-6);
  }
  // One unknown corner: the other three (renormalised) decide.
  GridLayer holes(g, 0.1f);
  holes.at(5, 5) = NAN;
  const Eigen::Vector2d mid = 0.5 * (g.cellCenter(5, 5) + g.cellCenter(6, 6));
  EXPECT_NEAR(holes.interpolate(mid), 0.1, 1e-6);
  // Only unknown cells contribute: NaN. Outside the map: NaN.
  EXPECT_TRUE(std::isnan(holes.interpolate(g.cellCenter(5, 5))));
  EXPECT_TRUE(std::isnan(holes.interpolate(g.cellCenter(-1, 3))));
  // Between the outermost centre and the border: the border cell's value.
  EXPECT_NEAR(plane.interpolate(g.cellCenter(0, 4) - Eigen::Vector2d(0.4 * g.resolution, 0)),
              plane.at(0, 4), 1e-6);
}

TEST(SyntheticTerrain, StripsEdgeMapMarksStepsOnly) {
  const test::StripsMap m = test::stripsMap();
  const GridGeometry& g = m.edge.geometry();
  int edges = 0;
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const float e = m.edge.at(i, j);
      EXPECT_TRUE(e == 0.0f || std::abs(e - 0.12f) < 1e-6) << e;
      if (e > 0.0f) ++edges;
    }
  }
  EXPECT_GT(edges, 4 * 2 * 40);  // every strip has two edges, two cells wide, ~50 cells long
  EXPECT_LT(edges, g.rows * g.cols / 2);
}

}  // namespace
}  // namespace hexapod_planner
