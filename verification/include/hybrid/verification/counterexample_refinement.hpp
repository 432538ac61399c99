#pragma once
// Counterexamples refined: from the worst samples of a sampled check, a
// local maximisation of the check's own violation (lyapunov_check.hpp,
// ViolationFunction) that stays in the set, and what holds at the point it
// finds. A sampled check sees the violation at its samples only; a local
// search from the worst of them finds a larger one when there is one
// nearby, and a violation found at a point of the set is a counterexample
// like a sample's.
//
// The search is a compass (pattern) search: each free component moved by
// ± its step, a move taken when it stays in box ∩ set (exact membership,
// tolerance 0) and raises the violation, the steps halved when no move does.
// It needs no derivative (V may be only Lipschitz, the flow set-valued) and
// never leaves the set, so the point it reports is in the set exactly.
// Components that fix a mode or a thin part (a discrete q, v = 0 of a stick
// set) are held: moving them would leave the part of the set the sample
// came from, which the membership test would refuse anyway for a thin part.
#include <span>
#include <string>
#include <vector>

#include "hybrid/state_set.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/state_samplers.hpp"

namespace hybrid::verification {

struct RefineOptions {
  double initial_step = 1e-2;   // per free component, as a fraction of its box width
  double final_step = 1e-9;     // stop when the steps have shrunk below this fraction
  long max_evaluations = 4000;  // of the violation, per start
};

struct RefinedCounterexample {
  std::vector<double> start{}, x{};
  double start_value = 0.0, value = 0.0;  // the violation at start and at x (value >= start_value)
  long evaluations = 0;
  std::vector<int> held{};  // components the search did not move
  // Not empty: user code threw during the search, with this message; x is
  // the best point before it.
  std::string model_error{};
};

// The components a search from x must hold: `discrete`, those the box fixes
// (lo_i = hi_i), and those at one of the set's thin values
// (thin_values_of) at x.
std::vector<int> held_components(const StateSet& set, const Box& box, std::span<const double> x,
                                 const std::vector<int>& discrete = {});

// The search from one start (which must lie in box ∩ set: InvalidArgument
// otherwise), holding `held` fixed.
RefinedCounterexample refine_counterexample(const ViolationFunction& violation, const StateSet& set, const Box& box,
                                            std::span<const double> start, const std::vector<int>& held,
                                            const RefineOptions& options = {});

// The best of the searches from each start, each holding `discrete` and
// its own held_components. Throws InvalidArgument for no start.
RefinedCounterexample refine_counterexample(const ViolationFunction& violation, const StateSet& set, const Box& box,
                                            const std::vector<std::vector<double>>& starts,
                                            const std::vector<int>& discrete, const RefineOptions& options = {});

// Each atom of `set` at x: its name (components named), value g(x) as it
// stands in the formula, whether it holds (g ≥ 0), and whether it is active
// (|g| ≤ active_tolerance (1 + max_i |x_i|): x on its boundary to the
// resolution of the search that found x, which stops at steps of 1e-9 of
// the box and whose g may grow faster than the distance to the boundary).
struct AtomAt {
  std::string name;
  double value = 0.0;
  bool holds = false, active = false;
};
std::vector<AtomAt> atoms_at(const StateSet& set, std::span<const double> x,
                             const std::vector<std::string>& components = {}, double active_tolerance = 1e-6);

}  // namespace hybrid::verification
