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

// A bank with the absolute tolerance kTol (the override), as the tests
// below were written for; the scaled tolerances have their own tests.
GuardBank absolute_bank(const StateSet& c, const StateSet& d) { return GuardBank(c, d, 2, kTol); }

// A segment starts at x, with x's tolerances measured first (the engine's
// order: hybrid_loop.cpp measures, flow_segment.cpp starts).
void start_at(GuardBank& bank, const double* x, double res = 0.0, const double* xdot = nullptr) {
  bank.measure(
      x, res, [xdot] { return xdot; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  bank.start_segment(x);
}

const std::vector<double> kRelaxed(3, kTol);  // every atom of BallSets relaxed by kTol

// The bouncing ball's sets: C = {h ≥ 0}, D = {h ≤ 0, v ≤ 0}.
struct BallSets {
  StateSet c = at_least(0, 0.0);
  StateSet d = at_most(0, 0.0) && at_most(1, 0.0);
};

TEST(GuardBank, NumbersTheAtomsOfCFirstAndNamesThemWithTheComponents) {
  const BallSets s;
  const GuardBank bank = absolute_bank(s.c, s.d);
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
  GuardBank bank = absolute_bank(c, d);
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
  GuardBank bank = absolute_bank(c, d);
  const double x[1] = {0.25};
  bank.evaluate(x);
  EXPECT_EQ(bank.value(0), 0.75);
  EXPECT_EQ(bank.value(0), c.atom_value(0, x));
}

TEST(GuardBank, AnAtomOfCStartingInsideItsBandHoldsDownToMinusTolerance) {
  const BallSets s;
  GuardBank bank = absolute_bank(s.c, s.d);
  const double in_band[2] = {-0.5 * kTol, 1.0};
  start_at(bank, in_band);
  EXPECT_EQ(bank.threshold(0), -kTol);
  EXPECT_TRUE(bank.truth(0));
  EXPECT_TRUE(bank.flow_set_holds(in_band));
  // D's atoms keep threshold 0: only C's boundary gets the band (D is
  // tested with the tolerance where a change is located).
  EXPECT_EQ(bank.threshold(1), 0.0);
  EXPECT_EQ(bank.threshold(2), 0.0);

  const double outside[2] = {-2.0 * kTol, 1.0};
  start_at(bank, outside);
  EXPECT_EQ(bank.threshold(0), 0.0);
  EXPECT_FALSE(bank.truth(0));
  EXPECT_FALSE(bank.flow_set_holds(outside));

  const double inside[2] = {0.5, 1.0};
  start_at(bank, inside);
  EXPECT_EQ(bank.threshold(0), 0.0);
  EXPECT_TRUE(bank.truth(0));
}

TEST(GuardBank, ThinAtomsOfCHoldDownToMinusToleranceEverywhere) {
  const StateSet c = equal_to(1, 0.0);  // v = 0: v ≥ 0 and v ≤ 0, both thin
  const StateSet d = nowhere();
  GuardBank bank = absolute_bank(c, d);
  const double x[2] = {3.0, 0.25};
  start_at(bank, x);
  EXPECT_EQ(bank.threshold(0), -kTol);
  EXPECT_EQ(bank.threshold(1), -kTol);
  EXPECT_TRUE(bank.truth(0));   // v − 0 = 0.25
  EXPECT_FALSE(bank.truth(1));  // 0 − v = −0.25 < −tol
}

TEST(GuardBank, ABandStartAtomBecomesOrdinaryOnceItReachesZero) {
  const BallSets s;
  GuardBank bank = absolute_bank(s.c, s.d);
  const double start[2] = {-0.5 * kTol, 1.0};
  start_at(bank, start);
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
  GuardBank bank = absolute_bank(s.c, s.d);
  // Flight down through the floor: h ≥ 0 turns false (relevant), h ≤ 0 turns
  // true (relevant); v ≤ 0 stays true.
  const double above[2] = {1.0, -1.0}, below[2] = {-1.0, -1.0};
  start_at(bank, above);
  EXPECT_EQ(bank.observe(below), 2);
  EXPECT_TRUE(bank.changed(0) && bank.relevant_change(0));
  EXPECT_TRUE(bank.changed(1) && bank.relevant_change(1));
  EXPECT_FALSE(bank.changed(2));
  // The way back up: h ≥ 0 turns true, h ≤ 0 turns false, both irrelevant.
  start_at(bank, below);
  EXPECT_EQ(bank.observe(above), 2);
  EXPECT_FALSE(bank.relevant_change(0));
  EXPECT_FALSE(bank.relevant_change(1));
}

TEST(GuardBank, TheApexOfAFlightCannotMatter) {
  // v ≤ 0 turns true at h = 1: in C, and D needs h ≤ 0 too.
  const BallSets s;
  GuardBank bank = absolute_bank(s.c, s.d);
  const double rising[2] = {1.0, 0.5}, falling[2] = {1.0, -0.5};
  start_at(bank, rising);
  ASSERT_EQ(bank.observe(falling), 1);
  ASSERT_TRUE(bank.relevant_change(2));
  EXPECT_TRUE(bank.change_cannot_matter(2, kRelaxed));
}

TEST(GuardBank, AChangeThatPutsXIntoDWithinToleranceCanMatter) {
  // h = 1e-12: h ≤ 0 is false (g = −1e-12) but holds relaxed (g ≥ −tol) at
  // both checkpoints, so v ≤ 0 turning true puts x in D within tolerance.
  const BallSets s;
  GuardBank bank = absolute_bank(s.c, s.d);
  const double rising[2] = {1e-12, 0.5}, falling[2] = {1e-12, -0.5};
  start_at(bank, rising);
  ASSERT_EQ(bank.observe(falling), 1);
  EXPECT_FALSE(bank.change_cannot_matter(2, kRelaxed));
}

TEST(GuardBank, ADAtomEnteringItsBandAtOneEndOnlyCanMatter) {
  // h goes from 1 to 1e-12: h ≤ 0 stays false, but turns true relaxed; the
  // located point of the v change could be relaxed-in D.
  const BallSets s;
  GuardBank bank = absolute_bank(s.c, s.d);
  const double high[2] = {1.0, 0.5}, low[2] = {1e-12, -0.5};
  start_at(bank, high);
  ASSERT_EQ(bank.observe(low), 1);
  ASSERT_TRUE(bank.changed(2));
  EXPECT_FALSE(bank.change_cannot_matter(2, kRelaxed));
}

// --- the scaled tolerances (no override) -----------------------------------

TEST(GuardBankScaled, ABoundsRoundingToleranceIsRelativeToItsTerms) {
  // kRoundingRelative (|x_c| + |c|): x[0] ≥ 3 at x[0] = 2.5, and the product
  // x0 x1 ≤ 2 at (2.5, −4): |−10| + 2.
  const StateSet c = at_least(0, 3.0);
  const StateSet d = product_at_most(0, 1, 2.0, "x0 x1 <= 2");
  const GuardBank bank(c, d, 2, std::nullopt);
  const double x[2] = {2.5, -4.0};
  EXPECT_DOUBLE_EQ(bank.rounding_tolerance(0, x), engine::kRoundingRelative * 5.5);
  EXPECT_DOUBLE_EQ(bank.rounding_tolerance(1, x), engine::kRoundingRelative * 12.0);
  // Scaled by 1e-6 (bound too): the tolerance scales with it.
  const StateSet c_small = at_least(0, 3e-6), none = nowhere();  // the bank keeps references
  const GuardBank small(c_small, none, 2, std::nullopt);
  const double xs[2] = {2.5e-6, 0.0};
  EXPECT_DOUBLE_EQ(small.rounding_tolerance(0, xs), engine::kRoundingRelative * 5.5e-6);
}

TEST(GuardBankScaled, RatesAreTheAtomsDerivativesAlongTheFlow) {
  // ġ of h ≥ 0 is ḣ, of h ≤ 0 is −ḣ, of v ≤ 0 is −v̇; a product's is the
  // product rule; a general atom's (central differences) agrees with its
  // derivative to the difference's truncation, ~1e-10 here.
  const StateSet c = at_least(0, 0.0) && product_at_least(0, 1, 1.0, "h v >= 1");
  const StateSet d = at_most(0, 0.0) && at_most(1, 0.0) &&
                     StateSet::atom("circle", [](const double* x) { return 4.0 - x[0] * x[0] - x[1] * x[1]; });
  const GuardBank bank(c, d, 2, std::nullopt);
  const double x[2] = {1.5, -2.0}, xdot[2] = {-2.0, -9.81};
  std::vector<double> r;
  bank.rates(x, xdot, r);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0], -2.0);
  EXPECT_EQ(r[1], -2.0 * -2.0 + 1.5 * -9.81);
  EXPECT_EQ(r[2], 2.0);
  EXPECT_EQ(r[3], 9.81);
  EXPECT_NEAR(r[4], -2.0 * 1.5 * -2.0 - 2.0 * -2.0 * -9.81, 1e-8);
}

TEST(GuardBankScaled, AnApexJustAboveTheFloorIsNotOnTheFloor) {
  // The Zeno ball's apex 7.6e-10 after its 15th impact, v = 0: h ≤ 0 fails
  // with every tolerance it can get (its rate, −v, is 0), so x ∉ D; the old
  // absolute 1e-9 put it in D.
  const BallSets s;
  GuardBank bank(s.c, s.d, 2, std::nullopt);
  const double apex[2] = {7.6e-10, 0.0}, xdot[2] = {0.0, -9.81};
  bank.measure(
      apex, 1e-14, [&] { return xdot; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  EXPECT_FALSE(bank.point_in_jump_set());
  EXPECT_TRUE(bank.point_in_flow_set());
  GuardBank old = absolute_bank(s.c, s.d);
  old.measure(
      apex, 1e-14, [&] { return xdot; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  EXPECT_TRUE(old.point_in_jump_set());
}

TEST(GuardBankScaled, AStateLocatedPastACrossingIsWithinItsRateAllowance) {
  // A ball that crossed the floor at speed 3 and was located 1e-14 s late is
  // 3e-14 below it: with the event's time resolution 1e-14 the allowance
  // kRateSafety · 1e-14 · 3 keeps it in C; without an event (res = 0) it
  // is outside C, and far below (1e-12) it is outside either way.
  // (A fresh bank each time: a tolerance an event gave stays with the atom
  // while the state stays within it.)
  const BallSets s;
  const double xdot[2] = {-3.0, -9.81};
  auto in_c = [&](double h, double res) {
    GuardBank bank(s.c, s.d, 2, std::nullopt);
    const double x[2] = {h, -3.0};
    bank.measure(
        x, res, [&] { return xdot; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
    return bank.point_in_flow_set();
  };
  EXPECT_TRUE(in_c(-3e-14, 1e-14));
  EXPECT_FALSE(in_c(-3e-14, 0.0));
  EXPECT_FALSE(in_c(-1e-12, 1e-14));
}

TEST(GuardBankScaled, EventFunctionsAreTheSetsMarginsWithDirections) {
  // One root function per set: its margin over r_i = g_i − threshold_i (∧
  // as min, ∨ as max), ≥ 0 exactly on the set; C watched falling, D rising.
  // At (h, v) = (0.5, 1): C = {h ≥ 0} gives 0.5, D = {h ≤ 0, v ≤ 0} gives
  // min(−0.5, −1) = −1.
  const BallSets s;
  GuardBank bank(s.c, s.d, 2, std::nullopt);
  const double x[2] = {0.5, 1.0};
  start_at(bank, x);
  ASSERT_EQ(bank.root_count(), 2);
  double r[2];
  GuardBank::event_values(&bank, 0.0, x, r);
  EXPECT_EQ(r[0], 0.5);
  EXPECT_EQ(r[1], -1.0);
  EXPECT_EQ(bank.event_directions()[0], -1);
  EXPECT_EQ(bank.event_directions()[1], +1);
  // At the apex (h > 0, v = 0) D's margin stays −h: no root for v ≤ 0 alone.
  const double apex[2] = {0.5, 0.0};
  GuardBank::event_values(&bank, 0.0, apex, r);
  EXPECT_EQ(r[1], -0.5);
}

TEST(GuardBankScaled, AnEventsToleranceStaysWhileTheStateStaysOnTheBoundary) {
  // v located 1e-17 below 0 at a slip-to-stick event (res 1e-14, v̇ = −5)
  // holds v = 0; later, in the stick phase (v̇ = 0, no event), the same v
  // still holds: the tolerance was carried. Once a checkpoint sees v far
  // from 0, it is dropped.
  const StateSet c = equal_to(1, 0.0), d = nowhere();  // the bank keeps references
  GuardBank bank(c, d, 2, std::nullopt);
  const double stuck[2] = {1.0, -1e-17}, at_event[2] = {0.0, -5.0}, resting[2] = {0.0, 0.0};
  bank.measure(
      stuck, 1e-14, [&] { return at_event; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  EXPECT_TRUE(bank.point_in_flow_set());
  bank.measure(
      stuck, 0.0, [&] { return resting; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  EXPECT_TRUE(bank.point_in_flow_set());
  bank.start_segment(stuck);
  const double moving[2] = {1.0, 0.5};
  bank.observe(moving);
  bank.accept();
  bank.measure(
      stuck, 0.0, [&] { return resting; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  EXPECT_FALSE(bank.point_in_flow_set());
}

TEST(GuardBankWatched, AStillComponentThatMovesEndsTheRestrictionFromTheLastCheckpoint) {
  // The sets of the test above at q = 0: restricted to C's first v ≥ 0 and
  // D's v ≤ 0. If q moves after all (the probes saw q̇ = 0, a later
  // checkpoint sees q = 1e-3), every atom is looked at again, the skipped
  // ones from their values at the last checkpoint (by hand: v = 0.4 there,
  // 0.3 now), so the change of q's atoms is seen between the two.
  const StateSet c = (equal_to(0, 0.0) && at_least(1, 0.0)) || (equal_to(0, 1.0) && at_least(1, 0.0));
  const StateSet d = equal_to(0, 0.0) && at_most(1, 0.0);
  GuardBank bank(c, d, 2, std::nullopt);
  const double x0[2] = {0.0, 0.5}, x1[2] = {0.0, 0.4}, x2[2] = {1e-3, 0.3};
  const double still_q[2] = {0.0, -1.0}, moving_q[2] = {1.0, -1.0};
  start_at(bank, x0);
  const char moving[2] = {0, 1};
  bank.select_watched(moving);
  ASSERT_TRUE(bank.restricted_to_margins());
  bank.start_rates(x0, still_q);
  bank.checkpoint_rates(x1, still_q);
  EXPECT_EQ(bank.observe(x1), 0);
  bank.accept();
  EXPECT_EQ(bank.previous_value(5), 0.5);  // skipped: still the segment's start
  bank.checkpoint_rates(x2, moving_q);
  EXPECT_FALSE(bank.restricted_to_margins());
  EXPECT_EQ(bank.previous_value(5), 0.4);  // re-evaluated at the last checkpoint
  EXPECT_EQ(bank.previous_rate(5), -1.0);
  // C's q ≤ 0 (atom 1) and D's q ≤ 0 (atom 7) turn false; C's q ≥ 0 and
  // everything else keeps its truth.
  EXPECT_EQ(bank.observe(x2), 2);
  EXPECT_TRUE(bank.changed(1));
  EXPECT_TRUE(bank.changed(7));
  EXPECT_EQ(bank.value(5), 0.3);
  EXPECT_EQ(bank.watch_of(2), bank.watch_of(5));  // watched again, as one
}

TEST(GuardBankWatched, NoRestrictionWhereAToleranceCouldFlipAStillAtomOfD) {
  // D = (q ≥ 1 ∧ v ≤ 0) ∨ v ≤ −1 at q = 1 − 1e-10: q ≥ 1 is false by its
  // sign but true within its rounding tolerance (1e-9 (|q| + 1) ≈ 2e-9),
  // which stop_at's membership test applies. Folding it as false would drop
  // the first part, so the bank does not restrict itself.
  const StateSet c = everywhere();
  const StateSet d = (at_least(0, 1.0) && at_most(1, 0.0)) || at_most(1, -1.0);
  GuardBank bank(c, d, 2, std::nullopt);
  const double x[2] = {1.0 - 1e-10, 0.5};
  start_at(bank, x);
  const char moving[2] = {0, 1};
  bank.select_watched(moving);
  EXPECT_FALSE(bank.restricted_to_margins());
  // At q = 0.5 the same atom is false beyond any tolerance: restricted.
  const double far[2] = {0.5, 0.5};
  start_at(bank, far);
  bank.select_watched(moving);
  EXPECT_TRUE(bank.restricted_to_margins());
}

TEST(GuardBankWatched, AnAtomHeldDownToMinusTolIsScaledToOrderOneInItsMargin) {
  // C = {v = 0 ∧ φ ≤ 1} (a stick phase): the thin atoms of v hold down to
  // −tol, so r = g + tol is tiny for the whole segment; in the root function
  // it is r / tol (the margin's sign, hence its roots, unchanged). v is
  // located 1e-13 below 0 (res 1e-12, v̇ = −5: tol ≈ 4 · 1e-12 · 5 = 2e-11):
  // the margin is min(≈ 1, ≈ 1e9, 1 − 0.5) = 0.5 exactly, not ≈ 2e-11.
  const StateSet c = equal_to(0, 0.0) && at_most(1, 1.0), d = nowhere();  // the bank keeps references
  GuardBank bank(c, d, 2, std::nullopt);
  const double x[2] = {-1e-13, 0.5}, xdot[2] = {-5.0, 1.0};
  bank.measure(
      x, 1e-12, [&] { return xdot; }, [] { return static_cast<const std::vector<double>*>(nullptr); });
  bank.start_segment(x);
  ASSERT_LT(bank.threshold(0), 0.0);  // held down to −tol
  const char moving[2] = {1, 1};
  bank.select_watched(moving);
  double r[1];
  GuardBank::event_values(&bank, 0.0, x, r);
  EXPECT_EQ(r[0], 0.5);
  // v at −2 tol: outside, and the margin says so.
  const double out[2] = {2.0 * bank.threshold(0), 0.5};
  GuardBank::event_values(&bank, 0.0, out, r);
  EXPECT_LT(r[0], 0.0);
}

}  // namespace
}  // namespace hybrid

namespace hybrid {
namespace {

TEST(GuardBankWatched, OnePerDistinctBoundAndNoneForComponentsTheFlowDoesNotMove) {
  // x = (q, v), a mode and a velocity: C = (q = 0 ∧ v ≥ 0) ∨ (q = 1 ∧ v ≥ 0),
  // D = q = 0 ∧ v ≤ 0. The flow moves v only: C's v ≥ 0 of the q = 0 part
  // and D's v ≤ 0 are watched; the four q atoms of C and two of D are not
  // (their component keeps its value), nor is the v ≥ 0 of C's q = 1 part,
  // which q = 1 being false decides (the bank is restricted to the atoms
  // the folded margins read): 2 of 9 atoms.
  const StateSet c = (equal_to(0, 0.0) && at_least(1, 0.0)) || (equal_to(0, 1.0) && at_least(1, 0.0));
  const StateSet d = equal_to(0, 0.0) && at_most(1, 0.0);
  engine::GuardBank bank(c, d, 2, std::nullopt);
  ASSERT_EQ(bank.size(), 9);
  const double x[2] = {0.0, 0.5};
  bank.measure(
      x, 0.0, [] { return static_cast<const double*>(nullptr); },
      [] { return static_cast<const std::vector<double>*>(nullptr); });
  bank.start_segment(x);
  const char moving[2] = {0, 1};
  bank.select_watched(moving);
  ASSERT_EQ(bank.watched_count(), 2);
  EXPECT_TRUE(bank.restricted_to_margins());
  EXPECT_GE(bank.watch_of(2), 0);   // C's v ≥ 0 of q = 0
  EXPECT_EQ(bank.watch_of(5), -1);  // C's v ≥ 0 of q = 1: cannot alter C while q = 0
  EXPECT_EQ(bank.watch_of(0), -1);  // C's q ≥ 0
  // The q atoms fold out of the root functions with their truths at q = 0:
  // C = (true ∧ v ≥ 0) ∨ (false ∧ …) is v ≥ 0, D = true ∧ v ≤ 0 is v ≤ 0.
  double folded[2];
  engine::GuardBank::event_values(&bank, 0.0, x, folded);
  EXPECT_EQ(folded[0], 0.5);
  EXPECT_EQ(folded[1], -0.5);
  // Everything moving: every distinct (bound, threshold, direction) once.
  const char all[2] = {1, 1};
  bank.select_watched(all);
  EXPECT_FALSE(bank.restricted_to_margins());     // nothing is still: nothing to fold
  EXPECT_EQ(bank.watch_of(2), bank.watch_of(5));  // C's two v ≥ 0 (same bound, threshold, direction): one
  EXPECT_EQ(bank.watched_count(), 2 + 4 + 2);     // + C's q ≥ 0, q ≤ 0, q ≥ 1, q ≤ 1 and D's q ≥ 0, q ≤ 0
  // The root functions are the margins: C's max(min(0, 0, 0.5), min(q ≥ 1:
  // −1 + tol, …)) = 0 (q = 0 is an equality: its atoms are exactly 0
  // here), D's min(0, 0, −0.5) = −0.5.
  ASSERT_EQ(bank.root_count(), 2);
  double r[2];
  engine::GuardBank::event_values(&bank, 0.0, x, r);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], -0.5);
}

}  // namespace
}  // namespace hybrid
