#include "hexapod_planner/grid_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hexapod_planner {

bool GridGeometry::contains(const Eigen::Vector2d& p) const {
  const double u = (p.x() - origin.x()) / resolution;
  const double v = (p.y() - origin.y()) / resolution;
  return u >= 0.0 && v >= 0.0 && u < rows && v < cols;
}

void GridGeometry::validate() const {
  auto fail = [](const char* name, double value, const char* range) {
    std::ostringstream s;
    s << "GridGeometry: " << name << " = " << value << " is outside the allowed range " << range;
    throw std::invalid_argument(s.str());
  };
  if (!(std::isfinite(resolution) && resolution > 0.0)) fail("resolution", resolution, "(0, inf) m");
  if (rows < 1) fail("rows", rows, "[1, inf)");
  if (cols < 1) fail("cols", cols, "[1, inf)");
  if (!origin.allFinite()) fail("origin", origin.x() + origin.y(), "finite");
}

GridLayer::GridLayer(const GridGeometry& geometry, float fill) : geometry_(geometry) {
  geometry_.validate();
  data_.assign(static_cast<std::size_t>(geometry_.rows) * geometry_.cols, fill);
}

GridLayer::GridLayer(const GridGeometry& geometry, std::vector<float> data)
    : geometry_(geometry), data_(std::move(data)) {
  geometry_.validate();
  const std::size_t expected = static_cast<std::size_t>(geometry_.rows) * geometry_.cols;
  if (data_.size() != expected) {
    std::ostringstream s;
    s << "GridLayer: data size = " << data_.size() << " but rows*cols = " << expected;
    throw std::invalid_argument(s.str());
  }
}

double interpolateHeight(const GridLayer& layer, const Eigen::Vector2d& p) {
  const GridGeometry& g = layer.geometry();
  if (!g.contains(p)) return std::numeric_limits<double>::quiet_NaN();
  // Continuous index relative to cell centres, clamped to the outermost centres.
  const double u = std::clamp((p.x() - g.origin.x()) / g.resolution - 0.5, 0.0, double(g.rows - 1));
  const double v = std::clamp((p.y() - g.origin.y()) / g.resolution - 0.5, 0.0, double(g.cols - 1));
  const int i0 = std::min(static_cast<int>(u), std::max(g.rows - 2, 0));
  const int j0 = std::min(static_cast<int>(v), std::max(g.cols - 2, 0));
  const int i1 = std::min(i0 + 1, g.rows - 1);
  const int j1 = std::min(j0 + 1, g.cols - 1);
  const double tu = u - i0;
  const double tv = v - j0;
  const int is[4] = {i0, i1, i0, i1};
  const int js[4] = {j0, j0, j1, j1};
  const double ws[4] = {(1 - tu) * (1 - tv), tu * (1 - tv), (1 - tu) * tv, tu * tv};
  double sum = 0.0;
  double wsum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const float value = layer.at(is[k], js[k]);
    if (std::isfinite(value) && ws[k] > 0.0) {
      sum += ws[k] * value;
      wsum += ws[k];
    }
  }
  if (wsum <= 1e-12) return std::numeric_limits<double>::quiet_NaN();  // only unknown cells contribute
  return sum / wsum;
}

}  // namespace hexapod_planner
