// Arc operations on hand-built arcs whose domains are known exactly.
//
// The main arc M (one component p) jumps at its first sample, twice at one
// instant, and at its last sample:
//
//   k  t  j  p
//   0  0  0   5    j = 0 lives only at t = 0 (jump at t_0)
//   1  0  1   0    flow p = 2t on [0, 2] x {1}
//   2  1  1   2
//   3  2  1   4    two jumps at t = 2: 4 -> 10 -> 20
//   4  2  2  10    j = 2 lives only at t = 2
//   5  2  3  20    flow p = 20 + 2(t - 2) on [2, 3] x {3}
//   6  3  3  22
//   7  3  4   0    jump at the last sample: j = 4 lives only at t = 3
//
// Every interpolation weight below is 1/4, 1/2 or 3/4 of integers, so every
// expected value is exact in binary and compared with EXPECT_EQ.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hybrid/arc_operations.hpp"
#include "hybrid/errors.hpp"

namespace hybrid {
namespace {

struct Row {
  double t;
  long j;
  double p;
};

HybridArc arc_m() {
  HybridArc a(1, {"p"});
  const Row rows[] = {{0, 0, 5}, {0, 1, 0}, {1, 1, 2}, {2, 1, 4}, {2, 2, 10}, {2, 3, 20}, {3, 3, 22}, {3, 4, 0}};
  for (const Row& r : rows) a.push_back(r.t, r.j, &r.p);
  return a;
}

// Three components a, b, c; one jump at t = 1.
HybridArc arc_abc() {
  HybridArc a(3, {"a", "b", "c"});
  const double x0[] = {1, 2, 3}, x1[] = {4, 5, 6}, x2[] = {7, 8, 9};
  a.push_back(0.0, 0, x0);
  a.push_back(1.0, 0, x1);
  a.push_back(1.0, 1, x2);
  return a;
}

void expect_rows(const HybridArc& a, const std::vector<Row>& expected) {
  ASSERT_EQ(a.size(), expected.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.t(k), expected[k].t) << "sample " << k;
    EXPECT_EQ(a.j(k), expected[k].j) << "sample " << k;
    EXPECT_EQ(a.x(k)[0], expected[k].p) << "sample " << k;
  }
}

// A valid hybrid arc: every step either flows (t up, j same) or jumps (t same, j + 1).
bool steps_are_valid(const HybridArc& a) {
  for (std::size_t k = 0; k + 1 < a.size(); ++k) {
    const double dt = a.t(k + 1) - a.t(k);
    const long dj = a.j(k + 1) - a.j(k);
    if (!((dt > 0 && dj == 0) || (dt == 0 && dj == 1))) return false;
  }
  return true;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no exception)";
}

const std::vector<double> kGrid = {0, 0.5, 2, 2.5, 3};  // the jump instants 0, 2, 3 and two flow times

// Between jumps: p(0.5, 1) = 2 * 0.5 = 1 and p(2.5, 3) = 20 + 2 * 0.5 = 21.
TEST(InterpolateOnGrid, BeforeTakesTheFirstSampleOfEachJumpInstant) {
  expect_rows(interpolate_on_grid(arc_m(), kGrid, JumpPolicy::before),
              {{0, 0, 5}, {0.5, 1, 1}, {2, 1, 4}, {2.5, 3, 21}, {3, 3, 22}});
}

TEST(InterpolateOnGrid, AfterTakesTheLastSampleOfEachJumpInstant) {
  expect_rows(interpolate_on_grid(arc_m(), kGrid, JumpPolicy::after),
              {{0, 1, 0}, {0.5, 1, 1}, {2, 3, 20}, {2.5, 3, 21}, {3, 4, 0}});
}

TEST(InterpolateOnGrid, BothEmitsEveryJumpAndIsAValidArc) {
  const HybridArc out = interpolate_on_grid(arc_m(), kGrid, JumpPolicy::both);
  expect_rows(
      out, {{0, 0, 5}, {0, 1, 0}, {0.5, 1, 1}, {2, 1, 4}, {2, 2, 10}, {2, 3, 20}, {2.5, 3, 21}, {3, 3, 22}, {3, 4, 0}});
  EXPECT_TRUE(steps_are_valid(out));
  EXPECT_EQ(out.jump_count(), 4);
}

// Means of the first and last values: (5 + 0)/2, (4 + 20)/2, (22 + 0)/2; the
// intermediate value 10 at (2, 2) does not enter.
TEST(InterpolateOnGrid, MeanAveragesFirstAndLastWithTheLargestJ) {
  expect_rows(interpolate_on_grid(arc_m(), kGrid, JumpPolicy::mean),
              {{0, 1, 2.5}, {0.5, 1, 1}, {2, 3, 12}, {2.5, 3, 21}, {3, 4, 11}});
}

TEST(InterpolateOnGrid, NanMarksJumpInstantsOnly) {
  const HybridArc out = interpolate_on_grid(arc_m(), kGrid, JumpPolicy::nan);
  ASSERT_EQ(out.size(), 5u);
  const long js[] = {1, 1, 3, 3, 4};
  const bool is_nan[] = {true, false, true, false, true};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(out.t(k), kGrid[k]);
    EXPECT_EQ(out.j(k), js[k]) << k;
    EXPECT_EQ(std::isnan(out.x(k)[0]), is_nan[k]) << k;
  }
  EXPECT_EQ(out.x(1)[0], 1.0);
  EXPECT_EQ(out.x(3)[0], 21.0);
}

// A grid point on a sample without a jump (t = 1) is that sample under every
// policy; p(0.25, 1) = 0.5, and a repeated grid time repeats its sample.
TEST(InterpolateOnGrid, FlowTimesAreTheSameUnderEveryPolicy) {
  const std::vector<double> grid = {0.25, 1, 1};
  for (JumpPolicy p : {JumpPolicy::before, JumpPolicy::after, JumpPolicy::both, JumpPolicy::mean, JumpPolicy::nan}) {
    expect_rows(interpolate_on_grid(arc_m(), grid, p), {{0.25, 1, 0.5}, {1, 1, 2}, {1, 1, 2}});
  }
}

TEST(InterpolateOnGrid, RejectsTimesOutsideTheSpanNamingThem) {
  const HybridArc m = arc_m();
  const std::vector<double> late = {1, 3.5};
  const std::vector<double> early = {-0.25};
  const std::vector<double> not_a_number = {std::numeric_limits<double>::quiet_NaN()};
  EXPECT_NE(message_of([&] { interpolate_on_grid(m, late, JumpPolicy::after); }).find("t = 3.5"), std::string::npos);
  EXPECT_NE(message_of([&] { interpolate_on_grid(m, early, JumpPolicy::after); }).find("t = -0.25"), std::string::npos);
  EXPECT_THROW(interpolate_on_grid(m, not_a_number, JumpPolicy::after), InvalidArgument);
  EXPECT_THROW(interpolate_on_grid(HybridArc(1, {}), early, JumpPolicy::after), InvalidArgument);
}

TEST(InterpolateOnGrid, RejectsADecreasingGrid) {
  const std::vector<double> grid = {1, 0.5};
  EXPECT_NE(message_of([&] { interpolate_on_grid(arc_m(), grid, JumpPolicy::before); }).find("nondecreasing"),
            std::string::npos);
}

// [0.5, 2.5]: a new first sample p(0.5) = 1 inside the flow on j = 1, all
// samples at the jump instant t = 2, a new last sample p(2.5) = 21 on j = 3.
TEST(RestrictT, InterpolatesNewEndSamplesInsideFlows) {
  const HybridArc r = restrict_t(arc_m(), 0.5, 2.5);
  expect_rows(r, {{0.5, 1, 1}, {1, 1, 2}, {2, 1, 4}, {2, 2, 10}, {2, 3, 20}, {2.5, 3, 21}});
  EXPECT_TRUE(steps_are_valid(r));
}

TEST(RestrictT, BothBoundsInsideOneFlowStep) {
  expect_rows(restrict_t(arc_m(), 0.25, 0.75), {{0.25, 1, 0.5}, {0.75, 1, 1.5}});
  expect_rows(restrict_t(arc_m(), 0.5, 0.5), {{0.5, 1, 1}});
}

TEST(RestrictT, AJumpInstantKeepsAllItsSamples) {
  expect_rows(restrict_t(arc_m(), 0, 0), {{0, 0, 5}, {0, 1, 0}});   // the jump at t_0
  expect_rows(restrict_t(arc_m(), 3, 3), {{3, 3, 22}, {3, 4, 0}});  // the jump at T
  expect_rows(restrict_t(arc_m(), 2, 2), {{2, 1, 4}, {2, 2, 10}, {2, 3, 20}});
}

TEST(RestrictT, BoundsBeyondTheSpanKeepTheArcsEnds) { EXPECT_EQ(restrict_t(arc_m(), -1, 10).size(), arc_m().size()); }

TEST(RestrictT, RejectsAnEmptyResultAndSwappedBounds) {
  EXPECT_NE(message_of([] { restrict_t(arc_m(), 4, 5); }).find("no part"), std::string::npos);
  EXPECT_THROW(restrict_t(arc_m(), 2, 1), InvalidArgument);
}

TEST(RestrictJ, KeepsTheSamplesOfTheRange) {
  expect_rows(restrict_j(arc_m(), 2, 3), {{2, 2, 10}, {2, 3, 20}, {3, 3, 22}});
  expect_rows(restrict_j(arc_m(), 0, 0), {{0, 0, 5}});
  expect_rows(restrict_j(arc_m(), 4, 100), {{3, 4, 0}});
}

TEST(RestrictJ, RejectsAnEmptyResult) {
  EXPECT_NE(message_of([] { restrict_j(arc_m(), 5, 9); }).find("j in [5, 9]"), std::string::npos);
  EXPECT_THROW(restrict_j(arc_m(), 3, 2), InvalidArgument);
}

TEST(SelectComponents, ByIndexKeepsOrderNamesAndDomain) {
  const std::vector<int> idx = {2, 0};
  const HybridArc s = select_components(arc_abc(), idx);
  EXPECT_EQ(s.component_names(), (std::vector<std::string>{"c", "a"}));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.x(1)[0], 6.0);
  EXPECT_EQ(s.x(1)[1], 4.0);
  EXPECT_EQ(s.t(2), 1.0);
  EXPECT_EQ(s.j(2), 1);
}

TEST(SelectComponents, ByName) {
  const std::vector<std::string> names = {"b"};
  const HybridArc s = select_components(arc_abc(), names);
  EXPECT_EQ(s.component_names(), names);
  EXPECT_EQ(s.x(2)[0], 8.0);
}

TEST(SelectComponents, RejectsUnknownComponents) {
  const std::vector<std::string> unknown = {"a", "d"};
  EXPECT_NE(message_of([&] { select_components(arc_abc(), unknown); }).find("'d'"), std::string::npos);
  for (const int bad : {3, -1}) {
    const std::vector<int> idx = {bad};
    EXPECT_NE(message_of([&] { select_components(arc_abc(), idx); }).find("index " + std::to_string(bad)),
              std::string::npos);
  }
  EXPECT_THROW(select_components(arc_abc(), std::span<const int>{}), InvalidArgument);
}

// sum = a + b + c: 1+2+3, 4+5+6, 7+8+9.
TEST(Transform, MapsEverySampleAndKeepsTheDomain) {
  const HybridArc s = transform(arc_abc(), 1, {"sum"},
                                [](std::span<const double> x, std::span<double> y) { y[0] = x[0] + x[1] + x[2]; });
  EXPECT_EQ(s.component_names(), (std::vector<std::string>{"sum"}));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.x(0)[0], 6.0);
  EXPECT_EQ(s.x(1)[0], 15.0);
  EXPECT_EQ(s.x(2)[0], 24.0);
  EXPECT_EQ(s.jump_count(), 1);
}

TEST(Transform, AnUnwrittenComponentIsNanNotAStaleValue) {
  long calls = 0;
  const HybridArc s = transform(arc_abc(), 2, {"first", "once"}, [&](std::span<const double> x, std::span<double> y) {
    y[0] = x[0];
    if (calls++ == 0) y[1] = 1.0;  // written for sample 0 only
  });
  EXPECT_EQ(s.x(0)[1], 1.0);
  EXPECT_TRUE(std::isnan(s.x(1)[1]));
  EXPECT_THROW(transform(arc_abc(), 2, {"only_one"}, [](auto, auto) {}), InvalidArgument);
}

// dom M: [0,0]x{0} ∪ [0,2]x{1} ∪ [2,2]x{2} ∪ [2,3]x{3} ∪ [3,3]x{4}.
TEST(FlowLengths, IncludeZeroLengthIntervals) {
  EXPECT_EQ(flow_lengths(arc_m()), (std::vector<double>{0, 2, 0, 1, 0}));
  EXPECT_EQ(total_flow_time(arc_m()), 3.0);
  EXPECT_EQ(shortest_flow_interval(arc_m()), 0.0);
  EXPECT_EQ(shortest_flow_interval(arc_m(), true), 1.0);
}

TEST(FlowLengths, AnArcWithoutJumpsHasOneInterval) {
  HybridArc a(1, {});
  const double x = 0;
  a.push_back(0.5, 0, &x);
  a.push_back(1.25, 0, &x);
  a.push_back(2.0, 0, &x);
  EXPECT_EQ(flow_lengths(a), (std::vector<double>{1.5}));
  EXPECT_EQ(shortest_flow_interval(a), 1.5);
  EXPECT_EQ(shortest_flow_interval(a, true), 1.5);
}

TEST(FlowLengths, ArcsThatNeverFlow) {
  HybridArc point(1, {});
  const double x = 0;
  point.push_back(1.0, 0, &x);
  EXPECT_EQ(flow_lengths(point), (std::vector<double>{0}));
  EXPECT_EQ(shortest_flow_interval(point), 0.0);
  EXPECT_THROW(shortest_flow_interval(point, true), InvalidArgument);

  HybridArc jumps_only = point;  // (1, 0) -> (1, 1): one jump, no flow
  jumps_only.push_back(1.0, 1, &x);
  EXPECT_EQ(flow_lengths(jumps_only), (std::vector<double>{0, 0}));
  EXPECT_EQ(total_flow_time(jumps_only), 0.0);
  EXPECT_THROW(shortest_flow_interval(jumps_only, true), InvalidArgument);

  const HybridArc empty(1, {});
  EXPECT_TRUE(flow_lengths(empty).empty());
  EXPECT_EQ(total_flow_time(empty), 0.0);
  EXPECT_THROW(shortest_flow_interval(empty), InvalidArgument);
}

}  // namespace
}  // namespace hybrid
