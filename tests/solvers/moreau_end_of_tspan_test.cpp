// The end of a Moreau run (moreau_loop.hpp, moreau_steps): it ends at the
// end of TSPAN exactly, with N = ⌈(T − t0)/h⌉ steps whose last one is
// shortened when h does not divide the span, and a step count that does not
// fit the counter (long) is refused with the numbers. Before: ⌈span/h⌉
// full steps, so --dt 0.3 on [0, 1] ended at t = 1.2 and --dt 100 on
// [0, 10] at t = 100, both labelled t_reached; a count beyond 2^63 wrapped
// to one step.
//
// Expected values: the closed form of x' ∈ −Sign(x) (from x0 = 5 the
// solution is 5 − t while positive, and the implicit relay step is exact on
// it: x₊ = x − h for x > h, docs/numerics.md), and the step-count formula.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "hybrid/errors.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybrid {
namespace {

// x' ∈ −Sign(x): B = c = 1, F = 1, f = 0, A = 0 (prox and theta coincide).
struct SignInclusion {
  static constexpr int dim = 1;
  Vec<1> smooth_flow(const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> relay_input() const { return Vec<1>::Ones(); }
  Vec<1> relay_output() const { return Vec<1>::Ones(); }
  double relay_bound() const { return 1.0; }
  Eigen::Matrix<double, 1, 1> linear_part() const { return Eigen::Matrix<double, 1, 1>::Zero(); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

MoreauResult sign_run(double t0, double t1, double h, MoreauVariant variant = MoreauVariant::prox) {
  return simulate_moreau(SignInclusion{}, Vec<1>{5.0}, Horizon{.t0 = t0, .t = t1}, {.h = h, .variant = variant});
}

TEST(MoreauEndOfTspan, AStepThatDoesNotDivideTheSpanEndsAtTheSpansEnd) {
  for (MoreauVariant variant : {MoreauVariant::prox, MoreauVariant::theta}) {
    const auto r = sign_run(0.0, 1.0, 0.3, variant);
    const auto& arc = r.simulation.arc;
    EXPECT_EQ(r.simulation.cause, TerminationCause::t_reached);
    // Exact equality in double: the last sample's time is T itself.
    EXPECT_EQ(arc.end_time().t, 1.0);
    EXPECT_EQ(r.simulation.stats.steps, 4);  // ⌈1 / 0.3⌉ = 4: three of 0.3, one of 0.1
    ASSERT_EQ(arc.size(), 5u);
    EXPECT_EQ(arc.t(3), 3 * 0.3);  // the full steps keep t_k = t0 + k h
    // 5 − t at t = 1 (a last step of 0.3 would give 3.8): four subtractions,
    // each rounded once, so a few ulps of 5.
    EXPECT_NEAR(arc.x(4)[0], 4.0, 4 * 5.0 * std::numeric_limits<double>::epsilon());
  }
}

TEST(MoreauEndOfTspan, AStepLongerThanTheSpanIsShortenedToIt) {
  const auto r = sign_run(0.0, 10.0, 100.0);
  EXPECT_EQ(r.simulation.cause, TerminationCause::t_reached);
  EXPECT_EQ(r.simulation.arc.end_time().t, 10.0);
  EXPECT_EQ(r.simulation.stats.steps, 1);
  // One implicit step of 10 from 5: the relay sticks at 0 (|5| ≤ h F).
  EXPECT_EQ(r.simulation.arc.x(1)[0], 0.0);
}

TEST(MoreauEndOfTspan, AQuotientWithinRoundingOfAnIntegerTakesFullSteps) {
  // 0.3 / 0.1 = 2.9999999999999996 in double: three steps of 0.1, not a
  // fourth of 4e-17; the run still ends at 0.3 itself (t0 + 3 h would be
  // 0.30000000000000004).
  const auto r = sign_run(0.0, 0.3, 0.1);
  EXPECT_EQ(r.simulation.stats.steps, 3);
  EXPECT_EQ(r.simulation.arc.end_time().t, 0.3);
  EXPECT_NEAR(r.simulation.arc.x(3)[0], 4.7, 3 * 5.0 * std::numeric_limits<double>::epsilon());
}

TEST(MoreauEndOfTspan, AShiftedSpanEndsAtItsEnd) {
  const auto r = sign_run(2.5, 3.6, 0.25);  // ⌈1.1 / 0.25⌉ = 5 steps, the last of 0.1
  EXPECT_EQ(r.simulation.stats.steps, 5);
  EXPECT_EQ(r.simulation.arc.end_time().t, 3.6);
  // 5 − 1.1, to the rounding of five steps (and of the last step's length
  // 3.6 − (2.5 + 4 · 0.25), exact here).
  EXPECT_NEAR(r.simulation.arc.x(5)[0], 3.9, 5 * 5.0 * std::numeric_limits<double>::epsilon());
}

TEST(MoreauEndOfTspan, Algorithm1TakesTheShortenedStepLikeTheProxStep) {
  // Algorithm 1's fixed point converges to the prox step (docs/paper_notes.md),
  // the shortened last step included: with tolerance 1e-14 per step, 334
  // steps stay within 1e-11 of each other.
  const models::PidLoop loop;
  const Horizon h{.t = 1.0};
  const auto a = simulate_moreau(loop, Vec<3>{2.0, 0.0, 0.0}, h,
                                 {.h = 0.003, .variant = MoreauVariant::algorithm1, .fixed_point_tolerance = 1e-14});
  const auto p = simulate_moreau(loop, Vec<3>{2.0, 0.0, 0.0}, h, {.h = 0.003, .variant = MoreauVariant::prox});
  EXPECT_EQ(a.simulation.stats.steps, 334);  // ⌈1 / 0.003⌉
  EXPECT_EQ(a.simulation.arc.end_time().t, 1.0);
  EXPECT_EQ(p.simulation.arc.end_time().t, 1.0);
  const std::size_t last = a.simulation.arc.size() - 1;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.simulation.arc.x(last)[i], p.simulation.arc.x(last)[i], 1e-11) << "component " << i;
  }
}

TEST(MoreauEndOfTspan, AStepCountBeyondTheCounterIsRefusedWithTheNumbers) {
  // (1e10 − 0)/1e-300 overflows to ∞; 1e19 steps exceed 2^63 − 1 ≈ 9.22e18.
  for (const double h : {1e-300, 1e-9}) {
    try {
      sign_run(0.0, 1e10, h);
      ADD_FAILURE() << "h = " << h << ": no InvalidArgument";
    } catch (const InvalidArgument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("tspan [0, 1e+10] with h = "), std::string::npos) << m;
      EXPECT_NE(m.find("more than the step counter holds (9223372036854775807)"), std::string::npos) << m;
    }
  }
}

TEST(MoreauEndOfTspan, ALargeCountThatFitsRuns) {
  // 2^62 steps fit: the run starts (and is cancelled by its progress
  // callback after the first 4096 steps, moreau_loop.hpp's kProgressEvery).
  MoreauOptions o{.h = 1.0, .sample_every = 1L << 40};  // (few samples: the arc reserves for steps / sample_every)
  o.progress = [](const SimulationProgress&) { return false; };
  const auto r = simulate_moreau(SignInclusion{}, Vec<1>{5.0}, Horizon{.t = std::ldexp(1.0, 62)}, o);
  EXPECT_EQ(r.simulation.cause, TerminationCause::cancelled) << r.simulation.message;
  EXPECT_EQ(r.simulation.stats.steps, 4096);
}

}  // namespace
}  // namespace hybrid
