#pragma once
// Coulomb friction in `hybridsim paper`: PID (17), H_delta (23), reset PID
// (30) and its shifted representation (33) from the five initial conditions
// (Figs. 4, 7, 10, 12, 13, 14, 16), settling times, resets and fitted decay
// rates; and Conjecture 1's resets from (2, Fs, 0).
#include <nlohmann/json.hpp>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybridsim/paper_representation.hpp"
#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

// The figures' solutions the Lyapunov checks run along, and the rows of
// (33) against (30) for the representation section.
struct CoulombSolutions {
  std::vector<hybrid::HybridArc> pid17, hdelta23, reset30, shifted33;
  json conjecture1_rows = json::array();
};

// (23) starts from the Lemma 3 match (q0, tau0) of lemmas.matched3.
CoulombSolutions coulomb_section(PaperRun& run, const LemmaRuns& lemmas);

// Resets and inter-reset times along (30) from (sigma, phi, v) = (2, Fs, 0).
void conjecture1_resets(PaperRun& run);

}  // namespace hybridsim::paper
