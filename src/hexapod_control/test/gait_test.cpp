// Gait scheduler: tripod phases against the hand-derived timeline, the touchdown-wait rule, stop/start,
// and a wave-gait table as configuration.
#include "hexapod_control/gait_scheduler.h"
#include "test_robot.h"

#include <hexapod_description/validation.h>

#include <gtest/gtest.h>

#include <cmath>

using hexapod_control::GaitScheduler;

namespace {
const std::vector<bool> kAllLanded(6, true);
// the two tripods of robot.yaml
const std::vector<int>& kA = hexapod_control::test::robot().tripod_groups[0];
const std::vector<int>& kB = hexapod_control::test::robot().tripod_groups[1];
GaitScheduler::Config tripodConfig() {
  GaitScheduler::Config c;
  c.lift_off_phase = GaitScheduler::Config::tripodTable(hexapod_control::test::robot());
  return c;
}
}  // namespace

TEST(GaitScheduler, TripodPhasesFollowTheTimeline) {
  GaitScheduler::Config c = tripodConfig();
  c.swing_duration = 0.4;
  c.stance_duration = 0.4;
  c.wait_for_touchdown = false;
  GaitScheduler g(c, 6);
  g.setWalking(true);
  const double dt = 0.001;
  // t in (0, 0.4): A swings with phase t / 0.4; t in (0.4, 0.8): B swings.
  std::vector<int> lifts;
  for (int k = 1; k <= 1600; ++k) {
    g.update(dt, kAllLanded);
    const double t = k * dt;
    for (int i : g.liftOffs()) lifts.push_back(i);
    const double cyc = std::fmod(t, 0.8);
    if (std::abs(cyc - 0.4) < 2 * dt || cyc < 2 * dt || cyc > 0.8 - 2 * dt) continue;  // at the events
    const bool a_swing = cyc < 0.4;
    for (int i : kA) {
      EXPECT_EQ(g.isSwing(i), a_swing) << "t=" << t;
      if (a_swing) {
        EXPECT_NEAR(g.swingPhase(i), cyc / 0.4, 1e-6);
        EXPECT_NEAR(g.swingTime(i), cyc, 1e-6);
      }
    }
    for (int i : kB) {
      EXPECT_EQ(g.isSwing(i), !a_swing) << "t=" << t;
      if (!a_swing) {
        EXPECT_NEAR(g.swingPhase(i), (cyc - 0.4) / 0.4, 1e-6);
      }
    }
  }
  // lift-off events at t = 0, 0.4, 0.8, 1.2 and 1.6 s, three legs each
  EXPECT_EQ(lifts.size(), 15u);
  EXPECT_EQ(g.stepCount(), 5u);
}

/// Walks `g` through tripod A's first swing (0.3 s at 1 kHz), A's legs landing as their swing ends.
/// Every foot down but the second leg of tripod A.
static std::vector<bool> oneALegInTheAir() {
  std::vector<bool> landed(6, true);
  landed[kA[1]] = false;
  return landed;
}

static void walkThroughFirstSwing(GaitScheduler& g, double dt) {
  g.setWalking(true);
  std::vector<bool> landed(6, true);
  for (int k = 0; k < 300; ++k) {
    for (int i : kA) landed[i] = !g.isSwing(i);
    g.update(dt, landed);
  }
}

TEST(GaitScheduler, NextTripodWaitsForTouchdownAtMostMaxWait) {
  GaitScheduler::Config c = tripodConfig();
  c.swing_duration = 0.3;
  c.stance_duration = 0.3;
  c.max_touchdown_wait = 0.1;
  c.hold_after_wait = false;  // the wait alone (the safe hold is tested below)
  GaitScheduler g(c, 6);
  const double dt = 0.001;
  walkThroughFirstSwing(g, dt);
  // A's scheduled swing ended at 0.3 s; keep one A leg "in the air": B must not lift for 0.1 s.
  const std::vector<bool> landed = oneALegInTheAir();
  int held = 0;
  for (int k = 0; k < 200 && !g.isSwing(kB[0]); ++k) {
    g.update(dt, landed);
    ++held;
  }
  EXPECT_NEAR(held * dt, 0.1, 2.5 * dt);
  for (int i : kB) EXPECT_TRUE(g.isSwing(i)) << i;
  for (int i : kA) EXPECT_FALSE(g.isSwing(i)) << i;

  // And with every foot down, B lifts right at the event.
  GaitScheduler g2(c, 6);
  g2.setWalking(true);
  int k = 0;
  for (; k < 1000 && !g2.isSwing(kB[0]); ++k) g2.update(dt, kAllLanded);
  EXPECT_NEAR(k * dt, 0.3, 1.5 * dt);
}

TEST(GaitScheduler, SafeHoldPastTheWaitUntilTheLegLands) {
  GaitScheduler::Config c = tripodConfig();
  c.swing_duration = 0.3;
  c.stance_duration = 0.3;
  c.max_touchdown_wait = 0.1;
  ASSERT_TRUE(c.hold_after_wait);  // the default
  GaitScheduler g(c, 6);
  const double dt = 0.001;
  walkThroughFirstSwing(g, dt);
  // One A leg never finds ground: B does not lift within the wait, nor after it (2 s); the hold is counted once.
  std::vector<bool> landed = oneALegInTheAir();
  int k = 0;
  for (; k < 2000; ++k) {
    g.update(dt, landed);
    for (int i : kB) ASSERT_FALSE(g.isSwing(i)) << "B lifted at " << k * dt << " s with an A leg in the air";
    if (k * dt < 0.1 - 2.5 * dt) {
      EXPECT_FALSE(g.holding()) << k;
    }
  }
  EXPECT_TRUE(g.holding());
  EXPECT_EQ(g.holds(), 1u);
  // The leg lands: B lifts at the next update, the hold ends.
  landed[kA[1]] = true;
  g.update(dt, landed);
  for (int i : kB) EXPECT_TRUE(g.isSwing(i)) << i;
  EXPECT_FALSE(g.holding());
  EXPECT_EQ(g.holds(), 1u);
  // A stop requested during a hold stops the gait (and ends the hold).
  GaitScheduler h(c, 6);
  h.setWalking(true);
  landed = std::vector<bool>(6, true);
  for (int j = 0; j < 300; ++j) {
    for (int i : kA) landed[i] = !h.isSwing(i);
    h.update(dt, landed);
  }
  landed = std::vector<bool>(6, true);
  landed[kA[0]] = false;
  for (int j = 0; j < 500; ++j) h.update(dt, landed);
  ASSERT_TRUE(h.holding());
  h.setWalking(false);
  h.update(dt, landed);
  EXPECT_FALSE(h.holding());
  EXPECT_FALSE(h.active());
}

TEST(GaitScheduler, StopFinishesTheSwingThenHolds) {
  GaitScheduler::Config c = tripodConfig();
  GaitScheduler g(c, 6);
  g.setWalking(true);
  g.update(0.1, kAllLanded);
  EXPECT_TRUE(g.isSwing(kA[0]));
  g.setWalking(false);
  for (int k = 0; k < 100; ++k) g.update(0.01, kAllLanded);
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(g.isSwing(i));
  EXPECT_FALSE(g.active());
  const unsigned steps = g.stepCount();
  g.setWalking(true);
  g.update(0.01, kAllLanded);
  EXPECT_EQ(g.stepCount(), steps + 1);  // B lifts at once on restart
  EXPECT_TRUE(g.isSwing(kB[0]));
}

TEST(GaitScheduler, WaveGaitIsAConfiguration) {
  GaitScheduler::Config c = tripodConfig();
  c.swing_duration = 0.2;
  c.stance_duration = 1.0;  // cycle 1.2 s, one leg at a time
  c.wait_for_touchdown = false;
  c.lift_off_phase = {0.0, 1.0 / 6, 2.0 / 6, 3.0 / 6, 4.0 / 6, 5.0 / 6};
  GaitScheduler g(c, 6);
  g.setWalking(true);
  for (int k = 1; k <= 1200; ++k) {
    g.update(0.001, kAllLanded);
    int swinging = 0;
    for (int i = 0; i < 6; ++i) swinging += g.isSwing(i);
    EXPECT_LE(swinging, 1);
    const double t = k * 0.001;
    const int expect = static_cast<int>(std::floor(t / 0.2 + 1e-9));
    if (std::abs(t / 0.2 - std::round(t / 0.2)) > 0.01 && expect < 6) {
      EXPECT_TRUE(g.isSwing(expect)) << t;
    }
  }
}

TEST(GaitScheduler, ValidateRejectsBadTables) {
  GaitScheduler::Config c = tripodConfig();
  c.lift_off_phase = {0, 0.5, 0};
  EXPECT_THROW(c.validate(6), std::invalid_argument);
  c = tripodConfig();
  EXPECT_NO_THROW(c.validate(6));
  c.swing_duration = -1;
  EXPECT_THROW(c.validate(6), hexapod_description::ParameterError);
}
