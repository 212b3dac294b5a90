/**
 * @file params.h
 * @brief The one place where the planner's ROS parameters are read (private namespace of the nodelet,
 *        defaults in config/planner.yaml) and validated at start-up.
 *
 * Parameter names equal the Config field names, so a validation error ("<name> = <value> is outside the
 * allowed range <range>") names the ROS parameter.
 */
#pragma once

#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"

#include <ros/node_handle.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace hexapod_planner {
namespace ros_layer {

/// Everything the nodelet is configured with.
struct PlannerParams {
  NdciConfig ndci;                      ///< sigma_cells (or sigma_x_cells / sigma_y_cells), unknown_cost
  FootholdOptimizerConfig optimizer;    ///< alpha, beta, gamma, max_adjustment, solver, max_iterations, ...
  double map_timeout = 1.0;             ///< [s] a map older than this (vs the request stamp) is "no map"; (0, 3600]
  double costmap_scale = 0.12;          ///< [m] J mapped to occupancy 100 on /planner/costmap; (0, 10]
  double edge_marker_threshold = 0.02;  ///< [m] J above which a marker is drawn red ("on an edge"); [0, 10]
};

namespace detail {
template <typename T>
T read(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value = fallback;
  nh.param<T>(name, value, fallback);
  return value;
}
inline void check(bool ok, const std::string& name, double value, const char* range) {
  if (ok) return;
  std::ostringstream s;
  s << "hexapod_planner: parameter " << name << " = " << value << " is outside the allowed range " << range;
  throw std::invalid_argument(s.str());
}
}  // namespace detail

/// Reads and validates all parameters from @p pnh. Throws std::invalid_argument naming the parameter.
inline PlannerParams loadPlannerParams(const ros::NodeHandle& pnh) {
  using detail::read;
  PlannerParams p;
  const double sigma = read(pnh, "sigma_cells", p.ndci.sigma_x_cells);
  p.ndci.sigma_x_cells = read(pnh, "sigma_x_cells", sigma);
  p.ndci.sigma_y_cells = read(pnh, "sigma_y_cells", sigma);
  p.ndci.unknown_cost = read(pnh, "unknown_cost", p.ndci.unknown_cost);
  FootholdOptimizerConfig& o = p.optimizer;
  o.alpha = read(pnh, "alpha", o.alpha);
  o.beta = read(pnh, "beta", o.beta);
  o.gamma = read(pnh, "gamma", o.gamma);
  o.max_adjustment = read(pnh, "max_adjustment", o.max_adjustment);
  o.solver = solverFromString(read(pnh, "solver", toString(o.solver)));  // throws naming the value
  o.max_iterations = read(pnh, "max_iterations", o.max_iterations);
  o.max_time = read(pnh, "max_time", o.max_time);
  o.x_tolerance = read(pnh, "x_tolerance", o.x_tolerance);
  o.f_tolerance = read(pnh, "f_tolerance", o.f_tolerance);
  o.gradient_tolerance = read(pnh, "gradient_tolerance", o.gradient_tolerance);
  o.grid_step = read(pnh, "grid_step", o.grid_step);
  o.seed_step = read(pnh, "seed_step", o.seed_step);
  o.seed_candidates = read(pnh, "seed_candidates", o.seed_candidates);
  o.seed_margin = read(pnh, "seed_margin", o.seed_margin);
  o.seed_separation = read(pnh, "seed_separation", o.seed_separation);
  o.lm_residual_offset = read(pnh, "lm_residual_offset", o.lm_residual_offset);
  o.lbfgs_memory = read(pnh, "lbfgs_memory", o.lbfgs_memory);
  p.map_timeout = read(pnh, "map_timeout", p.map_timeout);
  p.costmap_scale = read(pnh, "costmap_scale", p.costmap_scale);
  p.edge_marker_threshold = read(pnh, "edge_marker_threshold", p.edge_marker_threshold);

  p.ndci.validate();
  o.validate();
  detail::check(p.map_timeout > 0.0 && p.map_timeout <= 3600.0, "map_timeout", p.map_timeout, "(0, 3600] s");
  detail::check(p.costmap_scale > 0.0 && p.costmap_scale <= 10.0, "costmap_scale", p.costmap_scale, "(0, 10] m");
  detail::check(p.edge_marker_threshold >= 0.0 && p.edge_marker_threshold <= 10.0, "edge_marker_threshold",
                p.edge_marker_threshold, "[0, 10] m");
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_planner
