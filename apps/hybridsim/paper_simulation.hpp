#pragma once
// How `hybridsim paper` simulates: the steps and horizons of a run (full or
// --quick), Moreau time-stepping for the relay inclusions and CVODE event
// location for the automata.
#include <string>
#include <vector>

#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybridsim::paper {

// The run's steps and horizons.
struct Settings {
  bool quick = false;
  double h = 1e-4;        // Moreau step of the figures
  long every = 100;       // keep every N-th Moreau step
  double T = 100.0;       // figure horizon
  double T_conv = 100.0;  // (39), (48): |x|_A at t = 50 and 100
  long check_samples = 100000;
  double T_rep = 20.0;
  std::vector<double> rep_steps{1e-3, 1e-4};
  std::string moreau() const;  // "Moreau prox, h = ..."
};
// The full run, or --quick: shorter horizons, coarser steps, fewer samples.
Settings settings_for(bool quick);

// Event-driven runs of the automata (CVODE).
hybrid::SimulationOptions automaton_options();
inline constexpr const char* kCvode = "CVODE BDF, rtol 1e-10, atol 1e-12, max step 1e-2";

// Membership of D for the time-stepped loops: the default 1e-9 (absolute,
// in atom units) lets (30) reset every delta once |phi sigma| < 1e-9 near the
// ends of A (an artifact: in exact arithmetic phi sigma > 0 there), and
// (39) likewise; 1e-15 keeps the timer's round-off (tau = 0.00999...98 at
// delta) inside D and pushes the artifact to the rounding level.
inline constexpr double kMoreauSetTolerance = 1e-15;

// The Moreau options of the figures' time-stepped arcs (the along-solution
// checks recompute their steps with the same ones).
inline hybrid::MoreauOptions figure_moreau_options(const Settings& s) {
  return {.h = s.h, .sample_every = s.every, .set_tolerance = kMoreauSetTolerance};
}

template <class M>
hybrid::HybridArc moreau_arc(const M& model, const hybrid::Vec<M::dim>& x0, double T, const Settings& s) {
  return hybrid::simulate_moreau(model, x0, hybrid::Horizon{.t = T, .j = 1000000}, figure_moreau_options(s))
      .simulation.arc;
}
template <class M>
hybrid::HybridArc automaton_arc(const M& model, const hybrid::Vec<M::dim>& x0, double T) {
  return hybrid::simulate(model, x0, hybrid::Horizon{.t = T}, automaton_options()).arc;
}

}  // namespace hybridsim::paper
