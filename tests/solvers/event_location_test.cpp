// Event location with default options (issue 14): CVODE's rootfinding
// locates the sign changes of the atoms, and the engine's grazing check
// finds what step ends cannot show (a guard entered and left inside one
// step; the two-crossing case is in cvode_pitfalls_test.cpp). Expected
// event times are closed forms.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

// x'' = −1 thrown up from (0, v0) under a ceiling at 1: D = {x ≥ 1 ∧ v ≥ 0}
// (moving up at the ceiling), G: v ↦ −v. With v0² / 2 = 1 + δ the apex is
// δ above the ceiling and the ball is inside D for 2 √(2δ) only: CVODE's
// steps on this quadratic flow are far longer, so both step ends lie
// below the ceiling.
struct ThrownAtCeiling {
  static constexpr int dim = 2;
  static constexpr std::array<std::string_view, dim> components{"height", "velocity"};
  Vec<2> flow(const Vec<2>& x) const { return {x[1], -1.0}; }
  Vec<2> jump(const Vec<2>& x) const { return {x[0], -x[1]}; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return at_least<dim>(0, 1.0) && at_least<dim>(1, 0.0); }
};

// Closed form: x(t) = v0 t − t²/2 = 1 first at t = v0 − √(v0² − 2).
double ceiling_time(double v0) { return v0 - std::sqrt(v0 * v0 - 2.0); }

class CeilingGrazing : public ::testing::TestWithParam<double> {};

TEST_P(CeilingGrazing, CvodeFindsTheApexJustInsideDWithDefaultOptions) {
  const double delta = GetParam();
  const double v0 = std::sqrt(2.0 * (1.0 + delta));
  const auto r = simulate(ThrownAtCeiling{}, Vec<2>{0.0, v0}, Horizon{.t = 2.0 * v0, .j = 5});
  ASSERT_EQ(r.arc.jump_count(), 1) << "apex " << delta << " above the ceiling: " << r.message;
  // The time error is the height error over the speed at the crossing,
  // √(2δ): CVODE keeps the local height error near rtol·|x| + atol ≈ 1e-8
  // (a few steps: global ≲ 10× that), so 1e-7 / √(2δ).
  const double speed = std::sqrt(2.0 * delta);
  EXPECT_NEAR(r.arc.jump_times()[0], ceiling_time(v0), 1e-7 / speed);
  EXPECT_EQ(r.stats.grazing_events, 1);
  test_support::expect_arc_invariants(r, ThrownAtCeiling{});
}

TEST_P(CeilingGrazing, OdeintFindsItToo) {
  const double delta = GetParam();
  const double v0 = std::sqrt(2.0 * (1.0 + delta));
  const auto r = simulate_odeint(ThrownAtCeiling{}, Vec<2>{0.0, v0}, Horizon{.t = 2.0 * v0, .j = 5});
  ASSERT_EQ(r.arc.jump_count(), 1) << "apex " << delta << " above the ceiling: " << r.message;
  // Dopri5 and its dense output are exact for a quadratic up to rounding:
  // the time is resolved to the locator's 1e-14, over the speed √(2δ).
  EXPECT_NEAR(r.arc.jump_times()[0], ceiling_time(v0), 1e-12 / std::sqrt(2.0 * delta));
  test_support::expect_arc_invariants(r, ThrownAtCeiling{});
}

// 1 %, 0.1 % and 0.01 % of the apex height above the ceiling.
INSTANTIATE_TEST_SUITE_P(ApexAboveTheCeiling, CeilingGrazing, ::testing::Values(1e-2, 1e-3, 1e-4));

TEST(CeilingGrazing, AnApexJustBelowTheCeilingIsNoEvent) {
  // The negative control: 0.01 % below, the ball never reaches D.
  const double v0 = std::sqrt(2.0 * (1.0 - 1e-4));
  for (bool odeint : {false, true}) {
    const Horizon h{.t = 2.0 * v0, .j = 5};
    const auto r = odeint ? simulate_odeint(ThrownAtCeiling{}, Vec<2>{0.0, v0}, h)
                          : simulate(ThrownAtCeiling{}, Vec<2>{0.0, v0}, h);
    EXPECT_EQ(r.arc.jump_count(), 0) << (odeint ? "odeint" : "cvode");
    EXPECT_EQ(r.cause, TerminationCause::t_reached);
  }
}

// x' = p'(τ) = −3(τ − 0.3)(τ − 0.7), τ' = 1: x(τ) = p(τ) + x0 with
// p(τ) = −τ³ + 1.5τ² − 0.63τ, a minimum at τ = 0.3 and a maximum at 0.7 (the
// rate is negative before, between the extrema positive, negative after).
// From τ = 0.25 with the maximum δ above D = {x ≥ 0}: a step over
// [0.25, 1] sees x < 0 and ẋ < 0 at both ends. G: x ↦ x − 1.
struct TwoExtrema {
  static constexpr int dim = 2;
  Vec<2> flow(const Vec<2>& x) const { return {-3.0 * (x[1] - 0.3) * (x[1] - 0.7), 1.0}; }
  Vec<2> jump(const Vec<2>& x) const { return {x[0] - 1.0, x[1]}; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return at_least<dim>(0, 0.0); }
  static double p(double tau) { return -tau * tau * tau + 1.5 * tau * tau - 0.63 * tau; }
};

TEST(TwoExtremaInOneStep, TheCrossingBeforeTheMaximumIsFound) {
  const double delta = 1e-3, tau0 = 0.25;
  const double x0 = TwoExtrema::p(tau0) - TwoExtrema::p(0.7) + delta;
  // Closed form: the root of p(τ) − p(0.7) + δ in (0.3, 0.7), by bisection
  // of the polynomial (monotone there).
  double lo = 0.3, hi = 0.7;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (TwoExtrema::p(mid) - TwoExtrema::p(0.7) + delta < 0.0 ? lo : hi) = mid;
  }
  for (bool odeint : {false, true}) {
    const Horizon h{.t = 2.0, .j = 1};
    const auto r =
        odeint ? simulate_odeint(TwoExtrema{}, Vec<2>{x0, tau0}, h) : simulate(TwoExtrema{}, Vec<2>{x0, tau0}, h);
    ASSERT_EQ(r.arc.jump_count(), 1) << (odeint ? "odeint: " : "cvode: ") << r.message;
    // x is a cubic in t, integrated to rtol 1e-8 (Dopri5 exactly); the
    // crossing's slope is p'(t*) ≈ 0.07: 1e-6.
    EXPECT_NEAR(r.arc.jump_times()[0] + tau0, hi, 1e-6) << (odeint ? "odeint" : "cvode");
  }
}

TEST(CvodeRootfinding, LocatesEveryCrossingOfTheBouncingBall) {
  // Dropped from rest at 1 m with restitution 0.8, J = 5: the sixth impact
  // ends the run (j_reached). The root functions are the sets' margins, C's
  // h and D's min(−h, −v): CVODE reports each impact once (both cross 0
  // there, in one root return) and no apex (D's margin stays −h < 0 when v
  // turns negative; the engine sees v ≤ 0 change at the step's end and
  // drops it, since it cannot matter with h > 0, without bracketing it).
  // So 6 roots, none bracketed by the engine.
  const models::BouncingBall ball{.restitution = 0.8};
  const auto r = simulate(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 100.0, .j = 5});
  ASSERT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  EXPECT_EQ(r.stats.integrator_roots, 6);
  EXPECT_EQ(r.stats.bracketed_events, 0);
  EXPECT_GT(r.stats.guard_evaluations, 0);
  // Impact k at t_k = t1 (1 + 2 Σ_{i<k} e^i), t1 = √(2/g): to 1e-7 (CVODE
  // keeps each flight's relative error near rtol = 1e-8; five flights add).
  const double t1 = std::sqrt(2.0 / ball.gravity);
  double expected = t1, flight = 2.0 * t1;
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), 5u);
  for (double t : times) {
    EXPECT_NEAR(t, expected, 1e-7);
    flight *= ball.restitution;
    expected += flight;
  }
}

TEST(CvodeRootfinding, OdeintReportsNoIntegratorRoots) {
  const models::BouncingBall ball{.restitution = 0.8};
  const auto r = simulate_odeint(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 100.0, .j = 5});
  EXPECT_EQ(r.stats.integrator_roots, 0);
  EXPECT_EQ(r.stats.guard_evaluations, 0);
  // Every change the engine tests was bracketed by it: at each of the six
  // impacts two atoms change (h ≥ 0 and h ≤ 0), and a long Dopri5 step
  // over an apex and the next impact brackets the apex too.
  EXPECT_GE(r.stats.bracketed_events, 12);
  EXPECT_GE(r.stats.bracketed_events, r.stats.located_events);
}

// A component that the start's probes see at rest and that moves later:
// q' = max(0, s − 1), s' = 1 from (0, 0), D = {q ≥ 0.1 ∧ s ≥ 1.5}, G sends
// q to −10. At the start q ≥ 0.1 is false, so D's s ≥ 1.5 cannot matter
// and the checkpoints skip it (guard_bank.hpp, restricted_to_margins); once
// q leaves 0 (just after s = 1) every atom is compared again, and the jump
// is at s = 1.5, where q = (s − 1)² / 2 = 0.125 ≥ 0.1 (closed form).
struct LateMover {
  static constexpr int dim = 2;
  static constexpr std::array<std::string_view, dim> components{"q", "s"};
  Vec<2> flow(const Vec<2>& x) const { return {std::max(0.0, x[1] - 1.0), 1.0}; }
  Vec<2> jump(const Vec<2>& x) const { return {-10.0, x[1]}; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return at_least<dim>(0, 0.1) && at_least<dim>(1, 1.5); }
};

TEST(StillComponents, OneThatMovesLaterStillHasItsEventsFound) {
  const auto r = simulate(LateMover{}, Vec<2>{0.0, 0.0}, Horizon{.t = 3.0, .j = 5});
  ASSERT_EQ(r.arc.jump_count(), 1) << r.message;
  // s = t is integrated exactly (s' = 1) and the crossing of s ≥ 1.5 is
  // bracketed on the dense output to the locator's resolution (about 1e-14
  // here): 1e-10 leaves room for the step at which q is seen to move.
  EXPECT_NEAR(r.arc.jump_times()[0], 1.5, 1e-10);
  test_support::expect_arc_invariants(r, LateMover{});
}

}  // namespace
}  // namespace hybrid
