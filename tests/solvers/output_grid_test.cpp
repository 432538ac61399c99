// The output grid (SimulationOptions::output_step, libhybrid/src/output_samples.cpp):
// samples at t0 + k·Δ strictly inside every flow interval, from the dense
// output, besides the steps and the events, on both flow integrators.
//
// Expected values from the bouncing ball's closed form (models/bouncing_ball.hpp):
// from (h0, 0), impact k at t_k (t₁ = √(2h0/γ), flights of 2λᵏv₁/γ, v₁ = γt₁);
// on flight k (after impact k, velocity λᵏv₁) h(t) = λᵏv₁ (t − t_k) − γ (t − t_k)²/2,
// v(t) = λᵏv₁ − γ (t − t_k). The grid points of a flight are the k·Δ in
// (t_k, t_{k+1}): floor(t_{k+1}/Δ) − floor(t_k/Δ) of them (no t_k lies near
// a grid point: checked below).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

constexpr double kStep = 0.01;

// Impact times t_1..t_n and the post-impact velocities (index 0: t = 0, v = 0).
struct Flights {
  std::vector<double> t{0.0};
  std::vector<double> v_after{0.0};
  double gravity;
};

Flights closed_form_flights(const BouncingBall& b, double h0, int impacts) {
  Flights f{.gravity = b.gravity};
  const double t1 = std::sqrt(2.0 * h0 / b.gravity), v1 = b.gravity * t1;
  double t = t1;
  for (int k = 1; k <= impacts; ++k) {
    f.t.push_back(t);
    f.v_after.push_back(std::pow(b.restitution, k) * v1);
    t += 2.0 * std::pow(b.restitution, k) * v1 / b.gravity;
  }
  return f;
}

// (h, v) at time t of flight k (k = 0: the drop from (h0, 0)).
std::array<double, 2> closed_form_state(const Flights& f, double h0, int k, double t) {
  const double s = t - f.t[k];
  const double h = (k == 0 ? h0 : 0.0) + f.v_after[k] * s - 0.5 * f.gravity * s * s;
  return {h, f.v_after[k] - f.gravity * s};
}

// The samples of flow interval j whose time is a grid time k·Δ (the engine
// computes t0 + k·Δ, t0 = 0, so equality is exact).
std::vector<std::size_t> grid_samples(const HybridArc& arc, long j) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const double k = std::round(arc.t(i) / kStep);
    if (arc.j(i) == j && k >= 1 && arc.t(i) == k * kStep) out.push_back(i);
  }
  return out;
}

template <class Integrator>
class OutputGrid : public ::testing::Test {};

using Integrators = ::testing::Types<CvodeIntegrator, OdeintIntegrator>;
TYPED_TEST_SUITE(OutputGrid, Integrators);

// rtol 1e-10, atol 1e-12: the closed-form comparisons below are then bounded
// by the event time error (≤ 1e-8, bouncing_ball_test.cpp) times the speed
// (≤ 4.43 m/s), plus the dense output's error on a parabola, which both
// methods represent almost exactly: 1e-7 (measured: 9e-10 with CVODE, 3e-12
// with odeint). A sample read from the wrong flight, or at a time off by one
// grid step, is off by ≥ 1e-3.
const SimulationOptions kOptions{.rtol = 1e-10, .atol = 1e-12, .output_step = kStep};
constexpr double kStateTolerance = 1e-7;

TYPED_TEST(OutputGrid, EveryGridPointOfEveryFlightMatchesTheParabola) {
  const BouncingBall ball;
  const double h0 = 1.0;
  const Flights f = closed_form_flights(ball, h0, 4);
  TypeParam integrator;
  // JSPAN [0, 3] with the default rule: flights 0..3, the end at impact 4.
  const auto r = simulate_with(ball, Vec<2>{h0, 0.0}, Horizon{.t = 10.0, .j = 3}, kOptions, integrator);
  ASSERT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  // No impact within 1e-6 of a grid point, so the located time (within
  // 1e-8 of t_k) has the same grid points on each side.
  for (int k = 1; k <= 4; ++k) {
    EXPECT_GT(std::abs(f.t[k] / kStep - std::round(f.t[k] / kStep)), 1e-4) << "impact " << k << " near a grid point";
  }
  const auto intervals = r.arc.flow_intervals();
  ASSERT_EQ(intervals.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const auto idx = grid_samples(r.arc, k);
    const long first = static_cast<long>(std::floor(f.t[k] / kStep)) + 1;
    const long expected = static_cast<long>(std::floor(f.t[k + 1] / kStep)) - first + 1;
    ASSERT_EQ(static_cast<long>(idx.size()), expected) << "flight " << k;
    for (std::size_t n = 0; n < idx.size(); ++n) {
      const std::size_t i = idx[n];
      // Every grid time of the flight, in order: (first + n)·Δ.
      EXPECT_EQ(r.arc.t(i), static_cast<double>(first + static_cast<long>(n)) * kStep) << "flight " << k;
      const auto cf = closed_form_state(f, h0, k, r.arc.t(i));
      EXPECT_NEAR(r.arc.x(i)[BouncingBall::height], cf[0], kStateTolerance) << "t = " << r.arc.t(i);
      EXPECT_NEAR(r.arc.x(i)[BouncingBall::velocity], cf[1], kStateTolerance) << "t = " << r.arc.t(i);
    }
  }
  test_support::expect_arc_invariants(r, ball);
}

TYPED_TEST(OutputGrid, SamplesInTimeOrderAndNoJumpTimeStoredTwice) {
  const BouncingBall ball;
  TypeParam integrator;
  const auto r = simulate_with(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 3}, kOptions, integrator);
  for (std::size_t i = 1; i < r.arc.size(); ++i) {
    // Either a flow (t strictly increases, j equal) or a jump (t equal, j + 1):
    // a sample stored twice would be two equal (t, j).
    const bool flows = r.arc.t(i) > r.arc.t(i - 1) && r.arc.j(i) == r.arc.j(i - 1);
    const bool jumps = r.arc.t(i) == r.arc.t(i - 1) && r.arc.j(i) == r.arc.j(i - 1) + 1;
    EXPECT_TRUE(flows || jumps) << "samples " << i - 1 << ", " << i << ": (" << r.arc.t(i - 1) << ", " << r.arc.j(i - 1)
                                << ") then (" << r.arc.t(i) << ", " << r.arc.j(i) << ")";
  }
  for (double tj : r.arc.jump_times()) {
    long at_tj = 0;
    for (std::size_t i = 0; i < r.arc.size(); ++i) at_tj += r.arc.t(i) == tj;
    EXPECT_EQ(at_tj, 2) << "jump at t = " << tj << ": the samples before and after it, once each";
  }
}

// store_steps = false: the solution is x0, the grid, two samples per jump
// and the end, nothing else: 1 + Σ grid counts + 2·3 + 1.
TYPED_TEST(OutputGrid, GridWithoutStoredStepsHasExactlyTheExpectedSamples) {
  const BouncingBall ball;
  const Flights f = closed_form_flights(ball, 1.0, 4);
  SimulationOptions o = kOptions;
  o.store_steps = false;
  TypeParam integrator;
  const auto r = simulate_with(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0, .j = 3}, o, integrator);
  ASSERT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  const long grid_points = static_cast<long>(std::floor(f.t[4] / kStep));  // every k·Δ in (0, t_4): 221
  EXPECT_EQ(static_cast<long>(r.arc.size()), 1 + grid_points + 2 * 3 + 1);
  EXPECT_GT(r.stats.steps, 0);
}

// A grid point that is also a requested output time is stored once, and the
// two lists merge in time order.
TYPED_TEST(OutputGrid, MergesWithOutputTimesWithoutDuplicates) {
  const BouncingBall ball;
  SimulationOptions o = kOptions;
  o.store_steps = false;
  o.output_times = {0.005, 1 * kStep, 0.0150000001, 20 * kStep};  // two of them grid times
  TypeParam integrator;
  const auto r = simulate_with(ball, Vec<2>{1.0, 0.0}, Horizon{.t = 0.3, .j = 0}, o, integrator);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  // x0, 0.005, 0.01 (both lists), 0.0150000001, the grid 0.02..0.29 with 0.2
  // once, the end 0.3 (a grid time too, stored once as the end).
  std::vector<double> expected{0.0, 0.005, 0.01, 0.0150000001};
  for (int k = 2; k <= 29; ++k) expected.push_back(k * kStep);
  expected.push_back(0.3);
  ASSERT_EQ(r.arc.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(r.arc.t(i), expected[i]) << "sample " << i;
}

// The grid is anchored at TSPAN's start: t0 + k·Δ, so two runs from the same
// t0 share their grid times whatever happens in between.
TYPED_TEST(OutputGrid, AnchoredAtTheStartOfTspan) {
  const BouncingBall ball;
  SimulationOptions o = kOptions;
  o.store_steps = false;
  TypeParam integrator;
  const double t0 = 0.003;
  const auto r = simulate_with(ball, Vec<2>{1.0, 0.0}, Horizon{.t0 = t0, .t = 0.1, .j = 0}, o, integrator);
  ASSERT_EQ(r.arc.size(), 11u);  // x0, t0 + 0.01 .. t0 + 0.09, the end 0.1
  for (int k = 1; k <= 9; ++k) EXPECT_EQ(r.arc.t(k), t0 + k * kStep) << k;
  // Free fall from rest: h = h0 − γ (t − t0)²/2.
  for (std::size_t i = 0; i < r.arc.size(); ++i) {
    const double s = r.arc.t(i) - t0;
    EXPECT_NEAR(r.arc.x(i)[BouncingBall::height], 1.0 - 0.5 * ball.gravity * s * s, kStateTolerance);
  }
}

}  // namespace
}  // namespace hybrid
