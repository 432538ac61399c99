// Sets as formulas over atoms g ≥ 0 (libhybrid/state_set.hpp). Expected
// memberships follow from the definitions by hand.
#include <gtest/gtest.h>

#include "hybrid/state_set.hpp"

namespace hybrid {
namespace {

TEST(StateSet, ComponentBoundsAndTolerance) {
  const StateSet s = at_least(0, 1.0);
  EXPECT_TRUE(s.contains(Vec<1>{1.0}));
  EXPECT_TRUE(s.contains(Vec<1>{2.0}));
  EXPECT_FALSE(s.contains(Vec<1>{1.0 - 1e-6}));
  EXPECT_TRUE(s.contains(Vec<1>{1.0 - 1e-10}, 1e-9));  // inflated by the tolerance
  EXPECT_FALSE(s.contains(Vec<1>{1.0 - 1e-8}, 1e-9));
  EXPECT_EQ(s.atom_count(), 1);
  EXPECT_EQ(s.atom_name(0), "x[0] >= 1");
}

TEST(StateSet, ConjunctionDisjunctionNegation) {
  const StateSet band = at_least(0, 0.0) && at_most(0, 1.0);
  EXPECT_TRUE(band.contains(Vec<1>{0.5}));
  EXPECT_FALSE(band.contains(Vec<1>{1.5}));
  const StateSet outside = !band;  // closure of the complement: x ≤ 0 or x ≥ 1
  EXPECT_TRUE(outside.contains(Vec<1>{-1.0}));
  EXPECT_TRUE(outside.contains(Vec<1>{1.0}));  // boundary belongs to both (closed sets)
  EXPECT_FALSE(outside.contains(Vec<1>{0.5}));
  const StateSet either = at_most(0, -1.0) || at_least(0, 1.0);
  EXPECT_TRUE(either.contains(Vec<1>{-2.0}));
  EXPECT_FALSE(either.contains(Vec<1>{0.0}));
  EXPECT_EQ(either.atom_count(), 2);
}

TEST(StateSet, NegatedAtomsReportSignedValues) {
  const StateSet s = !at_least(0, 2.0);  // {2 − x ≥ 0}
  EXPECT_DOUBLE_EQ(s.atom_value(0, Vec<1>{3.0}.data()), -1.0);
  EXPECT_TRUE(s.contains(Vec<1>{1.0}));
}

TEST(StateSet, EqualityIsTwoAtoms) {
  const StateSet s = equal_to(1, 0.0);
  EXPECT_EQ(s.atom_count(), 2);
  EXPECT_TRUE(s.contains(Vec<2>{5.0, 0.0}));
  EXPECT_FALSE(s.contains(Vec<2>{5.0, 1e-3}));
  EXPECT_TRUE(s.contains(Vec<2>{5.0, 1e-12}, 1e-9));
}

TEST(StateSet, ConstantsFoldAndHaveNoAtoms) {
  EXPECT_TRUE((everywhere() && at_least(0, 0.0)).atom_count() == 1);
  EXPECT_TRUE((nowhere() && at_least(0, 0.0)).is_nothing());
  EXPECT_TRUE((everywhere() || at_least(0, 0.0)).is_everything());
  EXPECT_TRUE((!everywhere()).is_nothing());
  EXPECT_FALSE(nowhere().contains(Vec<1>{0.0}, 1.0));
  EXPECT_TRUE(everywhere().contains(Vec<1>{0.0}));
}

TEST(StateSet, LambdaAtomsOnFixedSizeVectors) {
  const StateSet disk = StateSet::atom("disk", [](const Vec<2>& x) { return 1.0 - x.squaredNorm(); });
  EXPECT_TRUE(disk.contains(Vec<2>{0.5, 0.5}));
  EXPECT_FALSE(disk.contains(Vec<2>{1.0, 1.0}));
  EXPECT_EQ(disk.describe(), "disk");
}

}  // namespace
}  // namespace hybrid
