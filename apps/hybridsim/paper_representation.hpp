#pragma once
// The representation distances of `hybridsim paper` (Lemmas 3 and 7), each
// one a `hybridsim compare` run (compare_command.hpp, run_compare itself):
// the relay inclusion by Moreau time-stepping, the automaton by CVODE with
// all jump branches explored over a grid of its free initial components (q,
// tau), the best complete match reported as a sup distance at the samples
// and as the (tau, eps)-closeness eps (the graphical distance, which allows
// the O(h) shift of the jump times of time-stepping).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

struct RepresentationCase {
  std::string lemma, inclusion, automaton;
  std::vector<double> x0;  // in the inclusion's components
  double T = 20.0, h = 1e-3;
  std::string variant = "prox";
};

// One compare run; the JSON of run_compare plus the settings (or "error").
json representation_distance(const RepresentationCase& c);

// Lemma 3 (pid-coulomb vs hdelta-coulomb) and Lemma 7 (reset-pid-stribeck
// vs hdelta-reset-stribeck) from the five Coulomb and Stribeck initial
// conditions at each of the run's steps.
struct LemmaRuns {
  json lemma3 = json::array(), lemma7 = json::array();
  // Per initial condition, the matched automaton state at the first step
  // (an object with q and tau), or null: the initial logic states (q0,
  // tau0) of the automata of Figs. 10 and 24.
  std::vector<json> matched3, matched7;
};
LemmaRuns lemma_representation_runs(PaperRun& run);

// report.md's "Representation distances" and numbers.json["representation"]
// (with the rows of Conjecture 1's (33) against (30), conjecture1_rows).
void representation_section(PaperRun& run, const LemmaRuns& lemmas, const json& conjecture1_rows);

}  // namespace hybridsim::paper
