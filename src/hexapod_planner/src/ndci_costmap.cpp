#include "hexapod_planner/ndci_costmap.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexapod_planner {
namespace {
constexpr int kMaxSupport = 24;  // cells per axis for sigma <= 10 cells (2*10 + 1)

/// One axis of the separable kernel: w_k = cos^2(a_k) and dw_k/dx = -2 cos(a_k) sin(a_k) k for the n cells
/// of the support, with phases a_k = a0 - k * step, stepped by the angle-addition recurrence
/// (cos_step, sin_step = cos/sin of the step) instead of one cos/sin per cell; k = pi / (2 sigma r).
inline void axisKernel(double a0, int n, double cos_step, double sin_step, double k, double* w, double* dw,
                       double& sum_w, double& sum_dw) {
  double c = std::cos(a0);
  double s = std::sin(a0);
  for (int i = 0; i < n; ++i) {
    w[i] = c * c;
    dw[i] = -2.0 * c * s * k;
    sum_w += w[i];
    sum_dw += dw[i];
    const double c_next = c * cos_step + s * sin_step;
    s = s * cos_step - c * sin_step;
    c = c_next;
  }
}
}  // namespace

void NdciConfig::validate(const std::string& prefix) const {
  using hexapod_description::validation::requireRange;
  requireRange(prefix + "sigma_x_cells", sigma_x_cells, 1.0, 10.0, "cells");
  requireRange(prefix + "sigma_y_cells", sigma_y_cells, 1.0, 10.0, "cells");
  requireRange(prefix + "unknown_cost", unknown_cost, 0.0, 10.0, "m");
}

NdciCostmap::NdciCostmap(const GridLayer& edge, const NdciConfig& config)
    : geometry_(edge.geometry()), config_(config) {
  config_.validate();
  geometry_.validate();
  sx_ = config_.sigma_x_cells;
  sy_ = config_.sigma_y_cells;
  // A point whose support leaves the padded array is > sigma + 1 cells outside the map, so all of its
  // support is outside the map and J = unknown_cost exactly there (see evaluate()).
  pad_ = static_cast<int>(std::ceil(2.0 * std::max(sx_, sy_))) + 2;
  padded_rows_ = geometry_.rows + 2 * pad_;
  padded_cols_ = geometry_.cols + 2 * pad_;
  values_.assign(static_cast<std::size_t>(padded_rows_) * padded_cols_, config_.unknown_cost);
  for (int i = 0; i < geometry_.rows; ++i) {
    for (int j = 0; j < geometry_.cols; ++j) {
      const float d = edge.at(i, j);
      values_[static_cast<std::size_t>(i + pad_) * padded_cols_ + (j + pad_)] =
          std::isfinite(d) ? static_cast<double>(d) : config_.unknown_cost;
    }
  }
  const double r = geometry_.resolution;
  kx_ = M_PI / (2.0 * sx_ * r);
  ky_ = M_PI / (2.0 * sy_ * r);
  cdx_ = std::cos(M_PI / (2.0 * sx_));
  sdx_ = std::sin(M_PI / (2.0 * sx_));
  cdy_ = std::cos(M_PI / (2.0 * sy_));
  sdy_ = std::sin(M_PI / (2.0 * sy_));
}

double NdciCostmap::cellValue(int i, int j) const {
  if (i < -pad_ || j < -pad_ || i >= geometry_.rows + pad_ || j >= geometry_.cols + pad_) return config_.unknown_cost;
  return values_[static_cast<std::size_t>(i + pad_) * padded_cols_ + (j + pad_)];
}

double NdciCostmap::evaluate(double x, double y, double* gx, double* gy) const {
  const double r = geometry_.resolution;
  // Continuous padded index: the centre of padded cell I sits at u = I.
  const double u = (x - geometry_.origin.x()) / r - 0.5 + pad_;
  const double v = (y - geometry_.origin.y()) / r - 0.5 + pad_;
  // Support |u - I| < sigma (compact support of Eq. 1).
  const int i_min = static_cast<int>(std::floor(u - sx_)) + 1;
  const int i_max = static_cast<int>(std::ceil(u + sx_)) - 1;
  const int j_min = static_cast<int>(std::floor(v - sy_)) + 1;
  const int j_max = static_cast<int>(std::ceil(v + sy_)) - 1;
  if (!(i_min >= 0 && j_min >= 0 && i_max < padded_rows_ && j_max < padded_cols_)) {
    // Far outside the map (or non-finite input): every cell in the support is unknown.
    if (gx) *gx = 0.0;
    if (gy) *gy = 0.0;
    if (!std::isfinite(u) || !std::isfinite(v)) return std::numeric_limits<double>::quiet_NaN();
    return config_.unknown_cost;
  }
  const int nx = i_max - i_min + 1;
  const int ny = j_max - j_min + 1;

  // Kernel factors along each axis: phase a_k = pi (x - x_k) / (2 sigma_x), stepping by -pi/(2 sigma)
  // from cell to cell (angle-addition recurrence instead of one cos/sin per cell).
  double wx[kMaxSupport], dwx[kMaxSupport], wy[kMaxSupport], dwy[kMaxSupport];
  double sum_wx = 0.0, sum_dwx = 0.0, sum_wy = 0.0, sum_dwy = 0.0;
  axisKernel((M_PI / (2.0 * sx_)) * (u - i_min), nx, cdx_, sdx_, kx_, wx, dwx, sum_wx, sum_dwx);
  axisKernel((M_PI / (2.0 * sy_)) * (v - j_min), ny, cdy_, sdy_, ky_, wy, dwy, sum_wy, sum_dwy);

  // Value-weighted sums N = sum d w, dN/dx, dN/dy (Eq. 1-2 with d_ij weighting each kernel).
  double n = 0.0, nxd = 0.0, nyd = 0.0;
  for (int k = 0; k < nx; ++k) {
    const double* row = &values_[static_cast<std::size_t>(i_min + k) * padded_cols_ + j_min];
    double row_w = 0.0;
    double row_d = 0.0;
    for (int l = 0; l < ny; ++l) {
      row_w += row[l] * wy[l];
      row_d += row[l] * dwy[l];
    }
    n += wx[k] * row_w;
    nxd += dwx[k] * row_w;
    nyd += wx[k] * row_d;
  }
  // Normalisation S = sum w = (sum wx)(sum wy) > 0 for sigma >= 1 cell; quotient rule for the gradient.
  const double s_total = sum_wx * sum_wy;
  const double j_value = n / s_total;
  if (gx) *gx = (nxd - j_value * sum_dwx * sum_wy) / s_total;
  if (gy) *gy = (nyd - j_value * sum_wx * sum_dwy) / s_total;
  return j_value;
}

void NdciCostmap::evaluateLattice(const Eigen::Vector2d& start, double step, int nx, int ny, double* out) const {
  if (nx <= 0 || ny <= 0) return;
  const double r = geometry_.resolution;
  const double u0 = (start.x() - geometry_.origin.x()) / r - 0.5 + pad_;
  const double v0 = (start.y() - geometry_.origin.y()) / r - 0.5 + pad_;
  const double du = step / r;
  // Whole lattice inside the padded array? Otherwise evaluate pointwise (exact, slower; rare).
  const double u_last = u0 + (nx - 1) * du;
  const double v_last = v0 + (ny - 1) * du;
  if (!(std::floor(u0 - sx_) + 1 >= 0 && std::floor(v0 - sy_) + 1 >= 0 && std::ceil(u_last + sx_) - 1 < padded_rows_ &&
        std::ceil(v_last + sy_) - 1 < padded_cols_) || !std::isfinite(u0 + v0 + du)) {
    for (int a = 0; a < nx; ++a)
      for (int b = 0; b < ny; ++b) out[a * ny + b] = evaluate(start.x() + a * step, start.y() + b * step, nullptr, nullptr);
    return;
  }
  // Per-axis kernel factors, normalised by their sums (S = Sx * Sy factorises).
  auto factors = [](double u, double s, double cd, double sd, int* first, int* count, double* w) {
    const int i_min = static_cast<int>(std::floor(u - s)) + 1;
    const int i_max = static_cast<int>(std::ceil(u + s)) - 1;
    const double a0 = (M_PI / (2.0 * s)) * (u - i_min);
    double c = std::cos(a0), sn = std::sin(a0), sum = 0.0;
    const int n = i_max - i_min + 1;
    for (int k = 0; k < n; ++k) {
      w[k] = c * c;
      sum += w[k];
      const double c_next = c * cd + sn * sd;
      sn = sn * cd - c * sd;
      c = c_next;
    }
    for (int k = 0; k < n; ++k) w[k] /= sum;
    *first = i_min;
    *count = n;
  };
  std::vector<int> y_first(ny), y_count(ny);
  std::vector<double> wy(static_cast<std::size_t>(ny) * kMaxSupport);
  int col_lo = padded_cols_, col_hi = -1;
  for (int b = 0; b < ny; ++b) {
    factors(v0 + b * du, sy_, cdy_, sdy_, &y_first[b], &y_count[b], &wy[static_cast<std::size_t>(b) * kMaxSupport]);
    col_lo = std::min(col_lo, y_first[b]);
    col_hi = std::max(col_hi, y_first[b] + y_count[b] - 1);
  }
  const int width = col_hi - col_lo + 1;
  std::vector<double> row(width);
  double wx[kMaxSupport];
  for (int a = 0; a < nx; ++a) {
    int x_first = 0, x_count = 0;
    factors(u0 + a * du, sx_, cdx_, sdx_, &x_first, &x_count, wx);
    // First pass along x: row[c] = sum_k wx_k v(i_k, c) for every needed column.
    std::fill(row.begin(), row.end(), 0.0);
    for (int k = 0; k < x_count; ++k) {
      const double* values = &values_[static_cast<std::size_t>(x_first + k) * padded_cols_ + col_lo];
      for (int c = 0; c < width; ++c) row[c] += wx[k] * values[c];
    }
    // Second pass along y.
    for (int b = 0; b < ny; ++b) {
      const double* w = &wy[static_cast<std::size_t>(b) * kMaxSupport];
      const double* rv = &row[y_first[b] - col_lo];
      double sum = 0.0;
      for (int l = 0; l < y_count[b]; ++l) sum += w[l] * rv[l];
      out[a * ny + b] = sum;
    }
  }
}

}  // namespace hexapod_planner
