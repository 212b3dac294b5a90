// The tripod-trot controller of paper Section 5, composed from the pieces in this package:
// contact detection from joint torques -> state estimation (EKF, IMU + leg kinematics) -> gait scheduler ->
// foothold preplanning (Eq. 3) -> swing trajectories (Eq. 13-15) and body trajectory (Eq. 12) -> CBC
// (Eq. 16-21) -> joint commands (Eq. 22-23). It sees only what the robot measures (SensorData). ROS-free;
// the nodelet and the closed-loop harness both drive it through update(). Plans and elevation maps are
// gated here (step, deadline, age), and the velocity command is clamped here.
#pragma once

#include "hexapod_control/balance_controller.h"
#include "hexapod_control/body_trajectory.h"
#include "hexapod_control/contact_detector.h"
#include "hexapod_control/foothold_preplanner.h"
#include "hexapod_control/gait_scheduler.h"
#include "hexapod_control/joint_command.h"
#include "hexapod_control/leg_kinematics.h"
#include "hexapod_control/state_estimator.h"
#include "hexapod_control/swing_trajectory.h"
#include "hexapod_control/types.h"

#include <hexapod_description/grid.h>
#include <hexapod_description/robot_description.h>

#include <functional>
#include <memory>
#include <vector>

namespace hexapod_control {

/// The foothold request sent at each lift-off event (one per step).
struct FootholdRequestData {
  unsigned step_id = 0;
  int swing_group = -1;                 ///< index into RobotDescription::tripod_groups, -1 if none matches
  double stamp = 0.0;                   ///< controller time of the lift-off [s]
  std::vector<int> legs;
  std::vector<Eigen::Vector3d> preplanned;  ///< Eq. 3, world [m]
};

class Controller {
 public:
  enum class Mode { kIdle = 0, kStandingUp = 1, kStanding = 2, kWalking = 3, kDamping = 4 };
  enum class LegMode { kStance, kSwing, kSearch };

  struct Config {
    GaitScheduler::Config gait;
    FootholdPreplanner::Config preplanner;
    SwingTrajectory::Config swing;
    SwingImpedance::Config impedance;
    CentroidalBalanceController::Config cbc;
    BodyTrajectory::Config body;
    JointCommandMapper::Config joints;
    double nominal_reach = 0.24;        ///< foot from the hip yaw axis along the mounting direction [m]
    double stand_up_duration = 2.0;     ///< [s]
    ContactDetector::Config contact;
    StateEstimator::Config estimator;
    double early_touchdown_phase = 0.5; ///< a swing foot touching down after this phase lands early
    /// Without foot switches a touchdown also needs the foot to have stopped: its downward speed below this
    /// [m/s]. A swing leg's own inertia loads its joints like a ground force (up to 40 N while it accelerates
    /// down), but a foot on the ground does not move.
    double touchdown_max_speed = 0.1;
    double dls_lambda = 0.02;           ///< damped least squares [m]
    double max_vx = 0.3, max_vy = 0.2, max_yaw_rate = 1.0;  ///< command limits [m/s], [rad/s]
    double stop_delay = 0.2;            ///< zero command this long -> stop walking [s]
    bool fit_stance_plane_tilt = false; ///< Eq. 3 heights: tilted LSQ plane (true) or level mean (false)
    double plan_deadline = 0.15;        ///< [s] after the lift-off: later plans are ignored (blind step)
    double elevation_map_timeout = 1.0; ///< [s] an elevation map older than this gives no heights
    /// Foothold guard (perceptive mode): a swing target whose footprint (the foot radius + 1 cm around it) has
    /// an unknown cell or a height spread above foothold_max_step (the side or nose of a riser) moves to the
    /// nearest point within foothold_search_radius whose footprint is known and flat.
    bool foothold_guard = true;
    double foothold_max_step = 0.02;     ///< [m] height spread allowed under the foot
    double foothold_search_radius = 0.06;  ///< [m]
    void validate() const;
  };

  /// Per-leg view for diagnostics, markers and tests.
  struct LegInfo {
    LegMode mode = LegMode::kStance;
    bool contact = false;            ///< filtered
    bool scheduled_swing = false;
    double swing_phase = 0.0;
    bool planned_target = false;     ///< the target came from a plan (fixed for this swing)
    Eigen::Vector3d foot = Eigen::Vector3d::Zero();      ///< measured foot centre, world
    Eigen::Vector3d target = Eigen::Vector3d::Zero();    ///< touchdown target / support point, world
    Eigen::Vector3d preplanned = Eigen::Vector3d::Zero();
    Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< CBC GRF, world [N]
    Eigen::Vector3d swing_reference = Eigen::Vector3d::Zero();
    Eigen::Vector3d foot_velocity = Eigen::Vector3d::Zero();  ///< measured foot centre velocity, world [m/s]
    SwingTrajectory trajectory;
  };

  /// The body posture over the terrain (perceptive mode, body.follow_terrain): the LSQ plane through the six
  /// legs' support points / swing targets; `tilted` when it is stairs or a slope (r2 >= body.tilt_min_r2 or
  /// spread >= body.tilt_min_spread, and slope >= body.tilt_min_slope), else the body stays level over the mean
  /// height of those six points.
  struct Posture {
    bool active = false;    ///< perceptive posture (else the paper's level body over the stance feet)
    bool tilted = false;
    double r2 = 0.0;        ///< coefficient of determination of the plane fit [-]
    double slope = 0.0;     ///< |gradient| of the plane [-]
    double spread = 0.0;    ///< highest minus lowest of the six points [m]
    double ground_z = 0.0;  ///< the plane under the body (ground, not foot centre) [m]
    double roll = 0.0, pitch = 0.0;  ///< commanded attitude [rad] (before the low-pass and bound)
  };

  /// What applyPlan() did with a plan.
  enum class PlanVerdict { kApplied, kWrongStep, kLate, kRejected };

  Controller(const hexapod_description::RobotDescription& robot, const Config& config);

  /// One control tick at s.stamp [s]: returns the joint command for every joint (leg order). Until the state
  /// estimator is ready the joints hold where they were at the first tick; then the robot stands up. A new
  /// s.epoch (the simulator teleported the robot) or time running backwards restarts both.
  JointCommandData update(const SensorData& s, const VelocityCommand& cmd);

  /// Enter / leave the safe damping stance (stale inputs, faults). Leaving restarts with a stand-up.
  void setDamping(bool on);
  /// A plan for the swing of `step_id`: footholds for `legs` on the terrain surface (odom; hexapod_msgs/
  /// FootholdPlan: z from the elevation layer). Applied only for the current step, within plan_deadline of its
  /// lift-off (controller time) and while its legs swing; the verdict is counted. The swing target is the foot
  /// centre over the foothold: the highest terrain under the foot (the controller's heights) + the foot radius,
  /// else the plan's z + the radius. Planned targets stay fixed for the swing; Eq. 12 shifts the body by their
  /// mean offset.
  PlanVerdict applyPlan(unsigned step_id, const std::vector<int>& legs, const std::vector<Eigen::Vector3d>& footholds);
  void setFootholdRequestCallback(std::function<void(const FootholdRequestData&)> cb) { request_cb_ = std::move(cb); }
  /// Terrain heights for Eq. 3 from an elevation map stamped `stamp` [s] (controller time); unused once it is
  /// older than elevation_map_timeout.
  void setElevationMap(std::shared_ptr<const hexapod_description::TerrainGrid> map, double stamp);
  /// Terrain heights for Eq. 3 from a function (tests: the true terrain); used when no map is set.
  void setHeightFunction(HeightFunction h) { height_ = std::move(h); }

  Mode mode() const { return mode_; }
  const std::vector<LegInfo>& legs() const { return legs_; }
  const BodyState& bodyTarget() const { return body_target_; }
  /// The posture decision of the last tick.
  const Posture& posture() const { return posture_; }
  const BodyState& bodyEstimate() const { return estimator_.estimate(); }
  const StateEstimator& estimator() const { return estimator_; }
  /// The torque-based contact estimate (used when SensorData carries no foot switches).
  const ContactDetector& contacts() const { return contacts_; }
  /// True when the last tick's contacts came from foot switches.
  bool usesFootSwitches() const { return use_switches_; }
  const GaitScheduler& gait() const { return gait_; }
  unsigned currentStep() const { return step_id_; }
  int swingGroup() const { return swing_group_; }
  unsigned qpFailures() const { return cbc_.failures(); }
  unsigned plannedSteps() const { return planned_steps_; }
  unsigned blindSteps() const { return blind_steps_; }
  /// Number of restarts after a teleport (new epoch) or a time jump.
  unsigned restarts() const { return restarts_; }
  /// Legs that found no ground within their search during a safe hold and swung back to their lift-off point.
  unsigned retreats() const { return retreats_; }
  /// Swing targets the foothold guard moved off an unknown cell or a riser / found no safe point for.
  unsigned footholdsMoved() const { return footholds_moved_; }
  unsigned footholdsUnsafe() const { return footholds_unsafe_; }
  unsigned plansLate() const { return plans_late_; }
  unsigned plansWrongStep() const { return plans_wrong_step_; }
  /// Updates whose velocity command was clamped (or zeroed as non-finite).
  uint64_t commandsClamped() const { return commands_clamped_; }
  const Config& config() const { return config_; }
  const LegKinematics& kinematics(int leg) const { return kin_[leg]; }
  /// Nominal foot position of a leg in the body frame (Eq. 3's {B}p_hip interpretation) [m].
  Eigen::Vector3d nominalFoot(int leg) const;
  /// What the sensors of a robot standing still in the nominal stance read: nominal joint angles, joint torques
  /// carrying `normal_force` [N] per foot, every foot switch pressed, the IMU at rest and level (tests,
  /// benchmarks).
  SensorData nominalStandingSensors(double normal_force = 40.0) const;
  /// Velocity command after clamping (the last update's).
  const VelocityCommand& clampedCommand() const { return cmd_; }

 private:
  void restart();
  double heightAt(double x, double y) const;
  void startStandUp();
  void startStanding();
  void onLiftOff(const std::vector<int>& legs, double t);
  Eigen::Vector3d stancePlane() const;
  Posture terrainPosture(double yaw) const;
  Eigen::Vector3d preplannedTarget(int leg, double t_sw_i) const;
  /// The swing target (foot centre) of a planned foothold (terrain surface, odom).
  Eigen::Vector3d plannedTarget(int leg, const Eigen::Vector3d& foothold) const;
  /// Highest known terrain height within `radius` of (x, y) (centre and four points at the radius); NaN if none.
  double footprintHeight(double x, double y, double radius) const;
  /// The foothold guard: the nearest (x, y) within foothold_search_radius whose footprint is known and flat
  /// (itself if it is), on rings of 1 cm; `top` = the highest height under the foot there. False if none.
  bool safeFoothold(int leg, Eigen::Vector2d& xy, double& top) const;
  /// Footprint of the foot at xy: known everywhere and flat; `top` = its highest height.
  bool footprintSafe(int leg, const Eigen::Vector2d& xy, double& top) const;
  int groupOf(const std::vector<int>& legs) const;

  hexapod_description::RobotDescription robot_;
  Config config_;
  std::vector<LegKinematics> kin_;
  ContactDetector contacts_;
  StateEstimator estimator_;
  GaitScheduler gait_;
  FootholdPreplanner preplanner_;
  SwingImpedance impedance_;
  CentroidalBalanceController cbc_;
  BodyTrajectory body_;
  JointCommandMapper joints_;

  Mode mode_ = Mode::kIdle;
  bool damping_ = false;
  double t_prev_ = 0.0, t_mode_ = 0.0, zero_cmd_time_ = 0.0;
  bool have_t_ = false;
  uint32_t epoch_ = 0;
  Eigen::VectorXd q_hold_;              // joint angles held while the estimator initialises
  Eigen::VectorXd q_last_;              // last finite joint angles (a non-finite reading keeps these)
  std::vector<bool> stance_;            // scratch: legs the estimator takes as fixed on the ground
  std::vector<double> switch_off_time_; // per leg: how long its foot switch has been open [s]
  bool use_switches_ = false;
  std::shared_ptr<const hexapod_description::TerrainGrid> map_;
  double map_stamp_ = -1e9, lift_off_time_ = -1e9;
  std::vector<LegInfo> legs_;
  std::vector<double> contact_lost_time_;
  std::vector<double> swing_start_time_;
  std::vector<Eigen::Vector3d> lift_off_point_;  ///< foot at its last lift-off (world): where a retreat goes
  std::vector<Eigen::Vector3d> stand_start_, q_;
  BodyState body_target_;
  Posture posture_;
  VelocityCommand cmd_;
  unsigned step_id_ = 0, planned_steps_ = 0, blind_steps_ = 0, restarts_ = 0;
  unsigned plans_late_ = 0, plans_wrong_step_ = 0;
  unsigned retreats_ = 0;
  mutable unsigned footholds_moved_ = 0, footholds_unsafe_ = 0;
  uint64_t commands_clamped_ = 0;
  int swing_group_ = -1;
  std::vector<int> swing_legs_;
  std::function<void(const FootholdRequestData&)> request_cb_;
  HeightFunction height_;
  std::vector<Eigen::Vector3d> r_;      // scratch: stance offsets
  std::vector<int> stance_idx_;
  std::vector<Eigen::Vector3d> forces_;
  std::vector<Eigen::Vector3d> qd_, fk_;  // scratch: per-leg joint velocities and foot (hip frame) of the tick
  std::vector<Eigen::Matrix3d> jac_;      // scratch: per-leg Jacobian of the tick
};

}  // namespace hexapod_control
