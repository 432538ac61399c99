// The event locator (hybrid/engine/event_locator.hpp) on functions with
// known roots. The truth is g(t) ≥ 0; the returned bracket keeps truth
// `before` at lo and its negation at hi, and is at most the root-time
// resolution res = 100 ε (|t| + |width|) wide (the loop's exit condition).
// For closed forms whose sign is exact in floating point (t − r with r a
// double, (t − r)³, a step) the root lies in [lo, hi] exactly; for cos and
// exp the computed sign can be wrong within a few ulps of the root, so the
// root is required within res + 1e-15 (a few ulps of the values' slope 1).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hybrid/engine/event_locator.hpp"

namespace hybrid {
namespace {

using engine::Bracket;
using engine::locate_change;
using engine::time_resolution;

// g counting its calls, for the work bounds.
template <class F>
struct Counted {
  F f;
  int* calls;
  double operator()(double t) const {
    ++*calls;
    return f(t);
  }
};
template <class F>
Bracket locate_counted(F f, double lo, double hi, bool before, int& calls) {
  calls = 0;
  return locate_change(Counted<F>{f, &calls}, lo, hi, before);
}

TEST(EventLocator, TimeResolutionIsAHundredUlpsOfTimeAndWidth) {
  const double eps = std::numeric_limits<double>::epsilon();
  EXPECT_EQ(time_resolution(1.0, 0.5), 100.0 * eps * 1.5);
  EXPECT_EQ(time_resolution(-1e6, 2.0), 100.0 * eps * (1e6 + 2.0));
}

TEST(EventLocator, LinearRootIsBracketedToTheResolution) {
  const double r = 0.3;
  int calls = 0;
  const Bracket b = locate_counted([r](double t) { return t - r; }, 0.0, 1.0, false, calls);
  EXPECT_LT(b.lo, r);
  EXPECT_GE(b.hi, r);
  EXPECT_LE(b.hi - b.lo, time_resolution(1.0, 1.0));
  EXPECT_TRUE(b.lo_moved);
  EXPECT_LE(calls, 10);  // a secant step is exact for a line, then the margin steps
}

TEST(EventLocator, FallingCosineHasItsRootAtHalfPi) {
  int calls = 0;
  const Bracket b = locate_counted([](double t) { return std::cos(t); }, 0.0, 3.0, true, calls);
  const double res = time_resolution(3.0, 3.0);
  EXPECT_LE(b.hi - b.lo, res);
  EXPECT_NEAR(b.hi, std::numbers::pi / 2.0, res + 1e-15);
  EXPECT_GE(std::cos(b.lo), 0.0);
  EXPECT_LT(std::cos(b.hi), 0.0);
  // Anderson–Björck converges superlinearly from both ends; Illinois with
  // forced bisections needed about 36 evaluations per event.
  EXPECT_LE(calls, 20);
}

TEST(EventLocator, ExponentialRootIsLogTwo) {
  int calls = 0;
  const Bracket b = locate_counted([](double t) { return std::exp(t) - 2.0; }, 0.0, 1.0, false, calls);
  EXPECT_LE(b.hi - b.lo, time_resolution(1.0, 1.0));
  EXPECT_NEAR(b.hi, std::numbers::ln2, time_resolution(1.0, 1.0) + 1e-15);
  EXPECT_LE(calls, 20);
}

TEST(EventLocator, FlatTripleRootFallsBackOnBisection) {
  // (t − ½)³: the secant crawls at a flat root; bisection after two
  // iterations that did not halve the bracket still reaches the resolution.
  const double r = 0.5;
  const Bracket b = locate_change([r](double t) { return (t - r) * (t - r) * (t - r); }, 0.0, 0.9, false);
  EXPECT_LT(b.lo, r);
  EXPECT_GE(b.hi, r);
  EXPECT_LE(b.hi - b.lo, time_resolution(0.9, 0.9));
}

TEST(EventLocator, JumpDiscontinuityIsBracketed) {
  // A guard that jumps from −1 to +1 at 0.7 (a discontinuous atom).
  const double r = 0.7;
  const Bracket b = locate_change([r](double t) { return t < r ? -1.0 : 1.0; }, 0.0, 1.0, false);
  EXPECT_LT(b.lo, r);
  EXPECT_GE(b.hi, r);
  EXPECT_LE(b.hi - b.lo, time_resolution(1.0, 1.0));
}

TEST(EventLocator, NonFiniteValuesInsideTheBracketAreBisectedAround) {
  // g is NaN past 0.8: NaN ≥ 0 is false, the same truth as after the root
  // 0.25 of the finite part; the secant is skipped while an end is NaN.
  const double r = 0.25;
  const Bracket b = locate_change([r](double t) { return t > 0.8 ? std::numeric_limits<double>::quiet_NaN() : r - t; },
                                  0.0, 1.0, true);
  // g(r) = 0 still holds (g ≥ 0), so here lo ≤ r < hi.
  EXPECT_LE(b.lo, r);
  EXPECT_GT(b.hi, r);
  EXPECT_LE(b.hi - b.lo, time_resolution(1.0, 1.0));
}

TEST(EventLocator, AChangeRightAtTheStartLeavesLoInPlace) {
  // The truth changes within the resolution of lo: every point after lo
  // already has the new truth, so lo never moves (the engine reads this as
  // "no flow possible from x").
  const Bracket b = locate_change([](double t) { return t > 0.0 ? 1.0 : -1.0; }, 0.0, 1.0, false);
  EXPECT_EQ(b.lo, 0.0);
  EXPECT_FALSE(b.lo_moved);
  EXPECT_LE(b.hi, time_resolution(1.0, 1.0));
}

TEST(EventLocator, ABracketAlreadyBelowTheResolutionIsReturnedAsIs) {
  const double lo = std::nextafter(1.0, 0.0), hi = 1.0;  // g(lo) < 0 ≤ g(hi) = 0
  int calls = 0;
  const Bracket b = locate_counted([](double t) { return t - 1.0; }, lo, hi, false, calls);
  EXPECT_EQ(b.lo, lo);
  EXPECT_EQ(b.hi, hi);
  EXPECT_FALSE(b.lo_moved);
  EXPECT_EQ(calls, 2);  // both ends, no iteration
}

}  // namespace
}  // namespace hybrid

namespace hybrid {
namespace {

// u(σ) = −σ³ + 1.5σ² − 0.63σ + c has u' = −3(σ − 0.3)(σ − 0.7): a
// minimum at 0.3 and a maximum at 0.7,
// u'(0) = −0.63 and u'(1) = −0.63 (the same sign at both ends). Hermite
// interpolation is exact for a cubic, so the maximum is found at 0.7 when
// u(0.7) = −0.049 + c ≥ 0, and not at all below.
TEST(HermiteMaximum, FindsTheInteriorMaximumOfACubicWithSameSignEndRates) {
  auto u = [](double s, double c) { return -s * s * s + 1.5 * s * s - 0.63 * s + c; };
  for (double c : {0.0495, 0.05, 0.2}) {
    const double sigma = engine::hermite_maximum(u(0.0, c), u(1.0, c), -0.63, -0.63);
    EXPECT_NEAR(sigma, 0.7, 1e-12) << "c = " << c;
  }
  EXPECT_TRUE(std::isnan(engine::hermite_maximum(u(0.0, 0.0485), u(1.0, 0.0485), -0.63, -0.63)));
  // A monotone cubic has no interior maximum.
  EXPECT_TRUE(std::isnan(engine::hermite_maximum(-1.0, -0.5, 0.4, 0.6)));
}

}  // namespace
}  // namespace hybrid
