// Branch and bound of a quadratic on a polyhedron ∩ box
// (verification/region_prover.hpp). Every expected verdict comes from the
// closed form of the quadratic's maximum on the region, stated at each test.
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/errors.hpp"
#include "hybrid/verification/region_prover.hpp"

namespace {

using namespace hybrid;
using namespace hybrid::verification;
using Verdict = RegionProofResult::Verdict;

// Q with exact coefficients: H (row-major), h, h0.
IntervalQuadratic quadratic(int n, std::vector<double> H, std::vector<double> h, double h0) {
  IntervalQuadratic q{n, {}, {}, {h0, h0}};
  for (double v : H) q.H.push_back({v, v});
  for (double v : h) q.h.push_back({v, v});
  return q;
}

ConditionOnRegion on_box(IntervalQuadratic q, std::vector<double> lo, std::vector<double> hi,
                         Region region = Region()) {
  ConditionOnRegion c;
  c.lo = std::move(lo);
  c.hi = std::move(hi);
  c.value = std::move(q);
  for (const auto& k : region.constraints) c.region.push_back(exact_constraint(k));
  return c;
}

TEST(RegionProver, AConcaveQuadraticTouchingZeroOnTheBoxEdgeIsProvedAtZeroTolerance) {
  // Q = −v² on v ∈ [0, 2]: max 0 at v = 0. The exact one-dimensional
  // maximum bounds the whole box by 0 (a plain centred form gives c r² > 0).
  const auto r = prove_at_most(on_box(quadratic(1, {-1.0}, {0.0}, 0.0), {0.0}, {2.0}), {.tolerance = 0.0});
  EXPECT_EQ(r.verdict, Verdict::proved);
  EXPECT_EQ(r.boxes, 1);
}

TEST(RegionProver, ARegionThatExcludesThePositiveQuadrantsProvesTheProduct) {
  // Q = x y on [−1, 1]², region x ≤ 0, y ≥ 0: Q ≤ 0 there (max 0 on the
  // axes). The cross term bounds a cell at the corner by r²/2, so the
  // tolerance decides how small the cells there get.
  const auto q = quadratic(2, {0.0, 0.5, 0.5, 0.0}, {0.0, 0.0}, 0.0);
  const auto r =
      prove_at_most(on_box(q, {-1, -1}, {1, 1}, Region(2).at_most(0, 0.0).at_least(1, 0.0)), {.tolerance = 1e-9});
  EXPECT_EQ(r.verdict, Verdict::proved);
  EXPECT_FALSE(r.empty);
}

TEST(RegionProver, ACounterexampleIsInTheRegionWithARigorousValue) {
  // Q = x y − 0.2 on x, y ≥ 0.5: Q ≥ 0.05 everywhere there.
  const auto q = quadratic(2, {0.0, 0.5, 0.5, 0.0}, {0.0, 0.0}, -0.2);
  const auto r =
      prove_at_most(on_box(q, {-1, -1}, {1, 1}, Region(2).at_least(0, 0.5).at_least(1, 0.5)), {.tolerance = 1e-9});
  ASSERT_EQ(r.verdict, Verdict::fails);
  ASSERT_EQ(r.counterexample.size(), 2u);
  const double x = r.counterexample[0], y = r.counterexample[1];
  EXPECT_GE(x, 0.5);
  EXPECT_GE(y, 0.5);
  EXPECT_LE(r.value.lo, x * y - 0.2);
  EXPECT_GE(r.value.hi, x * y - 0.2);
  EXPECT_GT(r.value.lo, 1e-9);
}

TEST(RegionProver, ASlantedFaceOnWhichQVanishesIsProved) {
  // Q = (kσ + F)² − (φ + F)² on σ ≤ 0, φ ≤ kσ, kσ ≤ −F (the D_v jump of
  // (44)): Q = (kσ − φ)(kσ + φ + 2F) ≤ 0, zero all along φ = kσ. The
  // constraint multiplier makes the cells on that face O(r²).
  const double k = 0.75, F = 1.0;
  // (kσ + F)² − (φ + F)² = k²σ² − φ² + 2kFσ − 2Fφ.
  const auto q = quadratic(2, {k * k, 0.0, 0.0, -1.0}, {2 * k * F, -2 * F}, 0.0);
  Region region(2);
  region.at_most(0, 0.0).linear_at_most({-k, 1.0}, 0.0).linear_at_most({k, 0.0}, -F);
  const auto r = prove_at_most(on_box(q, {-3, -3}, {3, 3}, region), {.tolerance = 1e-9});
  EXPECT_EQ(r.verdict, Verdict::proved) << r.boxes << " boxes, " << r.undecided_boxes << " left";
}

TEST(RegionProver, OneDimensionalMaximaAreExact) {
  // Q = −(x − 0.3)² on [0, 1]: max exactly 0, inside. The one-dimensional
  // part of the bound is the exact maximum, so Q ≤ 0 is proved on one cell.
  const auto r = prove_at_most(on_box(quadratic(1, {-1.0}, {0.6}, -0.09), {0.0}, {1.0}), {.tolerance = 0.0});
  EXPECT_EQ(r.verdict, Verdict::proved);
  EXPECT_EQ(r.boxes, 1);
}

// Q = −(x − y)² on [−1, 1]²: max exactly 0 along x = y. The cross term
// keeps the bound of every cell on the diagonal above 0, and no point is
// above 0: at tolerance 0 neither proved nor refuted.
const IntervalQuadratic kMinusSquaredDifference = quadratic(2, {-1.0, 1.0, 1.0, -1.0}, {0.0, 0.0}, 0.0);

TEST(RegionProver, AMaximumOfExactlyZeroOnALineIsUndecidedAtZeroTolerance) {
  const auto r =
      prove_at_most(on_box(kMinusSquaredDifference, {-1, -1}, {1, 1}), {.tolerance = 0.0, .min_relative_width = 1e-3});
  ASSERT_EQ(r.verdict, Verdict::undecided);
  EXPECT_GT(r.undecided_boxes, 0);
  EXPECT_LT(r.undecided_volume, 0.05 * r.volume);
  ASSERT_FALSE(r.undecided_examples.empty());
  for (const auto& [lo, hi] : r.undecided_examples) {  // each cell left meets the diagonal
    EXPECT_LE(std::max(lo[0], lo[1]), std::min(hi[0], hi[1]));
  }
  // With a tolerance it is proved: −(x − y)² ≤ 1e-9.
  EXPECT_EQ(prove_at_most(on_box(kMinusSquaredDifference, {-1, -1}, {1, 1}), {.tolerance = 1e-9}).verdict,
            Verdict::proved);
}

TEST(RegionProver, TheBudgetLeavesTheRestUndecidedNeverProved) {
  const auto r = prove_at_most(on_box(kMinusSquaredDifference, {-1, -1}, {1, 1}), {.tolerance = 0.0, .max_boxes = 5});
  EXPECT_EQ(r.verdict, Verdict::undecided);
  EXPECT_EQ(r.boxes, 5);
  EXPECT_GT(r.undecided_volume, 0.0);
}

TEST(RegionProver, AnEmptyRegionIsProvedVacuouslyAndSaysSo) {
  const auto q = quadratic(1, {1.0}, {0.0}, 1.0);  // Q > 0 everywhere, but on no state
  const auto r = prove_at_most(on_box(q, {-1.0}, {1.0}, Region(1).above(0, 0.0).below(0, 0.0)), {});
  EXPECT_EQ(r.verdict, Verdict::proved);
  EXPECT_TRUE(r.empty);
  // Strict on a fixed component: v > 0 with v = 0 is empty.
  const auto fixed = prove_at_most(on_box(q, {-1.0}, {1.0}, Region(1).equal(0, 0.0).above(0, 0.0)), {});
  EXPECT_TRUE(fixed.empty);
}

TEST(RegionProver, ABoundedInputIsAnUnknownWithinItsEnclosure) {
  // Q = w x on x ∈ [0, 1], w ∈ [−1, −0.5]: Q ≤ 0. With w ∈ [−1, 0.5] at
  // every point, no point is certainly above 0 (w could be −1 there), and
  // every cell may be: undecided, never fails.
  BoundedInput negative{"w",
                        {},
                        [](std::span<const double>) { return -0.75; },
                        [](std::span<const double>, std::span<const double>) {
                          return std::pair{-1.0, -0.5};
                        }};
  auto c = on_box(quadratic(1, {0.0}, {0.0}, 0.0), {0.0}, {1.0});
  c.input_coefficients = {IntervalAffine{{{1.0, 1.0}}, {0.0, 0.0}}};
  c.inputs = {&negative};
  EXPECT_EQ(prove_at_most(c, {.tolerance = 0.0}).verdict, Verdict::proved);
  BoundedInput either{"w",
                      {},
                      [](std::span<const double>) { return 0.0; },
                      [](std::span<const double>, std::span<const double>) {
                        return std::pair{-1.0, 0.5};
                      }};
  c.inputs = {&either};
  EXPECT_EQ(prove_at_most(c, {.tolerance = 0.0, .max_boxes = 2000}).verdict, Verdict::undecided);
}

TEST(RegionProver, ACounterexampleTheModelDoesNotConfirmIsNotOne) {
  // Q = 1 on [0, 1]: fails, unless the confirmation refuses every point.
  auto c = on_box(quadratic(1, {0.0}, {0.0}, 1.0), {0.0}, {1.0});
  EXPECT_EQ(prove_at_most(c, {}).verdict, Verdict::fails);
  c.confirm = [](std::span<const double>) { return false; };
  EXPECT_EQ(prove_at_most(c, {.max_boxes = 100}).verdict, Verdict::undecided);
}

TEST(RegionProver, PointValuesAreRoundedOutward) {
  // Q = fl(1/3)·x − 1 at x = 3: in exact arithmetic 3·fl(1/3) − 1 = −2⁻⁵⁴,
  // which floating point rounds to 0. The bounds must contain −2⁻⁵⁴.
  const double third = 1.0 / 3.0;
  const auto c = on_box(quadratic(1, {0.0}, {third}, -1.0), {0.0}, {3.0});
  const Bounds b = value_at(c, std::vector<double>{3.0});
  EXPECT_EQ(third * 3.0 - 1.0, 0.0);
  EXPECT_LE(b.lo, -std::ldexp(1.0, -54));
  EXPECT_GE(b.hi, -std::ldexp(1.0, -54));
  EXPECT_LT(b.hi - b.lo, 1e-15);
}

TEST(RegionProver, RefusesBadInput) {
  auto c = on_box(quadratic(1, {0.0}, {0.0}, 0.0), {1.0}, {0.0});  // lo > hi
  EXPECT_THROW(prove_at_most(c, {}), InvalidArgument);
  c = on_box(quadratic(1, {0.0}, {0.0}, 0.0), {0.0}, {1.0});
  EXPECT_THROW(prove_at_most(c, {.tolerance = std::nan("")}), InvalidArgument);
  EXPECT_THROW(prove_at_most(c, {.tolerance = -1.0}), InvalidArgument);
  EXPECT_THROW(prove_at_most(c, {.max_boxes = 0}), InvalidArgument);
  c.hi = {INFINITY};
  EXPECT_THROW(prove_at_most(c, {}), InvalidArgument);
}

}  // namespace
