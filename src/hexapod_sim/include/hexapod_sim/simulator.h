// ROS-free core of the hexapod simulator: a Bullet (float64) btMultiBody built generically from the
// URDF, torque-driven joints with a PD actuator model, terrain from files, ground-truth state,
// per-foot contact monitor and an IMU. The ROS node (bullet_sim) and the controller's closed-loop
// harness both drive this class directly.
//
// Usage:
//   auto desc = hexapod_description::loadRobotDescription(urdf, yaml);
//   hexapod_sim::Simulator sim(desc, hexapod_sim::loadTerrainFile("strips.yaml"), hexapod_sim::SimConfig{});
//   loop { sim.setCommand(cmd); sim.step(); const SimState& s = sim.state(); }
#pragma once

#include <hexapod_description/robot_types.h>
#include <hexapod_sim/actuator_config.h>
#include <hexapod_sim/terrain.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod_description {
struct RobotDescription;
}

namespace hexapod_sim {

/// Thrown for a URDF the importer cannot build (missing joints or links, bad inertia) and when the
/// simulation state becomes non-finite (the simulator then refuses to step further).
class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimConfig {
  double dt = 1e-3;                 ///< control/physics tick [s] (1 kHz); one step() advances time by dt
  int substeps = 1;                 ///< Bullet steps per tick (dt/substeps each); the actuator PD is
                                    ///< re-evaluated at every substep (stiffer joints stay stable)
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< [m/s^2] in odom
  double foot_friction = 1.0;       ///< friction coefficient of the sphere feet
  double link_friction = 0.5;       ///< friction coefficient of every other robot collision shape
  double ground_friction = 0.8;     ///< terrain friction (unless the terrain file sets one);
                                    ///< Bullet multiplies the two surfaces: mu = foot * ground
  double restitution = 0.0;
  double linear_damping = 0.0;      ///< btMultiBody base damping (Bullet's default 0.04 is removed)
  double angular_damping = 0.0;
  bool use_urdf_joint_damping = true;  ///< add tau = -damping * qd from the URDF <dynamics> tag
  int solver_iterations = 50;       ///< maximum sequential-impulse iterations per Bullet step
  double solver_residual_threshold = 1e-10;  ///< stop iterating below this squared residual
  bool fixed_base = false;          ///< weld the root link to the world (tests, e.g. a pendulum)

  /// Spawn pose of the root link (base_link) in odom. If spawn_above_terrain, position.z is the
  /// height above the highest terrain surface under the base (x, y).
  Eigen::Vector3d spawn_position{0.0, 0.0, 0.30};
  double spawn_yaw = 0.0;           ///< [rad]
  bool spawn_above_terrain = true;
  /// Spawn joint positions in joint order [rad] (a standing pose: hexapod_description::stanceJointPositions);
  /// empty: all zero. The simulator holds them with default_kp / default_kd until the first command arrives.
  Eigen::VectorXd spawn_q;
  double default_kp = 60.0;         ///< [N m/rad] gains of the hold command before any command
  double default_kd = 1.0;          ///< [N m s/rad]

  /// Command validation: commands with non-finite values, wrong sizes, gains outside
  /// [0, max_kp] x [0, max_kd] or |effort| > max_effort_factor * URDF effort are rejected.
  double max_kp = 2000.0;
  double max_kd = 50.0;
  double max_effort_factor = 2.0;

  double contact_distance = 0.002;  ///< a foot counts as in contact at Bullet distance <= this [m]

  /// Actuator lag, command delay and joint friction (actuator_config.h); default: ideal actuators.
  ActuatorConfig actuators;

  /// Throws hexapod_description::ParameterError naming the first bad field ("SimConfig.dt = 0 is out of
  /// range: allowed (0, inf) s"). The Simulator constructors call it. `gravity` is not checked: it is the
  /// input through which the tests inject a numerical blow-up (the ROS layer bounds it).
  void validate() const;
};

/// One actuator command per joint, in the simulator's joint order (jointNames()); paper Eq. 23.
using hexapod_description::JointCommandData;
/// Contact state of one foot (sum over its contact points with the terrain; point force-weighted).
using hexapod_description::FootContactState;

/// Ideal IMU at the base_link origin, axes of base_link (ground truth; SensorModel adds noise and bias).
struct ImuState {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< odom <- base_link
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< [rad/s] in base_link
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();    ///< specific force a - g [m/s^2] in base_link
};

struct SimState {
  uint64_t tick = 0;   ///< number of step() calls since construction (reset keeps counting)
  double time = 0.0;   ///< tick * dt [s]
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();           ///< base_link origin in odom [m]
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();  ///< odom <- base_link
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();    ///< of the base_link origin, in odom [m/s]
  Eigen::Vector3d base_angular_velocity_world = Eigen::Vector3d::Zero();  ///< [rad/s] in odom
  Eigen::Vector3d base_angular_velocity_body = Eigen::Vector3d::Zero();   ///< [rad/s] in base_link
  Eigen::VectorXd q;    ///< joint positions [rad], joint order
  Eigen::VectorXd qd;   ///< joint velocities [rad/s]
  Eigen::VectorXd tau;  ///< motor torque of the last substep [N m]: PD torque after the actuator lag and the
                        ///< clamp to the effort limit, before joint friction (SimConfig::actuators)
  Eigen::VectorXd friction_tau;  ///< Coulomb joint friction torque of the last substep [N m] (0 without it): the
                                 ///< impulse of SimConfig::actuators.coulomb_solver over the substep; at rest it is
                                 ///< whatever holds the joint (statically indeterminate in a closed chain of stance legs)
  std::vector<FootContactState> feet;  ///< foot order (footLinks())
  ImuState imu;
};

/// A collision primitive of the robot, in the frame of URDF link `link` (for ray casting).
struct RobotShape {
  enum Type { kBox, kSphere, kCylinder } type = kBox;
  std::string link;        ///< URDF link it belongs to
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< link frame <- shape frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: edges; sphere: (r, r, r); cylinder: (r, r, length along z)
};

class Simulator {
 public:
  /// The hexapod: joints in desc.jointNames() order, feet = the legs' foot links.
  Simulator(const hexapod_description::RobotDescription& desc, const Terrain& terrain, const SimConfig& config = {});
  /// Any URDF file: `joint_names` (empty: every non-fixed joint in URDF order) are actuated,
  /// `foot_links` are monitored for contact and get foot_friction. Throws SimError.
  Simulator(const std::string& urdf_path, const std::vector<std::string>& joint_names,
            const std::vector<std::string>& foot_links, const Terrain& terrain, const SimConfig& config = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Validates and stores a command (held until the next one; with SimConfig::actuators.delay_ticks = d it
  /// takes effect d ticks late). Returns false, leaves the previous
  /// command in force and counts the rejection if invalid; `why` receives the reason.
  bool setCommand(const JointCommandData& command, std::string* why = nullptr);
  /// One control tick of config().dt: `substeps` Bullet steps, the actuator model evaluated at each.
  /// Throws SimError if the state became non-finite (and on every later call).
  void step();
  const SimState& state() const { return state_; }
  double time() const { return state_.time; }
  uint64_t tick() const { return state_.tick; }

  /// Teleports the robot: root pose in odom, joint positions (empty: spawn_q), zero velocities;
  /// the hold command becomes q. Throws SimError on size mismatch or non-finite input.
  void resetRobot(const Eigen::Isometry3d& base_pose, const Eigen::VectorXd& q = Eigen::VectorXd());
  /// Back to the configured spawn pose above the current terrain.
  void resetToSpawn();
  /// Replaces the terrain and respawns the robot at the spawn pose above it.
  void loadTerrain(const Terrain& terrain);
  const Terrain& terrain() const;
  /// Incremented by every loadTerrain (consumers such as the camera rebuild their scenes).
  int terrainVersion() const { return terrain_version_; }

  /// Spawn pose of the base above the current terrain.
  Eigen::Isometry3d spawnPose() const;

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  uint64_t rejectedCommands() const { return rejected_commands_; }
  /// The last accepted command (not yet in force while it waits out the actuator delay).
  const JointCommandData& currentCommand() const { return command_; }
  /// The command the joints' PD used in the last step (the delayed one).
  const JointCommandData& appliedCommand() const;

  const SimConfig& config() const { return config_; }
  const std::vector<std::string>& jointNames() const;
  const std::vector<std::string>& footLinks() const;
  int numJoints() const;
  Eigen::VectorXd jointLower() const;   ///< URDF limits [rad]
  Eigen::VectorXd jointUpper() const;
  Eigen::VectorXd jointEffort() const;  ///< [N m]
  Eigen::MatrixXd jointAxesWorld() const;  ///< 3 x n joint axes in odom (current state)

  /// Pose of any URDF link (also the merged fixed-joint ones, e.g. camera_depth_optical_frame) in odom.
  /// Throws SimError for an unknown link.
  Eigen::Isometry3d linkPose(const std::string& urdf_link) const;
  /// Total mass of the multibody [kg] (should equal the URDF's).
  double totalMass() const;
  /// Number of btMultiBody links (movable joints; fixed-joint links are merged into their parent).
  int numBodyLinks() const;
  /// Robot collision primitives (for ray casting); poses via linkPose(shape.link).
  const std::vector<RobotShape>& robotShapes() const;

  /// Bullet ray test of the whole world (terrain and robot) from `from` to `to` in odom: the hit
  /// fraction in [0, 1], or a value > 1 for no hit. `normal` receives the hit normal if not null;
  /// with include_robot false only the terrain is tested.
  double rayTest(const Eigen::Vector3d& from, const Eigen::Vector3d& to, Eigen::Vector3d* normal = nullptr,
                 bool include_robot = true) const;

  /// Bullet internals for advanced use (btMultiBodyDynamicsWorld*, btMultiBody*).
  void* bulletWorld() const;
  void* bulletMultiBody() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SimConfig config_;
  SimState state_;
  JointCommandData command_;
  std::string error_;
  uint64_t rejected_commands_ = 0;
  int terrain_version_ = 0;
  void init(const Terrain& terrain);
  void updateState(bool first);
};

}  // namespace hexapod_sim
