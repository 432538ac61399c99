// The Boost.Odeint back end (solvers/odeint_integrator.hpp) against the
// independent CVODE back end and against closed forms. Odeint locates no
// events itself, so every jump time here is the engine's bracketing on the
// Dopri5 dense output.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;
using models::QuadraticBlowup;

// Both solvers integrate to rtol 1e-10 / atol 1e-12, i.e. ~1e-10 relative
// per unit of flow; a jump time inherits that error divided by the guard's
// transversal speed, accumulated over ≤ 10 jumps (the next flight starts from
// the last jump's error), while the engine's bracketing adds only ~100 ulp ≈
// 1e-14. Measured: 2.3e-10 on the ball (vs CVODE BDF) and 1.6e-9 on the
// moving guard (vs CVODE Adams), so 1e-8 holds with margin and is still far
// too tight to hide a misplaced crossing (a linear instead of the Dopri5
// dense output shifts them by 1e-3 to 1).
constexpr double kAgreement = 1e-8;
const SimulationOptions kTight{.rtol = 1e-10, .atol = 1e-12};

// max |Δ| of two equally long lists of jump times, recorded as a test
// property (visible with --gtest_output=xml).
double max_time_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << m;
  ::testing::Test::RecordProperty("max_jump_time_difference", os.str());
  return m;
}

TEST(OdeintAgreement, BouncingBallMatchesCvodeAndClosedForm) {
  const BouncingBall ball;
  const Vec<2> x0{1.0, 0.0};
  const Horizon h{.t = 100.0, .j = 10};
  const auto cvode = simulate(ball, x0, h, kTight);
  const auto od = simulate_odeint(ball, x0, h, kTight);
  ASSERT_EQ(cvode.arc.jump_count(), 10) << cvode.message;
  ASSERT_EQ(od.arc.jump_count(), cvode.arc.jump_count()) << od.message;
  EXPECT_EQ(od.cause, TerminationCause::j_reached) << od.message;
  const auto tc = cvode.arc.jump_times(), to = od.arc.jump_times();
  EXPECT_LE(max_time_difference(tc, to), kAgreement);
  // Closed form (models/bouncing_ball.hpp): t₁ = √(2/γ), v₁ = γ t₁, flight k
  // after impact k lasts 2 λᵏ v₁ / γ.
  const double t1 = std::sqrt(2.0 / ball.gravity), v1 = ball.gravity * t1;
  double expected = t1;
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(to[k], expected, kAgreement) << "impact " << k + 1;
    expected += 2.0 * std::pow(ball.restitution, k + 1) * v1 / ball.gravity;
  }
  // Dopri5 costs 6 evaluations per try (FSAL), rejections and restarts more.
  EXPECT_GT(od.stats.steps, 0);
  EXPECT_GE(od.stats.rhs_evaluations, 6 * od.stats.steps);
  test_support::expect_arc_invariants(cvode, ball);
  test_support::expect_arc_invariants(od, ball);
}

// A two-mode automaton whose guard moves with time, so the crossing times
// have no closed form: s = (x, q, t), t a clock,
//   x' = q (1 + 0.5 cos t),  q' = 0,  t' = 1,
//   C = {q (x − 0.2 sin t) ≤ 1},  D = {q (x − 0.2 sin t) ≥ 1},  G = (x, −q, t).
// Along the flow d = q (x − 0.2 sin t) has d' = 1 + 0.5 cos t − 0.2 q cos t
// ≥ 0.3 > 0, so every flight takes d from −1 to 1 transversally (about two
// time units): roughly ten jumps on [0, 20]. D is entered exactly when C is
// left, so jump priority is the consistent rule.
struct MovingGuardSwitch {
  static constexpr int dim = 3;
  enum Component { x, q, clock };
  static constexpr std::array<std::string_view, dim> components{"x", "q", "t"};

  static double distance(const Vec<3>& s) { return s[q] * (s[x] - 0.2 * std::sin(s[clock])); }
  Vec<3> flow(const Vec<3>& s) const { return {s[q] * (1.0 + 0.5 * std::cos(s[clock])), 0.0, 1.0}; }
  Vec<3> jump(const Vec<3>& s) const { return {s[x], -s[q], s[clock]}; }
  StateSet flow_set() const {
    return StateSet::atom("q (x - 0.2 sin t) <= 1", [](const Vec<3>& s) { return 1.0 - distance(s); });
  }
  StateSet jump_set() const {
    return StateSet::atom("q (x - 0.2 sin t) >= 1", [](const Vec<3>& s) { return distance(s) - 1.0; });
  }
};

TEST(OdeintAgreement, MovingGuardSwitchMatchesCvode) {
  // The reference is CVODE with Adams, the non-stiff method, and its own
  // rootfinding. Checked once against the quasi-closed form (x integrates to
  // x_j + q((t − t_j) + 0.5 (sin t − sin t_j)); each crossing is a scalar root,
  // solved in long double): Adams is off by ≤ 1.7e-9 and Odeint by ≤ 2.4e-9,
  // but BDF (the default) by 1.2e-8 at this tolerance, so BDF would fail
  // the bound through its own error, not Odeint's.
  const MovingGuardSwitch m;
  const Vec<3> x0{0.0, 1.0, 0.0};
  const Horizon h{.t = 20.0};
  SimulationOptions adams = kTight;
  adams.method = FlowMethod::adams;
  const auto cvode = simulate(m, x0, h, adams);
  const auto od = simulate_odeint(m, x0, h, kTight);
  EXPECT_EQ(cvode.cause, TerminationCause::t_reached) << cvode.message;
  EXPECT_EQ(od.cause, TerminationCause::t_reached) << od.message;
  ASSERT_GT(cvode.arc.jump_count(), 5);
  ASSERT_EQ(od.arc.jump_count(), cvode.arc.jump_count());
  EXPECT_LE(max_time_difference(cvode.arc.jump_times(), od.arc.jump_times()), kAgreement);
  test_support::expect_arc_invariants(cvode, m);
  test_support::expect_arc_invariants(od, m);
}

TEST(OdeintAgreement, MaxStepIsHonored) {
  // The fall is quadratic in t, which Dopri5 integrates exactly: its error
  // estimate is rounding, so without the limit each step is 4.5 times the
  // last (odeint's growth cap). The first impact is at √(2/γ) ≈ 0.45, past
  // the horizon.
  const BouncingBall ball;
  const auto r = simulate_odeint(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 0.4}, {.max_step = 0.01});
  EXPECT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  EXPECT_EQ(r.arc.jump_count(), 0);
  EXPECT_EQ(r.arc.end_time().t, 0.4);  // the back end reports t_stop exactly
  EXPECT_GE(r.arc.size(), 41u);
  for (std::size_t k = 0; k + 1 < r.arc.size(); ++k) {
    EXPECT_LE(r.arc.t(k + 1) - r.arc.t(k), 0.01 + 1e-15) << "samples " << k << ", " << k + 1;
  }
  test_support::expect_arc_invariants(r, ball);
}

TEST(OdeintAgreement, TooManyStepsInOneSegmentIsASolverFailure) {
  // The first flight lasts ≈ 0.45, i.e. ≈ 450 steps of 1e-3: far over 10.
  const BouncingBall ball;
  const auto r =
      simulate_odeint(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0}, {.max_step = 1e-3, .max_internal_steps = 10});
  EXPECT_EQ(r.cause, TerminationCause::solver_failure) << r.message;
  EXPECT_NE(r.message.find("ODEINT_TOO_MUCH_WORK"), std::string::npos) << r.message;
  EXPECT_LE(r.arc.end_time().t, 10 * 1e-3 + 1e-15);
  test_support::expect_arc_invariants(r, ball);
}

TEST(OdeintAgreement, QuadraticBlowupEndsBeforeEscapeTime) {
  // x(t) = 1 / (1 − t) escapes at t = 1 (analysis). Dopri5's steps shrink
  // like 1/x until they fall below the time resolution (ODEINT_STEP_TOO_SMALL)
  // or |x| passes max_state_magnitude. A numerical solution escapes at 1 plus
  // its accumulated integration error (≈ steps × rtol, from the steps where
  // x = O(1)), of either sign: measured 1 + 5.7e-10 at the default rtol 1e-8,
  // 1 − 1.8e-11 at 1e-10. So "before the escape" holds up to that error:
  // 1e-8 here, while flowing on towards T = 2 would fail by O(1).
  const QuadraticBlowup m;
  const auto r = simulate_odeint(m, Vec<1>{1.0}, Horizon{.t = 2.0});
  ASSERT_TRUE(r.cause == TerminationCause::state_not_finite || r.cause == TerminationCause::solver_failure)
      << to_string(r.cause) << ": " << r.message;
  EXPECT_LT(r.arc.end_time().t, 1.0 + 1e-8);
  EXPECT_GT(r.arc.end_time().t, 0.99);
  if (r.cause == TerminationCause::solver_failure) {
    EXPECT_NE(r.message.find("blow-up"), std::string::npos) << r.message;
  }
  for (std::size_t k = 0; k < r.arc.size(); ++k) EXPECT_TRUE(std::isfinite(r.arc.x(k)[0])) << "sample " << k;
  test_support::expect_arc_invariants(r, m);
}

// x' = 1 from 0; D = {−(x − 2)(x − 2.1) ≥ 0} = [2, 2.1], one atom negative at
// both ends of a step over the band; G(x) = x + 10. (BandCrossing of
// cvode_pitfalls_test.cpp.)
struct ThinBand {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>& x) const { return Vec<1>::Constant(x[0] + 10.0); }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const {
    return StateSet::atom("band", [](const Vec<1>& x) { return -(x[0] - 2.0) * (x[0] - 2.1); });
  }
};

TEST(OdeintAgreement, InteriorSamplingFindsTheBandOnTheDenseOutput) {
  // x' = 1 has zero error estimate, so Dopri5 runs at max_step = 1 within a
  // few steps; 19 interior samples put checks ≤ 0.05 apart, below the band
  // width 0.1. Expected entry t = 2 by analysis (x = t); bracketing ~1e-14.
  const auto r =
      simulate_odeint(ThinBand{}, Vec<1>{0.0}, Horizon{.t = 20.0, .j = 1}, {.max_step = 1.0, .interior_samples = 19});
  ASSERT_EQ(r.arc.jump_count(), 1) << r.message;
  EXPECT_NEAR(r.arc.jump_times()[0], 2.0, 1e-9);
  test_support::expect_arc_invariants(r, ThinBand{});
}

}  // namespace
}  // namespace hybrid
