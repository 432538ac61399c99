// StateSet and the state's components (libhybrid/state_set.hpp): printing
// with the model's component names, the run-time check that a set reads no
// component past the state, and the compile-time check of constant
// component indices (Component<N>). Expected strings are the formats of
// at_least/at_most ("x[i] >= c", value printed by ostream) with x[i]
// replaced by the name.
#include <gtest/gtest.h>

#include <type_traits>

#include "hybrid/errors.hpp"
#include "hybrid/state_set.hpp"

namespace hybrid {
namespace {

// A constant index converts to Component<N> only inside [0, N): the
// conversion is consteval, and out of range it calls a non-constexpr
// function, so it is not a constant expression (the integral_constant
// cannot be formed). This is what makes at_least<dim>(3, 0.0) in a
// 1-dimensional model a compile error.
template <int N, int I>
concept IndexFits = requires {
  typename std::integral_constant<int, Component<N>(I).index>;
};

static_assert(IndexFits<1, 0>);
static_assert(IndexFits<6, 5>);
static_assert(!IndexFits<1, 1>);
static_assert(!IndexFits<1, 3>);
static_assert(!IndexFits<6, 6>);
static_assert(!IndexFits<2, -1>);
// The bounds with the dimension given take the checked index.
static_assert(std::is_same_v<decltype(&at_least<2>), StateSet (*)(Component<2>, double)>);
static_assert(std::is_same_v<decltype(&equal_to<3>), StateSet (*)(Component<3>, double)>);

TEST(StateSetComponents, CheckedBoundsAreTheSameSetsAsUnchecked) {
  const StateSet checked = at_least<2>(1, 0.5) && equal_to<2>(0, 1.0);
  const StateSet unchecked = at_least(1, 0.5) && equal_to(0, 1.0);
  EXPECT_EQ(checked.describe(), unchecked.describe());
  StateSet::BoundForm a, b;
  ASSERT_TRUE(checked.bound_form(0, a));
  ASSERT_TRUE(unchecked.bound_form(0, b));
  EXPECT_EQ(a, b);
}

TEST(StateSetComponents, DescribeNamesComponentBounds) {
  const std::vector<std::string> names{"height", "velocity"};
  const StateSet d = at_most(0, 0.0) && at_most(1, 0.0);
  EXPECT_EQ(d.describe(), "(x[0] <= 0 and x[1] <= 0)");
  EXPECT_EQ(d.describe(names), "(height <= 0 and velocity <= 0)");
  EXPECT_EQ(d.atom_name(1, names), "velocity <= 0");
  // A negated bound, and a timer window as the automata write it.
  const std::vector<std::string> timer{"sigma", "phi", "tau"};
  EXPECT_EQ((!at_least(2, 0.1)).describe(timer), "not(tau >= 0.1)");
  EXPECT_EQ((at_least(2, 0.01) || at_most(2, 0.02)).describe(timer), "(tau >= 0.01 or tau <= 0.02)");
}

TEST(StateSetComponents, DescribeKeepsTheNamesOfOtherAtoms) {
  const std::vector<std::string> names{"sigma", "phi", "v"};
  const StateSet s = product_at_least(1, 0, 0.0, "phi sigma >= 0") ||
                     StateSet::atom("v^2 <= 1", [](const double* x) { return 1.0 - x[2] * x[2]; });
  EXPECT_EQ(s.describe(names), "(phi sigma >= 0 or v^2 <= 1)");
  // Fewer names than the bound's component: the bound keeps its own name.
  EXPECT_EQ(at_least(3, 1.0).describe(names), "x[3] >= 1");
}

TEST(StateSetComponents, ComponentsReadIsTheLargestIndexPlusOne) {
  EXPECT_EQ(everywhere().components_read(), 0);
  EXPECT_EQ(nowhere().components_read(), 0);
  EXPECT_EQ(at_least(3, 0.0).components_read(), 4);
  EXPECT_EQ(product_at_most(1, 4, 0.0, "x1 x4 <= 0").components_read(), 5);
  EXPECT_EQ((at_least(0, 0.0) && !at_most(2, 1.0)).components_read(), 3);
  EXPECT_EQ(StateSet::atom("g", [](const Vec<3>& x) { return x[0]; }).components_read(), 3);
  EXPECT_EQ(StateSet::atom("g", [](const double* x) { return x[0]; }).components_read(), 0);  // not known
  EXPECT_EQ(StateSet::atom(
                "g", [](const double* x) { return x[1]; }, 2)
                .components_read(),
            2);
}

TEST(StateSetComponents, RequireComponentsNamesTheSetTheIndexAndTheAtom) {
  EXPECT_NO_THROW(at_least(0, 0.0).require_components(1, "model m: flow set C"));
  try {
    (at_least(0, 0.0) && at_most(3, 1.0)).require_components(1, "model m: flow set C");
    FAIL() << "component 3 of a 1-dimensional state was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "model m: flow set C reads component 3 (atom 'x[3] <= 1'), but the state has 1 component");
  }
}

TEST(StateSetComponents, PullingBackChecksTheSubsystemsSet) {
  auto map = std::make_shared<const StateSet::StateMap>([](const double* X, double* z) { z[0] = X[0]; });
  EXPECT_NO_THROW(at_most(0, 1.0).pulled_back(map, 1, "a: "));
  try {
    at_most(1, 1.0).pulled_back(map, 1, "a: ");
    FAIL() << "component 1 of a 1-dimensional subsystem was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("subsystem a"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reads component 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hybrid
