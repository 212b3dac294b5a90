/**
 * @file params.h
 * @brief The one place where the planner's ROS parameters are read (private namespace of the nodelet,
 *        defaults in config/planner.yaml) and validated at start-up, through hexapod_description's
 *        ros_params / validation helpers.
 *
 * Parameter names equal the Config field names, and a bad value throws hexapod_description::ParameterError
 * naming the resolved parameter, its value and the allowed range
 * ("/foothold_planner/max_adjustment = -0.2 is out of range: allowed (0, 0.5] m").
 */
#pragma once

#include "hexapod_planner/foothold_optimizer.h"
#include "hexapod_planner/ndci_costmap.h"

#include <hexapod_description/ros/param_reader.h>

#include <ros/node_handle.h>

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

/// Reads and validates all parameters from @p pnh. Throws hexapod_description::ParameterError naming the
/// parameter.
inline PlannerParams loadPlannerParams(const ros::NodeHandle& pnh) {
  namespace rp = hexapod_description::ros_params;
  using rp::read;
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
  // The two production solvers: lbfgs (default) and lm (docs/planner.md gives each one's role).
  o.solver = solverFromString(rp::readChoice(pnh, "solver", toString(o.solver), {"lbfgs", "lm"}));
  o.max_iterations = read(pnh, "max_iterations", o.max_iterations);
  o.max_time = read(pnh, "max_time", o.max_time);
  o.x_tolerance = read(pnh, "x_tolerance", o.x_tolerance);
  o.f_tolerance = read(pnh, "f_tolerance", o.f_tolerance);
  o.gradient_tolerance = read(pnh, "gradient_tolerance", o.gradient_tolerance);
  o.seed_step = read(pnh, "seed_step", o.seed_step);
  o.seed_candidates = read(pnh, "seed_candidates", o.seed_candidates);
  o.seed_margin = read(pnh, "seed_margin", o.seed_margin);
  o.seed_separation = read(pnh, "seed_separation", o.seed_separation);
  o.lm_residual_offset = read(pnh, "lm_residual_offset", o.lm_residual_offset);
  o.lbfgs_memory = read(pnh, "lbfgs_memory", o.lbfgs_memory);

  const std::string prefix = rp::fullName(pnh, "") + "/";  // errors name the resolved parameter
  p.ndci.validate(prefix);
  o.validate(prefix);
  p.map_timeout = rp::readInRangeOpenLow(pnh, "map_timeout", p.map_timeout, 0.0, 3600.0, "s");
  p.costmap_scale = rp::readInRangeOpenLow(pnh, "costmap_scale", p.costmap_scale, 0.0, 10.0, "m");
  p.edge_marker_threshold = rp::readInRange(pnh, "edge_marker_threshold", p.edge_marker_threshold, 0.0, 10.0, "m");
  return p;
}

}  // namespace ros_layer
}  // namespace hexapod_planner
