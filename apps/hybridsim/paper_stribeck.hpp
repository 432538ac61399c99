#pragma once
// Stribeck friction in `hybridsim paper`: PID (17) hunting, the limit
// automaton (23)+(36), the Coulomb reset law on the Stribeck plant (38), the
// two-step reset PID (39), its automaton (44) and the Clegg integrator (48)
// from the five Stribeck initial conditions (Figs. 5, 8, 19, 20, 21, 24 and
// clegg48), the hunting amplitude and period, and |x|_A at t = 50 and 100.
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybridsim/paper_representation.hpp"
#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

// The figures' solutions the Lyapunov checks run along.
struct StribeckSolutions {
  std::vector<hybrid::HybridArc> pid17, limit23, coulomb_reset38, hdelta44;  // pid17: PID (17), Figs. 5, 8
};

// (44) starts from the Lemma 7 match (q0, tau0) of lemmas.matched7.
StribeckSolutions stribeck_section(PaperRun& run, const LemmaRuns& lemmas);

}  // namespace hybridsim::paper
