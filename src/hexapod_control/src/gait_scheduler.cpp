#include "hexapod_control/gait_scheduler.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace hexapod_control {
namespace {
double wrap01(double x) {
  x = std::fmod(x, 1.0);
  return x < 0 ? x + 1.0 : x;
}
}  // namespace

void GaitScheduler::Config::validate(int num_legs) const {
  using namespace hexapod_description::validation;
  requireRangeOpenLow("gait.swing_duration", swing_duration, 0.05, 5.0, "s");
  requireRange("gait.stance_duration", stance_duration, 0.0, 10.0, "s");
  requireSize("gait.lift_off_phase", lift_off_phase.size(), static_cast<size_t>(num_legs));
  for (size_t i = 0; i < lift_off_phase.size(); ++i)  // a cycle phase: [0, 1)
    if (!(lift_off_phase[i] >= 0.0 && lift_off_phase[i] < 1.0))
      throw hexapod_description::ParameterError("gait.lift_off_phase[" + std::to_string(i) + "]",
                                                toText(lift_off_phase[i]), "[0, 1)");
  requireRange("gait.max_touchdown_wait", max_touchdown_wait, 0.0, 2.0, "s");
}

std::vector<double> GaitScheduler::Config::tripodTable(const hexapod_description::RobotDescription& robot) {
  std::vector<double> t(robot.numLegs(), 0.0);
  for (int i : robot.tripod_groups.at(1)) t.at(i) = 0.5;
  return t;
}

GaitScheduler::GaitScheduler(const Config& config, int num_legs)
    : config_(config), n_(num_legs), swing_(num_legs, false) {
  config_.validate(num_legs);
  for (int i = 0; i < n_; ++i) pending_ = pending_ || liftsAt(i, tau_);
}

double GaitScheduler::swingFraction() const {
  return config_.swing_duration / (config_.swing_duration + config_.stance_duration);
}

double GaitScheduler::sinceLiftOff(int leg, double tau) const { return wrap01(tau - config_.lift_off_phase[leg]); }

bool GaitScheduler::liftsAt(int leg, double tau) const {
  const double d = wrap01(config_.lift_off_phase[leg] - tau);
  return d < 1e-12 || d > 1.0 - 1e-12;
}

double GaitScheduler::swingPhase(int leg) const {
  if (!swing_[leg]) return 0.0;
  return std::clamp(sinceLiftOff(leg, tau_) / swingFraction(), 0.0, 1.0);
}

void GaitScheduler::setWalking(bool walking) {
  walking_ = walking;
  if (walking) running_ = true;
}

bool GaitScheduler::active() const {
  return running_ || std::any_of(swing_.begin(), swing_.end(), [](bool b) { return b; });
}

bool GaitScheduler::allLanded(const std::vector<bool>& landed) const {
  for (int i = 0; i < n_; ++i)
    if (!swing_[i] && !liftsAt(i, tau_) && !landed[i]) return false;
  return true;
}

bool GaitScheduler::canFire(const std::vector<bool>& landed) const {
  if (!walking_) return false;
  if (!config_.wait_for_touchdown || allLanded(landed)) return true;
  return wait_ >= config_.max_touchdown_wait && !config_.hold_after_wait;
}

void GaitScheduler::update(double dt, const std::vector<bool>& landed) {
  lift_offs_.clear();
  swing_ends_.clear();
  if (!running_ || dt <= 0.0) return;
  const double sf = swingFraction();
  double remaining = dt / (config_.swing_duration + config_.stance_duration);
  bool waited = false;
  for (int guard = 0; guard < 4 * n_ + 4; ++guard) {
    if (pending_) {
      if (!canFire(landed)) {
        if (!walking_) {
          running_ = false;
          holding_ = false;
        } else if (!waited) {
          wait_ += dt;
          waited = true;
          if (config_.wait_for_touchdown && config_.hold_after_wait && wait_ >= config_.max_touchdown_wait &&
              !holding_) {
            holding_ = true;
            ++holds_;
          }
        }
        return;
      }
      for (int i = 0; i < n_; ++i)
        if (liftsAt(i, tau_)) {
          swing_[i] = true;
          lift_offs_.push_back(i);
        }
      pending_ = false;
      wait_ = 0.0;
      holding_ = false;
      ++steps_;
    }
    if (remaining <= 1e-15) break;
    double to_event = 1.0;
    for (int i = 0; i < n_; ++i) {
      double d = wrap01(config_.lift_off_phase[i] - tau_);
      if (d < 1e-12) d = 1.0;
      to_event = std::min(to_event, d);
    }
    double to_end = 1.0;
    for (int i = 0; i < n_; ++i)
      if (swing_[i]) to_end = std::min(to_end, std::max(0.0, sf - sinceLiftOff(i, tau_)));
    const double adv = std::min({remaining, to_event, to_end});
    tau_ = wrap01(tau_ + adv);
    remaining -= adv;
    for (int i = 0; i < n_; ++i)
      if (swing_[i] && sinceLiftOff(i, tau_) >= sf - 1e-12) {
        swing_[i] = false;
        swing_ends_.push_back(i);
      }
    for (int i = 0; i < n_; ++i)
      if (!swing_[i] && liftsAt(i, tau_)) {
        pending_ = true;
        tau_ = config_.lift_off_phase[i];  // snap: rounding must not put the clock a hair before the event
      }
  }
}

}  // namespace hexapod_control
