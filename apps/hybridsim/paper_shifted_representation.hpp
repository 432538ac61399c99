#pragma once
// Fig. 16 and Conjecture 1's first step: the shifted automaton (33)
// (hdelta-reset-coulomb-shifted) as a representation of the reset PID (30)
// (reset-pid-coulomb), one Fig. 13 solution at a time.
#include <nlohmann/json.hpp>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/models/friction_pid.hpp"
#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

// The (33) solution representing a solution `rst` of (30), where it
// starts, and its row of numbers.json["representation"]["conjecture1_33_vs_30"].
struct ShiftedRun {
  hybrid::HybridArc hat;
  hybrid::Vec<6> x0;
  double t0 = 0.0;
  json row;
};

// Start from rst's state after its jumps at t = 0; if the projected (33)
// solution does not follow rst there (Conjecture 1 assumes every
// slip-to-stick transition to be a reset; (30) skips the reset when it
// sticks without overshoot), start again right after rst's first reset with
// t > 0. Compared over [t0, t0 + window], (33) by CVODE up to T.
ShiftedRun shifted_representation(const hybrid::HybridArc& rst, double T, double window,
                                  const hybrid::models::FrictionPidParameters& p);

// report.md: the rows of shifted_representation, and why any restarted.
void conjecture1_table(PaperRun& run, const json& rows);

}  // namespace hybridsim::paper
