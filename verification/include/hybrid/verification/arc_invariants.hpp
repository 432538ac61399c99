#pragma once
// The invariants every simulated solution of x' = f(x), x ∈ C; x⁺ ∈ G(x),
// x ∈ D must satisfy, checked on its samples:
//
//  1. t and j are nondecreasing;
//  2. between consecutive samples exactly one of t, j increases, and j by 1
//     (a jump is two samples with the same t);
//  3. every sample of a flow (incident to a step with t increasing) lies in
//     C inflated by set_tolerance;
//  4. under jump priority, no flow sample lies in D (strictly) except the
//     last sample of its flow interval (the located event);
//  5. the sample after a jump equals one successor G(x) of the sample before
//     it, within jump_tolerance (the engine copies G's output: 0 is right).
//
// The check returns every violation with the sample index, so a failing test
// says where the arc went wrong.
#include <functional>
#include <string>
#include <vector>

#include "hybrid/erased_model.hpp"
#include "hybrid/hybrid_arc.hpp"
#include "hybrid/simulate_with.hpp"

namespace hybrid::verification {

struct ArcInvariantOptions {
  Priority priority = Priority::jump;
  double set_tolerance = 1e-9;
  double jump_tolerance = 0.0;
};

struct ArcInvariantReport {
  std::vector<std::string> violations;
  bool ok() const { return violations.empty(); }
  std::string summary() const;  // the first few violations, one per line
};

ArcInvariantReport check_arc_invariants(const HybridArc& arc, const ErasedModel& model,
                                        const ArcInvariantOptions& options);

template <HybridModel M>
ArcInvariantReport check_arc_invariants(const HybridArc& arc, const M& model, const ArcInvariantOptions& options = {}) {
  return check_arc_invariants(arc, erase(model), options);
}

}  // namespace hybrid::verification
