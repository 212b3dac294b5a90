// deterministic_walk: one run of the walking experiment in the deterministic lockstep mode
// (walk_experiment.launch clock:=sim). The simulator, the controller, and unless blind the depth camera,
// the elevation mapper and the foothold planner run in this process on the simulated timeline
// (hexapod_integration::PerceptionTimeline, launch_configs/walk_run.h): camera frames at their stamps, maps
// and plans used at stamp + latency, the loop waiting for results that are due. Same terrain, seed and
// parameters: the same report, bit for bit, on any machine at any load.
//
// Parameters: the same files, validated by the same loaders, as the nodelets of the ROS stack, each in a
// private sub-namespace named after its node: ~bullet_sim (hexapod_sim/config/sim.yaml), ~tripod_controller
// (control.yaml), ~elevation_map (perception.yaml), ~foothold_planner (planner.yaml); the experimenter's
// (speed, distance, timeout, ...) as walk_experiment's; ~timeline/map_latency and ~timeline/plan_latency
// (sim-time latencies, launch_configs/config/timeline.yaml). Writes the run's JSON to ~output and exits.
#include <ros/ros.h>

#include <hexapod_control/ros/params.h>
#include <hexapod_description/robot_description.h>
#include <hexapod_description/ros/param_reader.h>
#include <hexapod_perception/ros/params.h>
#include <hexapod_planner/ros/params.h>
#include <hexapod_sim/ros/params.h>
#include <launch_configs/ros/walk_params.h>
#include <launch_configs/walk_run.h>

#include <fstream>
#include <string>

namespace {

using hexapod_description::ros_params::read;
using hexapod_description::ros_params::readInRange;

hexapod_description::RobotDescription loadRobot(const ros::NodeHandle& nh, const hexapod_sim::ros_params::NodeParams& p) {
  if (!p.urdf_path.empty()) return hexapod_description::loadRobotDescription(p.urdf_path, p.robot_yaml);
  std::string xml;
  if (!nh.getParam("/robot_description", xml))
    throw hexapod_description::ParameterError("/robot_description", "\"\"", "the URDF (or ~bullet_sim/urdf_path)");
  return hexapod_description::loadRobotDescriptionFromString(xml, p.robot_yaml);
}

int run(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  const ros::NodeHandle sim_nh(pnh, "bullet_sim"), ctl_nh(pnh, "tripod_controller"), map_nh(pnh, "elevation_map"),
      plan_nh(pnh, "foothold_planner");
  const hexapod_sim::ros_params::NodeParams sim = hexapod_sim::ros_params::load(sim_nh);
  const hexapod_description::RobotDescription robot = loadRobot(nh, sim);
  const hexapod_control::ros_layer::NodeParams ctl = hexapod_control::ros_layer::loadNodeParams(ctl_nh, robot.numLegs());
  const bool blind = read(pnh, "blind", false);

  hexapod_integration::Scenario sc;
  sc.terrain_file = sim.terrain_path;
  sc.sim = sim.sim;
  if (sim.spawn_joint_positions.empty()) {
    sc.sim->spawn_q = hexapod_description::stanceJointPositions(robot, sim.stance_reach, sim.stance_depth);
  } else {
    hexapod_description::validation::requireSize(hexapod_description::ros_params::fullName(sim_nh, "spawn/joint_positions"),
                                                 sim.spawn_joint_positions.size(), static_cast<size_t>(robot.numJoints()));
    sc.sim->spawn_q = Eigen::Map<const Eigen::VectorXd>(sim.spawn_joint_positions.data(), robot.numJoints());
  }
  sc.sensors = sim.sensors;
  sc.foot_switches = sim.sensors.foot_switches.enabled;
  sc.sensor_seed = sim.sensor_seed;
  sc.controller = ctl.controller;
  sc.blind = blind;
  if (!blind) {
    if (!sim.camera_enabled)
      throw hexapod_description::ParameterError(hexapod_description::ros_params::fullName(sim_nh, "camera/enabled"),
                                                "false", "true for a perceptive run (or ~blind: true)");
    const hexapod_perception::ros_layer::PerceptionParams per = hexapod_perception::ros_layer::loadParams(map_nh);
    const hexapod_planner::ros_layer::PlannerParams plan = hexapod_planner::ros_layer::loadPlannerParams(plan_nh);
    hexapod_integration::TimelineSetup tl;
    tl.camera = sim.camera;
    tl.camera_rate = sim.camera_rate;
    tl.mapper = per.mapper;
    tl.self_filter = per.self_filter;
    tl.self_filter_radius = per.self_filter_radius;
    tl.ndci = plan.ndci;
    tl.optimizer = plan.optimizer;
    tl.map_timeout = plan.map_timeout;
    tl.max_adjustment = ctl.max_adjustment;
    tl.use_elevation_map = ctl.use_elevation_map;
    tl.map_latency = readInRange(pnh, "timeline/map_latency", tl.map_latency, 0.0, 1.0, "s");
    tl.plan_latency = readInRange(pnh, "timeline/plan_latency", tl.plan_latency, 0.0, 1.0, "s");
    tl.parallel = read(pnh, "timeline/parallel", true);
    sc.timeline = tl;
  }

  launch_configs::WalkRunConfig wc = launch_configs::ros_layer::loadWalkRunConfig(pnh);
  wc.terrain_path = sim.terrain_path;
  wc.sensor_profile = sim.sensors.name;
  const std::string output = read<std::string>(pnh, "output", "walk_experiment.json");

  ROS_INFO("deterministic_walk: %s, terrain %s, sensors '%s' (seed %lu), %s", wc.label.c_str(), sim.terrain_path.c_str(),
           sim.sensors.name.c_str(), static_cast<unsigned long>(sim.sensor_seed),
           blind ? "blind" : ("perceptive, map latency " + std::to_string(sc.timeline->map_latency) + " s, plan latency " +
                              std::to_string(sc.timeline->plan_latency) + " s").c_str());
  const launch_configs::RunReport r = launch_configs::runWalk(robot, sc, wc);
  std::ofstream(output) << launch_configs::toJson(r).dump(2) << "\n";
  const auto& wall = r.extra["wall"];
  ROS_INFO("deterministic_walk: %s - %d slips, %d/%d edge touchdowns, %.3f m in %.1f s; %.1f s of sim time in %.1f s "
           "(%.1fx real time); wrote %s",
           r.result.c_str(), r.walk.slips, r.walk.edge_touchdowns, r.walk.touchdowns, r.distance, r.walk_time,
           r.extra["sim_time"].get<double>(), wall["run_wall_time"].get<double>(), wall["real_time_factor"].get<double>(),
           output.c_str());
  return r.result.rfind("error", 0) == 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "deterministic_walk");
  ros::NodeHandle nh, pnh("~");
  try {
    return run(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("deterministic_walk: %s", e.what());
    return 1;
  }
}
