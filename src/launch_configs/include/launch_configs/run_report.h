/**
 * @file run_report.h
 * @brief The JSON of one walking run (ROS-free, header-only): the one definition of its keys, written by
 *        both recorders, walk_experiment (the wall-clock mode, from ROS topics) and deterministic_walk (the
 *        deterministic lockstep mode, on the simulated timeline). experiment.py and the checks read these keys.
 */
#pragma once

#include <hexapod_sim/walk_metrics.h>
#include <launch_configs/estimation_metrics.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace launch_configs {

/// Everything a run reports; toJson() gives its keys.
struct RunReport {
  std::string label, terrain, result, sensor_profile = "unknown";
  hexapod_sim::WalkMetrics::Totals walk;     ///< slips, touchdowns, edges, attitude over the walk
  double distance = 0.0;                     ///< planar distance walked, start to end of the walk [m]
  double walk_time = 0.0;                    ///< [s] sim time
  std::map<int, int> plan_status;            ///< FootholdPlan status -> plans received while walking
  double mean_plan_adjustment = 0.0;         ///< mean over OK plans of the mean horizontal adjustment [m]
  std::uint64_t blind_steps = 0, planned_steps = 0, qp_failures = 0;
  EstimatorErrorMetrics::Totals estimator;
  std::uint64_t estimator_messages = 0, estimator_unpaired = 0;
  double estimator_pair_dt_max_ms = 0.0;
  MapErrorStats map;
  std::uint64_t maps_unpaired = 0, contact_msgs_dropped = 0;
  /// Keys of the recorder's own (appended after the common ones), e.g. the clock mode and timing.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

inline nlohmann::ordered_json toJson(const RunReport& r) {
  const hexapod_sim::WalkMetrics::Totals& t = r.walk;
  nlohmann::ordered_json plans = nlohmann::ordered_json::object();
  for (const auto& kv : r.plan_status) plans[std::to_string(kv.first)] = kv.second;
  const EstimatorErrorMetrics::Totals& est = r.estimator;
  nlohmann::ordered_json j = {
      {"label", r.label},
      {"terrain", r.terrain},
      {"result", r.result},
      {"fell", t.fell},
      {"slips", t.slips},
      {"touchdowns", t.touchdowns},
      {"edge_touchdowns", t.edge_touchdowns},
      {"roll_variance", t.roll_variance},
      {"pitch_variance", t.pitch_variance},
      {"roll_max", t.roll_max},
      {"pitch_max", t.pitch_max},
      {"distance", r.distance},
      {"walk_time", r.walk_time},
      {"mean_speed", r.walk_time > 0 ? r.distance / r.walk_time : 0.0},
      {"plans", plans},
      {"mean_plan_adjustment", r.mean_plan_adjustment},
      {"blind_steps", r.blind_steps},
      {"planned_steps", r.planned_steps},
      {"qp_failures", r.qp_failures},
      {"sensor_profile", r.sensor_profile},
      // the estimator against truth over the walk (NaN -> null when no estimate was paired)
      {"estimator_pos_drift_m", est.pos_drift_m},
      {"estimator_pos_drift_pct", r.distance > 0 ? 100.0 * est.pos_drift_m / r.distance : std::nan("")},
      {"estimator_yaw_drift_deg", est.yaw_drift_deg},
      {"estimator_rp_rms_deg", est.rp_rms_deg},
      {"estimator_roll_rms_deg", est.roll_rms_deg},
      {"estimator_pitch_rms_deg", est.pitch_rms_deg},
      {"estimator_vel_rms", est.vel_rms},
      {"estimator_z_err_m", est.z_err_m},
      {"estimator_pos_max_m", est.pos_max_m},
      {"estimator_samples", est.samples},
      {"estimator_messages", r.estimator_messages},
      {"estimator_unpaired", r.estimator_unpaired},
      {"estimator_pair_dt_max_ms", r.estimator_pair_dt_max_ms},
      // the elevation map against the true terrain, the estimate's error compensated
      {"map_rmse_m", r.map.rmse()},
      {"map_bias_m", r.map.bias()},
      {"map_cells", r.map.cells},
      {"maps_compared", r.map.maps},
      {"maps_unpaired", r.maps_unpaired},
      {"map_edge_recall", r.map.edgeRecall()},        // true edges found within 1 cell
      {"map_edge_precision", r.map.edgePrecision()},  // detected edges within 1 cell of a true edge
      {"map_true_edges", r.map.true_edges},
      {"contact_msgs_dropped", r.contact_msgs_dropped},
  };
  for (auto it = r.extra.begin(); it != r.extra.end(); ++it) j[it.key()] = it.value();
  return j;
}

}  // namespace launch_configs
