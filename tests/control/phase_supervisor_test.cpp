#include "control/phase_supervisor.hpp"

#include <string>

#include <gtest/gtest.h>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

SupervisorInput in(double t, double f_n, double v_n, Segment s) { return {t, f_n, v_n, s}; }

SupervisorParams unfiltered() {
  SupervisorParams p;
  p.normal_velocity_filter_s = 0.0;
  return p;
}

// The documented default threshold is 1 N (docs/scenarios.md).
TEST(PhaseSupervisor, StaysFreeBelowTheImpactThreshold) {
  PhaseSupervisor s;
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(s.update(in(0.004 * k, 0.98, -0.05, Segment::kApproachDA)));
  }
  EXPECT_EQ(s.phase(), Phase::kFree);
  EXPECT_FALSE(s.impact_seen());
  EXPECT_EQ(s.event_count(), 0u);
}

TEST(PhaseSupervisor, FirstImpactStartsTransitionAndIsLoggedWithItsCause) {
  PhaseSupervisor s;
  const auto ev = s.update(in(5.2, 12.5, -0.02, Segment::kApproachDA));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->from, Phase::kFree);
  EXPECT_EQ(ev->to, Phase::kTransition);
  EXPECT_EQ(ev->kind, SwitchCause::kFirstImpact);
  EXPECT_DOUBLE_EQ(ev->t_s, 5.2);
  EXPECT_EQ(std::string(ev->cause()), "first impact: f_n 12.50 N > 1.00 N");
  EXPECT_EQ(s.phase(), Phase::kTransition);
  EXPECT_DOUBLE_EQ(s.first_impact_t_s(), 5.2);
  ASSERT_EQ(s.event_count(), 1u);
  EXPECT_EQ(s.event(0).cause(), ev->cause());
}

TEST(PhaseSupervisor, ConstrainedOnlyAfterNormalVelocityStaysSmallForTheDwell) {
  PhaseSupervisor s(unfiltered());  // threshold 0.01 m/s, dwell 0.1 s
  s.update(in(5.0, 20.0, -0.05, Segment::kApproachDA));
  double t = 5.0;
  // Bounces: the normal speed dips below the threshold for less than the dwell.
  for (int bounce = 0; bounce < 3; ++bounce) {
    for (int k = 0; k < 20; ++k) EXPECT_FALSE(s.update(in(t += 0.004, 0.0, 0.001, Segment::kApproachDA)));
    EXPECT_FALSE(s.update(in(t += 0.004, 30.0, 0.05, Segment::kApproachDA)));
  }
  EXPECT_EQ(s.phase(), Phase::kTransition);
  // Settled: 0.1 s inside the band → constrained at exactly dwell after entry.
  const double t_in = t + 0.004;
  std::optional<PhaseEvent> ev;
  for (int k = 0; k < 40 && !ev; ++k) ev = s.update(in(t += 0.004, 45.0, 0.002, Segment::kFeedAB));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->to, Phase::kConstrained);
  EXPECT_EQ(ev->kind, SwitchCause::kSettled);
  EXPECT_NEAR(ev->t_s - t_in, 0.1, 1e-9);
}

TEST(PhaseSupervisor, AToolAtRestNextToThePartIsNotInStableContact) {
  PhaseSupervisor s(unfiltered());  // contact_force_n 1 N, dwell 0.1 s
  s.update(in(5.0, 20.0, -0.05, Segment::kApproachDA));
  double t = 5.0;
  // Bounced off and at rest 0.2 mm away: no normal velocity, 0.2 N of noise.
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(s.update(in(t += 0.004, 0.2, 0.0, Segment::kFeedAB)));
  EXPECT_EQ(s.phase(), Phase::kTransition);
  // Touching with 1.5 N: the dwell starts now.
  const double t_in = t + 0.004;
  std::optional<PhaseEvent> ev;
  for (int k = 0; k < 40 && !ev; ++k) ev = s.update(in(t += 0.004, 1.5, 0.0, Segment::kFeedAB));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->kind, SwitchCause::kSettled);
  EXPECT_NEAR(ev->t_s - t_in, 0.1, 1e-9);
}

TEST(PhaseSupervisor, ZeroContactForceIsThePapersVelocityOnlyTest) {
  SupervisorParams p = unfiltered();
  p.contact_force_n = 0.0;
  PhaseSupervisor s(p);
  s.update(in(5.0, 20.0, -0.05, Segment::kApproachDA));
  double t = 5.0;
  std::optional<PhaseEvent> ev;
  for (int k = 0; k < 40 && !ev; ++k) ev = s.update(in(t += 0.004, 0.0, 0.0, Segment::kFeedAB));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->kind, SwitchCause::kSettled);
  EXPECT_NEAR(ev->t_s - 5.004, 0.1, 1e-9);
}

TEST(PhaseSupervisor, AForceRisingOnAToolAtRestNeedsNoTransition) {
  // Impacts too short for the sensor samples, then the free-motion law
  // presses the resting tool on: when f_n crosses the threshold the tool has
  // been still for longer than the dwell, so force control starts at once.
  SupervisorParams p = unfiltered();
  p.impact_force_threshold_n = 5.0;
  PhaseSupervisor s(p);
  double t = 5.0;
  for (int k = 0; k < 30; ++k) EXPECT_FALSE(s.update(in(t += 0.004, 3.0, 0.001, Segment::kApproachDA)));
  const auto ev = s.update(in(t += 0.004, 5.5, 0.001, Segment::kApproachDA));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->to, Phase::kConstrained);
  EXPECT_EQ(ev->kind, SwitchCause::kFirstImpact);
  EXPECT_NE(std::string(ev->cause()).find("at rest"), std::string::npos) << ev->cause();
}

TEST(PhaseSupervisor, AnImpactAfterAShortQuietSpellStillStartsTheTransition) {
  PhaseSupervisor s(unfiltered());
  double t = 5.0;
  for (int k = 0; k < 10; ++k) s.update(in(t += 0.004, 0.0, -0.02, Segment::kApproachDA));  // approaching
  for (int k = 0; k < 5; ++k) s.update(in(t += 0.004, 0.0, 0.002, Segment::kApproachDA));   // 20 ms quiet
  const auto ev = s.update(in(t += 0.004, 12.0, 0.0, Segment::kApproachDA));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->to, Phase::kTransition);
}

TEST(PhaseSupervisor, FilterIgnoresZeroMeanChatterButNotARealBounce) {
  PhaseSupervisor s;  // default 20 ms filter
  s.update(in(6.0, 20.0, 0.0, Segment::kApproachDA));  // impact → transition
  ASSERT_EQ(s.phase(), Phase::kTransition);
  double t = 6.0;
  // ±0.02 m/s chatter with a 24 ms period (what Eq. 25 does with the bus delay).
  std::optional<PhaseEvent> ev;
  for (int k = 0; k < 100 && !ev; ++k) {
    const double vn = (k % 6 < 3) ? 0.02 : -0.02;
    ev = s.update(in(t += 0.004, 40.0, vn, Segment::kFeedAB));
  }
  ASSERT_TRUE(ev) << "chatter kept the supervisor in transition";
  EXPECT_EQ(ev->to, Phase::kConstrained);

  PhaseSupervisor s2;
  s2.update(in(6.0, 20.0, 0.0, Segment::kApproachDA));
  t = 6.0;
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(s2.update(in(t += 0.004, 0.0, 0.05, Segment::kFeedAB)));  // leaving at 5 cm/s
  }
}

TEST(PhaseSupervisor, LandingAtAAtRestWithoutImpactStartsForceControl) {
  PhaseSupervisor s;
  EXPECT_FALSE(s.update(in(5.996, 0.0, 0.0, Segment::kApproachDA)));
  const auto ev = s.update(in(6.0, 0.0, 0.0, Segment::kFeedAB));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->kind, SwitchCause::kLandedAtA);
  EXPECT_EQ(ev->to, Phase::kConstrained);  // v_n already in the band: nothing to dissipate
}

TEST(PhaseSupervisor, LandingAtAStillMovingEntersTransition) {
  SupervisorParams p = unfiltered();
  PhaseSupervisor s(p);
  EXPECT_FALSE(s.update(in(5.996, 0.0, -0.05, Segment::kApproachDA)));
  const auto ev = s.update(in(6.0, 0.0, -0.05, Segment::kFeedAB));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->kind, SwitchCause::kLandedAtA);
  EXPECT_EQ(ev->to, Phase::kTransition);
}

TEST(PhaseSupervisor, LandingRuleCanBeDisabled) {
  SupervisorParams p;
  p.land_at_A = false;
  PhaseSupervisor s(p);
  EXPECT_FALSE(s.update(in(6.0, 0.0, 0.0, Segment::kFeedAB)));
  EXPECT_EQ(s.phase(), Phase::kFree);
}

TEST(PhaseSupervisor, ConstrainedEndsAtBAndContactIsNeverReentered) {
  PhaseSupervisor s(unfiltered());
  s.update(in(5.0, 20.0, 0.0, Segment::kApproachDA));
  double t = 5.0;
  while (s.phase() != Phase::kConstrained) s.update(in(t += 0.004, 45.0, 0.0, Segment::kFeedAB));
  const auto ev = s.update(in(10.0, 45.0, 0.0, Segment::kRetreatBC));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->from, Phase::kConstrained);
  EXPECT_EQ(ev->to, Phase::kFree);
  EXPECT_EQ(ev->kind, SwitchCause::kReachedB);
  EXPECT_TRUE(s.task_left_surface());
  // Leaving the surface still shows force for a moment: no new impact phase.
  EXPECT_FALSE(s.update(in(10.004, 40.0, 0.01, Segment::kRetreatBC)));
  EXPECT_FALSE(s.update(in(13.0, 50.0, 0.0, Segment::kDone)));
  EXPECT_EQ(s.phase(), Phase::kFree);
  EXPECT_EQ(s.event_count(), 3u);
}

TEST(PhaseSupervisor, TransitionAlsoEndsAtBIfContactNeverSettled) {
  PhaseSupervisor s;
  s.update(in(5.0, 20.0, -0.05, Segment::kApproachDA));
  const auto ev = s.update(in(10.0, 20.0, 0.3, Segment::kRetreatBC));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->from, Phase::kTransition);
  EXPECT_EQ(ev->to, Phase::kFree);
}

TEST(PhaseSupervisor, TransitionThatNeverSettlesEndsAfterItsLimit) {
  SupervisorParams p = unfiltered();
  p.max_transition_s = 0.5;
  PhaseSupervisor s(p);
  ASSERT_TRUE(s.update(in(1.0, 20.0, -0.05, Segment::kApproachDA)));
  // Chatter of +/-0.05 m/s never stays in the 0.01 m/s band.
  for (int k = 1; k < 125; ++k) {
    EXPECT_FALSE(s.update(in(1.0 + 0.004 * k, 20.0, (k % 2) ? 0.05 : -0.05, Segment::kFeedAB))) << k;
  }
  const auto ev = s.update(in(1.5, 20.0, 0.05, Segment::kFeedAB));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->to, Phase::kConstrained);
  EXPECT_EQ(ev->kind, SwitchCause::kTransitionTimeout);
  EXPECT_NE(std::string(ev->cause()).find("0.500 s"), std::string::npos);
}

TEST(PhaseSupervisor, DirectSwitchGoesFromFreeToConstrainedAtTheFirstImpact) {
  SupervisorParams p;
  p.strategy = SwitchingStrategy::kDirectSwitch;
  PhaseSupervisor s(p);
  const auto ev = s.update(in(5.5, 8.0, -0.03, Segment::kApproachDA));
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->from, Phase::kFree);
  EXPECT_EQ(ev->to, Phase::kConstrained);
  // Bounces do not bring it back to transition or free before B.
  EXPECT_FALSE(s.update(in(5.6, 0.0, 0.2, Segment::kApproachDA)));
  EXPECT_EQ(s.phase(), Phase::kConstrained);
}

TEST(PhaseSupervisor, InvalidThresholdThrowsNamingIt) {
  SupervisorParams p;
  p.impact_force_threshold_n = 0.0;
  try {
    PhaseSupervisor s(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("impact_force_threshold_n"), std::string::npos);
  }
}

}  // namespace
}  // namespace hil::control
