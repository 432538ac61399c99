// Bouncing ball against its closed form (models/bouncing_ball.hpp):
// from (h0, 0), t₁ = √(2h0/γ), v₁ = γ t₁, the k-th flight after an impact
// lasts 2 λᵏ v₁ / γ, the post-impact velocity of impact k is λᵏ v₁, and the
// impacts accumulate at the Zeno time t₁ + 2 λ v₁ / (γ (1 − λ)).
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

struct ClosedForm {
  double t1, v1, gamma, lambda;
  double jump_time(int k) const {  // k = 1, 2, ...: time of impact k
    double t = t1;
    for (int i = 1; i < k; ++i) t += 2.0 * std::pow(lambda, i) * v1 / gamma;
    return t;
  }
  double post_velocity(int k) const { return std::pow(lambda, k) * v1; }
  double zeno_time() const { return t1 + 2.0 * lambda * v1 / (gamma * (1.0 - lambda)); }
};

ClosedForm closed_form(const BouncingBall& b, double h0) {
  const double t1 = std::sqrt(2.0 * h0 / b.gravity);
  return {t1, b.gravity * t1, b.gravity, b.restitution};
}

void check_against_closed_form(const BouncingBall& ball, double h0, FlowMethod method) {
  const SimulationOptions opts{.method = method, .rtol = 1e-10, .atol = 1e-12};
  const auto r = simulate(ball, Vec<2>{h0, 0.0}, Horizon{.t = 100.0, .j = 10}, opts);
  const ClosedForm cf = closed_form(ball, h0);
  ASSERT_EQ(r.arc.jump_count(), 10) << r.message;
  EXPECT_EQ(r.cause, TerminationCause::j_reached);
  const auto times = r.arc.jump_times();
  const auto idx = r.arc.jump_sample_indices();
  for (int k = 1; k <= 10; ++k) {
    // 1e-8: the bound; the event time error is the integration error
    // of the flight (rtol 1e-10 over ~10 steps) plus the root resolution
    // (~1e-15 s), far below it.
    EXPECT_NEAR(times[k - 1], cf.jump_time(k), 1e-8) << "impact " << k;
    EXPECT_NEAR(r.arc.x(idx[k - 1] + 1)[BouncingBall::velocity], cf.post_velocity(k), 1e-8) << "impact " << k;
    EXPECT_LT(times[k - 1], cf.zeno_time()) << "impact " << k;
  }
  for (std::size_t k = 0; k < r.arc.size(); ++k) {
    EXPECT_GE(r.arc.x(k)[BouncingBall::height], -1e-9) << "sample " << k;
  }
  test_support::expect_arc_invariants(r, ball);
}

TEST(BouncingBall, MatchesClosedFormWithBdf) { check_against_closed_form(BouncingBall{}, 1.0, FlowMethod::bdf); }

TEST(BouncingBall, MatchesClosedFormWithAdams) { check_against_closed_form(BouncingBall{}, 1.0, FlowMethod::adams); }

TEST(BouncingBall, MatchesClosedFormForOtherParameters) {
  check_against_closed_form(BouncingBall{.gravity = 1.62, .restitution = 0.55}, 3.0, FlowMethod::bdf);
}

TEST(BouncingBall, EventLogRecordsBracketGuardAndStates) {
  const BouncingBall ball;
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 100.0, .j = 3}, {.rtol = 1e-10, .atol = 1e-12});
  ASSERT_EQ(r.events.size(), 3u);
  for (const auto& e : r.events) {
    EXPECT_LE(e.bracket_lo, e.bracket_hi);
    EXPECT_EQ(e.t, e.bracket_hi);  // the after-crossing end of the bracket
    EXPECT_LT(e.bracket_hi - e.bracket_lo, 1e-12);
    ASSERT_GE(e.guard, 0);
    EXPECT_EQ(r.guard_names[e.guard], "D: height <= 0");
    EXPECT_NEAR(e.x_after[1], -ball.restitution * e.x_before[1], 1e-15);
  }
  EXPECT_EQ(r.stats.segments, 4);  // three flights to impacts 1-3, one to impact 4 (due at J = 3)
  EXPECT_GT(r.stats.steps, 0);
  EXPECT_GT(r.stats.rhs_evaluations, r.stats.steps);
  test_support::expect_arc_invariants(r, ball);
}

TEST(BouncingBall, ZenoIsDetectedWhenJumpsAccumulate) {
  // With λ = 0.5 and a tiny zeno_flow_time, flights shrink geometrically
  // until their length is below the root resolution; the simulator must say
  // zeno_suspected, not loop or pass the Zeno time.
  const BouncingBall ball{.restitution = 0.5};
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0},
                          {.rtol = 1e-10, .atol = 1e-12, .zeno_jumps = 20, .zeno_flow_time = 1e-9});
  EXPECT_EQ(r.cause, TerminationCause::zeno_suspected) << r.message;
  EXPECT_LE(r.arc.end_time().t, closed_form(ball, 1.0).zeno_time() + 1e-6);
  test_support::expect_arc_invariants(r, ball);
}

}  // namespace
}  // namespace hybrid
