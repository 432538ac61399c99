#pragma once
// The guard bank: every atom of the flow set C and of the jump set D as an
// event function g(x), with the rule that says which change of an atom's
// truth can alter membership.
//
// Event detection tracks the truth value of every atom, not its sign: an
// atom a ≥ 0 of C matters when it turns false (the flow leaves C), an atom
// of D when it turns true (the flow reaches D). Sets are monotone formulas of
// their atoms (negations live in the atoms), so no other change can alter
// membership. This is the trigger rule that makes the CVODE pitfalls
// harmless (docs/numerics.md):
//  - a guard exactly zero at the start is "true" and is not an event until it
//    goes negative (a ball restarted on the floor moving up triggers nothing);
//  - a post-jump state a hair outside C (within set_tolerance) counts as on
//    the boundary: moving inwards triggers nothing, moving outwards is "no
//    flow possible";
//  - a guard identically zero never changes truth.
//
// Atoms are numbered C's first (0 … flow_atoms − 1), then D's. The bank keeps
// the values and truths of two checkpoints (the previous and the current
// one) so the engine can ask what changed in between.
#include <string>
#include <vector>

#include "hybrid/state_set.hpp"

namespace hybrid::engine {

class GuardBank {
 public:
  GuardBank(const StateSet& flow_set, const StateSet& jump_set);

  int size() const { return ng_; }
  int flow_atoms() const { return nc_; }
  bool is_flow_atom(int i) const { return i < nc_; }
  // Atoms evaluated inline as component or product bounds, after merging
  // copies (the automata repeat q = 0, v = 0, … in several parts of C and D,
  // and Ξ̄ in both): the rest go through StateSet::atom_value.
  int distinct_bound_atoms() const { return static_cast<int>(forms_.size()); }
  // "C: height >= 0", "D: height <= 0": the set, then the atom's own name
  // (x[i] replaced by the component names).
  std::vector<std::string> names(const std::vector<std::string>& components) const;

  // g_i(x) of one atom, the same double as StateSet::atom_value.
  double atom_value(int i, const double* x) const {
    return i < nc_ ? flow_set_.atom_value(i, x) : jump_set_.atom_value(i - nc_, x);
  }
  // g(x) of every atom into the current checkpoint's values; bounds inline
  // (the formula of StateSet::atom_value, so the values are the same doubles).
  void evaluate(const double* x) {
    const std::size_t nf = forms_.size();
    for (std::size_t u = 0; u < nf; ++u) {
      const StateSet::BoundForm& f = forms_[u];
      double y = x[f.component];
      if (f.factor >= 0) y = x[f.component] * x[f.factor];
      const double g = f.upper ? f.bound - y : y - f.bound;
      form_values_[u] = f.negated ? -g : g;
    }
    for (int i = 0; i < ng_; ++i) g_[i] = source_[i] >= 0 ? form_values_[source_[i]] : atom_value(i, x);
  }
  double value(int i) const { return g_[i]; }
  double previous_value(int i) const { return g_prev_[i]; }

  // Atom i holds when g ≥ threshold(i): 0, except for an atom of C that a
  // segment starts inside its tolerance band (−tol ≤ g < 0) or that belongs
  // to an equality, which holds down to −tol (the start counts as on the
  // boundary; a thin set is held only up to rounding).
  double threshold(int i) const { return threshold_[i]; }
  bool truth(int i, double g) const { return g >= threshold_[i]; }
  bool truth(int i) const { return truth_[i] != 0; }

  // A flow segment starts at x: evaluates every atom there, sets the
  // thresholds, and makes x both checkpoints.
  void start_segment(const double* x, double tol);
  // The next checkpoint at x: evaluates, compares each atom's truth with the
  // last checkpoint's, and returns how many changed.
  int observe(const double* x);
  bool changed(int i) const { return new_truth_[i] != truth_[i]; }
  // The change of atom i since the last checkpoint can alter membership
  // (C's atom turned false, or D's turned true).
  bool relevant_change(int i) const {
    const bool before = truth_[i] != 0, after = new_truth_[i] != 0;
    return i < nc_ ? (before && !after) : (!before && after);
  }
  // Atom i alone changed truth since the last checkpoint, relevantly, and
  // just past the change x would be in C and not in D (with D's tolerance):
  // the engine would drop the located change, so it need not locate it.
  bool change_cannot_matter(int i, double tol);
  // The observed checkpoint becomes the last one.
  void accept();

  // C at x from the atoms' truths with the segment's thresholds.
  bool flow_set_holds(const double* x);

 private:
  const StateSet& flow_set_;
  const StateSet& jump_set_;
  int nc_ = 0, ng_ = 0;
  std::vector<double> g_, g_prev_;  // atom values at this and at the previous checkpoint
  std::vector<char> truth_, new_truth_, scratch_truth_;
  std::vector<double> threshold_;
  std::vector<int> band_;  // atoms of C (not thin) that started this segment inside their band (threshold −tol)
  std::vector<StateSet::BoundForm> forms_;  // distinct bound atoms (evaluate)
  std::vector<double> form_values_;
  std::vector<int> source_;  // atom i's entry in forms_, or −1 for a general atom
};

}  // namespace hybrid::engine
