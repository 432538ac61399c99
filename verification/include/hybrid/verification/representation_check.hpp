#pragma once
// Representation checks (Lemmas 3 and 7 of the paper): a differential
// inclusion's solution x(t) against the solutions of a hybrid automaton
// that is meant to represent it. The lemmas are existence statements — some
// initial logic state (q₀, τ₀, a₀, ...) and some choice of jump branches give
// an automaton solution whose physical part equals x(t) — so the check takes
// every candidate initial state with all of its maximal solutions, keeps the
// complete ones (defined up to T), and reports the best match.
//
// Comparison: the automaton solution is projected onto the inclusion's
// coordinates; jumps that leave the projected state unchanged (stick/slip
// switches, identity on the physical state) are dropped. Then
//   sup_distance  = max over the projected automaton samples of
//                   |x_a(t) − x(t)|₂ (x linearly interpolated on the
//                   inclusion's grid, after its jumps at t),
//   closeness     = (τ, ε)-closeness of the two arcs (verification/arc_distance.hpp).
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/simulation_result.hpp"
#include "hybrid/verification/arc_distance.hpp"

namespace hybrid::verification {

// Automaton state → inclusion state.
using Projection = std::function<void(std::span<const double> automaton, std::span<double> inclusion)>;

struct AutomatonCandidate {
  std::vector<double> initial_state;        // full automaton x₀
  std::vector<SimulationResult> solutions;  // its maximal solutions (explore), possibly empty (refused x₀)
};

struct RepresentationReport {
  double sup_distance = std::numeric_limits<double>::infinity();
  ClosenessReport closeness;    // of the best match
  std::vector<double> matched;  // the best candidate's automaton x₀
  long candidates = 0;          // candidate initial states
  long solutions = 0;           // automaton solutions examined
  long complete = 0;            // ... that reach T
  long ended_early = 0;         // ... that end before T (left C ∪ D, ...)
  HybridArc matched_arc;        // the best match, projected, identity jumps dropped
  std::string message;
};

// The projected arc with identity jumps dropped (|Δx| ≤ 1e-12 (1 + |x|)).
HybridArc project_arc(const HybridArc& automaton, const Projection& projection, const std::vector<std::string>& names,
                      bool drop_identity_jumps = true);

// max over the samples of `a` of |a(t) − b(t, J_b(t))|₂, b interpolated.
double sup_distance_at_samples(const HybridArc& a, const HybridArc& b);

// A solution counts as complete when it is defined up to T (t_reached, or
// j_reached at T).
RepresentationReport compare_representation(const HybridArc& inclusion,
                                            const std::vector<AutomatonCandidate>& candidates,
                                            const Projection& projection, double T,
                                            double tau = std::numeric_limits<double>::infinity());

}  // namespace hybrid::verification
