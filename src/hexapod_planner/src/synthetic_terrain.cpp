#include "hexapod_planner/synthetic_terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace hexapod_planner {

GridLayer makeBoxElevation(const GridGeometry& geometry, const std::vector<TerrainBox>& boxes) {
  GridLayer layer(geometry, 0.0f);
  for (int i = 0; i < geometry.rows; ++i) {
    for (int j = 0; j < geometry.cols; ++j) {
      const Eigen::Vector2d c = geometry.cellCenter(i, j);
      float h = 0.0f;
      for (const TerrainBox& b : boxes) {
        const Eigen::Vector2d d = c - b.center;
        const double lx = std::cos(b.yaw) * d.x() + std::sin(b.yaw) * d.y();
        const double ly = -std::sin(b.yaw) * d.x() + std::cos(b.yaw) * d.y();
        if (std::abs(lx) <= 0.5 * b.length && std::abs(ly) <= 0.5 * b.width) h = std::max(h, float(b.height));
      }
      layer.at(i, j) = h;
    }
  }
  return layer;
}

GridLayer edgeMapFromElevation(const GridLayer& elevation) {
  const GridGeometry& g = elevation.geometry();
  GridLayer edge(g, 0.0f);
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const float h = elevation.at(i, j);
      if (!std::isfinite(h)) {
        edge.at(i, j) = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      float d = 0.0f;
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int k = i + di;
          const int l = j + dj;
          if ((di == 0 && dj == 0) || k < 0 || l < 0 || k >= g.rows || l >= g.cols) continue;
          const float hn = elevation.at(k, l);
          if (std::isfinite(hn)) d = std::max(d, std::abs(hn - h));
        }
      }
      edge.at(i, j) = d;
    }
  }
  return edge;
}

std::vector<TerrainBox> makeStrips(const GridGeometry& geometry, std::uint32_t seed, double max_yaw) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(0.15, 0.35);
  std::uniform_real_distribution<double> width(0.17, 0.23);
  std::uniform_real_distribution<double> yaw(-max_yaw, max_yaw);
  std::uniform_real_distribution<double> lateral(-0.15, 0.15);
  const double x_end = geometry.origin.x() + geometry.rows * geometry.resolution;
  const double y_mid = geometry.origin.y() + 0.5 * geometry.cols * geometry.resolution;
  const double y_len = geometry.cols * geometry.resolution;
  std::vector<TerrainBox> strips;
  double x = geometry.origin.x() + gap(rng);
  while (true) {
    TerrainBox b;
    b.length = width(rng);
    b.width = 0.8 * y_len + 0.4 * y_len * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    b.center = {x + 0.5 * b.length, y_mid + lateral(rng)};
    b.yaw = yaw(rng);
    b.height = 0.12;
    if (b.center.x() + 0.5 * b.length > x_end) break;
    strips.push_back(b);
    x += b.length + gap(rng);
  }
  return strips;
}

std::vector<Eigen::Vector3d> tripodFootholds(const Eigen::Vector2d& body, double yaw, int group) {
  static const double legs[6][3] = {{0.22, -0.10, -M_PI / 4}, {0.00, -0.14, -M_PI / 2}, {-0.22, -0.10, -3 * M_PI / 4},
                                    {-0.22, 0.10, 3 * M_PI / 4}, {0.00, 0.14, M_PI / 2}, {0.22, 0.10, M_PI / 4}};
  std::vector<Eigen::Vector3d> feet;
  for (int k = group; k < 6; k += 2) {
    const Eigen::Vector2d local(legs[k][0] + 0.24 * std::cos(legs[k][2]), legs[k][1] + 0.24 * std::sin(legs[k][2]));
    const Eigen::Vector2d world = body + Eigen::Vector2d(std::cos(yaw) * local.x() - std::sin(yaw) * local.y(),
                                                         std::sin(yaw) * local.x() + std::cos(yaw) * local.y());
    feet.emplace_back(world.x(), world.y(), 0.0);
  }
  return feet;
}

std::vector<Eigen::Vector3d> randomTripod(const GridGeometry& g, std::mt19937& rng, double margin) {
  std::uniform_real_distribution<double> ux(g.origin.x(), g.origin.x() + g.rows * g.resolution);
  std::uniform_real_distribution<double> uy(g.origin.y(), g.origin.y() + g.cols * g.resolution);
  std::uniform_real_distribution<double> uyaw(-0.3, 0.3);
  while (true) {
    const auto feet = tripodFootholds({ux(rng), uy(rng)}, uyaw(rng), static_cast<int>(rng() % 2));
    bool inside = true;
    for (const auto& p : feet) {
      for (double dx : {-margin, margin}) {
        for (double dy : {-margin, margin}) {
          if (!g.contains(p.head<2>() + Eigen::Vector2d(dx, dy))) inside = false;
        }
      }
    }
    if (inside) return feet;
  }
}

}  // namespace hexapod_planner
