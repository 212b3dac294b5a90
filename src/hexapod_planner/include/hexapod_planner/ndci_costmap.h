/**
 * @file ndci_costmap.h
 * @brief Normalized Derivable Convolution Interpolation (NDCI, paper Section 3.1, Eq. 1-2): a continuous,
 *        continuously differentiable terrain cost J(p) over a discrete edge (height-difference) map.
 *
 * Definition used here (see docs/planner.md for why it differs from Eq. 1 as printed):
 *
 *   w_ij(p) = cos^2(pi (x - x_ij) / (2 sigma_x)) * cos^2(pi (y - y_ij) / (2 sigma_y))
 *             if |x - x_ij| < sigma_x and |y - y_ij| < sigma_y, else 0            (kernel of Eq. 1)
 *   J(p)    = sum_ij d_ij w_ij(p) / sum_ij w_ij(p)                                (normalised Eq. 1)
 *   grad J  = (sum d_ij grad w_ij - J sum grad w_ij) / sum w_ij                   (quotient rule, Eq. 2)
 *
 * d_ij is the edge value of cell (i, j) [m]; unknown (NaN) cells and every cell outside the map take
 * NdciConfig::unknown_cost, so unknown terrain never reads as safe and J is defined (and C^1) on the
 * whole plane. No ROS in this header.
 */
#pragma once

#include <hexapod_description/grid.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace hexapod_planner {

// The stack's one grid type (hexapod_description/grid.h): the planner's edge and elevation layers.
using hexapod_description::GridGeometry;
using hexapod_description::GridLayer;

/// Parameters of the NDCI costmap.
struct NdciConfig {
  /// Smoothing factor sigma_x of Eq. 1 in cells; the kernel's support (the paper's m) is |x - x_ij| <
  /// sigma_x. Allowed [1, 10]. Default 2: with 1 cell the gradient vanishes at every cell centre (terraces
  /// that stall gradient solvers; docs/planner.md section 1); 2 cells has none.
  double sigma_x_cells = 2.0;
  /// Smoothing factor sigma_y of Eq. 1 in cells, allowed [1, 10], default 2 (see sigma_x_cells).
  double sigma_y_cells = 2.0;
  /// Edge value [m] given to unknown (NaN) cells and to cells outside the map. Allowed [0, 10] m.
  /// Default 0.12 m: as costly as the paper's strip edge (0.12 m step), so unknown never reads as safe.
  double unknown_cost = 0.12;

  /// Throws hexapod_description::ParameterError naming the parameter (`prefix` + field name), its value
  /// and the allowed range.
  void validate(const std::string& prefix = "") const;
};

/**
 * @brief The NDCI terrain cost J(p) and its gradient (Eq. 1-2, normalised, value-weighted).
 *
 * Construction copies the edge layer into a padded array (NaN and the padding replaced by
 * unknown_cost), so a query has no bounds checks: it evaluates one sin/cos pair per axis (the other
 * kernel values follow by angle-addition recurrences) and a (2 sigma)^2-cell weighted sum.
 * Thread-safe for concurrent queries (const).
 */
class NdciCostmap {
 public:
  /// @throws hexapod_description::ParameterError if @p config or the layer geometry is invalid.
  NdciCostmap(const GridLayer& edge, const NdciConfig& config);

  /**
   * @brief J(p) (normalised Eq. 1) and optionally grad J(p) (Eq. 2 with the quotient rule).
   * @param p horizontal point [m] in the map frame; any finite point (outside the map J -> unknown_cost)
   * @param gradient if not null, receives dJ/dx, dJ/dy [m/m]
   * @return J(p) [m]
   */
  double evaluate(const Eigen::Vector2d& p, Eigen::Vector2d* gradient = nullptr) const {
    double gx = 0.0;
    double gy = 0.0;
    const double value = evaluate(p.x(), p.y(), gradient ? &gx : nullptr, gradient ? &gy : nullptr);
    if (gradient) *gradient = {gx, gy};
    return value;
  }
  /// Same as evaluate(p, gradient) on raw coordinates; @p gx and @p gy may be null (both or neither).
  double evaluate(double x, double y, double* gx, double* gy) const;

  /**
   * @brief J on a regular lattice: out[a * ny + b] = J(start + (a, b) * step), a < nx, b < ny.
   *
   * Same values as evaluate() (up to summation order, ~1e-16), but exploits that the kernel is a product
   * of per-axis factors: the x factors are computed once per lattice row, the y factors once per lattice
   * column, and the weighted sum is done as two 1-D passes. ~20x cheaper than nx*ny evaluate() calls.
   * @param start first lattice point [m]; @param step lattice spacing [m] > 0
   */
  void evaluateLattice(const Eigen::Vector2d& start, double step, int nx, int ny, double* out) const;

  const GridGeometry& geometry() const { return geometry_; }
  const NdciConfig& config() const { return config_; }
  /// The edge value used for cell (i, j) (unknown_cost for NaN or outside the map) [m].
  double cellValue(int i, int j) const;

 private:
  GridGeometry geometry_;
  NdciConfig config_;
  int pad_ = 0;          // padding cells on each side of the map
  int padded_rows_ = 0;
  int padded_cols_ = 0;
  std::vector<double> values_;  // padded, row-major, no NaN
  double kx_ = 0.0;      // pi / (2 sigma_x) [1/m]
  double ky_ = 0.0;
  double sx_ = 0.0;      // sigma_x in cells
  double sy_ = 0.0;
  double cdx_ = 0.0, sdx_ = 0.0;  // cos/sin of the kernel phase step between neighbouring cells
  double cdy_ = 0.0, sdy_ = 0.0;
};

}  // namespace hexapod_planner
