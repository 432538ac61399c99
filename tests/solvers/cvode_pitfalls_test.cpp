// One test per CVODE pitfall of docs/numerics.md. Each model is the smallest one
// that shows the pitfall; the expected values are closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

// --- root at the start time: x0 ∈ D -------------------------------------

TEST(CvodePitfalls, StartOnTheFloorMovingDownJumpsAtOnce) {
  // CVODE never reports a guard that is zero at the start; the engine tests
  // x0 ∈ D first. From (0, −1): jump at t = 0 to (0, 0.8), then a flight of
  // 2·0.8/γ before the next impact.
  const BouncingBall ball;
  for (Priority p : {Priority::jump, Priority::flow}) {
    const auto r =
        simulate(ball, Vec<2>{0.0, -1.0}, Horizon{.t = 10.0, .j = 2}, {.priority = p, .rtol = 1e-10, .atol = 1e-12});
    ASSERT_EQ(r.arc.jump_count(), 2) << r.message;
    EXPECT_EQ(r.arc.jump_times()[0], 0.0);
    if (p == Priority::jump) {
      EXPECT_EQ(r.events[0].guard, -1);  // found by the membership test, not by a root
    } else {
      // Flow priority tries to flow first and finds the flow leaves C at once.
      ASSERT_GE(r.events[0].guard, 0);
      EXPECT_EQ(r.guard_names[r.events[0].guard], "C: height >= 0");
    }
    EXPECT_NEAR(r.arc.jump_times()[1], 2.0 * 0.8 / ball.gravity, 1e-9);
    test_support::expect_arc_invariants(r, ball, p);
  }
}

TEST(CvodePitfalls, BallAtRestOnTheFloorDoesNotFallThrough) {
  // (0, 0) ∈ C ∩ D; g maps it to itself: the solution is Zeno at t = 0 (it
  // never flows below the floor).
  const BouncingBall ball;
  const auto r = simulate(ball, Vec<2>{0.0, 0.0}, Horizon{.t = 1.0}, {.zeno_jumps = 30});
  EXPECT_EQ(r.cause, TerminationCause::zeno_suspected) << r.message;
  EXPECT_EQ(r.arc.end_time().t, 0.0);
  for (std::size_t k = 0; k < r.arc.size(); ++k) EXPECT_GE(r.arc.x(k)[0], 0.0);
  test_support::expect_arc_invariants(r, ball);
}

// --- spurious re-detection after a jump ----------------------------------

// A ball whose impact keeps the height: after the jump h is about −1e-16,
// a hair below the guard, and a naive restart reports the same guard again
// about 1e-14 later.
struct BallKeepingHeight : BouncingBall {
  Vec<2> jump(const Vec<2>& x) const { return {x[0], -restitution * x[1]}; }
};

TEST(CvodePitfalls, NoSpuriousRedetectionAfterJump) {
  const BallKeepingHeight ball;
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 100.0, .j = 8}, {.rtol = 1e-10, .atol = 1e-12});
  ASSERT_EQ(r.arc.jump_count(), 8) << r.message;
  const double t1 = std::sqrt(2.0 / ball.gravity), v1 = ball.gravity * t1;
  double expected = t1;
  const auto times = r.arc.jump_times();
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(times[k], expected, 1e-8) << "impact " << k + 1;
    expected += 2.0 * std::pow(ball.restitution, k + 1) * v1 / ball.gravity;
  }
  test_support::expect_arc_invariants(r, ball);
}

// --- a guard identically zero --------------------------------------------

// p' = 1, q' = 0 with q ≡ 0; C = {q = 0} (two atoms, both identically zero
// along the flow), D = {p ≥ 1}, G(p, q) = (0, q). Jumps at t = 1, 2, 3.
struct ClockOnThinSet {
  static constexpr int dim = 2;
  Vec<2> flow(const Vec<2>&) const { return {1.0, 0.0}; }
  Vec<2> jump(const Vec<2>& x) const { return {0.0, x[1]}; }
  StateSet flow_set() const { return equal_to(1, 0.0); }
  StateSet jump_set() const { return at_least(0, 1.0); }
};

TEST(CvodePitfalls, GuardIdenticallyZeroIsNeitherAnErrorNorAnEvent) {
  const ClockOnThinSet m;
  const auto r = simulate(m, Vec<2>{0.0, 0.0}, Horizon{.t = 10.0, .j = 3}, {.rtol = 1e-10, .atol = 1e-12});
  EXPECT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(times[k], k + 1.0, 1e-9);
  for (const auto& e : r.events) EXPECT_EQ(r.guard_names[e.guard], "D: x1 >= 1");
  test_support::expect_arc_invariants(r, m);
}

// --- two crossings inside one step ----------------------------------------

// x' = 1 from 0; D = {−(x − 2)(x − 2.1) ≥ 0} = [2, 2.1], one atom that is
// negative at both ends of a step over the band. G(x) = x + 10.
struct BandCrossing {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>& x) const { return Vec<1>::Constant(x[0] + 10.0); }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const {
    return StateSet::atom("band", [](const Vec<1>& x) { return -(x[0] - 2.0) * (x[0] - 2.1); });
  }
};

TEST(CvodePitfalls, DoubleCrossingInsideOneStepIsFoundWithoutInteriorSampling) {
  // CVODE sees only sign changes between step ends, and its steps on this
  // linear flow are longer than the band near x = 2 (with or without a max
  // step of 1): the engine's grazing check finds the entry from the atom's
  // rate at the step's ends (rising, then falling: a maximum in between).
  // Odeint's steps step over the band too; the same check finds it there.
  for (double max_step : std::array<double, 2>{INFINITY, 1.0}) {
    for (bool odeint : {false, true}) {
      const Horizon h{.t = 20.0, .j = 1};
      const SimulationOptions o{.max_step = max_step};
      const auto r =
          odeint ? simulate_odeint(BandCrossing{}, Vec<1>{0.0}, h, o) : simulate(BandCrossing{}, Vec<1>{0.0}, h, o);
      const char* back_end = odeint ? " odeint" : " cvode";
      ASSERT_EQ(r.arc.jump_count(), 1) << "max_step " << max_step << back_end << ": " << r.message;
      EXPECT_NEAR(r.arc.jump_times()[0], 2.0, 1e-9);  // x = t exactly; the root is bracketed to ~1e-14
      // CVODE's steps always step over the band here; Odeint's with max_step
      // 1 may end inside it, and then the change is seen at that step end.
      if (!odeint) EXPECT_EQ(r.stats.grazing_events, 1) << "max_step " << max_step << ": not the grazing check";
      test_support::expect_arc_invariants(r, BandCrossing{});
    }
  }
}

TEST(CvodePitfalls, DoubleCrossingInsideOneStepIsFoundWithInteriorSampling) {
  // max_step 1 and 19 interior samples: consecutive checks are at most 0.05
  // apart, below the band width 0.1, so the entry at x = 2 (t = 2) is found.
  const auto r =
      simulate(BandCrossing{}, Vec<1>{0.0}, Horizon{.t = 20.0, .j = 1}, {.max_step = 1.0, .interior_samples = 19});
  ASSERT_EQ(r.arc.jump_count(), 1) << r.message;
  // 1e-9: x = t exactly along the flow; the root is bracketed to ~1e-14.
  EXPECT_NEAR(r.arc.jump_times()[0], 2.0, 1e-9);
  test_support::expect_arc_invariants(r, BandCrossing{});
}

// --- tiny guard values -----------------------------------------------------

// D = {1e-200 (x − 1) ≥ 0}: CVODE 6.4.1 tests glo·ghi < 0, which underflows
// to −0 for values this small, so its rootfinding misses these crossings.
// The engine also compares each atom with its threshold (g ≥ 0, no
// product) at every step end and brackets a change CVODE did not report,
// so every crossing is located.
struct TinyGuard {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>&) const { return Vec<1>::Zero(); }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const {
    return StateSet::atom("tiny", [](const Vec<1>& x) { return 1e-200 * (x[0] - 1.0); });
  }
};

TEST(CvodePitfalls, TinyGuardValuesAreLocated) {
  // The default tolerances scale with each atom's terms, so guards of size
  // 1e-200 need no setting (an absolute 1e-9 would contain every x).
  const auto r = simulate(TinyGuard{}, Vec<1>{0.0}, Horizon{.t = 10.0, .j = 4}, {.rtol = 1e-10, .atol = 1e-12});
  ASSERT_EQ(r.arc.jump_count(), 4) << r.message;
  const auto times = r.arc.jump_times();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(times[k], k + 1.0, 1e-9);
  // Each crossing located by the engine: four jumps plus the fifth crossing,
  // at which the jump due at J = 4 ends the solution; CVODE reported none.
  EXPECT_EQ(r.stats.located_events, 5);
  EXPECT_EQ(r.stats.bracketed_events, 5);
  EXPECT_EQ(r.stats.integrator_roots, 0);
  test_support::expect_arc_invariants(r, TinyGuard{}, Priority::jump, 0.0);
}

// --- the 500-step default ---------------------------------------------------

struct Oscillator {  // x'' = −x, no jumps: x(t) = cos t from (1, 0)
  static constexpr int dim = 2;
  Vec<2> flow(const Vec<2>& x) const { return {x[1], -x[0]}; }
  Vec<2> jump(const Vec<2>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

TEST(CvodePitfalls, MoreThan500StepsInOneSegmentIsNotAFailure) {
  const auto r =
      simulate(Oscillator{}, Vec<2>{1.0, 0.0}, Horizon{.t = 2.0}, {.rtol = 1e-10, .atol = 1e-12, .max_step = 1e-3});
  EXPECT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  EXPECT_GT(r.stats.steps, 1900);
  // 1e-8: rtol 1e-10 over 2000 steps of a non-dissipative flow.
  EXPECT_NEAR(r.arc.state(r.arc.size() - 1)[0], std::cos(2.0), 1e-8);
  test_support::expect_arc_invariants(r, Oscillator{});
}

TEST(CvodePitfalls, StepLimitPerSegmentIsReportedWithTheFlagName) {
  const auto r =
      simulate(Oscillator{}, Vec<2>{1.0, 0.0}, Horizon{.t = 2.0}, {.max_step = 1e-3, .max_internal_steps = 100});
  EXPECT_EQ(r.cause, TerminationCause::solver_failure);
  EXPECT_NE(r.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.message;
  EXPECT_LT(r.arc.end_time().t, 0.2);
  test_support::expect_arc_invariants(r, Oscillator{});
}

}  // namespace
}  // namespace hybrid
