// The guard bank (hybrid/engine/guard_bank.hpp) on small hand-made sets:
// numbering and names, deduplicated inline evaluation (the same doubles as
// StateSet::atom_value), thresholds and tolerance bands, the trigger rule
// (which changes of truth are relevant) and the "change cannot matter"
// filter. Expected values follow from the atoms' formulas by hand.
#include <gtest/gtest.h>

#include <array>

#include "hybrid/engine/guard_bank.hpp"
#include "hybrid/state_set.hpp"

namespace hybrid {
namespace {

using engine::GuardBank;

constexpr double kTol = 1e-9;

// The bouncing ball's sets: C = {h ≥ 0}, D = {h ≤ 0, v ≤ 0}.
struct BallSets {
  StateSet c = at_least(0, 0.0);
  StateSet d = at_most(0, 0.0) && at_most(1, 0.0);
};

TEST(GuardBank, NumbersTheAtomsOfCFirstAndNamesThemWithTheComponents) {
  const BallSets s;
  const GuardBank bank(s.c, s.d);
  EXPECT_EQ(bank.size(), 3);
  EXPECT_EQ(bank.flow_atoms(), 1);
  EXPECT_TRUE(bank.is_flow_atom(0));
  EXPECT_FALSE(bank.is_flow_atom(1));
  const std::vector<std::string> expected{"C: height >= 0", "D: height <= 0", "D: velocity <= 0"};
  EXPECT_EQ(bank.names({"height", "velocity"}), expected);
}

TEST(GuardBank, EvaluatesEachDistinctBoundOnceAndGivesTheSetsOwnValues) {
  // x[0] ≥ 1 appears in C and in D, x[1] ≤ 2 twice in C: two distinct bounds,
  // plus a product bound and one general atom, which are not merged.
  const StateSet c = at_least(0, 1.0) && (at_most(1, 2.0) || product_at_least(0, 1, 0.5, "x0 x1 >= 0.5"));
  const StateSet d = at_least(0, 1.0) && at_most(1, 2.0) &&
                     StateSet::atom("disc", [](const double* x) { return 4.0 - x[0] * x[0] - x[1] * x[1]; });
  GuardBank bank(c, d);
  ASSERT_EQ(bank.size(), 6);
  EXPECT_EQ(bank.distinct_bound_atoms(), 3);
  for (const std::array<double, 2> x : {std::array{0.3, 2.5}, std::array{1.0, 2.0}, std::array{-7.25, 1e-3}}) {
    bank.evaluate(x.data());
    for (int i = 0; i < bank.flow_atoms(); ++i) EXPECT_EQ(bank.value(i), c.atom_value(i, x.data())) << i;
    for (int i = bank.flow_atoms(); i < bank.size(); ++i) {
      EXPECT_EQ(bank.value(i), d.atom_value(i - bank.flow_atoms(), x.data())) << i;
    }
    EXPECT_EQ(bank.value(2), x[0] * x[1] - 0.5);  // the product bound, by its formula
    EXPECT_EQ(bank.value(5), 4.0 - x[0] * x[0] - x[1] * x[1]);
  }
}

TEST(GuardBank, NegatedBoundsReportTheNegatedValue) {
  const StateSet c = !at_least(0, 1.0);  // x[0] ≤ 1 as the negation of x[0] ≥ 1
  const StateSet d = nowhere();
  GuardBank bank(c, d);
  const double x[1] = {0.25};
  bank.evaluate(x);
  EXPECT_EQ(bank.value(0), 0.75);
  EXPECT_EQ(bank.value(0), c.atom_value(0, x));
}

TEST(GuardBank, AnAtomOfCStartingInsideItsBandHoldsDownToMinusTolerance) {
  const BallSets s;
  GuardBank bank(s.c, s.d);
  const double in_band[2] = {-0.5 * kTol, 1.0};
  bank.start_segment(in_band, kTol);
  EXPECT_EQ(bank.threshold(0), -kTol);
  EXPECT_TRUE(bank.truth(0));
  EXPECT_TRUE(bank.flow_set_holds(in_band));
  // D's atoms keep threshold 0: only C's boundary gets the band (D is
  // tested with the tolerance where a change is located).
  EXPECT_EQ(bank.threshold(1), 0.0);
  EXPECT_EQ(bank.threshold(2), 0.0);

  const double outside[2] = {-2.0 * kTol, 1.0};
  bank.start_segment(outside, kTol);
  EXPECT_EQ(bank.threshold(0), 0.0);
  EXPECT_FALSE(bank.truth(0));
  EXPECT_FALSE(bank.flow_set_holds(outside));

  const double inside[2] = {0.5, 1.0};
  bank.start_segment(inside, kTol);
  EXPECT_EQ(bank.threshold(0), 0.0);
  EXPECT_TRUE(bank.truth(0));
}

TEST(GuardBank, ThinAtomsOfCHoldDownToMinusToleranceEverywhere) {
  const StateSet c = equal_to(1, 0.0);  // v = 0: v ≥ 0 and v ≤ 0, both thin
  const StateSet d = nowhere();
  GuardBank bank(c, d);
  const double x[2] = {3.0, 0.25};
  bank.start_segment(x, kTol);
  EXPECT_EQ(bank.threshold(0), -kTol);
  EXPECT_EQ(bank.threshold(1), -kTol);
  EXPECT_TRUE(bank.truth(0));   // v − 0 = 0.25
  EXPECT_FALSE(bank.truth(1));  // 0 − v = −0.25 < −tol
}

TEST(GuardBank, ABandStartAtomBecomesOrdinaryOnceItReachesZero) {
  const BallSets s;
  GuardBank bank(s.c, s.d);
  const double start[2] = {-0.5 * kTol, 1.0};
  bank.start_segment(start, kTol);
  const double still_in_band[2] = {-0.25 * kTol, 1.0};
  EXPECT_EQ(bank.observe(still_in_band), 0);  // D's h ≤ 0 holds at both (g > 0)
  bank.accept();
  EXPECT_EQ(bank.threshold(0), -kTol);  // g < 0 still: the band stays
  const double above[2] = {1e-3, 1.0};
  bank.observe(above);
  EXPECT_FALSE(bank.changed(0));  // true in the band, true above (D's h ≤ 0 turns false)
  bank.accept();
  EXPECT_EQ(bank.threshold(0), 0.0);  // from here its crossing is at 0
  // So falling back to the old start value is now a change of truth.
  bank.observe(start);
  EXPECT_TRUE(bank.changed(0));
}

TEST(GuardBank, OnlyCTurningFalseAndDTurningTrueAreRelevant) {
  const BallSets s;
  GuardBank bank(s.c, s.d);
  // Flight down through the floor: h ≥ 0 turns false (relevant), h ≤ 0 turns
  // true (relevant); v ≤ 0 stays true.
  const double above[2] = {1.0, -1.0}, below[2] = {-1.0, -1.0};
  bank.start_segment(above, kTol);
  EXPECT_EQ(bank.observe(below), 2);
  EXPECT_TRUE(bank.changed(0) && bank.relevant_change(0));
  EXPECT_TRUE(bank.changed(1) && bank.relevant_change(1));
  EXPECT_FALSE(bank.changed(2));
  // The way back up: h ≥ 0 turns true, h ≤ 0 turns false, both irrelevant.
  bank.start_segment(below, kTol);
  EXPECT_EQ(bank.observe(above), 2);
  EXPECT_FALSE(bank.relevant_change(0));
  EXPECT_FALSE(bank.relevant_change(1));
}

TEST(GuardBank, TheApexOfAFlightCannotMatter) {
  // v ≤ 0 turns true at h = 1: in C, and D needs h ≤ 0 too.
  const BallSets s;
  GuardBank bank(s.c, s.d);
  const double rising[2] = {1.0, 0.5}, falling[2] = {1.0, -0.5};
  bank.start_segment(rising, kTol);
  ASSERT_EQ(bank.observe(falling), 1);
  ASSERT_TRUE(bank.relevant_change(2));
  EXPECT_TRUE(bank.change_cannot_matter(2, kTol));
}

TEST(GuardBank, AChangeThatPutsXIntoDWithinToleranceCanMatter) {
  // h = 1e-12: h ≤ 0 is false (g = −1e-12) but holds relaxed (g ≥ −tol) at
  // both checkpoints, so v ≤ 0 turning true puts x in D within tolerance.
  const BallSets s;
  GuardBank bank(s.c, s.d);
  const double rising[2] = {1e-12, 0.5}, falling[2] = {1e-12, -0.5};
  bank.start_segment(rising, kTol);
  ASSERT_EQ(bank.observe(falling), 1);
  EXPECT_FALSE(bank.change_cannot_matter(2, kTol));
}

TEST(GuardBank, ADAtomEnteringItsBandAtOneEndOnlyCanMatter) {
  // h goes from 1 to 1e-12: h ≤ 0 stays false, but turns true relaxed; the
  // located point of the v change could be relaxed-in D.
  const BallSets s;
  GuardBank bank(s.c, s.d);
  const double high[2] = {1.0, 0.5}, low[2] = {1e-12, -0.5};
  bank.start_segment(high, kTol);
  ASSERT_EQ(bank.observe(low), 1);
  ASSERT_TRUE(bank.changed(2));
  EXPECT_FALSE(bank.change_cannot_matter(2, kTol));
}

}  // namespace
}  // namespace hybrid
