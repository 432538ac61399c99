// Membership tolerances that scale (issue 14, item 3; guard_bank.hpp states
// the rule): no absolute floor, so a Zeno ball's tiny apexes are not "on the
// floor", and a homogeneous model scaled by λ jumps exactly as unscaled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

// Restitution 0.5 from rest at 1 m: impacts at t_k = t1 (1 + 2 Σ_{i<k} e^i),
// t1 = √(2/g), accumulating at t_Z = t1 (1 + e) / (1 − e). The apex after
// impact k is e^{2k} m high: 7.6e-10 after the 15th, inside an absolute
// 1e-9 band, where the old tolerance made the ball jump at its apex.
TEST(ZenoBall, EndsZenoSuspectedWithImpactsOnly) {
  const BouncingBall ball{.restitution = 0.5};
  for (Priority priority : {Priority::jump, Priority::flow}) {
    for (double atol : {1e-10, 1e-14}) {
      const SimulationOptions o{
          .priority = priority, .rtol = std::min(1e-8, 100.0 * atol), .atol = atol, .store_steps = false};
      const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 100000}, o);
      ASSERT_EQ(r.cause, TerminationCause::zeno_suspected) << r.message;
      ASSERT_GT(r.events.size(), 15u);
      for (const EventRecord& ev : r.events) {
        // An impact: the state before the jump is in D itself (h ≤ 0 and
        // v ≤ 0), not only within a tolerance of it.
        ASSERT_LE(ev.x_before[BouncingBall::height], 0.0) << "a jump in mid-air at t = " << ev.t << ", j = " << ev.j;
        ASSERT_LE(ev.x_before[BouncingBall::velocity], 0.0) << "a jump moving up at t = " << ev.t << ", j = " << ev.j;
      }
      const double t1 = std::sqrt(2.0 / ball.gravity);
      const double t_zeno = t1 * (1.0 + ball.restitution) / (1.0 - ball.restitution);
      // Flights whose apex is below ~100 atol are rounding noise to CVODE
      // (its height error is atol): the run ends there, and the extrapolated
      // limit is as good as the time such a flight lasts, 2 √(2 · 100 atol / g)
      // (measured: 1.5e-5 at atol 1e-10, 1.8e-7 at 1e-14).
      EXPECT_NEAR(r.zeno_time_estimate, t_zeno, 2.0 * std::sqrt(200.0 * atol / ball.gravity)) << "atol " << atol;
      EXPECT_NE(r.message.find("converge to t = "), std::string::npos) << r.message;
    }
  }
}

TEST(ZenoBall, AnAbsoluteToleranceStillOverridesTheScaledOnes) {
  // The documented override: with set_tolerance 1e-9 the apex 7.6e-10
  // after the 15th impact is in D (h ≤ 1e-9, v ≤ 0) and the ball jumps there.
  const BouncingBall ball{.restitution = 0.5};
  const auto r =
      simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 100000}, {.set_tolerance = 1e-9, .store_steps = false});
  bool mid_air = false;
  for (const EventRecord& ev : r.events) mid_air = mid_air || ev.x_before[BouncingBall::height] > 0.0;
  EXPECT_TRUE(mid_air) << "set_tolerance = 1e-9 no longer applies to the apex";
}

// Lemma 4: for α = 1, (33) is homogeneous in (σ̂, φ̂, v̂): λ x̂ is a solution
// whenever x̂ is. Scaled by 1e-6 (and atol with it, so CVODE's error weights
// scale too), the same jumps at the same times, and the state scaled.
TEST(ScaledModel, HomogeneousAutomatonJumpsAsUnscaled) {
  const models::HdeltaResetCoulombShifted m;  // α = 1 by default
  ASSERT_EQ(m.p.alpha, 1.0);
  const double lambda = 1e-6;
  const Vec<6> x0{2.0, 0.3, 0.0, 0.0, 0.02, 1.0};  // as the Lemma 4 test of representation_test.cpp
  Vec<6> x0_scaled = x0;
  x0_scaled.head<3>() *= lambda;
  const Horizon h{.t = 20.0, .j = 1000};
  const SimulationOptions o{.priority = Priority::model};
  SimulationOptions o_scaled = o;
  o_scaled.atol = o.atol * lambda;
  const auto r = simulate(m, x0, h, o);
  const auto s = simulate(m, x0_scaled, h, o_scaled);
  ASSERT_EQ(r.events.size(), s.events.size()) << r.message << " / " << s.message;
  ASSERT_GT(r.events.size(), 3u);
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    // Two integrations, each to CVODE's rtol = 1e-8 over 20 time units
    // (measured apart by up to 1.3e-7): 1e-6. The guards and modes are equal.
    EXPECT_NEAR(s.events[k].t, r.events[k].t, 1e-6) << "jump " << k;
    EXPECT_EQ(s.events[k].guard, r.events[k].guard) << "jump " << k;
    EXPECT_EQ(s.events[k].x_after[3], r.events[k].x_after[3]) << "q after jump " << k;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(s.events[k].x_after[c] / lambda, r.events[k].x_after[c],
                  1e-6 * (1.0 + std::abs(r.events[k].x_after[c])))
          << "component " << c << " after jump " << k;
    }
  }
  EXPECT_EQ(r.cause, s.cause);
}

}  // namespace
}  // namespace hybrid
