// simulate_moreau_ensemble (solvers/ensemble.hpp): the thread count must not
// change a single bit of any result, results come back in input order, and
// bad input is refused before any run starts. Speed is measured in
// bench/ensemble_bench.cpp, never asserted here.
#include <gtest/gtest.h>

#include "hybrid/errors.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/ensemble.hpp"

namespace hybrid {
namespace {

using models::ResetPidLoop;

// 50 initial conditions of reset-pid-coulomb on a 10 × 5 grid of
// (σ0, φ0) ∈ [−2, 2]², v0 = 0, τ0 = 0 (some start in D, most reset later).
std::vector<std::vector<double>> grid50() {
  std::vector<std::vector<double>> x0;
  for (int a = 0; a < 10; ++a) {
    for (int b = 0; b < 5; ++b) x0.push_back({-2.0 + 4.0 * a / 9.0, -2.0 + 4.0 * b / 4.0, 0.0, 0.0});
  }
  return x0;
}

const Horizon kHorizon{.t = 10.0};
const MoreauOptions kOptions{.h = 1e-3, .sample_every = 10};

// Every double with ==: t, j, x of every sample, the multipliers (NaN where
// there is none: compared as "both NaN"), the event log, the counters.
void expect_identical(const MoreauResult& a, const MoreauResult& b, const std::string& where) {
  const HybridArc& p = a.simulation.arc;
  const HybridArc& q = b.simulation.arc;
  ASSERT_EQ(p.size(), q.size()) << where;
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(p.t(k), q.t(k)) << where << " sample " << k;
    ASSERT_EQ(p.j(k), q.j(k)) << where << " sample " << k;
    for (int i = 0; i < p.dim(); ++i) ASSERT_EQ(p.x(k)[i], q.x(k)[i]) << where << " sample " << k << " x" << i;
  }
  ASSERT_EQ(a.multiplier.size(), b.multiplier.size()) << where;
  for (std::size_t k = 0; k < a.multiplier.size(); ++k) {
    const double u = a.multiplier[k], v = b.multiplier[k];
    ASSERT_TRUE(u == v || (std::isnan(u) && std::isnan(v))) << where << " multiplier " << k;
  }
  ASSERT_EQ(a.simulation.events.size(), b.simulation.events.size()) << where;
  for (std::size_t e = 0; e < a.simulation.events.size(); ++e) {
    ASSERT_EQ(a.simulation.events[e].t, b.simulation.events[e].t) << where << " event " << e;
    ASSERT_EQ(a.simulation.events[e].x_after, b.simulation.events[e].x_after) << where << " event " << e;
  }
  EXPECT_EQ(a.simulation.cause, b.simulation.cause) << where;
  EXPECT_EQ(a.simulation.stats.steps, b.simulation.stats.steps) << where;
  EXPECT_EQ(a.steps_outside_C, b.steps_outside_C) << where;
}

TEST(Ensemble, ThreadCountDoesNotChangeAnyBit) {
  const ResetPidLoop loop;
  const auto relay = erase_relay(loop);
  const auto x0 = grid50();
  const auto one = simulate_moreau_ensemble(relay, x0, kHorizon, kOptions, 1);
  ASSERT_EQ(one.size(), x0.size());
  long jumps = 0;
  for (const auto& r : one) jumps += static_cast<long>(r.simulation.events.size());
  EXPECT_GT(jumps, 50) << "the grid should exercise the resets";
  for (int threads : {2, 3}) {
    const auto many = simulate_moreau_ensemble(relay, x0, kHorizon, kOptions, threads);
    ASSERT_EQ(many.size(), x0.size());
    for (std::size_t i = 0; i < x0.size(); ++i) {
      expect_identical(one[i], many[i], std::to_string(threads) + " threads, run " + std::to_string(i));
    }
  }
}

TEST(Ensemble, ResultsAreInInputOrder) {
  const ResetPidLoop loop;
  const auto relay = erase_relay(loop);
  const auto x0 = grid50();
  const auto all = simulate_moreau_ensemble(relay, x0, kHorizon, kOptions, 3);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto single = simulate_moreau(relay, x0[i], kHorizon, kOptions);
    expect_identical(single, all[i], "run " + std::to_string(i));
  }
}

TEST(Ensemble, DefaultThreadCountAndEmptyInput) {
  const ResetPidLoop loop;
  const auto relay = erase_relay(loop);
  EXPECT_TRUE(simulate_moreau_ensemble(relay, {}, kHorizon, kOptions).empty());
  const std::vector<std::vector<double>> x0{{1.0, 0.5, 0.0, 0.0}, {-1.0, 0.5, 0.0, 0.0}};
  const auto r = simulate_moreau_ensemble(relay, x0, kHorizon, kOptions);  // threads = 0: all cores
  ASSERT_EQ(r.size(), 2u);
  expect_identical(simulate_moreau(relay, x0[1], kHorizon, kOptions), r[1], "threads = 0");
}

TEST(Ensemble, BadInputIsRefused) {
  const ResetPidLoop loop;
  const auto relay = erase_relay(loop);
  const std::vector<std::vector<double>> good{{1.0, 0.0, 0.0, 0.0}};
  EXPECT_THROW(simulate_moreau_ensemble(relay, good, kHorizon, kOptions, -1), InvalidArgument);
  const std::vector<std::vector<double>> short_state{{1.0, 0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  try {
    simulate_moreau_ensemble(relay, short_state, kHorizon, kOptions, 2);
    FAIL() << "a 3-component state for a 4-dimensional model was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_states[1]"), std::string::npos) << e.what();
  }
  const std::vector<std::vector<double>> nan_state{{1.0, std::nan(""), 0.0, 0.0}};
  EXPECT_THROW(simulate_moreau_ensemble(relay, nan_state, kHorizon, kOptions, 2), InvalidArgument);
  MoreauOptions bad = kOptions;
  bad.h = -1.0;
  EXPECT_THROW(simulate_moreau_ensemble(relay, good, kHorizon, bad, 2), InvalidArgument);
  EXPECT_THROW(simulate_moreau_ensemble(relay, good, Horizon{}, kOptions, 2), InvalidArgument);  // t = ∞
}

// A failing run is rethrown after the workers stop, and it is the failure
// of the smallest index whatever the thread count.
TEST(Ensemble, RunFailureIsRethrownDeterministically) {
  const ResetPidLoop loop;
  const auto relay = erase_relay(loop);
  // algorithm1 with a single allowed fixed-point iteration fails at the first
  // step that needs more (a slipping state); a state at rest on the
  // attractor converges at once.
  MoreauOptions o = kOptions;
  o.variant = MoreauVariant::algorithm1;
  o.max_fixed_point_iterations = 1;
  const std::vector<std::vector<double>> x0{{0.0, 0.0, 0.0, 0.0}, {2.0, 0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};
  for (int threads : {1, 2, 3})
    EXPECT_THROW(simulate_moreau_ensemble(relay, x0, kHorizon, o, threads), InvalidArgument);
}

}  // namespace
}  // namespace hybrid
