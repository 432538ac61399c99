// The simulate loop's contract beyond the closed-form systems: horizons that
// do not start at (0, 0), sample storage, bad input, flow vs jump priority.
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

TEST(EngineSemantics, HorizonOffsetsShiftTimeAndJumpCounter) {
  // The ball is autonomous: starting at (t0, j0) = (5, 3) shifts every jump
  // time by 5 and every j by 3.
  const BouncingBall ball;
  const SimulationOptions o{.rtol = 1e-10, .atol = 1e-12};
  const auto a = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 4}, o);
  const auto b = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t0 = 5.0, .t = 15.0, .j0 = 3, .j = 7}, o);
  ASSERT_EQ(a.arc.jump_count(), 4);
  ASSERT_EQ(b.arc.jump_count(), 4);
  EXPECT_EQ(b.arc.time(0), (HybridTime{5.0, 3}));
  EXPECT_EQ(b.arc.end_time().j, 7);
  // 1e-8: each run is accurate to ~1e-9 against the closed form.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(b.arc.jump_times()[k], a.arc.jump_times()[k] + 5.0, 1e-8);
  test_support::expect_arc_invariants(b, ball);
}

TEST(EngineSemantics, StoreStepsFalseKeepsOnlyEventsAndEnds) {
  const BouncingBall ball;
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 3}, {.store_steps = false});
  // x0, then per impact the pre- and post-jump samples, then the last event.
  EXPECT_EQ(r.arc.size(), 1u + 2u * 3u + 1u);
  test_support::expect_arc_invariants(r, ball);
}

TEST(EngineSemantics, FlowPriorityGivesTheSameImpactsForTheBall) {
  // C ∩ D = {h = 0, v ≤ 0}; from it the flow leaves C at once, so flow
  // priority must jump there too.
  const BouncingBall ball;
  const SimulationOptions jp{.priority = Priority::jump, .rtol = 1e-10, .atol = 1e-12};
  SimulationOptions fp = jp;
  fp.priority = Priority::flow;
  const auto a = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 6}, jp);
  const auto b = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 6}, fp);
  ASSERT_EQ(a.arc.jump_count(), b.arc.jump_count());
  for (std::size_t k = 0; k < a.arc.jump_times().size(); ++k) {
    EXPECT_NEAR(a.arc.jump_times()[k], b.arc.jump_times()[k], 1e-12);
  }
  test_support::expect_arc_invariants(b, ball, Priority::flow);
}

TEST(EngineSemantics, BadInputThrowsNamingTheProblem) {
  const BouncingBall ball;
  EXPECT_THROW(simulate(ball, Vec<2>{NAN, 0.0}, Horizon{.t = 1.0}), InvalidArgument);
  EXPECT_THROW(simulate(ball, Vec<2>{INFINITY, 0.0}, Horizon{.t = 1.0}), InvalidArgument);
  EXPECT_THROW(simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t0 = 1.0, .t = 0.0}), InvalidArgument);
  EXPECT_THROW(simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 1.0}, {.rtol = 0.0}), InvalidArgument);
  try {
    simulate(ball, Vec<2>{NAN, 0.0}, Horizon{.t = 1.0});
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("height"), std::string::npos) << e.what();
  }
}

// C = {x ≤ 1}, D = ∅, f = 2: the flow reaches the boundary at t = 0.5 and
// can neither continue nor jump.
struct Exit {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Constant(2.0); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return at_most(0, 1.0); }
  StateSet jump_set() const { return nowhere(); }
};

TEST(EngineSemantics, LeavingCOutsideDEndsWithLeftCAndD) {
  const auto r = simulate(Exit{}, Vec<1>{0.0}, Horizon{.t = 3.0});
  EXPECT_EQ(r.cause, TerminationCause::left_C_and_D) << r.message;
  EXPECT_NEAR(r.arc.end_time().t, 0.5, 1e-9);
  EXPECT_LE(r.arc.x(r.arc.size() - 1)[0], 1.0 + 1e-9);  // the last sample is not stored outside C
  test_support::expect_arc_invariants(r, Exit{});
}

TEST(EngineSemantics, AdamsAndBdfAgreeOnTheRamp) {
  const models::RampWithReset m{.ceiling = 1.0};
  for (FlowMethod method : {FlowMethod::bdf, FlowMethod::adams}) {
    const auto r = simulate(m, Vec<1>{0.0}, Horizon{.t = 3.5}, {.priority = Priority::flow, .method = method});
    ASSERT_EQ(r.arc.jump_count(), 3) << r.message;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.arc.jump_times()[k], k + 1.0, 1e-7);
    test_support::expect_arc_invariants(r, m, Priority::flow);
  }
}

}  // namespace
}  // namespace hybrid

namespace hybrid {
namespace {

// C = {x ≥ 0}, D = ∅, f = rate. With the absolute tolerance 1e-9 a start
// 1e-12 below the boundary is in C: it counts as on the boundary. Moving
// out, the flow ends where it leaves the tolerance band (x = −1e-9, after
// 1e-9 − 1e-12 time units) with left_C_and_D; moving in, it flows to T.
// With the default scaled tolerances the same start is outside C: a
// point no event located has only its rounding tolerance, 1e-9·|x|.
struct HalfLine {
  static constexpr int dim = 1;
  double rate = -1.0;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Constant(rate); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return at_least(0, 0.0); }
  StateSet jump_set() const { return nowhere(); }
};

TEST(EngineSemantics, StartInToleranceBandWithOutwardFlowStopsAtTheBandEdge) {
  const HalfLine out{.rate = -1.0};
  const auto r = simulate(out, Vec<1>{-1e-12}, Horizon{.t = 2.0}, {.set_tolerance = 1e-9});
  EXPECT_EQ(r.cause, TerminationCause::left_C_and_D) << r.message;
  EXPECT_LE(r.arc.end_time().t, 1e-9);
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], -1e-9, 1e-15);  // the edge of the band, not beyond
  test_support::expect_arc_invariants(r, out);
}

TEST(EngineSemantics, StartInToleranceBandWithInwardFlowFlows) {
  const HalfLine in{.rate = 1.0};
  const auto r = simulate(in, Vec<1>{-1e-12}, Horizon{.t = 2.0}, {.set_tolerance = 1e-9});
  EXPECT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], 2.0, 1e-9);
  test_support::expect_arc_invariants(r, in);
}

TEST(EngineSemantics, AStartJustOutsideCIsOutsideWithTheScaledTolerances) {
  for (double rate : {-1.0, 1.0}) {
    const HalfLine m{.rate = rate};
    const auto r = simulate(m, Vec<1>{-1e-12}, Horizon{.t = 2.0});
    EXPECT_EQ(r.cause, TerminationCause::left_C_and_D) << r.message;
    EXPECT_EQ(r.arc.size(), 1u);
    // The message names the atom that fails at the state it prints.
    EXPECT_NE(r.message.find("false there: C: x1 >= 0"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace hybrid
