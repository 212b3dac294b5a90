#include <hexapod_sim/sensor_model.h>

#include <hexapod_description/validation.h>

#include <cmath>

namespace hexapod_sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kG = 9.80665;  // [m/s^2] standard gravity (for the datasheet's ug)
}  // namespace

SensorProfile SensorProfile::ideal() { return SensorProfile(); }

SensorProfile SensorProfile::realistic() {
  SensorProfile p;
  p.name = "realistic";
  // Bosch BMI088 datasheet (BST-BMI088-DS001): gyro output noise 0.014 deg/s/sqrt(Hz), accelerometer
  // noise density 175 ug/sqrt(Hz) (the BMI088-class figures).
  p.imu.gyro_noise_density = 0.014 * kDeg;    // 2.44e-4 rad/s/sqrt(Hz) -> 7.7e-3 rad/s per 1 kHz sample
  p.imu.accel_noise_density = 175e-6 * kG;    // 1.72e-3 m/s^2/sqrt(Hz) -> 0.054 m/s^2 per sample
  p.imu.gyro_bias_max = 0.3 * kDeg;           // issue 10: constant bias up to 0.3 deg/s per axis
  // Bias random walks in the range Kalibr/VINS configurations use for Bosch BMI0xx parts.
  p.imu.gyro_bias_walk = 2e-5;                // rad/s/sqrt(s): 1.5e-4 rad/s (0.009 deg/s) after 60 s
  p.imu.accel_bias_walk = 2e-4;               // m/s^2/sqrt(s): 1.5e-3 m/s^2 after 60 s
  // Residual accelerometer offset after a static calibration (the raw BMI088 zero-g offset is +-20 mg):
  // 2 mg, a tilt ambiguity of 0.12 deg at most.
  p.imu.accel_bias_max = 0.02;
  p.imu.provides_orientation = false;         // a bare MEMS IMU: no attitude (REP-145 covariance -1)
  // 14-bit absolute encoder per turn (issue 10; e.g. AS5047P / MA730-class magnetic encoders).
  p.encoders.bits_per_turn = 14;
  p.encoders.finite_difference_velocity = true;
  // The driver's velocity: the mean of the last 4 one-tick differences of the measured angle
  // (0.096 rad/s resolution at 1 kHz instead of 0.38 rad/s for one tick; 2 ms delay).
  p.encoders.velocity_window_ticks = 4;
  p.effort_noise = 0.02;  // issue 10: about 2 % of the limit (current-sensing torque estimate), 1 sigma
  // A foot switch (microswitch or FSR with a comparator): 10 N trigger force, 2 N of noise on the force it
  // sees, 3 ms from the force to the bit (debounce filter + 1 kHz sampling + bus), as hobby and research
  // hexapods with foot contact sensors report.
  p.foot_switches.threshold = 10.0;
  p.foot_switches.noise = 2.0;
  p.foot_switches.latency_ticks = 3;
  p.actuators.time_constant = 0.003;  // issue 10: ~3 ms current-loop + winding torque lag
  p.actuators.delay_ticks = 1;        // issue 10: one tick of bus transport delay
  // Geared BLDC joint of 40-60 N m peak (low-ratio planetary, quasi-direct drive): output-side Coulomb
  // friction of ~1-1.5 % of the peak torque and a viscous term of a few 1e-2 N m s/rad are the orders of
  // magnitude that friction identification of such actuators reports. Order-of-magnitude values, not a
  // measured part; the URDF <dynamics damping> (0.1 N m s/rad) acts in addition.
  p.actuators.coulomb_friction = 0.6;   // N m
  p.actuators.viscous_friction = 0.05;  // N m s/rad
  return p;
}

SensorProfile SensorProfile::byName(const std::string& name, const std::string& parameter) {
  hexapod_description::validation::requireOneOf(parameter, name, {"ideal", "realistic"});
  return name == "ideal" ? ideal() : realistic();
}

void SensorProfile::validate() const {
  namespace v = hexapod_description::validation;
  v::requireNonEmpty("SensorProfile.name", name);
  v::requireRange("SensorProfile.imu.gyro_noise_density", imu.gyro_noise_density, 0.0, 1.0, "rad/s/sqrt(Hz)");
  v::requireRange("SensorProfile.imu.accel_noise_density", imu.accel_noise_density, 0.0, 10.0, "m/s^2/sqrt(Hz)");
  v::requireRange("SensorProfile.imu.gyro_bias_max", imu.gyro_bias_max, 0.0, 1.0, "rad/s");
  v::requireRange("SensorProfile.imu.gyro_bias_walk", imu.gyro_bias_walk, 0.0, 1.0, "rad/s/sqrt(s)");
  v::requireRange("SensorProfile.imu.accel_bias_max", imu.accel_bias_max, 0.0, 10.0, "m/s^2");
  v::requireRange("SensorProfile.imu.accel_bias_walk", imu.accel_bias_walk, 0.0, 10.0, "m/s^2/sqrt(s)");
  v::requireRange("SensorProfile.encoders.bits_per_turn", encoders.bits_per_turn, 0, 32);
  v::requireRange("SensorProfile.encoders.velocity_window_ticks", encoders.velocity_window_ticks, 1, 100, "ticks");
  v::requireRange("SensorProfile.effort_noise", effort_noise, 0.0, 1.0, "fraction of the effort limit");
  v::requireRange("SensorProfile.foot_switches.threshold", foot_switches.threshold, 0.0, 1e4, "N");
  v::requireRange("SensorProfile.foot_switches.noise", foot_switches.noise, 0.0, 1e3, "N");
  v::requireRange("SensorProfile.foot_switches.latency_ticks", foot_switches.latency_ticks, 0, 1000, "ticks");
  actuators.validate();
}

SensorModel::SensorModel(const SensorProfile& profile, const Eigen::VectorXd& effort_limits, double dt, uint64_t seed)
    : profile_(profile), dt_(dt), rng_(seed) {
  profile_.validate();
  hexapod_description::validation::requirePositive("SensorModel.dt", dt, "s");
  effort_sigma_ = profile_.effort_noise * effort_limits.cwiseAbs();
  if (profile_.encoders.bits_per_turn > 0) step_ = 2.0 * M_PI / std::ldexp(1.0, profile_.encoders.bits_per_turn);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3; ++k) gyro_bias_[k] = profile_.imu.gyro_bias_max * u(rng_);
  for (int k = 0; k < 3; ++k) accel_bias_[k] = profile_.imu.accel_bias_max * u(rng_);
}

double SensorModel::gyroSigma() const { return profile_.imu.gyro_noise_density / std::sqrt(dt_); }
double SensorModel::accelSigma() const { return profile_.imu.accel_noise_density / std::sqrt(dt_); }

void SensorModel::reset() {
  history_.clear();
  switch_history_.clear();
  ++epoch_;
}

hexapod_description::SensorData SensorModel::measure(const SimState& truth) {
  hexapod_description::SensorData d;
  d.tick = truth.tick;
  d.stamp = truth.time;
  d.epoch = epoch_;
  const int n = static_cast<int>(truth.q.size());

  // encoders: the angle rounded to the nearest code
  d.q = truth.q;
  if (step_ > 0)
    for (int i = 0; i < n; ++i) d.q[i] = std::round(truth.q[i] / step_) * step_;
  if (profile_.encoders.finite_difference_velocity) {
    // (q[k] - q[k - m]) / (m dt) over the m <= N ticks of history since the last reset; 0 with none
    if (history_.empty()) {
      d.qd = Eigen::VectorXd::Zero(n);
    } else {
      const double m = static_cast<double>(history_.size());
      d.qd = (d.q - history_.front()) / (m * dt_);
    }
    history_.push_back(d.q);
    while (static_cast<int>(history_.size()) > profile_.encoders.velocity_window_ticks) history_.pop_front();
  } else {
    d.qd = truth.qd;
  }

  // measured motor torque
  d.tau = truth.tau;
  if (profile_.effort_noise > 0)
    for (int i = 0; i < n && i < effort_sigma_.size(); ++i) d.tau[i] += effort_sigma_[i] * gauss_(rng_);

  // foot switches: the vertical part of the normal force (+ noise) against the threshold, latency ticks late
  if (profile_.foot_switches.enabled) {
    std::vector<uint8_t> now(truth.feet.size(), 0);
    for (size_t i = 0; i < truth.feet.size(); ++i) {
      const auto& f = truth.feet[i];
      double load = f.in_contact ? f.normal_force * std::max(f.normal.z(), 0.0) : 0.0;
      if (profile_.foot_switches.noise > 0) load += profile_.foot_switches.noise * gauss_(rng_);
      now[i] = load >= profile_.foot_switches.threshold ? 1 : 0;
    }
    switch_history_.push_back(std::move(now));
    while (static_cast<int>(switch_history_.size()) > profile_.foot_switches.latency_ticks + 1)
      switch_history_.pop_front();
    d.foot_switch = switch_history_.front();
  }

  // IMU: truth + bias + white noise; then the biases walk
  d.imu_valid = true;
  d.gyro = truth.imu.angular_velocity + gyro_bias_;
  d.accel = truth.imu.linear_acceleration + accel_bias_;
  const double sg = gyroSigma(), sa = accelSigma();
  if (sg > 0)
    for (int k = 0; k < 3; ++k) d.gyro[k] += sg * gauss_(rng_);
  if (sa > 0)
    for (int k = 0; k < 3; ++k) d.accel[k] += sa * gauss_(rng_);
  const double sq = std::sqrt(dt_);
  if (profile_.imu.gyro_bias_walk > 0)
    for (int k = 0; k < 3; ++k) gyro_bias_[k] += profile_.imu.gyro_bias_walk * sq * gauss_(rng_);
  if (profile_.imu.accel_bias_walk > 0)
    for (int k = 0; k < 3; ++k) accel_bias_[k] += profile_.imu.accel_bias_walk * sq * gauss_(rng_);
  return d;
}

}  // namespace hexapod_sim
