// The dwell timer of the automata H_δ rests on 2δ (τ' = 1 − dz₁(τ/δ) is 0
// there), and a numerical τ sits above 2δ by the integration error. That
// must not end a solution: with τ ≤ 2δ(1 + 1e-9) in C, hdelta-coulomb from
// (2, 0, 0, 0, 2δ) "left C" at t = 0.76 (CVODE, default tolerances, after
// the engine stopped handing guards to CVODE's rootfinder) and at t = 1.47
// (odeint), with left_C_and_D; this test failed then.
//
// Expected values: in stick from (σ, φ, v) = (2, 0, 0), σ' = −k_i v = 0 and
// φ' = σ = 2, so |φ| reaches F_s = 1 at t = 0.5 exactly (closed form, the
// first jump). The rest of the solution: the two back ends and a run with
// max_step 2e-3 (which never drifted) agree on the second jump within 1e-6
// (rtol 1e-8: the event times carry the integration error, ~1e-8 relative,
// accumulated over a slip phase of about 4 s).
#include <gtest/gtest.h>

#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

const Vec<5> kStart{2.0, 0.0, 0.0, 0.0, 0.02};
const Horizon kFive{.t = 5.0};

TEST(TimerAtRest, HdeltaCoulombFlowsOnWithTheTimerResting) {
  const SimulationOptions defaults{.priority = Priority::model};
  SimulationOptions bounded = defaults;
  bounded.max_step = 2e-3;
  const auto cvode = simulate(models::HdeltaCoulomb{}, kStart, kFive, defaults);
  OdeintIntegrator odeint;
  const auto dp = simulate_with(models::HdeltaCoulomb{}, kStart, kFive, defaults, odeint);
  const auto reference = simulate(models::HdeltaCoulomb{}, kStart, kFive, bounded);
  for (const auto* r : {&cvode, &dp, &reference}) {
    EXPECT_EQ(r->cause, TerminationCause::t_reached) << r->message;
    ASSERT_GE(r->arc.jump_count(), 2u) << r->message;
    EXPECT_NEAR(r->arc.jump_times()[0], 0.5, 1e-8);
  }
  EXPECT_NEAR(cvode.arc.jump_times()[1], reference.arc.jump_times()[1], 1e-6);
  EXPECT_NEAR(dp.arc.jump_times()[1], reference.arc.jump_times()[1], 1e-6);
}

TEST(TimerAtRest, InitialTimerAboveTwoDeltaIsStillRefused) {
  // Ξ̄ keeps τ ∈ [0, 2δ] for initial states (the upper bound left C and D only).
  EXPECT_THROW(
      simulate(models::HdeltaCoulomb{}, Vec<5>{2.0, 0.0, 0.0, 0.0, 0.03}, kFive, {.priority = Priority::model}),
      InvalidArgument);
}

}  // namespace
}  // namespace hybrid
