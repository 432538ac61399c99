// The invariant check must catch each kind of broken arc: hand-built arcs
// for the bouncing ball (C = {h ≥ 0}, D = {h ≤ 0, v ≤ 0}, g = (0, −0.8 v)),
// each violating exactly one invariant.
#include <gtest/gtest.h>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/verification/arc_invariants.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

HybridArc arc_of(std::initializer_list<std::array<double, 4>> rows) {
  HybridArc a(2, {"height", "velocity"});
  for (const auto& r : rows) {
    const double x[2] = {r[2], r[3]};
    a.push_back(r[0], static_cast<long>(r[1]), x);
  }
  return a;
}

std::string check(const HybridArc& a) {
  const auto rep = verification::check_arc_invariants(a, BouncingBall{});
  return rep.ok() ? "" : rep.violations.front();
}

TEST(ArcInvariants, AcceptsAValidArc) {
  // Flow to the floor, jump (0, −1) → (0, 0.8), flow up.
  EXPECT_EQ(check(arc_of({{0, 0, 0.5, -0.5}, {0.5, 0, 0.0, -1.0}, {0.5, 1, 0.0, 0.8}, {0.6, 1, 0.07, 0.7}})), "");
}

TEST(ArcInvariants, RejectsTimeGoingBack) {
  EXPECT_NE(check(arc_of({{0, 0, 1, 0}, {0.5, 0, 0.9, -0.4}, {0.4, 0, 0.8, -0.5}})).find("t decreases"),
            std::string::npos);
}

TEST(ArcInvariants, RejectsAStepWhereBothOrNeitherIncrease) {
  EXPECT_NE(check(arc_of({{0, 0, 0, -1}, {0.1, 1, 0, 0.8}})).find("exactly one"), std::string::npos);
  EXPECT_NE(check(arc_of({{0, 0, 1, 0}, {0, 0, 1, 0}})).find("exactly one"), std::string::npos);
}

TEST(ArcInvariants, RejectsAFlowSampleOutsideC) {
  EXPECT_NE(check(arc_of({{0, 0, 0.1, -1}, {0.2, 0, -0.1, -1.2}, {0.3, 0, 0.2, 1}})).find("outside C"),
            std::string::npos);
}

TEST(ArcInvariants, RejectsAFlowSampleInsideDUnderJumpPriority) {
  // (0, −1) ∈ D is passed through as an interior flow sample.
  EXPECT_NE(check(arc_of({{0, 0, 0.1, -1}, {0.1, 0, 0.0, -1}, {0.2, 0, 0.0, -1}})).find("inside D"), std::string::npos);
}

TEST(ArcInvariants, RejectsAJumpThatIsNotG) {
  EXPECT_NE(check(arc_of({{0, 0, 0, -1}, {0, 1, 0, 0.9}})).find("not G"), std::string::npos);
}

}  // namespace
}  // namespace hybrid
