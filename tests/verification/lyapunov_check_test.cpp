// The certificate checks themselves (lyapunov_check.hpp, state_samplers.hpp)
// on tiny systems whose answers are known in closed form, and the bouncing
// ball's energy as the analytic sanity check. Every check is seen to pass
// where the condition holds and to fail, with the expected counterexample,
// where it does not.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <iostream>
#include <random>

#include "hybrid/model_error.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate_with.hpp"
#include "hybrid/verification/counterexample_refinement.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/state_samplers.hpp"

namespace hybrid {
namespace {

using namespace verification;

// x' = −x on C = ℝ, x⁺ = k x on D = {x ≥ 0} (k = jump_gain).
struct Decay {
  static constexpr int dim = 1;
  double jump_gain = 0.5;
  Vec<1> flow(const Vec<1>& x) const { return -x; }
  Vec<1> jump(const Vec<1>& x) const { return jump_gain * x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return at_least(0, 0.0); }
};

// x' = 1 (a drift through 0), for the Clarke derivative of |x|.
struct Drift {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>{1.0}; }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

// G(x) = {x/2, 2x}: set-valued, one successor increases x².
struct TwoSuccessors {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>& x) const { return -x; }
  std::vector<Vec<1>> jump(const Vec<1>& x) const { return {0.5 * x, 2.0 * x}; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return everywhere(); }
};

// The relay inclusion x' ∈ drift − Sign(x) (B = c = 1, F = 1).
struct Relay {
  static constexpr int dim = 1;
  double drift = 0.0;
  Vec<1> smooth_flow(const Vec<1>&) const { return Vec<1>{drift}; }
  Vec<1> relay_input() const { return Vec<1>{1.0}; }
  Vec<1> relay_output() const { return Vec<1>{1.0}; }
  double relay_bound() const { return 1.0; }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

Certificate square(GradientFunction gradient = [](std::span<const double> x, std::span<double> g) {
  g[0] = 2 * x[0];
}) {
  return {.name = "x^2", .V = [](std::span<const double> x) { return x[0] * x[0]; }, .gradient = std::move(gradient)};
}

StateSamples line(double lo, double hi, long count = 100000, std::uint64_t seed = 7) {
  return sample_in_set(everywhere(), {{lo}, {hi}}, {.count = count, .seed = seed});
}

StateFunction times_square(double k) {
  return [k](std::span<const double> x) { return k * x[0] * x[0]; };
}

// --- samplers ---------------------------------------------------------------

TEST(LyapunovSamplers, UniformIsTheTop53BitsOfMt19937_64) {
  Random r(42);
  std::mt19937_64 e(42);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform();
    EXPECT_EQ(u, static_cast<double>(e() >> 11) * 0x1.0p-53);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(LyapunovSamplers, SameSeedSameSamplesOtherSeedOthers) {
  const Box box{{-1, -1}, {1, 1}};
  const StateSet disc = StateSet::atom("1 - |x|^2 >= 0", [](const double* x) { return 1 - x[0] * x[0] - x[1] * x[1]; });
  const auto a = sample_in_set(disc, box, {.count = 1000, .seed = 3});
  const auto b = sample_in_set(disc, box, {.count = 1000, .seed = 3});
  const auto c = sample_in_set(disc, box, {.count = 1000, .seed = 4});
  EXPECT_EQ(a.x, b.x);
  EXPECT_NE(a.x, c.x);
  ASSERT_EQ(a.size(), 1000u);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LE(a[k][0] * a[k][0] + a[k][1] * a[k][1], 1.0);
  // Acceptance ≈ π/4 (a 1000-sample estimate: ±5 standard deviations ≈ ±0.07).
  EXPECT_NEAR(static_cast<double>(a.size()) / static_cast<double>(a.attempts), M_PI / 4, 0.07);
}

TEST(LyapunovSamplers, AThinSetNeedsAProjectorAndGetsItsEqualitiesExactly) {
  // {v = 0, q ∈ {−1, 1}} in (s, v, q): never hit by uniform samples.
  const StateSet thin = equal_to(1, 0.0) && (equal_to(2, 1.0) || equal_to(2, -1.0));
  const Box box{{-1, -1, -1}, {1, 1, 1}};
  try {
    sample_in_set(thin, box, {.count = 10, .max_attempts = 10000});
    FAIL() << "a thin set without a projector must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("acceptance rate 0"), std::string::npos) << e.what();
  }
  const auto s = sample_in_set(thin, box, {.count = 10000}, all_of({fix(1, 0.0), choose(2, {-1.0, 1.0})}));
  ASSERT_EQ(s.size(), 10000u);
  EXPECT_EQ(s.attempts, 10000);  // every projected candidate is in the set
  long plus = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(s[k][1], 0.0);
    EXPECT_TRUE(s[k][2] == 1.0 || s[k][2] == -1.0);
    plus += s[k][2] == 1.0;
  }
  EXPECT_NEAR(plus / 10000.0, 0.5, 0.03);  // ±6 standard deviations
}

// The same thin set with the projector read from its formula: v and q get
// their equalities' values with probability ½ each (q one of ±1), so a
// candidate is accepted with probability ½ · ½ = ¼.
TEST(LyapunovSamplers, TheThinPartsOfASetAreReadFromItsFormula) {
  const StateSet thin = equal_to(1, 0.0) && (equal_to(2, 1.0) || equal_to(2, -1.0));
  const Box box{{-1, -1, -1}, {1, 1, 1}};
  const auto s = sample_in_set(thin, box, {.count = 10000}, thin_parts_of(thin, box));
  ASSERT_EQ(s.size(), 10000u);
  EXPECT_NEAR(10000.0 / static_cast<double>(s.attempts), 0.25, 0.02);  // ±6 standard deviations of the rate
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(s[k][1], 0.0);
    EXPECT_TRUE(s[k][2] == 1.0 || s[k][2] == -1.0);
  }
  // A bound at the box's edge on its own side leaves only the edge:
  // {x ≥ 1} on [0, 1] is {x = 1}; {x ≥ 0} on [0, 1] is not thin; a strict
  // (negated) bound, a fixed or a skipped component are left alone.
  const Box unit{{0, 0}, {1, 1}};
  const auto edge = sample_in_set(at_least(0, 1.0) && at_least(1, 0.0), unit, {.count = 1000},
                                  thin_parts_of(at_least(0, 1.0) && at_least(1, 0.0), unit));
  for (std::size_t k = 0; k < edge.size(); ++k) EXPECT_EQ(edge[k][0], 1.0);
  EXPECT_FALSE(thin_parts_of(at_least(1, 0.0), unit));
  EXPECT_FALSE(thin_parts_of(!at_most(0, 1.0), unit));
  EXPECT_FALSE(thin_parts_of(equal_to(0, 0.5), Box{{0.5, 0}, {0.5, 1}}));
  EXPECT_FALSE(thin_parts_of(equal_to(0, 0.5), unit, {0}));
  EXPECT_FALSE(thin_parts_of(equal_to(0, 2.0), unit));  // outside the box: nothing to sample there
}

TEST(LyapunovSamplers, TheAttemptCapIsAnError) {
  const StateSet tiny = at_least(0, 0.999);  // acceptance ≈ 5e-4 in [−1, 1]
  EXPECT_THROW(sample_in_set(tiny, {{-1}, {1}}, {.count = 100, .max_attempts = 1000}), InvalidArgument);
  const auto few =
      sample_in_set(tiny, {{-1}, {1}}, {.count = 100, .seed = 5, .max_attempts = 20000, .allow_fewer = true});
  EXPECT_GT(few.size(), 0u);
  EXPECT_LT(few.size(), 100u);
}

TEST(LyapunovSamplers, ArcSamplesAreFilteredBySet) {
  HybridArc a(1, {"x"});
  for (int k = 0; k <= 10; ++k) {
    const double x = k - 5.0;
    a.push_back(0.1 * k, 0, &x);
  }
  const std::vector<HybridArc> arcs{a};
  const auto s = samples_from_arcs(arcs, at_least(0, 0.0));
  ASSERT_EQ(s.size(), 6u);  // 0, 1, …, 5
  EXPECT_EQ(s[0][0], 0.0);
  EXPECT_EQ(s.attempts, 11);
}

// --- flow checks ------------------------------------------------------------

TEST(LyapunovCheck, DecayPassesWithRateBelowTwoAndFailsWithThree) {
  // x' = −x, V = x²: ⟨∇V, f⟩ = −2x². With W = (2 − 1e-9)x² the sum is
  // −1e-9 x² ≤ 0 (holds, tolerance 0); with W = 3x² it is x², so the worst
  // is the largest sampled x² (< 100 in [−10, 10]) at the largest |x|.
  const Decay m;
  const auto s = line(-10, 10);
  const auto ok = check_flow(erase(m), square(), s, {.rate = times_square(2 - 1e-9)});
  EXPECT_TRUE(ok.holds) << describe(ok);
  EXPECT_LE(ok.worst, 0.0);
  EXPECT_EQ(ok.samples, 100000);
  const auto bad = check_flow(erase(m), square(), s, {.rate = times_square(3)});
  EXPECT_FALSE(bad.holds) << describe(bad);
  EXPECT_GT(bad.worst, 99.0);
  EXPECT_LE(bad.worst, 100.0);
  EXPECT_NEAR(bad.worst, bad.counterexample[0] * bad.counterexample[0], 1e-12);
}

TEST(LyapunovCheck, AToleranceThatCouldHideAViolationIsRefused) {
  // The failing certificate above (W = 3x², worst ≈ 100) would "hold" with
  // an infinite tolerance and compare false with NaN everywhere; a negative
  // one would fail the exact identity. All three are bad input.
  const Decay m;
  const auto s = line(-10, 10, 10), in_d = line(0, 10, 10);
  for (const double tol : {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), -1.0}) {
    EXPECT_THROW(check_flow(erase(m), square(), s, {.tolerance = tol, .rate = times_square(3)}), InvalidArgument)
        << tol;
    EXPECT_THROW(check_jump(erase(m), square(), in_d, {.tolerance = tol}), InvalidArgument) << tol;
  }
}

TEST(LyapunovCheck, FiniteDifferencesAreUsedWhenTheGradientIsEmpty) {
  // Central differences of x² are exact up to rounding: the identity
  // ⟨∇V, f⟩ + 2x² = 0 holds to 1e-8 relative (rounding of (x ± h)² / 2h with
  // h = 1e-6 (1 + |x|) is ~1e-10 relative).
  const Decay m;
  const auto s = line(-10, 10);
  const auto r =
      check_flow(erase(m), square(nullptr), s, {.tolerance = 1e-8, .rate = times_square(2), .relative = true});
  EXPECT_TRUE(r.holds) << describe(r);
  EXPECT_GE(r.least, -1e-8);
  EXPECT_NE(r.what.find("finite differences"), std::string::npos) << r.what;
}

TEST(LyapunovCheck, AWrongGradientFails) {
  // ∇V given as x instead of 2x: ⟨x, −x⟩ + (2 − 1e-9)x² = (1 − 1e-9)x² > 0.
  const Decay m;
  const auto wrong = square([](std::span<const double> x, std::span<double> g) { g[0] = x[0]; });
  const auto r = check_flow(erase(m), wrong, line(-10, 10), {.rate = times_square(2 - 1e-9)});
  EXPECT_FALSE(r.holds) << describe(r);
  EXPECT_GT(r.worst, 98.0);
}

TEST(LyapunovCheck, GradientCheckComparesWithFiniteDifferences) {
  // 2x against central differences: agreement to rounding (~1e-10); the
  // wrong gradient x is off by |x|/(1 + |x|), up to 10/11 on [−10, 10].
  const auto s = line(-10, 10);
  const auto ok = check_gradient(square(), s, {}, 1e-8);
  EXPECT_TRUE(ok.holds) << describe(ok);
  const auto bad =
      check_gradient(square([](std::span<const double> x, std::span<double> g) { g[0] = x[0]; }), s, {}, 1e-8);
  EXPECT_FALSE(bad.holds);
  EXPECT_GT(bad.worst, 0.9);
  // A V without a gradient has nothing to check.
  EXPECT_THROW(check_gradient(square(nullptr), s, {}, 1e-8), InvalidArgument);
}

TEST(LyapunovCheck, RelaySupportFunctionOnTheSwitchingSurface) {
  // x' ∈ −Sign(x), V = x²: off 0, ⟨2x, −sign x⟩ = −2|x| < 0; at x = 0 the
  // gradient is 0 and the sup over s ∈ [−1, 1] of 0·(−s) is 0: holds with
  // tolerance 0, worst exactly 0 on the thin set {0}.
  const Relay relay;
  const auto e = erase_relay(relay);
  const auto off = check_flow(e, square(), line(-1, 1));
  EXPECT_TRUE(off.holds) << describe(off);
  EXPECT_LT(off.worst, 0.0);
  const auto zero = line(0, 0, 1000);
  const auto at0 = check_flow(e, square(), zero);
  EXPECT_TRUE(at0.holds) << describe(at0);
  EXPECT_EQ(at0.worst, 0.0);
  EXPECT_NE(at0.what.find("1000 samples on the switching surface"), std::string::npos) << at0.what;
  // V = (x − 1)² at x = 0: ∇V = −2, F(0) = −[−1, 1]; sup_s (−2)(−s) = 2 (at
  // s = 1): the support function, not s = 0 (0) or the inf (−2).
  const Certificate shifted{.name = "(x-1)^2",
                            .V = [](std::span<const double> x) { return (x[0] - 1) * (x[0] - 1); },
                            .gradient = [](std::span<const double> x, std::span<double> g) { g[0] = 2 * (x[0] - 1); }};
  const auto sup = check_flow(e, shifted, zero);
  EXPECT_FALSE(sup.holds);
  EXPECT_EQ(sup.worst, 2.0);
  EXPECT_EQ(sup.least, 2.0);
  // With a drift 0.5: F(0) = [−0.5, 1.5], sup of −2 f = 1 (f = −0.5).
  const Relay drifting{.drift = 0.5};
  EXPECT_EQ(check_flow(erase_relay(drifting), shifted, zero).worst, 1.0);
}

// SurfaceVelocities::solutions on x' ∈ drift − Sign(x) at x = 0 (F = 1):
// |drift| ≤ 1 sticks (s* = drift, velocity 0); |drift| > 1 leaves to the
// side sign(drift) with velocity drift − sign(drift), with the gradient of
// V's piece on that side. Values by hand.
TEST(LyapunovCheck, OnTheSwitchingSurfaceTheSolutionsVelocityCanBeCheckedAlone) {
  const auto zero = line(0, 0, 100);
  const FlowCheckOptions solutions{.on_surface = SurfaceVelocities::solutions};
  // V = (x − 1)², ∇V(0) = −2: in stick ⟨−2, 0⟩ = 0 (the support function,
  // with every velocity, gives 1: RelaySupportFunctionOnTheSwitchingSurface).
  const Certificate shifted{.name = "(x-1)^2",
                            .V = [](std::span<const double> x) { return (x[0] - 1) * (x[0] - 1); },
                            .gradient = [](std::span<const double> x, std::span<double> g) { g[0] = 2 * (x[0] - 1); }};
  const auto stick = check_flow(erase_relay(Relay{.drift = 0.5}), shifted, zero, solutions);
  EXPECT_TRUE(stick.holds) << describe(stick);
  EXPECT_EQ(stick.worst, 0.0);
  EXPECT_NE(stick.what.find("the solution's velocity"), std::string::npos) << stick.what;
  // drift 1.5: leaves to x > 0 at velocity 0.5, ⟨−2, 0.5⟩ = −1; drift −1.5:
  // to x < 0 at −0.5, ⟨−2, −0.5⟩ = 1: fails.
  EXPECT_NEAR(check_flow(erase_relay(Relay{.drift = 1.5}), shifted, zero, solutions).worst, -1.0, 1e-15);
  const auto leaves = check_flow(erase_relay(Relay{.drift = -1.5}), shifted, zero, solutions);
  EXPECT_FALSE(leaves.holds);
  EXPECT_NEAR(leaves.worst, 1.0, 1e-15);
  // A V with other pieces on each side (slope 2 for x > 0, −1 for x < 0,
  // 0 at 0): leaving to x > 0 at 0.5 gives 2·0.5 = 1, to x < 0 at −0.5
  // gives (−1)(−0.5) = 0.5; the surface's own gradient 0 would give 0.
  const Certificate kinked{.name = "kinked",
                           .V = [](std::span<const double> x) { return x[0] > 0 ? 2 * x[0] : -x[0]; },
                           .gradient = [](std::span<const double> x,
                                          std::span<double> g) { g[0] = x[0] > 0 ? 2.0 : (x[0] < 0 ? -1.0 : 0.0); }};
  EXPECT_EQ(check_flow(erase_relay(Relay{.drift = 1.5}), kinked, zero, solutions).worst, 1.0);
  EXPECT_EQ(check_flow(erase_relay(Relay{.drift = -1.5}), kinked, zero, solutions).worst, 0.5);
}

TEST(LyapunovCheck, ClarkeDerivativeIsTheMaxOverActivePieces) {
  // V = |x| = max(x, −x): pieces' gradients ±1, both active at 0.
  const Certificate abs_x{.name = "|x|",
                          .V = [](std::span<const double> x) { return std::abs(x[0]); },
                          .generalized_gradient =
                              [](std::span<const double> x, std::vector<double>& out) {
                                if (x[0] >= 0) out.push_back(1.0);
                                if (x[0] <= 0) out.push_back(-1.0);
                              }};
  // x' = −x: V° = −|x| everywhere (0 at x = 0): holds with W = |x| − tiny.
  const auto decay = check_flow(erase(Decay{}), abs_x, line(-1, 1),
                                {.rate = [](std::span<const double> x) { return (1 - 1e-12) * std::abs(x[0]); }});
  EXPECT_TRUE(decay.holds) << describe(decay);
  // x' = 1 at x = 0: V° = max(1·1, −1·1) = 1 > 0 (the min over pieces, −1,
  // would wrongly pass).
  const auto drift = check_flow(erase(Drift{}), abs_x, line(0, 0, 100));
  EXPECT_FALSE(drift.holds);
  EXPECT_EQ(drift.worst, 1.0);
  EXPECT_NE(drift.what.find("Clarke"), std::string::npos);
}

TEST(LyapunovCheck, NanNeverPasses) {
  const Certificate nan{.name = "nan", .V = [](std::span<const double>) { return std::nan(""); }};
  const auto r = check_flow(erase(Decay{}), nan, line(-1, 1, 10), {.tolerance = 1e300});
  EXPECT_FALSE(r.holds);
  EXPECT_EQ(r.worst, std::numeric_limits<double>::infinity());
}

TEST(LyapunovCheck, SamplesOutsideTheSetAreRefused) {
  EXPECT_THROW(check_jump(erase(Decay{}), square(), line(-1, 1, 10)), InvalidArgument);  // D = {x ≥ 0}
  StateSamples none;
  none.dim = 1;
  EXPECT_THROW(check_flow(erase(Decay{}), square(), none), InvalidArgument);
}

// --- jump, positivity, along arcs -------------------------------------------

TEST(LyapunovCheck, JumpCheckTakesEverySuccessor) {
  // x⁺ = x/2: V(g) − V(x) = −0.75 x² ≤ 0. x⁺ = 2x: 3x² > 0.
  const auto d = line(0, 10);
  const auto ok = check_jump(erase(Decay{.jump_gain = 0.5}), square(), d);
  EXPECT_TRUE(ok.holds) << describe(ok);
  EXPECT_NEAR(ok.least, -0.75 * 100, 0.75 * 100 * 1e-3);
  const auto bad = check_jump(erase(Decay{.jump_gain = 2.0}), square(), d);
  EXPECT_FALSE(bad.holds);
  EXPECT_NEAR(bad.worst, 3 * bad.counterexample[0] * bad.counterexample[0], 1e-9);
  // Set-valued G = {x/2, 2x}: the sup over successors is 3x².
  const auto both = check_jump(erase(TwoSuccessors{}), square(), d);
  EXPECT_FALSE(both.holds);
  EXPECT_NE(both.what.find("200000 successors"), std::string::npos) << both.what;
}

TEST(LyapunovCheck, AJumpCheckWithNoSuccessorIsUndecidedNotHolds) {
  // G(x) = {} on all of D = {x ≥ 0}: nothing is compared, so the sup over
  // no sample (−∞) must not read as "holds". With G(x) = {2x} on x ≥ 5 only,
  // the samples there decide (3x² > 0: fails), the others are skipped.
  const StateSet d_set = at_least(0, 0.0);
  const auto d = line(0, 10, 1000);
  const JumpFunction none = [](std::span<const double>, std::vector<double>&) {};
  const auto empty = check_jump(1, d_set, none, square(), d);
  EXPECT_TRUE(empty.undecided);
  EXPECT_FALSE(empty.holds);
  EXPECT_EQ(empty.samples, 0);
  EXPECT_NE(describe(empty).find("UNDECIDED"), std::string::npos) << describe(empty);
  const JumpFunction some = [](std::span<const double> x, std::vector<double>& out) {
    if (x[0] >= 5.0) out.push_back(2.0 * x[0]);
  };
  const auto partial = check_jump(1, d_set, some, square(), d);
  EXPECT_FALSE(partial.undecided);
  EXPECT_FALSE(partial.holds);
  EXPECT_GT(partial.samples, 0);
  EXPECT_GE(partial.counterexample[0], 5.0);
}

TEST(LyapunovCheck, PositivityReportsTheNegatedMinimum) {
  // V = x², |x|_𝒜 = |x| (𝒜 = {0}): V − c₁ x² = (1 − c₁) x².
  const auto s = line(-2, 2);
  const StateFunction dist = [](std::span<const double> x) { return std::abs(x[0]); };
  const auto ok = check_positivity(square(), s, dist, 1.0, 0.0);
  EXPECT_TRUE(ok.holds);
  EXPECT_EQ(ok.worst, 0.0);
  const auto bad = check_positivity(square(), s, dist, 1.5, 0.0);
  EXPECT_FALSE(bad.holds);
  EXPECT_NEAR(bad.worst, 0.5 * 4, 0.5 * 4 * 1e-3);
}

TEST(LyapunovCheck, AlongArcSeparatesFlowAndJumpSteps) {
  // V = x²: flow 1 → 0.5 → 0.6 (rise 0.36 − 0.25 = 0.11 at t = 0.1), jump
  // 0.6 → 0.9 (rise 0.81 − 0.36 = 0.45 at t = 0.2, j = 0), flow 0.9 → 0.1.
  HybridArc a(1, {"x"});
  const double xs[] = {1.0, 0.5, 0.6, 0.9, 0.1};
  a.push_back(0.0, 0, &xs[0]);
  a.push_back(0.1, 0, &xs[1]);
  a.push_back(0.2, 0, &xs[2]);
  a.push_back(0.2, 1, &xs[3]);
  a.push_back(0.3, 1, &xs[4]);
  const auto r = check_along_arc(a, square().V, {.flow_tolerance = 0.1, .jump_tolerance = 0.5});
  EXPECT_FALSE(r.flow.holds);
  EXPECT_NEAR(r.flow.worst, 0.11, 1e-15);
  EXPECT_EQ(r.flow_at.sample, 1u);
  EXPECT_EQ(r.flow_at.t, 0.1);
  EXPECT_EQ(r.flow.samples, 3);
  EXPECT_TRUE(r.jump.holds);
  EXPECT_NEAR(r.jump.worst, 0.45, 1e-15);
  EXPECT_EQ(r.jump_at.t, 0.2);
  EXPECT_EQ(r.jump_at.j, 0);
  EXPECT_EQ(r.jump.counterexample, std::vector<double>{0.6});
  EXPECT_EQ(r.jump.samples, 1);
  // An arc without jumps: a vacuous jump report, said so.
  HybridArc flow_only(1, {"x"});
  flow_only.push_back(0.0, 0, &xs[0]);
  flow_only.push_back(1.0, 0, &xs[1]);
  const auto v = check_along_arc(flow_only, square().V);
  EXPECT_EQ(v.jump.samples, 0);
  EXPECT_NE(v.jump.what.find("vacuous"), std::string::npos);
}

// The allowance is subtracted from each step's rise before the tolerance:
// the rise 0.11 of step 1 (V = x², 0.5 → 0.6) with an allowance of 0.1 for
// it leaves 0.01, and only that step's allowance is used for it.
TEST(LyapunovCheck, AlongArcSubtractsEachStepsAllowanceFromItsRise) {
  HybridArc a(1, {"x"});
  const double xs[] = {1.0, 0.5, 0.6, 0.7};
  for (int k = 0; k < 4; ++k) a.push_back(0.1 * k, 0, &xs[k]);
  const StepAllowance allow = [](const HybridArc&, std::size_t k) { return k == 1 ? 0.1 : 0.0; };
  const auto r = check_along_arc(a, square().V, {.flow_tolerance = 0.02, .flow_allowance = allow});
  // Step 2 (0.6 → 0.7) rises 0.13 with no allowance: it fails.
  EXPECT_FALSE(r.holds());
  EXPECT_NEAR(r.flow.worst, 0.13, 1e-15);
  EXPECT_EQ(r.flow_at.sample, 2u);
  EXPECT_NEAR(r.flow_at.rise, 0.13, 1e-15);
  EXPECT_EQ(r.flow_at.allowance, 0.0);
  const StepAllowance both = [](const HybridArc&, std::size_t k) { return k == 0 ? 0.0 : 0.12; };
  const auto ok = check_along_arc(a, square().V, {.flow_tolerance = 0.02, .flow_allowance = both});
  EXPECT_TRUE(ok.holds());
  EXPECT_NEAR(ok.flow.worst, 0.01, 1e-15);  // step 2: 0.13 − 0.12
}

// An allowance that is NaN, infinite or negative would void or tighten the
// check silently; no step at all is no evidence.
TEST(LyapunovCheck, AlongArcRefusesABadAllowanceAndIsUndecidedWithoutSteps) {
  HybridArc a(1, {"x"});
  const double xs[] = {1.0, 0.5};
  a.push_back(0.0, 0, &xs[0]);
  a.push_back(0.1, 0, &xs[1]);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -1e-3}) {
    const StepAllowance f = [bad](const HybridArc&, std::size_t) { return bad; };
    EXPECT_THROW(check_along_arc(a, square().V, {.flow_allowance = f}), InvalidArgument) << bad;
  }
  HybridArc single(1, {"x"});
  single.push_back(0.0, 0, &xs[0]);
  const auto r = check_along_arc(single, square().V);
  EXPECT_TRUE(r.undecided());
  EXPECT_FALSE(r.holds());
}

// A certificate with several active pieces at every sample gives the
// gradient check nothing to compare: undecided, never holds.
TEST(LyapunovCheck, AGradientCheckThatComparedNothingIsUndecided) {
  const Certificate two_pieces{.name = "|x|",
                               .V = [](std::span<const double> x) { return std::abs(x[0]); },
                               .generalized_gradient =
                                   [](std::span<const double>, std::vector<double>& out) {
                                     out.push_back(1.0);
                                     out.push_back(-1.0);
                                   }};
  StateSamples s;
  s.dim = 1;
  s.x = {0.0, 0.0};
  const auto r = check_gradient(two_pieces, s, {}, 1e-6);
  EXPECT_TRUE(r.undecided);
  EXPECT_FALSE(r.holds);
  EXPECT_EQ(r.samples, 0);
}

// --- analytic sanity: the bouncing ball's energy ----------------------------

TEST(LyapunovBouncingBall, EnergyIsConstantInFlowAndScaledByLambdaSquaredAtImpacts) {
  // E = v²/2 + γ h on x = (h, v), f = (v, −γ): ⟨∇E, f⟩ = γ v − v γ = 0
  // exactly (the two products are the same rounded value), so |worst| ≤
  // 1e-12 holds with room. At an impact (h = 0, v ≤ 0) g = (0, −λ v):
  // E(g) − E(x) = (λ² − 1) v²/2 ≤ 0 and E(g)/E(x) = λ² (to rounding, 1e-15).
  const models::BouncingBall ball;
  const double gam = ball.gravity, lam = ball.restitution;
  const Certificate energy{.name = "E = v^2/2 + g h",
                           .V = [gam](std::span<const double> x) { return 0.5 * x[1] * x[1] + gam * x[0]; },
                           .gradient =
                               [gam](std::span<const double> x, std::span<double> g) {
                                 g[0] = gam;
                                 g[1] = x[1];
                               }};
  const auto C = sample_in_set(ball.flow_set(), {{-1, -10}, {10, 10}}, {.count = 100000, .seed = 11});
  const auto flow = check_flow(erase(ball), energy, C, {.tolerance = 1e-12});
  EXPECT_TRUE(flow.holds) << describe(flow);
  EXPECT_LE(std::abs(flow.worst), 1e-12);
  EXPECT_LE(std::abs(flow.least), 1e-12);

  const auto D = sample_in_set(ball.jump_set(), {{0, -10}, {0, 0}}, {.count = 100000, .seed = 12});
  const auto jump = check_jump(erase(ball), energy, D);
  EXPECT_TRUE(jump.holds) << describe(jump);
  EXPECT_NEAR(jump.least, (lam * lam - 1) * 50, 0.36 * 50 * 1e-3);  // the largest |v| sampled ≈ 10
  const auto e = erase(ball);
  std::vector<double> g;
  double worst_ratio_error = 0.0;
  for (std::size_t k = 0; k < D.size(); ++k) {
    if (D[k][1] == 0.0) continue;  // E(x) = 0: no ratio
    g.clear();
    e.jump(e.context, 0.0, 0, D[k].data(), g);
    ASSERT_EQ(g.size(), 2u);
    const double ratio = energy.V(g) / energy.V(D[k]);
    worst_ratio_error = std::max(worst_ratio_error, std::abs(ratio - lam * lam) / (lam * lam));
  }
  EXPECT_LE(worst_ratio_error, 1e-15);
  std::cout << "  bouncing ball: flow worst " << flow.worst << " least " << flow.least << "; jump worst " << jump.worst
            << " least " << jump.least << "; |E(g)/E(x) - lambda^2|/lambda^2 <= " << worst_ratio_error << "\n";
}

// --- counterexample refinement ----------------------------------------------

TEST(CounterexampleRefinement, ClimbsToTheMaximumInsideTheSet) {
  // −(x − 0.3)² − (y + 0.2)² on {y ≤ 0} ∩ [−1, 1]²: maximum 0 at (0.3, −0.2).
  const auto f = [](std::span<const double> x) { return -(x[0] - 0.3) * (x[0] - 0.3) - (x[1] + 0.2) * (x[1] + 0.2); };
  const StateSet lower = at_most(1, 0.0);
  const Box box{{-1, -1}, {1, 1}};
  const auto r = refine_counterexample(f, lower, box, std::vector<double>{-0.5, -0.9}, {});
  EXPECT_NEAR(r.x[0], 0.3, 1e-8);
  EXPECT_NEAR(r.x[1], -0.2, 1e-8);
  EXPECT_GE(r.value, -1e-15);
  EXPECT_LT(r.start_value, r.value);
  // x + y on {x ≤ 0.2}: the maximum 1.2 on the set's boundary (0.2, 1),
  // never beyond it (membership is exact).
  const auto g = [](std::span<const double> x) { return x[0] + x[1]; };
  const auto b = refine_counterexample(g, at_most(0, 0.2), box, std::vector<double>{-0.9, -0.9}, {});
  EXPECT_LE(b.x[0], 0.2);
  EXPECT_NEAR(b.value, 1.2, 1e-8);
  const auto atoms = atoms_at(at_most(0, 0.2), b.x, {"x", "y"});
  ASSERT_EQ(atoms.size(), 1u);
  EXPECT_TRUE(atoms[0].holds);
  EXPECT_TRUE(atoms[0].active);
  EXPECT_EQ(atoms[0].name, "x <= 0.2");
}

// User code that throws during the search ends it with the message and
// the best point before the throw (hybridsim check: verdict model_error).
TEST(CounterexampleRefinement, AThrowDuringTheSearchIsReportedWithTheLastPoint) {
  const auto f = [](std::span<const double> x) {
    if (x[0] > 0.5) throw ModelError("V threw");
    return x[0];
  };
  const auto r = refine_counterexample(f, everywhere(), Box{{-1}, {1}}, std::vector<double>{0.0}, {});
  EXPECT_EQ(r.model_error, "V threw");
  EXPECT_LE(r.x[0], 0.5);
  EXPECT_GE(r.value, 0.0);
}

TEST(CounterexampleRefinement, HoldsTheThinPartsAndModesOfItsStart) {
  // On {y = 0} ∪ {x ≥ 0.9}, from (0, 0): y is held at its thin value, so
  // x + y climbs along y = 0 to x = 1 (value 1); a start off the thin part
  // moves both.
  const StateSet set = equal_to(1, 0.0) || at_least(0, 0.9);
  const Box box{{-1, -1}, {1, 1}};
  const auto g = [](std::span<const double> x) { return x[0] + x[1]; };
  const std::vector<double> on_line{0.0, 0.0};
  EXPECT_EQ(held_components(set, box, on_line), std::vector<int>{1});
  const auto r = refine_counterexample(g, set, box, std::vector<std::vector<double>>{on_line}, {});
  EXPECT_EQ(r.x[1], 0.0);
  EXPECT_NEAR(r.value, 1.0, 1e-8);
  const std::vector<double> off{0.95, 0.5};
  EXPECT_TRUE(held_components(set, box, off).empty());
  EXPECT_NEAR(refine_counterexample(g, set, box, off, {}).value, 2.0, 1e-8);
  // A declared mode is held whatever its value; a start outside the set is refused.
  EXPECT_EQ(held_components(set, box, off, {0}), std::vector<int>{0});
  EXPECT_THROW(refine_counterexample(g, set, box, std::vector<double>{0.0, 0.5}, {}), InvalidArgument);
}

}  // namespace
}  // namespace hybrid
