// The end of JSPAN (SimulationOptions::after_last_jump): with JSPAN [0, J],
// `flow` (the default) flows on after jump J until a jump would be due again
// and ends there with j_reached; `stop` (the HyEQ Toolbox's rule) ends right
// after jump J.
//
// Expected values: the bouncing ball's closed form (models/bouncing_ball.hpp):
// from (h0, 0) impact k at t_k, t₁ = √(2h0/γ), t_{k+1} = t_k + 2λᵏv₁/γ,
// v₁ = γt₁; the velocity just before impact k is −λ^{k−1}v₁, just after λᵏv₁.
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

double impact_time(const BouncingBall& b, double h0, int k) {
  const double t1 = std::sqrt(2.0 * h0 / b.gravity), v1 = b.gravity * t1;
  double t = t1;
  for (int i = 1; i < k; ++i) t += 2.0 * std::pow(b.restitution, i) * v1 / b.gravity;
  return t;
}

double first_impact_speed(const BouncingBall& b, double h0) { return std::sqrt(2.0 * h0 * b.gravity); }

// rtol 1e-10, atol 1e-12: the jump times then agree with the closed form to
// 1e-8, the bound the bouncing-ball tests use (integration error of a few
// flights plus the root resolution ~1e-15 s); velocities likewise.
SimulationOptions options(AfterLastJump rule) {
  SimulationOptions o{.rtol = 1e-10, .atol = 1e-12};
  o.after_last_jump = rule;
  return o;
}
constexpr double kTolerance = 1e-8;

TEST(AfterLastJump, StopEndsRightAfterTheThirdImpact) {
  const BouncingBall ball;
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 3}, options(AfterLastJump::stop));
  EXPECT_EQ(r.cause, TerminationCause::j_reached);
  EXPECT_NE(r.message.find("after_last_jump = stop"), std::string::npos) << r.message;
  ASSERT_EQ(r.arc.jump_count(), 3);
  const auto end = r.arc.end_time();
  EXPECT_EQ(end.j, 3);
  EXPECT_NEAR(end.t, impact_time(ball, 1.0, 3), kTolerance);
  // The last sample is the state right after jump 3: h = 0, v = λ³v₁.
  const auto x = r.arc.x(r.arc.size() - 1);
  EXPECT_EQ(x[BouncingBall::height], 0.0);  // G sets h = 0 exactly
  EXPECT_NEAR(x[BouncingBall::velocity], std::pow(ball.restitution, 3) * first_impact_speed(ball, 1.0), kTolerance);
  EXPECT_EQ(r.stats.segments, 3);  // the three flights before impacts 1-3, none after
  test_support::expect_arc_invariants(r, ball);
}

TEST(AfterLastJump, FlowEndsAtTheFourthImpactWithJThree) {
  const BouncingBall ball;
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 3}, options(AfterLastJump::flow));
  EXPECT_EQ(r.cause, TerminationCause::j_reached);
  EXPECT_NE(r.message.find("a jump was due at t = "), std::string::npos) << r.message;
  ASSERT_EQ(r.arc.jump_count(), 3);
  const auto end = r.arc.end_time();
  EXPECT_EQ(end.j, 3);
  EXPECT_NEAR(end.t, impact_time(ball, 1.0, 4), kTolerance);
  // The last sample is the state just before impact 4: h ≈ 0, v = −λ³v₁.
  const auto x = r.arc.x(r.arc.size() - 1);
  EXPECT_NEAR(x[BouncingBall::height], 0.0, kTolerance);
  EXPECT_NEAR(x[BouncingBall::velocity], -std::pow(ball.restitution, 3) * first_impact_speed(ball, 1.0), kTolerance);
  EXPECT_EQ(r.stats.segments, 4);
  test_support::expect_arc_invariants(r, ball);
}

TEST(AfterLastJump, FlowIsTheDefault) { EXPECT_EQ(SimulationOptions{}.after_last_jump, AfterLastJump::flow); }

// JSPAN [J, J] with `stop`: no jump allowed and nothing after one, so the
// solution is x0 alone (HyEQ's loop runs while j < J); `flow` flows to the
// first impact.
TEST(AfterLastJump, StopWithNoJumpAllowedIsTheInitialPointAlone) {
  const BouncingBall ball;
  const auto stopped =
      simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j0 = 2, .j = 2}, options(AfterLastJump::stop));
  EXPECT_EQ(stopped.cause, TerminationCause::j_reached);
  EXPECT_EQ(stopped.arc.size(), 1u);
  EXPECT_EQ(stopped.arc.end_time().j, 2);
  const auto flowed =
      simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j0 = 2, .j = 2}, options(AfterLastJump::flow));
  EXPECT_EQ(flowed.cause, TerminationCause::j_reached);
  EXPECT_NEAR(flowed.arc.end_time().t, impact_time(ball, 1.0, 1), kTolerance);
}

// TSPAN ends before jump J: both rules end the same way, at t = T.
TEST(AfterLastJump, TspanReachedFirstIsTheSameUnderBothRules) {
  const BouncingBall ball;
  const Horizon h{.t = 1.0, .j = 3};  // impacts at 0.45 and 1.17: one jump within TSPAN
  const auto a = simulate(ball, Vec<2>{1.0, 0.0}, h, options(AfterLastJump::stop));
  const auto b = simulate(ball, Vec<2>{1.0, 0.0}, h, options(AfterLastJump::flow));
  EXPECT_EQ(a.cause, TerminationCause::t_reached);
  EXPECT_EQ(b.cause, TerminationCause::t_reached);
  EXPECT_EQ(a.arc.times(), b.arc.times());
}

}  // namespace
}  // namespace hybrid
