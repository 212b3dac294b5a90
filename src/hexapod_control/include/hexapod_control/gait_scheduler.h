// Gait scheduler (paper Section 2.2, Fig. 4): a gait clock and a phase table that says when each leg
// swings. The tripod trot is one table; wave or ripple gaits are other tables, not other code.
#pragma once

#include <hexapod_description/robot_description.h>

#include <string>
#include <vector>

namespace hexapod_control {

/// Phase-table gait scheduler with the optional touchdown-wait rule.
///
/// The cycle lasts T_sw + T_st. Leg i lifts off at cycle phase `lift_off_phase[i]` and swings for the
/// fraction T_sw / (T_sw + T_st) of the cycle. Rule beyond the paper (on by default, see docs/control.md):
/// the clock does not cross a lift-off event while a leg whose scheduled swing has ended has not yet
/// touched down, waiting at most `max_touchdown_wait`; past that, with `hold_after_wait`, it holds until the
/// leg lands (safe hold) instead of lifting the next legs.
class GaitScheduler {
 public:
  struct Config {
    double swing_duration = 0.3;   ///< T_sw [s]
    double stance_duration = 0.3;  ///< T_st [s]
    /// per leg: cycle phase in [0, 1) at which the leg lifts off. Empty: the Controller fills in the tripod
    /// table of the robot (tripodTable); the scheduler itself needs one entry per leg.
    std::vector<double> lift_off_phase;
    bool wait_for_touchdown = true;  ///< the touchdown-wait rule
    double max_touchdown_wait = 0.3;  ///< [s]
    /// Safe hold: when max_touchdown_wait passes with a leg still in the air (its downward search found no
    /// ground), the clock keeps holding instead of lifting the next legs, until that leg lands (counted in
    /// holds()). false: the next legs lift after the wait regardless.
    bool hold_after_wait = true;
    /// Throws hexapod_description::ParameterError naming the field, its value and the allowed range.
    void validate(int num_legs) const;
    /// The tripod phase table of RobotDescription::tripod_groups (robot.yaml): group A lifts off at 0,
    /// group B at 0.5.
    static std::vector<double> tripodTable(const hexapod_description::RobotDescription& robot);
  };

  GaitScheduler(const Config& config, int num_legs);

  /// Starts (true) or requests a stop (false). A stop takes effect at the next lift-off event: legs in
  /// swing finish their swing, no new leg lifts off, the clock holds there.
  void setWalking(bool walking);
  bool walkingRequested() const { return walking_; }
  /// True while the clock runs or any leg is scheduled to swing.
  bool active() const;

  /// Advances the clock by dt [s]. `landed[i]`: leg i is on the ground (used by the touchdown-wait rule).
  void update(double dt, const std::vector<bool>& landed);

  /// Scheduled to swing now.
  bool isSwing(int leg) const { return swing_[leg]; }
  /// Swing phase in [0, 1] of a swinging leg (0 for stance legs).
  double swingPhase(int leg) const;
  /// Time since the leg's lift-off [s] (t_sw,i of Eq. 3), 0 in stance.
  double swingTime(int leg) const { return swingPhase(leg) * config_.swing_duration; }
  /// Legs that lifted off / whose scheduled swing ended during the last update.
  const std::vector<int>& liftOffs() const { return lift_offs_; }
  const std::vector<int>& swingEnds() const { return swing_ends_; }
  /// Seconds the clock has been held by the touchdown-wait rule at the current event.
  double waitTime() const { return wait_; }
  /// In the safe hold: the wait limit passed and a leg is still in the air.
  bool holding() const { return holding_; }
  /// Number of safe holds so far.
  unsigned holds() const { return holds_; }
  /// Number of lift-off events so far (a step = one lift-off event).
  unsigned stepCount() const { return steps_; }
  double clockPhase() const { return tau_; }
  const Config& config() const { return config_; }
  int numLegs() const { return n_; }

 private:
  double swingFraction() const;
  /// Phase elapsed since leg's lift-off, in [0, 1).
  double sinceLiftOff(int leg, double tau) const;
  bool liftsAt(int leg, double tau) const;

  Config config_;
  int n_;
  bool canFire(const std::vector<bool>& landed) const;
  bool allLanded(const std::vector<bool>& landed) const;

  bool walking_ = false;
  bool running_ = false;
  bool pending_ = false;  ///< the clock stands at a lift-off event that has not fired yet
  double tau_ = 0.0;   ///< cycle phase [0, 1)
  double wait_ = 0.0;
  unsigned steps_ = 0;
  bool holding_ = false;
  unsigned holds_ = 0;
  std::vector<bool> swing_;
  std::vector<int> lift_offs_, swing_ends_;
};

}  // namespace hexapod_control
