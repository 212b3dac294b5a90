#include "hexapod_control/controller.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace hexapod_control {
namespace {
void check(const std::string& name, double v, double lo, double hi, const std::string& unit) {
  hexapod_description::validation::requireRange("controller." + name, v, lo, hi, unit);
}
double yawOf(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }
/// The configuration with the robot's tripod table when none is given.
Controller::Config withGaitTable(Controller::Config c, const hexapod_description::RobotDescription& robot) {
  if (c.gait.lift_off_phase.empty()) c.gait.lift_off_phase = GaitScheduler::Config::tripodTable(robot);
  return c;
}
double finiteOr0(double x) { return std::isfinite(x) ? x : 0.0; }
}  // namespace

void Controller::Config::validate() const {
  preplanner.validate();
  swing.validate();
  impedance.validate();
  cbc.validate();
  body.validate();
  joints.validate();
  check("nominal_reach", nominal_reach, 0.05, 1.0, "m");
  contact.validate();
  estimator.validate();
  check("plan_deadline", plan_deadline, 0.0, 10.0, "s");
  check("touchdown_max_speed", touchdown_max_speed, 0.0, 10.0, "m/s");
  check("elevation_map_timeout", elevation_map_timeout, 1e-3, 3600.0, "s");
  check("foothold_max_step", foothold_max_step, 0.0, 0.5, "m");
  check("foothold_search_radius", foothold_search_radius, 0.0, 0.3, "m");
  check("stand_up_duration", stand_up_duration, 0.0, 20.0, "s");
  check("stop_delay", stop_delay, 0.0, 5.0, "s");
  // the ones in [0, 1]
  const std::pair<const char*, double> unit_range[] = {{"early_touchdown_phase", early_touchdown_phase},
                                                       {"dls_lambda", dls_lambda}};
  for (const auto& [name, v] : unit_range) check(name, v, 0.0, 1.0, "");
  // command limits: |vx|, |vy| [m/s] and |yaw rate| [rad/s]
  const double limits[] = {max_vx, max_vy, max_yaw_rate}, highest[] = {2.0, 2.0, 5.0};
  const char* limit_names[] = {"max_vx", "max_vy", "max_yaw_rate"};
  for (int k = 0; k < 3; ++k) check(limit_names[k], limits[k], 0.0, highest[k], k < 2 ? "m/s" : "rad/s");
}

Controller::Controller(const hexapod_description::RobotDescription& robot, const Config& config)
    : robot_(robot),
      config_(withGaitTable(config, robot)),
      contacts_(config.contact, robot.numLegs()),
      estimator_(robot, config.estimator),
      gait_(config_.gait, robot.numLegs()),
      preplanner_(config.preplanner),
      impedance_(config.impedance),
      cbc_(config.cbc, robot.total_mass, robot.base_inertia),
      body_(config.body),
      joints_(config.joints) {
  config_.validate();
  for (const auto& leg : robot_.legs) kin_.emplace_back(leg);
  const int n = robot_.numLegs();
  legs_.resize(n);
  for (auto& l : legs_) l.trajectory = SwingTrajectory(config_.swing);
  contact_lost_time_.assign(n, 1e9);
  swing_start_time_.assign(n, 0.0);
  lift_off_point_.assign(n, Eigen::Vector3d::Zero());
  stand_start_.assign(n, Eigen::Vector3d::Zero());
  q_.assign(n, Eigen::Vector3d::Zero());
  stance_.assign(n, true);
  switch_off_time_.assign(n, 1e9);
  qd_.assign(n, Eigen::Vector3d::Zero());
  fk_.assign(n, Eigen::Vector3d::Zero());
  jac_.assign(n, Eigen::Matrix3d::Zero());
}

Eigen::Vector3d Controller::nominalFoot(int leg) const {
  const double yaw = kin_[leg].mountYaw();
  Eigen::Vector3d p = robot_.legs[leg].hip_position +
                      config_.nominal_reach * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  p.z() = -(config_.body.body_height - robot_.legs[leg].foot_radius);
  return p;
}

SensorData Controller::nominalStandingSensors(double normal_force) const {
  SensorData s;
  s.q.setZero(robot_.numJoints());
  s.qd.setZero(robot_.numJoints());
  s.tau.setZero(robot_.numJoints());
  s.imu_valid = true;
  s.accel = Eigen::Vector3d(0, 0, config_.estimator.gravity);  // at rest, level: the specific force is up
  s.foot_switch.assign(robot_.numLegs(), 1);
  for (int i = 0; i < robot_.numLegs(); ++i) {
    Eigen::Vector3d q;
    kin_[i].inverse(nominalFoot(i) - robot_.legs[i].hip_position, q);
    s.q.segment<3>(3 * i) = q;
    // the foot pushes down with normal_force: tau = J^T f_applied (Eq. 22)
    s.tau.segment<3>(3 * i) = kin_[i].jacobian(q).transpose() * Eigen::Vector3d(0, 0, -normal_force);
  }
  return s;
}

int Controller::groupOf(const std::vector<int>& legs) const {
  for (int g = 0; g < 2; ++g) {
    std::vector<int> a = robot_.tripod_groups[g], b = legs;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a == b) return g;
  }
  return -1;
}

void Controller::setElevationMap(std::shared_ptr<const hexapod_description::TerrainGrid> map, double stamp) {
  map_ = std::move(map);
  map_stamp_ = stamp;
}

double Controller::heightAt(double x, double y) const {
  if (map_) {
    if (t_prev_ - map_stamp_ > config_.elevation_map_timeout) return std::numeric_limits<double>::quiet_NaN();
    return map_->heightAt(Eigen::Vector2d(x, y));
  }
  return height_ ? height_(x, y) : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector3d Controller::stancePlane() const {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& l : legs_)
    if (l.mode == LegMode::kStance) pts.push_back(l.target);
  if (pts.empty())
    for (const auto& l : legs_) pts.push_back(l.target);
  if (config_.fit_stance_plane_tilt) return FootholdPreplanner::fitPlane(pts);
  double z = 0;
  for (const auto& p : pts) z += p.z();
  return Eigen::Vector3d(z / static_cast<double>(pts.size()), 0.0, 0.0);
}

double Controller::footprintHeight(double x, double y, double radius) const {
  double top = std::numeric_limits<double>::quiet_NaN();
  const double offsets[5][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& o : offsets) {
    const double h = heightAt(x + radius * o[0], y + radius * o[1]);
    if (std::isfinite(h)) top = std::isfinite(top) ? std::max(top, h) : h;
  }
  return top;
}

bool Controller::footprintSafe(int leg, const Eigen::Vector2d& xy, double& top) const {
  const double rho = robot_.legs[leg].foot_radius + 0.01;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = 0; k < 9; ++k) {  // centre and eight points on the circle of radius rho
    const double a = k * M_PI / 4.0, d = k == 8 ? 0.0 : rho;
    const double h = heightAt(xy.x() + d * std::cos(a), xy.y() + d * std::sin(a));
    if (!std::isfinite(h)) return false;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  top = hi;
  return hi - lo <= config_.foothold_max_step;
}

bool Controller::safeFoothold(int leg, Eigen::Vector2d& xy, double& top) const {
  if (footprintSafe(leg, xy, top)) return true;
  const double step = 0.01;
  for (double r = step; r <= config_.foothold_search_radius + 1e-9; r += step) {
    const int n = std::max(8, static_cast<int>(std::ceil(2.0 * M_PI * r / step)));
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      const Eigen::Vector2d q = xy + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (footprintSafe(leg, q, top)) {
        xy = q;
        return true;
      }
    }
  }
  return false;
}

Eigen::Vector3d Controller::plannedTarget(int leg, const Eigen::Vector3d& foothold) const {
  // A plan's z is the terrain surface (the elevation layer, interpolated); the swing target is the foot centre:
  // the highest terrain under the foot sphere plus its radius (an interpolated height on a riser's edge lies
  // between the two levels, inside the step). The foothold guard moves it off unknown cells and risers.
  const double r = robot_.legs[leg].foot_radius;
  Eigen::Vector3d p = foothold;
  if (config_.foothold_guard && (map_ || height_)) {
    Eigen::Vector2d xy = p.head<2>();
    double top = 0.0;
    const bool was_safe = footprintSafe(leg, xy, top);
    if (was_safe || safeFoothold(leg, xy, top)) {
      if (!was_safe) ++footholds_moved_;
      p.head<2>() = xy;
      p.z() = top + r;
      return p;
    }
    ++footholds_unsafe_;
  }
  const double h = footprintHeight(p.x(), p.y(), r);
  if (std::isfinite(h)) p.z() = h + r;
  else if (std::isfinite(foothold.z())) p.z() = foothold.z() + r;
  else p.z() = legs_[leg].preplanned.z();
  return p;
}

Controller::Posture Controller::terrainPosture(double yaw) const {
  Posture p;
  if (!config_.body.follow_terrain || !(map_ || height_)) return p;
  // The plane through the support points of the stance legs and the targets of the swinging ones.
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(legs_.size());
  for (const auto& l : legs_) pts.push_back(l.target);
  const Eigen::Vector3d plane = FootholdPreplanner::fitPlane(pts);
  double mean = 0.0;
  for (const auto& q : pts) mean += q.z();
  mean /= static_cast<double>(pts.size());
  double ss_tot = 0.0, ss_res = 0.0;
  for (const auto& q : pts) {
    ss_tot += (q.z() - mean) * (q.z() - mean);
    const double r = q.z() - (plane[0] + plane[1] * q.x() + plane[2] * q.y());
    ss_res += r * r;
  }
  p.r2 = ss_tot > 1e-8 ? 1.0 - ss_res / ss_tot : 0.0;
  p.slope = std::hypot(plane[1], plane[2]);
  // Level (rough ground): the body height over the mean of the support points and the swing targets, so that
  // the legs reach footholds planned lower or higher than the stance feet.
  p.active = true;
  p.ground_z = mean - robot_.legs[0].foot_radius;
  double lo = pts[0].z(), hi = pts[0].z();
  for (const auto& q : pts) {
    lo = std::min(lo, q.z());
    hi = std::max(hi, q.z());
  }
  p.spread = hi - lo;
  // Stairs or a slope: a plane that explains the heights, or heights spread over more than one tall step (legs
  // a level body could not reach); either steeper than tilt_min_slope.
  const bool planar = p.r2 >= config_.body.tilt_min_r2 || p.spread >= config_.body.tilt_min_spread;
  if (!planar || p.slope < config_.body.tilt_min_slope) return p;
  // Stairs or a slope: follow the plane (heading frame: along = pitch, across = roll).
  const BodyState& e = estimator_.estimate();
  const double along = plane[1] * std::cos(yaw) + plane[2] * std::sin(yaw);
  const double across = -plane[1] * std::sin(yaw) + plane[2] * std::cos(yaw);
  p.tilted = true;
  p.pitch = -std::atan(along);
  p.roll = std::atan(across);
  p.ground_z = plane[0] + plane[1] * e.position.x() + plane[2] * e.position.y() - robot_.legs[0].foot_radius;
  return p;
}

Eigen::Vector3d Controller::preplannedTarget(int leg, double t_sw_i) const {
  const BodyState& e = estimator_.estimate();
  const Eigen::Vector3d p = preplanner_.preplan(e.position, e.rotation, nominalFoot(leg), e.velocity,
                                                e.angular_velocity, body_.desiredVelocity(),
                                                body_.desiredAngularVelocity(), config_.gait.stance_duration,
                                                config_.gait.swing_duration, t_sw_i);
  const HeightFunction h = map_ || height_ ? HeightFunction([this](double x, double y) { return heightAt(x, y); })
                                           : HeightFunction();
  Eigen::Vector3d target = FootholdPreplanner::withHeight(p, h, robot_.legs[leg].foot_radius, stancePlane());
  if (config_.foothold_guard && h) {  // perceptive: off unknown cells and risers (the planner starts from here)
    Eigen::Vector2d xy = target.head<2>();
    double top = 0.0;
    if (safeFoothold(leg, xy, top)) target = Eigen::Vector3d(xy.x(), xy.y(), top + robot_.legs[leg].foot_radius);
  }
  return target;
}

void Controller::startStandUp() {
  mode_ = Mode::kStandingUp;
  t_mode_ = t_prev_;
  for (int i = 0; i < robot_.numLegs(); ++i) {
    stand_start_[i] = kin_[i].forward(q_[i]);
    legs_[i].mode = LegMode::kStance;
  }
}

void Controller::startStanding() {
  mode_ = Mode::kStanding;
  const BodyState& e = estimator_.estimate();
  for (auto& l : legs_) {
    l.mode = LegMode::kStance;
    l.target = l.foot;
    l.planned_target = false;
  }
  const Eigen::Vector3d plane = stancePlane();
  body_.reset(e.position, yawOf(e.rotation), plane[0] - robot_.legs[0].foot_radius);
}

void Controller::setDamping(bool on) {
  if (on == damping_) return;
  damping_ = on;
  if (on) {
    mode_ = Mode::kDamping;
    gait_ = GaitScheduler(config_.gait, robot_.numLegs());
  } else {
    mode_ = Mode::kIdle;  // the next update stands up again
  }
}

void Controller::onLiftOff(const std::vector<int>& lifted, double t) {
  ++step_id_;
  ++blind_steps_;
  lift_off_time_ = t;
  swing_legs_ = lifted;
  swing_group_ = groupOf(lifted);
  FootholdRequestData req;
  req.step_id = step_id_;
  req.swing_group = swing_group_;
  req.stamp = t;
  for (int i : lifted) {
    LegInfo& l = legs_[i];
    l.mode = LegMode::kSwing;
    l.planned_target = false;
    swing_start_time_[i] = t;
    lift_off_point_[i] = l.foot;
    l.preplanned = preplannedTarget(i, 0.0);
    // Perceptive mode: the swing is planned over the terrain heights; blind: the Eq. 13 cycloid.
    if (config_.swing.terrain_aware && (map_ || height_))
      l.trajectory.setTerrain([this](double x, double y) { return heightAt(x, y); }, robot_.legs[i].foot_radius);
    else
      l.trajectory.setTerrain(HeightFunction(), robot_.legs[i].foot_radius);
    l.trajectory.start(l.foot, l.preplanned, config_.gait.swing_duration);
    req.legs.push_back(i);
    req.preplanned.push_back(l.preplanned);
  }
  if (request_cb_) request_cb_(req);
}

Controller::PlanVerdict Controller::applyPlan(unsigned step_id, const std::vector<int>& legs,
                                             const std::vector<Eigen::Vector3d>& footholds) {
  if (step_id != step_id_) {
    ++plans_wrong_step_;
    return PlanVerdict::kWrongStep;
  }
  if (t_prev_ - lift_off_time_ > config_.plan_deadline) {
    ++plans_late_;
    return PlanVerdict::kLate;
  }
  if (legs.size() != footholds.size() || mode_ != Mode::kWalking) return PlanVerdict::kRejected;
  std::vector<Eigen::Vector3d> opt, pre;
  double remaining = 0.0;
  for (size_t k = 0; k < legs.size(); ++k) {
    const int i = legs[k];
    if (i < 0 || i >= robot_.numLegs() || legs_[i].mode != LegMode::kSwing || !footholds[k].allFinite()) continue;
    const Eigen::Vector3d target = plannedTarget(i, footholds[k]);
    legs_[i].planned_target = true;
    legs_[i].trajectory.retarget(target, t_prev_ - swing_start_time_[i]);
    legs_[i].target = target;
    opt.push_back(target);
    pre.push_back(legs_[i].preplanned);
    remaining = std::max(remaining, config_.gait.swing_duration * (1.0 - gait_.swingPhase(i)));
  }
  if (opt.empty()) return PlanVerdict::kRejected;
  // Eq. 12 (with the mean; docs/control.md), blended by a cubic over the rest of the swing.
  body_.addCorrection(BodyTrajectory::correctionFromFootholds(opt, pre), remaining);
  ++planned_steps_;
  if (blind_steps_ > 0) --blind_steps_;
  return PlanVerdict::kApplied;
}

void Controller::restart() {
  gait_ = GaitScheduler(config_.gait, robot_.numLegs());
  for (auto& l : legs_) l.mode = LegMode::kStance;
  if (mode_ != Mode::kDamping) mode_ = Mode::kIdle;
  estimator_.reset();
  contacts_.reset();
  std::fill(switch_off_time_.begin(), switch_off_time_.end(), 1e9);
  q_hold_.resize(0);
  have_t_ = false;
}

JointCommandData Controller::update(const SensorData& m, const VelocityCommand& cmd_in) {
  const int n = robot_.numLegs();
  const int nj = robot_.numJoints();
  const double t = m.stamp;
  JointCommandData out;
  out.resize(nj);
  if (have_t_ && (t < t_prev_ || m.epoch != epoch_)) {
    // Teleported (the simulator's reset / new terrain) or time went back: forget the gait, the support points,
    // the reference and the estimate.
    ++restarts_;
    restart();
  }
  epoch_ = m.epoch;
  const double dt = have_t_ ? std::clamp(t - t_prev_, 0.0, 0.05) : 0.0;
  t_prev_ = t;
  have_t_ = true;
  // Joint readings: a non-finite one keeps the last finite value (the estimator counts and gates it too).
  if (q_last_.size() != nj) q_last_ = Eigen::VectorXd::Zero(nj);
  for (int k = 0; k < nj && k < m.q.size(); ++k)
    if (std::isfinite(m.q[k])) q_last_[k] = m.q[k];
  const bool have_qd = m.qd.size() == nj;
  std::vector<Eigen::Vector3d>& qd = qd_;  // scratch members: no allocation in the 1 kHz tick
  for (int i = 0; i < n; ++i) {
    q_[i] = q_last_.segment<3>(3 * i);
    qd[i] = have_qd ? Eigen::Vector3d(m.qd.segment<3>(3 * i)) : Eigen::Vector3d::Zero();
    if (!qd[i].allFinite()) qd[i].setZero();
    fk_[i] = kin_[i].forward(q_[i]);  // each leg's kinematics once per tick
    jac_[i] = kin_[i].jacobian(q_[i]);
  }
  // Contacts: the foot switches when the robot has them, else estimated from the joint torques (with the
  // attitude of the last estimate).
  use_switches_ = static_cast<int>(m.foot_switch.size()) == n;
  if (use_switches_) {
    for (int i = 0; i < n; ++i) {
      if (m.foot_switch[i]) {
        legs_[i].contact = true;
        switch_off_time_[i] = 0.0;
      } else {
        switch_off_time_[i] += dt;
        if (switch_off_time_[i] >= config_.contact.debounce) legs_[i].contact = false;
      }
    }
  } else {
    if (m.tau.size() == nj) contacts_.update(kin_, q_last_, m.tau, estimator_.estimate().rotation, dt);
    for (int i = 0; i < n; ++i) legs_[i].contact = contacts_.contact(i);
  }
  // The estimator takes the support legs as fixed (all six until the gait lifts some).
  for (int i = 0; i < n; ++i) stance_[i] = legs_[i].mode == LegMode::kStance;
  estimator_.update(m, stance_);
  const BodyState& e = estimator_.estimate();
  const Eigen::Matrix3d& R = e.rotation;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = R * (robot_.legs[i].hip_position + fk_[i]);
    legs_[i].foot = e.position + r;
    legs_[i].foot_velocity = e.velocity + e.angular_velocity.cross(r) + R * (jac_[i] * qd[i]);
  }
  const VelocityCommand clamped{std::clamp(finiteOr0(cmd_in.vx), -config_.max_vx, config_.max_vx),
                                std::clamp(finiteOr0(cmd_in.vy), -config_.max_vy, config_.max_vy),
                                std::clamp(finiteOr0(cmd_in.yaw_rate), -config_.max_yaw_rate, config_.max_yaw_rate)};
  if (clamped.vx != cmd_in.vx || clamped.vy != cmd_in.vy || clamped.yaw_rate != cmd_in.yaw_rate) ++commands_clamped_;
  cmd_ = clamped;

  if (!estimator_.ready() && !damping_) {
    // No estimate yet: hold the joints where they were at the first tick (the robot stands still meanwhile).
    if (q_hold_.size() != nj) q_hold_ = q_last_;
    mode_ = Mode::kIdle;
    out = JointCommandData::hold(q_hold_, config_.joints.stand_up_kp, config_.joints.stand_up_kd);
    return out;
  }
  if (damping_) {
    mode_ = Mode::kDamping;
    for (int i = 0; i < n; ++i)
      joints_.fill(kin_[i], JointCommandMapper::Phase::kDamping, q_[i], q_[i], Eigen::Vector3d::Zero(),
                   Eigen::Vector3d::Zero(), 3 * i, out);
    return out;
  }
  if (mode_ == Mode::kIdle) startStandUp();

  if (mode_ == Mode::kStandingUp) {
    const double T = config_.stand_up_duration;
    const double s = T > 0 ? std::clamp((t - t_mode_) / T, 0.0, 1.0) : 1.0;
    const double blend = 3 * s * s - 2 * s * s * s;
    const double dblend = T > 0 && s < 1.0 ? (6 * s - 6 * s * s) / T : 0.0;
    int in_contact = 0;
    for (const auto& l : legs_) in_contact += l.contact ? 1 : 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d goal = nominalFoot(i) - robot_.legs[i].hip_position;
      const Eigen::Vector3d l = stand_start_[i] + (goal - stand_start_[i]) * blend;
      const Eigen::Vector3d ld = (goal - stand_start_[i]) * dblend;
      Eigen::Vector3d qt;
      kin_[i].inverse(l, qt);
      qt = kin_[i].clampToLimits(qt);
      const Eigen::Vector3d qdt = kin_[i].dlsVelocity(q_[i], ld, config_.dls_lambda);
      Eigen::Vector3d f = Eigen::Vector3d::Zero();  // weight share of the feet on the ground, as foot force
      if (legs_[i].contact && in_contact > 0)
        f = -R.transpose() * Eigen::Vector3d(0, 0, blend * cbc_.mass() * config_.cbc.gravity / in_contact);
      legs_[i].force = -R * f;
      joints_.fill(kin_[i], JointCommandMapper::Phase::kStandUp, q_[i], qt, qdt, f, 3 * i, out);
    }
    if (s >= 1.0) startStanding();
    return out;
  }

  // Standing / walking.
  if (mode_ == Mode::kStanding && !cmd_.isZero()) {
    mode_ = Mode::kWalking;
    gait_.setWalking(true);
  }
  if (mode_ == Mode::kWalking) {
    zero_cmd_time_ = cmd_.isZero() ? zero_cmd_time_ + dt : 0.0;
    gait_.setWalking(zero_cmd_time_ < config_.stop_delay);
    std::vector<bool> landed(n);
    for (int i = 0; i < n; ++i) landed[i] = legs_[i].mode == LegMode::kStance;
    gait_.update(dt, landed);
    for (int i : gait_.swingEnds())
      if (legs_[i].mode == LegMode::kSwing) legs_[i].mode = LegMode::kSearch;
    if (!gait_.liftOffs().empty()) onLiftOff(gait_.liftOffs(), t);
    bool all_stance = true;
    for (const auto& l : legs_) all_stance = all_stance && l.mode == LegMode::kStance;
    if (!gait_.active() && all_stance) {
      mode_ = Mode::kStanding;
      swing_group_ = -1;
    }
  }

  // Touchdowns: early (after early_touchdown_phase) or while searching.
  for (int i = 0; i < n; ++i) {
    LegInfo& l = legs_[i];
    l.scheduled_swing = gait_.isSwing(i);
    l.swing_phase = gait_.swingPhase(i);
    if (l.mode == LegMode::kSwing && !l.planned_target) {
      l.preplanned = preplannedTarget(i, gait_.swingTime(i));
      l.trajectory.retarget(l.preplanned, t - swing_start_time_[i]);
    }
    // Safe hold, a leg whose search reached its depth limit without ground: it swings back to where it lifted off
    // (ground it stood on) and lands there on the first contact; the gait resumes once it stands.
    const double searched = config_.gait.swing_duration +
                            (config_.swing.search_speed > 0 ? config_.swing.max_search_depth / config_.swing.search_speed : 0.0);
    if (gait_.holding() && l.mode == LegMode::kSearch && t - swing_start_time_[i] >= searched) {
      l.trajectory.start(l.foot, lift_off_point_[i], config_.gait.swing_duration);
      swing_start_time_[i] = t;
      l.target = lift_off_point_[i];
      l.planned_target = true;
      ++retreats_;
    }
    const bool late = l.mode == LegMode::kSearch ||
                      (l.mode == LegMode::kSwing && l.swing_phase >= config_.early_touchdown_phase);
    // From torques only, the foot must also have stopped (a switch needs no such check).
    const bool blocked = use_switches_ || l.foot_velocity.z() > -config_.touchdown_max_speed;
    if (late && l.contact && blocked) {
      l.mode = LegMode::kStance;
      l.target = l.foot;
    }
  }

  // Body trajectory (Eq. 12 corrections are added by applyPlan()); perceptive mode: posture over stairs/slopes.
  const Eigen::Vector3d plane = stancePlane();
  posture_ = terrainPosture(yawOf(R));
  // Safe hold (a leg found no ground within its search and the touchdown wait): the body stops too.
  const VelocityCommand body_cmd = gait_.holding() ? VelocityCommand() : cmd_;
  body_target_ = posture_.active ? body_.update(dt, body_cmd, e.position, yawOf(R), posture_.ground_z, posture_.roll,
                                                posture_.pitch)
                                 : body_.update(dt, body_cmd, e.position, yawOf(R), plane[0] - robot_.legs[0].foot_radius);

  // CBC over the stance legs (Eq. 16-21).
  stance_idx_.clear();
  r_.clear();
  const Eigen::Vector3d com = e.position + R * robot_.base_com;
  for (int i = 0; i < n; ++i)
    if (legs_[i].mode == LegMode::kStance) {
      stance_idx_.push_back(i);
      r_.push_back(legs_[i].foot - com);
    }
  const Vector6d b = cbc_.desiredWrench(body_target_, e);
  cbc_.solve(b, r_, forces_);
  for (auto& l : legs_) l.force.setZero();
  for (size_t k = 0; k < stance_idx_.size(); ++k) legs_[stance_idx_[k]].force = forces_[k];

  // Joint commands (Eq. 22-23).
  const Eigen::Matrix3d& Rd = body_target_.rotation;
  for (int i = 0; i < n; ++i) {
    LegInfo& l = legs_[i];
    const Eigen::Vector3d& hip = robot_.legs[i].hip_position;
    Eigen::Vector3d qt, qdt, f_leg;
    JointCommandMapper::Phase phase;
    if (l.mode == LegMode::kStance) {
      // Stance PD target: the support point seen from the desired body pose.
      const Eigen::Vector3d rel = l.target - body_target_.position;
      const Eigen::Vector3d lt = Rd.transpose() * rel - hip;
      const Eigen::Vector3d ldt =
          Rd.transpose() * (-body_target_.velocity - body_target_.angular_velocity.cross(rel));
      kin_[i].inverse(lt, qt);
      qdt = kin_[i].dlsVelocity(q_[i], ldt, config_.dls_lambda);
      f_leg = -R.transpose() * l.force;  // Eq. 21, as the force the foot applies
      phase = JointCommandMapper::Phase::kStance;
      l.swing_reference = l.target;
    } else {
      Eigen::Vector3d p, v;
      l.trajectory.evaluate(t - swing_start_time_[i], p, v);
      l.target = l.trajectory.target();
      l.swing_reference = p;
      const Eigen::Vector3d lt = SwingImpedance::targetInLeg(R, e.position, hip, p);       // Eq. 14
      const Eigen::Vector3d ldt =
          SwingImpedance::targetVelocityInLeg(R, e.position, e.velocity, e.angular_velocity, p, v);
      kin_[i].inverse(lt, qt);
      qdt = kin_[i].dlsVelocity(q_[i], ldt, config_.dls_lambda);
      f_leg = impedance_.force(lt, fk_[i], ldt, jac_[i] * qd[i]);                          // Eq. 15
      phase = JointCommandMapper::Phase::kSwing;
    }
    qt = kin_[i].clampToLimits(qt);
    joints_.fill(kin_[i], phase, q_[i], qt, qdt, f_leg, 3 * i, out);
  }
  return out;
}

}  // namespace hexapod_control
