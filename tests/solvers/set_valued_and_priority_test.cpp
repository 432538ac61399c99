// Set-valued jump maps (selection and explore), the random priority, and the
// progress callback. Expected trees and jump positions are derived by hand in
// the comments.
#include <gtest/gtest.h>

#include <array>
#include <map>

#include "arc_assertions.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

// models::BranchingReset: x' = 1 on C = {x ≤ 1}; D = {x = 1}; G(x) = {0, 2}.
// Successor 0 flows one more time unit back to x = 1; successor 2 is in
// neither C nor D, so that solution ends there (left_C_and_D). With J jumps
// allowed the tree has J + 1 maximal solutions: for k = 1..J, "0 for k − 1
// jumps, then 2" ends with k jumps at t = k; "0 every time" reaches x = 1
// again at t = J + 1 with a jump due at j = J (j_reached).
using TwoSuccessors = models::BranchingReset;

TEST(SetValuedJumps, ExploreReturnsTheWholeTree) {
  const TwoSuccessors m;
  for (long J : {1L, 3L, 5L}) {
    const auto ex = explore(m, Vec<1>{0.0}, Horizon{.t = 100.0, .j = J});
    EXPECT_FALSE(ex.truncated) << ex.message;
    ASSERT_EQ(static_cast<long>(ex.solutions.size()), J + 1);
    std::map<long, int> ended_left_by_jumps;
    int reached_j = 0;
    for (const auto& s : ex.solutions) {
      const auto& r = s.result;
      test_support::expect_arc_invariants(r, m);
      if (r.cause == TerminationCause::left_C_and_D) {
        ++ended_left_by_jumps[r.arc.jump_count()];
        EXPECT_EQ(s.choices.back(), 1);  // the last branch took successor 2
        EXPECT_NEAR(r.arc.end_time().t, static_cast<double>(r.arc.jump_count()), 1e-8);
        EXPECT_EQ(r.arc.x(r.arc.size() - 1)[0], 2.0);
      } else {
        EXPECT_EQ(r.cause, TerminationCause::j_reached);
        EXPECT_EQ(r.arc.jump_count(), J);
        EXPECT_NEAR(r.arc.end_time().t, J + 1.0, 1e-8);
        ++reached_j;
      }
    }
    EXPECT_EQ(reached_j, 1);
    for (long k = 1; k <= J; ++k) EXPECT_EQ(ended_left_by_jumps[k], 1) << "J = " << J << ", k = " << k;
  }
}

TEST(SetValuedJumps, ExploreSaysWhenTheBoundCutsTheTree) {
  const auto ex = explore(TwoSuccessors{}, Vec<1>{0.0}, Horizon{.t = 100.0, .j = 5}, {.max_solutions = 2});
  EXPECT_TRUE(ex.truncated);
  EXPECT_EQ(ex.solutions.size(), 2u);
  EXPECT_NE(ex.message.find("max_solutions"), std::string::npos);
}

TEST(SetValuedJumps, SimulateFollowsTheFirstSuccessorByDefault) {
  const auto r = simulate(TwoSuccessors{}, Vec<1>{0.0}, Horizon{.t = 100.0, .j = 4});
  EXPECT_EQ(r.cause, TerminationCause::j_reached);
  for (const auto& e : r.events) {
    EXPECT_EQ(e.successor, 0);
    EXPECT_EQ(e.successor_count, 2);
  }
}

TEST(SetValuedJumps, SeededRandomSelectionIsReproducible) {
  const TwoSuccessors m;
  auto run = [&](std::uint64_t seed) {
    return simulate(m, Vec<1>{0.0}, Horizon{.t = 100.0, .j = 50},
                    {.jump_selection = JumpSelection::random, .seed = seed});
  };
  const auto a = run(7), b = run(7);
  ASSERT_EQ(a.arc.size(), b.arc.size());
  for (std::size_t k = 0; k < a.arc.size(); ++k) EXPECT_EQ(a.arc.x(k)[0], b.arc.x(k)[0]);
  // Successor 2 ends the solution: with a fair draw, the chance that seeds
  // 1..20 all end after the same number of jumps is negligible.
  std::map<long, int> lengths;
  for (std::uint64_t s = 1; s <= 20; ++s) ++lengths[run(s).arc.jump_count()];
  EXPECT_GT(lengths.size(), 2u);
}

// x' = 1, C = {x ≤ 2}, D = {x ≥ 1}, G(x) = 0. C ∩ D = [1, 2]. Under the random
// priority each visit of [1, 2] draws once: jump at x = 1 (probability p) or
// flow to x = 2, where the flow must leave C and the solution jumps. So
// every pre-jump state is 1 or 2, whatever the step size.
struct Overlap {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>&) const { return Vec<1>::Zero(); }
  StateSet flow_set() const { return at_most(0, 2.0); }
  StateSet jump_set() const { return at_least(0, 1.0); }
};

std::vector<int> jump_positions(const SimulationResult& r) {
  std::vector<int> out;
  for (const auto& e : r.events) out.push_back(static_cast<int>(std::lround(e.x_before[0])));
  return out;
}

TEST(RandomPriority, DrawsOncePerVisitIndependentOfStepSize) {
  const Overlap m;
  const Horizon h{.t = 1e6, .j = 200};
  const SimulationOptions coarse{.priority = Priority::random, .seed = 42};
  SimulationOptions fine = coarse;
  fine.max_step = 0.01;
  const auto a = simulate(m, Vec<1>{0.0}, h, coarse);
  const auto b = simulate(m, Vec<1>{0.0}, h, fine);
  ASSERT_EQ(a.arc.jump_count(), 200);
  const auto pa = jump_positions(a), pb = jump_positions(b);
  EXPECT_EQ(pa, pb);  // same draws: one per visit, not one per step
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_NEAR(a.events[k].x_before[0], pa[k], 1e-8);
    EXPECT_TRUE(pa[k] == 1 || pa[k] == 2);
  }
  // p = 0.5 over 200 visits: binomial mean 100, sd 7.1; ±35 is 5 sd.
  const long at_one = std::count(pa.begin(), pa.end(), 1);
  EXPECT_NEAR(at_one, 100, 35);
  test_support::expect_arc_invariants(a, m, Priority::flow);  // flow samples in C; D allowed (random)
}

TEST(RandomPriority, ProbabilityOneIsJumpPriorityAndZeroIsFlowPriority) {
  const Overlap m;
  const Horizon h{.t = 1e6, .j = 10};
  const auto always = simulate(m, Vec<1>{0.0}, h, {.priority = Priority::random, .jump_probability = 1.0});
  const auto never = simulate(m, Vec<1>{0.0}, h, {.priority = Priority::random, .jump_probability = 0.0});
  for (int p : jump_positions(always)) EXPECT_EQ(p, 1);
  for (int p : jump_positions(never)) EXPECT_EQ(p, 2);
  EXPECT_EQ(jump_positions(always).size(), 10u);
}

TEST(RandomPriority, SameSeedSameArcOtherSeedOtherArc) {
  const Overlap m;
  const Horizon h{.t = 1e6, .j = 60};
  auto run = [&](std::uint64_t seed) {
    return jump_positions(simulate(m, Vec<1>{0.0}, h, {.priority = Priority::random, .seed = seed}));
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));  // 60 fair draws agree by chance with probability 2^-60
}

TEST(Progress, CallbackSeesFractionsAndCanCancel) {
  const Overlap m;
  std::vector<double> fractions;
  SimulationOptions o{.priority = Priority::flow, .max_step = 0.05};
  o.progress = [&](const SimulationProgress& p) {
    fractions.push_back(p.t_fraction);
    return p.t < 3.0;
  };
  const auto r = simulate(m, Vec<1>{0.0}, Horizon{.t = 10.0}, o);
  EXPECT_EQ(r.cause, TerminationCause::cancelled) << r.message;
  EXPECT_GE(r.arc.end_time().t, 3.0);
  EXPECT_LT(r.arc.end_time().t, 3.0 + 0.05 + 1e-12);  // cancelled at the first step end past t = 3
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_NEAR(fractions.back(), r.arc.end_time().t / 10.0, 1e-12);
  test_support::expect_arc_invariants(r, m, Priority::flow);
}

}  // namespace
}  // namespace hybrid
