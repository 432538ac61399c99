// (τ, ε)-closeness and the graph distance on hand-built arcs whose distances
// follow from a short analysis, written next to each test. Distances use
// N((Δt, Δx)) = max(|Δt|, ‖Δx‖₂).
//
// The workhorse is the sawtooth S: x = t on [0, 1] × {0}, a jump to 0, then
// x = t − 1 on [1, 2] × {1}. Between two lines of slope 1 a time shift u
// trades against the state gap, so interior points are often closer than the
// ends of flow intervals: the supremum usually sits at a sample, where the
// computation is exact.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "hybrid/errors.hpp"
#include "hybrid/verification/arc_distance.hpp"

namespace hybrid {
namespace {

using verification::ClosenessReport;
using verification::graph_sup_distance;
using verification::tau_epsilon_closeness;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Row {
  double t;
  long j;
  double x;
};

HybridArc arc_of(std::initializer_list<Row> rows) {
  HybridArc a(1, {"x"});
  for (const Row& r : rows) a.push_back(r.t, r.j, &r.x);
  return a;
}

// x = t + shift on [t0, t1] × {j}, with `steps` equal flow steps.
void push_line(HybridArc& a, long j, double t0, double t1, double shift, int steps) {
  for (int k = 0; k <= steps; ++k) {
    const double t = k == steps ? t1 : t0 + (t1 - t0) * k / steps;
    const double x = t + shift;
    a.push_back(t, j, &x);
  }
}

// The sawtooth with its jump at t = jump_time (flow x = t until then, x = t −
// jump_time after), ending at t = 2, each flow sampled with `steps` steps.
// with_middle adds a second jump at the same instant through x = 5, so j = 1
// is a zero-length flow interval.
HybridArc sawtooth(double jump_time, int steps, bool with_middle = false) {
  HybridArc a(1, {"x"});
  push_line(a, 0, 0.0, jump_time, 0.0, steps);
  long j = 1;
  if (with_middle) {
    const double five = 5.0;
    a.push_back(jump_time, j++, &five);
  }
  push_line(a, j, jump_time, 2.0, -jump_time, steps);
  return a;
}

void expect_relative(double actual, double expected, double tolerance, const std::string& what) {
  EXPECT_LE(std::abs(actual - expected), tolerance * std::abs(expected))
      << what << ": actual " << actual << ", expected " << expected;
}

TEST(TauEpsilonCloseness, IdenticalArcsAreZeroClose) {
  for (const HybridArc& a : {sawtooth(1.0, 1), sawtooth(1.0, 5, true)}) {
    const ClosenessReport r = tau_epsilon_closeness(a, a, 10.0);
    EXPECT_EQ(r.epsilon, 0.0);
    EXPECT_EQ(r.jumps_compared, a.jump_count());
    EXPECT_EQ(r.epsilon_per_j, std::vector<double>(static_cast<std::size_t>(a.jump_count() + 1), 0.0));
    EXPECT_TRUE(r.reason.empty());
    EXPECT_EQ(graph_sup_distance(a, a), 0.0);
  }
}

// a = S (jump at 1), b = S with the jump at 1 + δ. With d = (1 + δ) − 1, the
// shift actually stored (exact by Sterbenz' lemma, but not exactly δ):
//  j = 0: a's line [0, 1] lies on b's; b's end (1 + d, 1 + d) is d from a's
//         end (1, 1) and farther from every other point (t, t), t ≤ 1: d.
//  j = 1: a's start (1, 0) can only match s ≥ 1 + d on x = s − 1 − d:
//         max(s − 1, s − 1 − d) ≥ d, attained at b's start: d. (Interior
//         points are only d/2 apart: a shift of d/2 halves the state gap.)
// With the extra jump through x = 5, j = 1 holds the single points (1, 5)
// and (1 + d, 5): again d. Sampling (1 or 7 steps per flow) changes nothing:
// the polylines are the same lines.
TEST(TauEpsilonCloseness, ShiftedJumpTimeGivesTheShift) {
  for (const double delta : {1e-3, 1e-6}) {
    for (const int steps : {1, 7}) {
      for (const bool middle : {false, true}) {
        const double jump_b = 1.0 + delta;
        const double d = jump_b - 1.0;
        const ClosenessReport r =
            tau_epsilon_closeness(sawtooth(1.0, steps, middle), sawtooth(jump_b, steps, middle), 10.0);
        const std::string what = "delta " + std::to_string(delta) + ", steps " + std::to_string(steps);
        expect_relative(r.epsilon, d, 1e-12, what);
        ASSERT_EQ(r.epsilon_per_j.size(), middle ? 3u : 2u) << what;
        for (const double e : r.epsilon_per_j) expect_relative(e, d, 1e-12, what);
        EXPECT_EQ(r.jumps_compared, middle ? 2 : 1);
      }
    }
  }
}

// a = S (one jump), b = S continued: a second jump at t = 2 to 0, then x =
// t − 2 on [2, 3]. Inside t + j ≤ 10 b reaches j = 2, which a's domain lacks.
TEST(TauEpsilonCloseness, DifferentJumpCountsAreInfinitelyFar) {
  const HybridArc a = sawtooth(1.0, 1);
  const HybridArc b = arc_of({{0, 0, 0}, {1, 0, 1}, {1, 1, 0}, {2, 1, 1}, {2, 2, 0}, {3, 2, 1}});
  for (const ClosenessReport& r : {tau_epsilon_closeness(a, b, 10.0), tau_epsilon_closeness(b, a, 10.0)}) {
    EXPECT_EQ(r.epsilon, kInf);
    EXPECT_EQ(r.reason.rfind("jump counts differ: ", 0), 0u) << r.reason;
    EXPECT_TRUE(r.epsilon_per_j.empty());
  }
}

// a = S (jump at 1), b = x = t on [0, 3], no jump.
//  τ = 0.5: both windows are t ≤ 0.5 at j = 0 only (a's j = 1 starts at
//           t + j = 2), and there the arcs coincide: ε = 0, 0 jumps compared.
//  τ = 1.5: b's points (t, t) up to t = 1.5 must match a's j = 0 flow, which
//           ends at (1, 1): ε = 1.5 − 1 = 0.5. a's j = 1 still starts
//           outside the window (1 + 1 > 1.5), so the counts are still equal.
//  τ = 10:  a has its jump inside the window, b none: infinite.
TEST(TauEpsilonCloseness, TauBeforeTheFirstJumpComparesNoJumps) {
  const HybridArc a = sawtooth(1.0, 1);
  const HybridArc b = arc_of({{0, 0, 0}, {3, 0, 3}});
  const ClosenessReport early = tau_epsilon_closeness(a, b, 0.5);
  EXPECT_EQ(early.epsilon, 0.0);
  EXPECT_EQ(early.jumps_compared, 0);
  EXPECT_EQ(early.epsilon_per_j, (std::vector<double>{0.0}));
  const ClosenessReport middle = tau_epsilon_closeness(a, b, 1.5);
  EXPECT_EQ(middle.epsilon, 0.5);
  EXPECT_EQ(middle.jumps_compared, 0);
  EXPECT_EQ(tau_epsilon_closeness(a, b, 10.0).epsilon, kInf);
}

// Two components (x1, x2) = (sawtooth, 1) and b = a + (3c, 4c), c = 2^-12 or
// 2^-22, so every sample and difference is exact and ‖(3c, 4c)‖₂ = 5c
// exactly (the max norm would give 4c, the 1-norm 7c). Each point of a has
// b's point at the same time 5c away, so ε ≤ 5c; a's start of each flow
// interval can only match s ≥ its time, where the state gap
// ‖(s − t + 3c, 4c)‖ ≥ 5c: ε = 5c, per j.
TEST(TauEpsilonCloseness, ConstantStateOffsetGivesItsEuclideanNorm) {
  for (const double c : {std::ldexp(1.0, -12), std::ldexp(1.0, -22)}) {
    HybridArc a(2, {"x1", "x2"}), b(2, {"x1", "x2"});
    const Row rows[] = {{0, 0, 0}, {0.5, 0, 0.5}, {1, 0, 1}, {1, 1, 0}, {1.75, 1, 0.75}, {2, 1, 1}};
    for (const Row& r : rows) {
      const double xa[2] = {r.x, 1.0}, xb[2] = {r.x + 3 * c, 1.0 + 4 * c};
      a.push_back(r.t, r.j, xa);
      b.push_back(r.t, r.j, xb);
    }
    const ClosenessReport r = tau_epsilon_closeness(a, b, 10.0);
    EXPECT_EQ(r.epsilon, 5 * c);
    EXPECT_EQ(r.epsilon_per_j, (std::vector<double>{5 * c, 5 * c}));
  }
}

// b = a = S cut at t = 1.5: b's points all lie on a (one direction gives 0),
// but a's points (t, t − 1), t ∈ (1.5, 2], are t − 1.5 from b's end
// (1.5, 0.5) and farther from the rest of b's line: ε = 0.5, all at j = 1.
// In the window t + j ≤ τ only a's points up to t = τ − 1 count:
// τ = 2.75 → 1.75 − 1.5 = 0.25; τ = 2.25 → a's window ends before b's end: 0.
TEST(TauEpsilonCloseness, BothDirectionsCountAPrefixIsNotClose) {
  const HybridArc a = sawtooth(1.0, 1);
  const HybridArc b = arc_of({{0, 0, 0}, {1, 0, 1}, {1, 1, 0}, {1.5, 1, 0.5}});
  const ClosenessReport r = tau_epsilon_closeness(a, b, 10.0);
  EXPECT_EQ(r.epsilon, 0.5);
  EXPECT_EQ(r.epsilon_per_j, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(tau_epsilon_closeness(b, a, 10.0).epsilon, 0.5);
  EXPECT_EQ(tau_epsilon_closeness(a, b, 2.75).epsilon, 0.25);
  EXPECT_EQ(tau_epsilon_closeness(b, a, 2.75).epsilon, 0.25);
  EXPECT_EQ(tau_epsilon_closeness(a, b, 2.25).epsilon, 0.0);
}

// The window restricts the points to be matched, not their matches (as in the
// definition). a = S, b = S with the jump at 1 + d, τ = 2: a's jump lands on
// t + j = 2 ≤ τ, b's on 2 + d > τ. Counting jumps inside the window alone
// (1 vs 0) would call the arcs infinitely far although they are d-close; per
// the definition, a's only window point at j = 1, (1, 0), has b's (1 + d, 0)
// at distance d, and at j = 0 the shift test's analysis gives d.
TEST(TauEpsilonCloseness, AJumpJustOutsideTheWindowIsStillMatched) {
  const double d = (1.0 + 1e-3) - 1.0;
  const ClosenessReport r = tau_epsilon_closeness(sawtooth(1.0, 1), sawtooth(1.0 + d, 1), 2.0);
  expect_relative(r.epsilon, d, 1e-12, "window edge");
  EXPECT_EQ(r.jumps_compared, 1);
}

TEST(TauEpsilonCloseness, RejectsBadInput) {
  const HybridArc a = sawtooth(1.0, 1);
  EXPECT_THROW(tau_epsilon_closeness(a, HybridArc(1, {}), 1.0), InvalidArgument);
  EXPECT_THROW(tau_epsilon_closeness(a, HybridArc(2, {}), 1.0), InvalidArgument);
  EXPECT_THROW(tau_epsilon_closeness(a, a, std::numeric_limits<double>::quiet_NaN()), InvalidArgument);
  const HybridArc skips_a_j = arc_of({{0, 0, 0}, {1, 0, 1}, {1, 2, 0}});
  EXPECT_THROW(tau_epsilon_closeness(skips_a_j, skips_a_j, 1.0), InvalidArgument);
}

// Ignoring j: x = t on [0, 1] against x = t on [0, 1.25]. The longer arc's
// end (1.25, 1.25) is 0.25 from (1, 1) and farther from the rest: 0.25.
TEST(GraphSupDistance, ExtraTimeCounts) {
  const HybridArc a = arc_of({{0, 0, 0}, {1, 0, 1}});
  const HybridArc b = arc_of({{0, 0, 0}, {0.5, 0, 0.5}, {1.25, 0, 1.25}});
  EXPECT_EQ(graph_sup_distance(a, b), 0.25);
  EXPECT_EQ(graph_sup_distance(b, a), 0.25);
}

// a jumps from 0 to 1 at t = 1; b never jumps but ramps from (0.75, 0) to
// (1.25, 1). Every sample of either arc is within 1/4 of the other graph,
// but the ramp's point (1 + u, 0.5 + 2u) is 0.5 − 2|u| from a (its lower
// branch ends at (1, 0), its upper starts at (1, 1)): the sup, 0.5, is inside
// b's flow step, where the nearest part of a switches branch.
TEST(GraphSupDistance, TheSupremumCanLieInsideAFlowStep) {
  const HybridArc a = arc_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {2, 1, 1}});
  const HybridArc b = arc_of({{0, 0, 0}, {0.75, 0, 0}, {1.25, 0, 1}, {2, 0, 1}});
  EXPECT_EQ(graph_sup_distance(a, b), 0.5);
  EXPECT_EQ(graph_sup_distance(b, a), 0.5);
}

// The same samples, once with j and once renumbered without jumps: the
// graphs coincide (distance 0) though the hybrid arcs are not close at all.
TEST(GraphSupDistance, IgnoresJumpIndices) {
  const HybridArc a = sawtooth(1.0, 3);
  HybridArc flat(1, {"x"});
  for (std::size_t k = 0; k < a.size(); ++k) flat.push_back(a.t(k), 0, a.x(k).data());
  EXPECT_EQ(graph_sup_distance(a, flat), 0.0);
  EXPECT_EQ(tau_epsilon_closeness(a, flat, 10.0).epsilon, kInf);
}

// Cross-check on random polylines against a brute force: the sup over 1001
// points per step of a's polyline of the distance to b's polyline, each
// point-to-step distance by ternary search on the (convex) function of the
// step parameter (80 iterations shrink the bracket to (2/3)^80 < 1e-14). The brute
// force is a lower bound within L·h/2 of the truth (L ≤ 1 the step's length
// in N, h = 1/1000 the parameter spacing).
double brute_directed(const HybridArc& a, const HybridArc& b) {
  const auto point_on = [](const HybridArc& arc, std::size_t k, double mu, double& t, double& x) {
    t = (1 - mu) * arc.t(k) + mu * arc.t(k + 1);
    x = (1 - mu) * arc.x(k)[0] + mu * arc.x(k + 1)[0];
  };
  double sup = 0;
  for (std::size_t ka = 0; ka + 1 < a.size(); ++ka) {
    for (int i = 0; i <= 1000; ++i) {
      double t, x;
      point_on(a, ka, i / 1000.0, t, x);
      double nearest = kInf;
      for (std::size_t kb = 0; kb + 1 < b.size(); ++kb) {
        const auto dist = [&](double mu) {
          double s, y;
          point_on(b, kb, mu, s, y);
          return std::max(std::abs(t - s), std::abs(x - y));
        };
        double lo = 0, hi = 1;
        for (int it = 0; it < 80; ++it) {
          const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
          if (dist(m1) < dist(m2)) {
            hi = m2;
          } else {
            lo = m1;
          }
        }
        nearest = std::min({nearest, dist(0), dist(1), dist(0.5 * (lo + hi))});
      }
      sup = std::max(sup, nearest);
    }
  }
  return sup;
}

TEST(GraphSupDistance, AgreesWithABruteForceOnRandomPolylines) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    HybridArc a(1, {"x"}), b(1, {"x"});
    for (HybridArc* arc : {&a, &b}) {
      double t = 0.3 * u(rng);
      for (int k = 0; k < 5; ++k) {
        const double x = u(rng);
        arc->push_back(t, 0, &x);
        t += 0.05 + 0.4 * u(rng);
      }
    }
    const double exact = graph_sup_distance(a, b);
    const double brute = std::max(brute_directed(a, b), brute_directed(b, a));
    EXPECT_GE(exact, brute - 1e-12) << "trial " << trial;       // never below an attained distance
    EXPECT_LE(exact, brute + 0.5 / 1000) << "trial " << trial;  // steps are at most 1 long in N
  }
}

// 81921 samples per arc: x = sin(t) at t_k = k 2^-13 on [0, 10], and b the
// same samples at t_k + δ, δ = 2^-10 (exact in binary). Every point of a has
// b's copy δ later in time with the same state, so ε ≤ δ; a's first point
// (0, 0) can only match s ≥ δ: ε = δ. Also a timing smoke test for
// the windowed sweep (an all-pairs scan would take minutes).
// 8e4 samples per arc: the sweep must give the exact shift on long arcs
// (its speed is measured in bench/, never asserted here).
TEST(TauEpsilonCloseness, LargeArcsGiveTheShift) {
  const double delta = std::ldexp(1.0, -10);
  HybridArc a(1, {"x"}), b(1, {"x"});
  const long n = 10L << 13;
  a.reserve(n + 1);
  b.reserve(n + 1);
  for (long k = 0; k <= n; ++k) {
    const double t = std::ldexp(static_cast<double>(k), -13);
    const double x = std::sin(t);
    a.push_back(t, 0, &x);
    b.push_back(t + delta, 0, &x);
  }
  expect_relative(tau_epsilon_closeness(a, b, kInf).epsilon, delta, 1e-12, "closeness");
  expect_relative(graph_sup_distance(a, b), delta, 1e-12, "graph distance");
}

}  // namespace
}  // namespace hybrid
