// Error-state EKF fusing the IMU with the leg kinematics of the stance feet (Bloesch et al., RSS 2012).
//
// Nominal state: p, v (odom), R (base_link -> odom), b_a, b_g (base_link), f_i (odom, one per leg).
// Error state (kN = 15 + 3 kMaxLegs): [dp, dv, dtheta, db_a, db_g, df_0 .. df_5], the attitude error in
// odom axes: R = Exp(dtheta) R_hat. A robot with fewer legs leaves the last foot blocks unused (zero).
//
// Prediction (every tick, dt from the stamps, at most kMaxDt): strapdown of the bias-corrected gyro and
// accelerometer, gravity along -z of odom. An IMU sample is the mean over the tick that ends at its stamp
// (the simulator's IMU: velocity change over the tick, in the body frame at its end), so the attitude is
// rotated first and the specific force applied in the frame at the tick's end. The transition F = I + E has
// E non-zero in six 3x3 blocks of the first 15 rows; F P F^T is applied in place by block rows and block
// columns. Without IMU samples the body keeps its velocity and last body rate with a large process noise,
// and the stance feet carry the estimate (leg odometry); status kNoImu after imu_timeout.
//
// Update (every stance foot, sequentially): z = hip_i + FK(q_i) = R^T (f_i - p) + noise, its covariance
// J diag(encoder_sigma^2) J^T + kinematic_sigma^2 I. A residual beyond the chi^2(3) gate `slip_gate` is
// rejected (slip or bad reading); after two consecutive rejections the foot is re-anchored at its
// kinematic position. An encoder reading that jumped further than the joint's velocity limit allows is
// dropped before (counted as encoder_rejected), so a one-sample glitch never reaches the gate. With
// foot_rolling, the sphere foot rolls without slipping: the foot state is the centre at anchoring and the
// measurement adds the rolling displacement r (phi x z) of the centre, phi the foot's rotation in odom since
// then (a 2 cm foot turning 0.15 rad per stance moves its centre 3 mm). A foot entering stance is anchored
// (state augmentation with the correct cross covariance with p and theta, so anchoring gives no spurious
// information), and anchored again every tick for touchdown_settle: the impact and the settling of the foot
// give no information.
//
// Start-up: over init_duration of standing still, the gyro mean gives b_g, the accelerometer mean gives roll
// and pitch (and b_a along gravity, the only observable part); yaw = 0, x = y = 0, z puts the ground under
// the stance feet (centre minus radius) at 0. The initial covariance couples the tilt with the horizontal
// accelerometer bias (the mean specific force fixes only their combination).
#include "hexapod_control/state_estimator.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hexapod_control {

namespace {
constexpr int kMaxLegs = 6;
constexpr int kN = 15 + 3 * kMaxLegs;
constexpr int kP = 0, kV = 3, kT = 6, kBa = 9, kBg = 12, kF = 15;
constexpr double kMaxDt = 0.02;          ///< [s] longest prediction step (a longer gap is propagated as this)
constexpr double kNoImuAccelNoise = 2.0;  ///< [m/s^2/sqrt(Hz)] body acceleration density without IMU
constexpr double kNoImuGyroNoise = 0.5;   ///< [rad/s/sqrt(Hz)] body rate density without IMU
/// An encoder reading that moved more than (velocity limit x elapsed time x kJumpFactor + kJumpMargin) from
/// the joint's last accepted reading is a glitch (no joint moves that fast); after kMaxJumpRejects such
/// readings in a row it is accepted (the joint really is there).
constexpr double kJumpFactor = 3.0;
constexpr double kJumpMargin = 0.05;  ///< [rad]
constexpr int kMaxJumpRejects = 5;
constexpr int kReanchorAfter = 2;  ///< consecutive gate rejections that re-anchor a stance foot

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using MatN = Eigen::Matrix<double, kN, kN>;
using VecN = Eigen::Matrix<double, kN, 1>;

Mat3 hat(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}
Mat3 expSO3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-12) return Mat3::Identity() + hat(w);
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}
bool finite(const Eigen::Ref<const Eigen::VectorXd>& v) { return v.allFinite(); }
}  // namespace

struct StateEstimator::Impl {
  // nominal state
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), ba = Vec3::Zero(), bg = Vec3::Zero();
  Mat3 R = Mat3::Identity();
  std::array<Vec3, kMaxLegs> foot{};       ///< foot centre at anchoring (odom)
  std::array<Mat3, kMaxLegs> foot_rot0{};  ///< the foot's orientation in odom at anchoring
  std::array<Vec3, kMaxLegs> roll{};       ///< displacement of the centre by rolling since anchoring (odom)
  MatN P = MatN::Zero();
  // bookkeeping
  std::array<bool, kMaxLegs> anchored{};  ///< foot state in use (the leg is in stance)
  std::array<int, kMaxLegs> rejects{};    ///< consecutive gate rejections
  std::array<double, kMaxLegs> t_touchdown{};  ///< when the leg entered stance [s]
  std::array<bool, kMaxLegs> was_stance{};
  Eigen::VectorXd q_good;                 ///< last accepted encoder reading per joint
  Eigen::VectorXd q_good_stamp;           ///< its time [s]
  Eigen::VectorXi jump_rejects;
  bool have_stamp = false;
  double last_stamp = 0.0;
  Vec3 omega_body = Vec3::Zero();  ///< last bias-corrected body rate (base_link)
  Vec3 accel_body = Vec3::Zero();  ///< last bias-corrected specific force (base_link)
  // initialisation
  double init_start = 0.0;
  bool init_started = false;
  int init_n = 0;
  Vec3 init_gyro = Vec3::Zero(), init_accel = Vec3::Zero();
};

void StateEstimator::Config::validate() const {
  using namespace hexapod_description::validation;
  requireRange("estimator.gyro_noise_density", gyro_noise_density, 1e-7, 1.0, "rad/s/sqrt(Hz)");
  requireRange("estimator.accel_noise_density", accel_noise_density, 1e-6, 10.0, "m/s^2/sqrt(Hz)");
  requireRange("estimator.gyro_bias_walk", gyro_bias_walk, 0.0, 0.1, "rad/s^2/sqrt(Hz)");
  requireRange("estimator.accel_bias_walk", accel_bias_walk, 0.0, 1.0, "m/s^3/sqrt(Hz)");
  requireRange("estimator.foot_walk", foot_walk, 0.0, 1.0, "m/sqrt(s)");
  requireRange("estimator.encoder_sigma", encoder_sigma, 1e-6, 0.1, "rad");
  requireRange("estimator.kinematic_sigma", kinematic_sigma, 1e-5, 0.1, "m");
  requireRange("estimator.slip_gate", slip_gate, 1.0, 1000.0, "(chi^2, 3 dof)");
  requireRange("estimator.init_duration", init_duration, 0.05, 10.0, "s");
  requireRange("estimator.init_max_rate", init_max_rate, 1e-3, 1.0, "rad/s");
  requireRange("estimator.imu_timeout", imu_timeout, 1e-3, 1.0, "s");
  requireRange("estimator.initial_gyro_bias_sigma", initial_gyro_bias_sigma, 1e-6, 0.5, "rad/s");
  requireRange("estimator.initial_accel_bias_sigma", initial_accel_bias_sigma, 1e-5, 5.0, "m/s^2");
  requireRange("estimator.gravity", gravity, 9.0, 10.0, "m/s^2");
  requireRange("estimator.touchdown_settle", touchdown_settle, 0.0, 0.2, "s");
  // foot_rolling: a bool, nothing to check
}

StateEstimator::StateEstimator(const hexapod_description::RobotDescription& robot, const Config& config)
    : robot_(robot), config_(config) {
  config_.validate();
  if (robot_.numLegs() < 1 || robot_.numLegs() > kMaxLegs)
    throw std::invalid_argument("StateEstimator: " + std::to_string(robot_.numLegs()) + " legs, supported 1.." +
                                std::to_string(kMaxLegs));
  for (const auto& leg : robot_.legs) kin_.emplace_back(leg);
  impl_ = std::make_shared<Impl>();
  reset();
}

void StateEstimator::reset() {
  *impl_ = Impl();
  const int nj = robot_.numJoints();
  impl_->q_good = Eigen::VectorXd::Constant(nj, std::numeric_limits<double>::quiet_NaN());
  impl_->q_good_stamp = Eigen::VectorXd::Zero(nj);
  impl_->jump_rejects = Eigen::VectorXi::Zero(nj);
  status_ = Status::kInitialising;
  body_ = BodyState();
  imu_age_ = 0.0;
}

Eigen::Matrix<double, 9, 9> StateEstimator::poseVelocityCovariance() const {
  const MatN& P = impl_->P;
  const int idx[3] = {kP, kT, kV};
  Eigen::Matrix<double, 9, 9> C;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) C.block<3, 3>(3 * a, 3 * b) = P.block<3, 3>(idx[a], idx[b]);
  return C;
}
Eigen::Vector3d StateEstimator::gyroBias() const { return impl_->bg; }
Eigen::Vector3d StateEstimator::accelBias() const { return impl_->ba; }
Eigen::Vector3d StateEstimator::footPosition(int leg) const {
  if (leg < 0 || leg >= robot_.numLegs()) throw std::out_of_range("StateEstimator::footPosition: leg index");
  return impl_->foot[leg] + impl_->roll[leg];
}

void StateEstimator::update(const SensorData& s, const std::vector<bool>& stance_in) {
  Impl& m = *impl_;
  const int nl = robot_.numLegs();
  const int nj = robot_.numJoints();
  if (!std::isfinite(s.stamp)) {
    ++counters_.imu_rejected;  // a sample without a valid time cannot be used at all
    return;
  }
  // ---- time step ----
  double dt = 0.0;
  if (m.have_stamp) {
    dt = s.stamp - m.last_stamp;
    if (!(dt > 0.0)) dt = 0.0;  // repeated or out-of-order stamp: no propagation
    dt = std::min(dt, kMaxDt);
  }
  if (!m.have_stamp || s.stamp > m.last_stamp) m.last_stamp = s.stamp;
  m.have_stamp = true;

  // ---- IMU sample ----
  bool imu_ok = s.imu_valid;
  if (imu_ok && !(finite(s.gyro) && finite(s.accel))) {
    ++counters_.imu_rejected;
    imu_ok = false;
  } else if (!imu_ok) {
    ++counters_.imu_missing;
  }
  if (imu_ok)
    imu_age_ = 0.0;
  else
    imu_age_ += dt;

  // ---- encoders: per leg, usable when all three joints are finite and none jumped ----
  std::array<bool, kMaxLegs> leg_ok{};
  std::array<Vec3, kMaxLegs> qleg{};
  const bool q_sized = s.q.size() == nj;
  for (int i = 0; i < nl; ++i) {
    leg_ok[i] = q_sized;
    if (!q_sized) continue;
    for (int j = 0; j < 3; ++j) {
      const int k = 3 * i + j;
      const double qk = s.q[k];
      if (!std::isfinite(qk)) {
        leg_ok[i] = false;
        continue;
      }
      if (std::isfinite(m.q_good[k])) {
        const double vmax = std::max(robot_.legs[i].joints[j].velocity, 1.0);
        const double lim = vmax * std::max(s.stamp - m.q_good_stamp[k], 1e-3) * kJumpFactor + kJumpMargin;
        if (std::abs(qk - m.q_good[k]) > lim && m.jump_rejects[k] < kMaxJumpRejects) {
          ++m.jump_rejects[k];
          leg_ok[i] = false;
          continue;
        }
      }
      m.q_good[k] = qk;
      m.q_good_stamp[k] = s.stamp;
      m.jump_rejects[k] = 0;
    }
    if (leg_ok[i])
      qleg[i] = s.q.segment<3>(3 * i);
    else
      ++counters_.encoder_rejected;
  }
  std::array<bool, kMaxLegs> stance{};
  for (int i = 0; i < nl; ++i) stance[i] = i < static_cast<int>(stance_in.size()) && stance_in[i];

  auto footInBase = [&](int i) -> Vec3 { return robot_.legs[i].hip_position + kin_[i].forward(qleg[i]); };
  // Orientation of leg i's foot (rigid with the shank) in odom: R times the joint chain's rotation.
  auto footRot = [&](int i) -> Mat3 {
    Mat3 r = m.R;
    for (int k = 0; k < 3; ++k) {
      const auto& j = robot_.legs[i].joints[k];
      r = r * j.origin.linear() * Eigen::AngleAxisd(qleg[i][k], j.axis.normalized()).toRotationMatrix();
    }
    return r;
  };

  // ---- start-up: average gyro and accelerometer while standing ----
  if (status_ == Status::kInitialising) {
    if (!imu_ok) return;
    if (!m.init_started) {
      m.init_started = true;
      m.init_start = s.stamp;
      m.init_n = 0;
      m.init_gyro.setZero();
      m.init_accel.setZero();
    }
    m.init_gyro += s.gyro;
    m.init_accel += s.accel;
    ++m.init_n;
    const Vec3 mean_gyro = m.init_gyro / m.init_n;
    if (s.gyro.norm() > 3.0 * config_.init_max_rate || (m.init_n > 50 && mean_gyro.norm() > config_.init_max_rate)) {
      m.init_started = false;  // moving: start over
      return;
    }
    if (s.stamp - m.init_start < config_.init_duration) return;
    if (mean_gyro.norm() > config_.init_max_rate) {
      m.init_started = false;
      return;
    }
    int n_st = 0;
    for (int i = 0; i < nl; ++i) n_st += stance[i] && leg_ok[i];
    if (n_st < 3) {  // the height and the foot anchors need feet on the ground
      m.init_started = false;
      return;
    }
    const Vec3 f = m.init_accel / m.init_n;
    const double T = s.stamp - m.init_start;
    // roll and pitch: base_link z axis along the measured specific force (yaw = 0)
    const Vec3 zb = f.normalized();  // odom z in base_link
    const double roll = std::atan2(zb.y(), zb.z());
    const double pitch = std::atan2(-zb.x(), std::hypot(zb.y(), zb.z()));
    m.R = (Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
    m.bg = mean_gyro;
    m.ba = f - m.R.transpose() * Vec3(0, 0, config_.gravity);  // along gravity only: the observable part
    m.v.setZero();
    double zsum = 0.0;
    for (int i = 0; i < nl; ++i)
      if (stance[i] && leg_ok[i]) zsum += (m.R * footInBase(i)).z() - robot_.legs[i].foot_radius;
    m.p = Vec3(0, 0, -zsum / n_st);
    // covariance: the horizontal accelerometer bias and the tilt are one unknown (the mean specific force
    // fixes their combination): dtheta_x = -u_y / g, dtheta_y = u_x / g with u = R db_a (odom axes).
    MatN& P = m.P;
    P.setZero();
    const double sk2 = config_.kinematic_sigma * config_.kinematic_sigma;
    P.block<3, 3>(kP, kP).diagonal() << 1e-10, 1e-10, sk2 / n_st;
    P.block<3, 3>(kV, kV).diagonal().setConstant(1e-4);  // standing still: 1 cm/s
    const double sb = config_.initial_accel_bias_sigma, g = config_.gravity;
    const double sbz = 3.0 * config_.accel_noise_density / std::sqrt(T);
    Eigen::Matrix<double, 6, 4> L = Eigen::Matrix<double, 6, 4>::Zero();  // (dtheta, db_a) from (u_x, u_y, u_z, yaw)
    L(0, 1) = -1.0 / g;
    L(1, 0) = 1.0 / g;
    L(2, 3) = 1.0;
    L.block<3, 3>(3, 0) = m.R.transpose();
    const Eigen::Vector4d var(sb * sb, sb * sb, sbz * sbz, 1e-10);
    Eigen::Matrix<double, 6, 6> Ptb = L * var.asDiagonal() * L.transpose();
    const double sg_att = 3.0 * config_.accel_noise_density / std::sqrt(T) / g;
    Ptb(0, 0) += sg_att * sg_att;
    Ptb(1, 1) += sg_att * sg_att;
    P.block<3, 3>(kT, kT) = Ptb.block<3, 3>(0, 0);
    P.block<3, 3>(kT, kBa) = Ptb.block<3, 3>(0, 3);
    P.block<3, 3>(kBa, kT) = Ptb.block<3, 3>(3, 0);
    P.block<3, 3>(kBa, kBa) = Ptb.block<3, 3>(3, 3);
    const double sbg = 2.0 * std::hypot(config_.gyro_noise_density / std::sqrt(T), config_.gyro_bias_walk * std::sqrt(T));
    P.block<3, 3>(kBg, kBg).diagonal().setConstant(std::max(sbg, 1e-6) * std::max(sbg, 1e-6));
    m.anchored.fill(false);
    m.rejects.fill(0);
    m.omega_body = s.gyro - m.bg;
    m.accel_body = s.accel - m.ba;
    status_ = Status::kReady;
    imu_age_ = 0.0;
    // fall through: the stance feet are anchored below (this tick's update gives them no information)
    dt = 0.0;
  }

  MatN& P = m.P;
  // ---- prediction ----
  if (dt > 0.0) {
    Vec3 w, fb;
    double qa, qg;
    if (imu_ok) {
      w = s.gyro - m.bg;
      fb = s.accel - m.ba;
      m.omega_body = w;
      m.accel_body = fb;
      qa = config_.accel_noise_density;
      qg = config_.gyro_noise_density;
    } else {
      w = m.omega_body;  // hold the last body rate; constant velocity
      qa = kNoImuAccelNoise;
      qg = kNoImuGyroNoise;
    }
    // nominal strapdown. An IMU sample is the mean over the tick that ends at its stamp (as the simulator's
    // IMU: the specific force from the velocity change over the tick in the frame at its end, the body
    // rate with which the attitude moved over it): rotate over the tick, then apply the specific force in
    // the frame at its end.
    const Mat3 R0 = m.R;
    m.R = m.R * expSO3(w * dt);
    {  // keep R orthonormal
      Eigen::Quaterniond qr(m.R);
      m.R = qr.normalized().toRotationMatrix();
    }
    const Vec3 fw = imu_ok ? Vec3(m.R * fb) : Vec3(0, 0, config_.gravity);
    const Vec3 a = fw - Vec3(0, 0, config_.gravity);
    m.p += m.v * dt + a * 0.5 * dt * dt;
    m.v += a * dt;
    // covariance: F = I + E with E non-zero in six 3x3 blocks of the first 15 rows (p,v dt I; p,theta and
    // v,theta from the specific force; p,b_a and v,b_a; theta,b_g). F P F^T = (P + E P) + (P + E P) E^T,
    // applied in place by block rows, then block columns, in an order that reads each source block before
    // it is modified.
    const double dt2 = 0.5 * dt * dt;
    const Mat3 Sf = imu_ok ? hat(fw) : Mat3::Zero();  // without IMU the velocity does not depend on R
    const Mat3 Apt = -dt2 * Sf, Avt = -dt * Sf;
    const Mat3 Apb = -dt2 * m.R, Avb = -dt * m.R, Atg = -dt * R0;
    P.middleRows<3>(kP) += dt * P.middleRows<3>(kV);
    P.middleRows<3>(kP).noalias() += Apt * P.middleRows<3>(kT);
    if (imu_ok) P.middleRows<3>(kP).noalias() += Apb * P.middleRows<3>(kBa);
    P.middleRows<3>(kV).noalias() += Avt * P.middleRows<3>(kT);
    if (imu_ok) {
      P.middleRows<3>(kV).noalias() += Avb * P.middleRows<3>(kBa);
      P.middleRows<3>(kT).noalias() += Atg * P.middleRows<3>(kBg);
    }
    P.middleCols<3>(kP) += dt * P.middleCols<3>(kV);
    P.middleCols<3>(kP).noalias() += P.middleCols<3>(kT) * Apt.transpose();
    if (imu_ok) P.middleCols<3>(kP).noalias() += P.middleCols<3>(kBa) * Apb.transpose();
    P.middleCols<3>(kV).noalias() += P.middleCols<3>(kT) * Avt.transpose();
    if (imu_ok) {
      P.middleCols<3>(kV).noalias() += P.middleCols<3>(kBa) * Avb.transpose();
      P.middleCols<3>(kT).noalias() += P.middleCols<3>(kBg) * Atg.transpose();
    }
    P.block<3, 3>(kV, kV).diagonal().array() += qa * qa * dt;
    P.block<3, 3>(kP, kP).diagonal().array() += qa * qa * dt * dt * dt / 3.0;
    P.block<3, 3>(kT, kT).diagonal().array() += qg * qg * dt;
    P.block<3, 3>(kBa, kBa).diagonal().array() += config_.accel_bias_walk * config_.accel_bias_walk * dt;
    P.block<3, 3>(kBg, kBg).diagonal().array() += config_.gyro_bias_walk * config_.gyro_bias_walk * dt;
    const double qf = config_.foot_walk * config_.foot_walk * dt;
    for (int i = 0; i < nl; ++i)
      if (m.anchored[i]) P.block<3, 3>(kF + 3 * i, kF + 3 * i).diagonal().array() += qf;
  }

  const double se2 = config_.encoder_sigma * config_.encoder_sigma;
  const double sk2 = config_.kinematic_sigma * config_.kinematic_sigma;
  auto measCov = [&](int i) -> Mat3 {
    const Mat3 J = kin_[i].jacobian(qleg[i]);
    return se2 * J * J.transpose() + sk2 * Mat3::Identity();
  };
  // Anchors foot i at p + R z (state augmentation): df = dp - [R z]x dtheta + R dz.
  auto anchor = [&](int i, const Vec3& z) {
    const int fi = kF + 3 * i;
    const Vec3 rz = m.R * z;
    m.foot[i] = m.p + rz;
    P.middleRows<3>(fi).setZero();
    P.middleCols<3>(fi).setZero();
    const Mat3 Jt = -hat(rz);
    Eigen::Matrix<double, 3, kN> row = P.middleRows<3>(kP) + Jt * P.middleRows<3>(kT);
    P.middleRows<3>(fi) = row;
    P.middleCols<3>(fi) = row.transpose();
    P.block<3, 3>(fi, fi) = row.middleCols<3>(kP) + row.middleCols<3>(kT) * Jt.transpose() +
                            m.R * measCov(i) * m.R.transpose();
    m.anchored[i] = true;
    m.rejects[i] = 0;
    m.roll[i].setZero();
    if (config_.foot_rolling) m.foot_rot0[i] = footRot(i);
  };
  auto release = [&](int i) {
    const int fi = kF + 3 * i;
    P.middleRows<3>(fi).setZero();
    P.middleCols<3>(fi).setZero();
    m.anchored[i] = false;
    m.rejects[i] = 0;
  };

  // ---- kinematic updates of the stance feet ----
  for (int i = 0; i < nl; ++i) {
    if (stance[i] && !m.was_stance[i]) m.t_touchdown[i] = s.stamp;
    m.was_stance[i] = stance[i];
    if (!stance[i]) {
      if (m.anchored[i]) release(i);
      continue;
    }
    if (!leg_ok[i]) continue;  // no usable reading: the foot keeps its state
    const Vec3 z = footInBase(i);
    // a foot that has just touched down (impact, settling) is anchored again every tick: no information
    if (!m.anchored[i] || s.stamp - m.t_touchdown[i] < config_.touchdown_settle) {
      anchor(i, z);
      continue;
    }
    const int fi = kF + 3 * i;
    const Mat3 Rt = m.R.transpose();
    // Rolling without slip: the centre has moved by r (phi x z) since anchoring, phi the foot's rotation in
    // odom; phi moves with the attitude error, so the attitude column uses the contact point d - r z.
    const double rad = config_.foot_rolling ? robot_.legs[i].foot_radius : 0.0;
    if (config_.foot_rolling) {
      const Eigen::AngleAxisd aa(footRot(i) * m.foot_rot0[i].transpose());
      m.roll[i] = rad * (aa.angle() * aa.axis()).cross(Vec3::UnitZ());
    }
    const Vec3 d = m.foot[i] + m.roll[i] - m.p;
    const Vec3 r = z - Rt * d;
    // H = [-R^T (p), R^T [d - r z]x (theta), R^T (foot i)]; H^T blocks: -R, -[d - r z]x R, R
    const Mat3 HtT = -hat(d - rad * Vec3::UnitZ()) * m.R;
    Eigen::Matrix<double, kN, 3> PHt = -P.middleCols<3>(kP) * m.R;
    PHt.noalias() += P.middleCols<3>(kT) * HtT;
    PHt.noalias() += P.middleCols<3>(fi) * m.R;
    Mat3 S = -Rt * PHt.middleRows<3>(kP) + HtT.transpose() * PHt.middleRows<3>(kT) + Rt * PHt.middleRows<3>(fi);
    S = 0.5 * (S + S.transpose()) + measCov(i);
    const Mat3 Si = S.inverse();
    const Vec3 Sir = Si * r;
    const double d2 = r.dot(Sir);
    if (!(d2 <= config_.slip_gate)) {
      ++counters_.slips_rejected;
      if (++m.rejects[i] >= kReanchorAfter) anchor(i, z);
      continue;
    }
    m.rejects[i] = 0;
    const Eigen::Matrix<double, kN, 3> K = PHt * Si;
    const VecN dx = PHt * Sir;
    for (int c = 0; c < 3; ++c) P.noalias() -= K.col(c) * PHt.col(c).transpose();  // rank 3: no GEMM packing
    // inject
    m.p += dx.segment<3>(kP);
    m.v += dx.segment<3>(kV);
    m.R = expSO3(dx.segment<3>(kT)) * m.R;
    m.ba += dx.segment<3>(kBa);
    m.bg += dx.segment<3>(kBg);
    for (int k = 0; k < nl; ++k)
      if (m.anchored[k]) m.foot[k] += dx.segment<3>(kF + 3 * k);
  }
  for (int r = 1; r < kN; ++r)  // symmetrise (rounding)
    for (int c = 0; c < r; ++c) P(r, c) = P(c, r) = 0.5 * (P(r, c) + P(c, r));

  // ---- outputs ----
  status_ = imu_age_ > config_.imu_timeout ? Status::kNoImu : Status::kReady;
  body_.position = m.p;
  body_.velocity = m.v;
  body_.rotation = m.R;
  body_.angular_velocity = m.R * m.omega_body;
}

}  // namespace hexapod_control
