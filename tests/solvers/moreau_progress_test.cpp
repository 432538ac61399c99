// MoreauOptions::progress: the same contract as SimulationOptions::progress
// (returning false cancels with TerminationCause::cancelled and keeps the
// arc up to the state reached), called every few thousand steps.
#include <gtest/gtest.h>

#include <vector>

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybrid {
namespace {

using models::ResetPidLoop;

const Horizon kHorizon{.t = 20.0};
MoreauOptions options() { return {.h = 1e-4, .sample_every = 100}; }  // 2e5 steps, with resets

TEST(MoreauProgress, FractionsAreNondecreasingInZeroOne) {
  std::vector<double> fractions;
  MoreauOptions o = options();
  o.progress = [&](const SimulationProgress& p) {
    fractions.push_back(p.t_fraction);
    EXPECT_EQ(p.j_fraction, 0.0);  // JSPAN unbounded
    return true;
  };
  const auto r = simulate_moreau(ResetPidLoop{}, Vec<4>{2.0, 0.0, 0.0, 0.0}, kHorizon, o);
  EXPECT_EQ(r.simulation.cause, TerminationCause::t_reached) << r.simulation.message;
  ASSERT_GE(fractions.size(), 10u);  // 2e5 steps: dozens of calls, not one per step
  EXPECT_LT(fractions.size(), 1000u);
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    EXPECT_GE(fractions[k], 0.0);
    EXPECT_LE(fractions[k], 1.0);
    if (k > 0) {
      EXPECT_GE(fractions[k], fractions[k - 1]);
    }
  }
}

TEST(MoreauProgress, CancelKeepsAPrefixOfTheUncancelledArc) {
  const Vec<4> x0{2.0, 0.0, 0.0, 0.0};
  for (MoreauVariant v : {MoreauVariant::prox, MoreauVariant::algorithm1}) {
    MoreauOptions o = options();
    o.variant = v;
    const auto full = simulate_moreau(ResetPidLoop{}, x0, kHorizon, o);
    double seen = 0.0;
    o.progress = [&](const SimulationProgress& p) {
      seen = p.t_fraction;
      return p.t_fraction < 0.3;
    };
    const auto cut = simulate_moreau(ResetPidLoop{}, x0, kHorizon, o);
    const auto& a = cut.simulation.arc;
    const auto& b = full.simulation.arc;
    EXPECT_EQ(cut.simulation.cause, TerminationCause::cancelled) << to_string(v);
    EXPECT_NE(cut.simulation.message.find("cancelled"), std::string::npos) << cut.simulation.message;
    ASSERT_GT(a.size(), 1u);
    ASSERT_LT(a.size(), b.size());
    EXPECT_GE(seen, 0.3);
    // Stopped at the first call at or past 30 %: at most one call interval later.
    EXPECT_NEAR(a.end_time().t, 0.3 * kHorizon.t, 0.5);
    // Every sample of the cancelled arc is the uncancelled run's, bit for bit,
    // except that the last one may be a step end the full run did not keep.
    for (std::size_t k = 0; k + 1 < a.size(); ++k) {
      EXPECT_EQ(a.time(k).t, b.time(k).t) << k;
      EXPECT_EQ(a.time(k).j, b.time(k).j) << k;
      const auto xa = a.x(k), xb = b.x(k);
      for (int i = 0; i < 4; ++i) EXPECT_EQ(xa[i], xb[i]) << k;
    }
    EXPECT_EQ(cut.multiplier.size(), a.size());
    EXPECT_LE(cut.simulation.events.size(), full.simulation.events.size());
  }
}

TEST(MoreauProgress, CancelAtTheFirstCall) {
  MoreauOptions o = options();
  long calls = 0;
  o.progress = [&](const SimulationProgress&) {
    ++calls;
    return false;
  };
  const auto r = simulate_moreau(ResetPidLoop{}, Vec<4>{2.0, 0.0, 0.0, 0.0}, kHorizon, o);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(r.simulation.cause, TerminationCause::cancelled);
  EXPECT_GE(r.simulation.arc.size(), 2u);  // the initial state and the state reached
}

}  // namespace
}  // namespace hybrid
