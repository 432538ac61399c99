// Systems whose solutions are known exactly (models/elementary_systems.hpp):
// the semantics of hybrid inclusions — priority on C ∩ D, "no flow
// possible", empty sets, pure jumps, pure flows, finite escape time.
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

using namespace models;

TEST(KnownAnswers, ResetEverywhereJumpPriorityJumpsJTimesAtT0) {
  const ResetOnEverything m;
  const auto r = simulate(m, Vec<1>{1.0}, Horizon{.t = 5.0, .j = 7}, {.priority = Priority::jump});
  EXPECT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  EXPECT_EQ(r.arc.jump_count(), 7);
  EXPECT_EQ(r.arc.size(), 8u);  // x0 and one sample per jump
  for (double t : r.arc.jump_times()) EXPECT_EQ(t, 0.0);
  EXPECT_EQ(r.arc.x(1)[0], 0.0);
  EXPECT_EQ(r.stats.segments, 0);  // never flowed
  test_support::expect_arc_invariants(r, m, Priority::jump);
}

TEST(KnownAnswers, ResetEverywhereFlowPriorityFlowsToT) {
  const ResetOnEverything m;
  const auto r = simulate(m, Vec<1>{1.0}, Horizon{.t = 5.0, .j = 7}, {.priority = Priority::flow});
  EXPECT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  EXPECT_EQ(r.arc.jump_count(), 0);
  EXPECT_EQ(r.arc.end_time().t, 5.0);
  EXPECT_EQ(r.arc.x(r.arc.size() - 1)[0], 1.0);  // f = 0: x stays exactly at x0
  test_support::expect_arc_invariants(r, m, Priority::flow);
}

TEST(KnownAnswers, RampFromCeilingUnderFlowPriorityJumpsFirst) {
  // x0 = 1.5 on the boundary of C = {x ≤ 1.5} with f = 1 pointing out: no
  // flow is possible, so the solution jumps to 0 at t = 0, flows x = t until
  // t = 1.5, and the next jump would exceed J = 1.
  const RampWithReset m;
  const auto r =
      simulate(m, Vec<1>{1.5}, Horizon{.t = 10.0, .j = 1}, {.priority = Priority::flow, .rtol = 1e-10, .atol = 1e-12});
  EXPECT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  ASSERT_EQ(r.arc.jump_count(), 1);
  EXPECT_EQ(r.arc.jump_times()[0], 0.0);
  EXPECT_EQ(r.arc.x(1)[0], 0.0);
  const auto end = r.arc.end_time();
  EXPECT_EQ(end.j, 1);
  // 1e-9: x = t is integrated exactly; what remains is the root resolution.
  EXPECT_NEAR(end.t, 1.5, 1e-9);
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], 1.5, 1e-9);
  for (std::size_t k = 1; k < r.arc.size(); ++k) EXPECT_NEAR(r.arc.x(k)[0], r.arc.t(k), 1e-9);
  test_support::expect_arc_invariants(r, m, Priority::flow);
}

TEST(KnownAnswers, RampInsideCUnderFlowPriorityJumpsAtCeiling) {
  const RampWithReset m{.ceiling = 2.0};
  const auto r = simulate(m, Vec<1>{0.5}, Horizon{.t = 7.0, .j = 10}, {.priority = Priority::flow});
  // Jumps at t = 1.5, 3.5, 5.5; then flows to T = 7 where x = 1.5.
  EXPECT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(times[k], 1.5 + 2.0 * k, 1e-7);
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], 1.5, 1e-7);
  test_support::expect_arc_invariants(r, m, Priority::flow);
}

TEST(KnownAnswers, EmptySetsGiveAOnePointSolution) {
  const EmptySets m;
  const auto r = simulate(m, Vec<1>{0.25}, Horizon{.t = 1.0, .j = 5});
  EXPECT_EQ(r.cause, TerminationCause::left_C_and_D) << r.message;
  ASSERT_EQ(r.arc.size(), 1u);
  EXPECT_EQ(r.arc.t(0), 0.0);
  EXPECT_EQ(r.arc.x(0)[0], 0.25);
  test_support::expect_arc_invariants(r, m);
}

TEST(KnownAnswers, SignFlipOnlyJumps) {
  const SignFlip m;
  const auto r = simulate(m, Vec<1>{3.0}, Horizon{.t = 1.0, .j = 9});
  EXPECT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  ASSERT_EQ(r.arc.size(), 10u);
  for (std::size_t k = 0; k < r.arc.size(); ++k) {
    EXPECT_EQ(r.arc.t(k), 0.0);
    EXPECT_EQ(r.arc.x(k)[0], (k % 2 == 0 ? 3.0 : -3.0));  // x_j = (−1)ʲ x0 exactly
  }
  test_support::expect_arc_invariants(r, m);
}

TEST(KnownAnswers, SignFlipWithUnboundedJspanIsZeno) {
  const SignFlip m;
  const auto r = simulate(m, Vec<1>{3.0}, Horizon{.t = 1.0}, {.zeno_jumps = 50});
  EXPECT_EQ(r.cause, TerminationCause::zeno_suspected) << r.message;
  EXPECT_EQ(r.arc.jump_count(), 50);
  test_support::expect_arc_invariants(r, m);
}

TEST(KnownAnswers, ConstantFlowOnlyFlows) {
  const ConstantFlow m;
  const auto r = simulate(m, Vec<1>{0.0}, Horizon{.t = 3.0, .j = 4});
  EXPECT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  EXPECT_EQ(r.arc.jump_count(), 0);
  EXPECT_EQ(r.arc.end_time().t, 3.0);
  // x(t) = 2t; BDF integrates a constant right-hand side exactly up to
  // rounding, so 1e-12 is a generous bound.
  for (std::size_t k = 0; k < r.arc.size(); ++k) EXPECT_NEAR(r.arc.x(k)[0], 2.0 * r.arc.t(k), 1e-12);
  EXPECT_NEAR(r.arc.at(1.25, 0)[0], 2.5, 1e-12);
  test_support::expect_arc_invariants(r, m);
}

TEST(KnownAnswers, QuadraticBlowupEndsBeforeEscapeTime) {
  // x(t) = 1 / (1 − t): escape at t = 1.
  const QuadraticBlowup m;
  const auto r = simulate(m, Vec<1>{1.0}, Horizon{.t = 2.0});
  ASSERT_TRUE(r.cause == TerminationCause::state_not_finite || r.cause == TerminationCause::solver_failure)
      << to_string(r.cause) << ": " << r.message;
  EXPECT_LT(r.arc.end_time().t, 1.0);
  EXPECT_GT(r.arc.end_time().t, 0.99);
  if (r.cause == TerminationCause::solver_failure) {
    EXPECT_NE(r.message.find("blow-up"), std::string::npos) << r.message;
  }
  // Away from the singularity the solution is accurate: x(0.5) = 2.
  EXPECT_NEAR(r.arc.at(0.5, 0)[0], 2.0, 1e-3);  // linear interpolation between samples
  for (std::size_t k = 0; k < r.arc.size(); ++k) EXPECT_TRUE(std::isfinite(r.arc.x(k)[0]));
  test_support::expect_arc_invariants(r, m);
}

}  // namespace
}  // namespace hybrid
