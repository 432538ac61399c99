#pragma once
// The guard bank: every atom of the flow set C and of the jump set D as an
// event function g(x), with the rule that says which change of an atom's
// truth can alter membership, each atom's membership tolerance, and the
// event functions r = g − threshold handed to a back end that locates
// events itself (CVODE's rootfinding).
//
// Event detection tracks the truth value of every atom, not its sign: an
// atom a ≥ 0 of C matters when it turns false (the flow leaves C), an atom
// of D when it turns true (the flow reaches D). Sets are monotone formulas of
// their atoms (negations live in the atoms), so no other change can alter
// membership. This is the trigger rule that makes the CVODE pitfalls
// harmless (docs/numerics.md):
//  - a guard exactly zero at the start is "true" and is not an event until it
//    goes negative (a ball restarted on the floor moving up triggers nothing);
//  - a post-jump state a hair outside C (within the atom's tolerance)
//    counts as on the boundary: moving inwards triggers nothing, moving
//    outwards is "no flow possible";
//  - a guard identically zero never changes truth.
//
// Membership tolerances (docs/numerics.md, "Membership tolerances"): unless
// the options give an absolute one, atom i holds at x when
//   g_i(x) ≥ −( kRoundingRelative · m_i(x) + kRateSafety · res · |ġ_i(x)| ),
// m_i the magnitude of the atom's terms (|x_c| + |c| for a bound x_c ≥ c,
// |x_c x_f| + |c| for a product, Σ_k |∂g/∂x_k| |x_k| for a general atom),
// ġ_i = ∇g_i · f its rate along the flow, res the time resolution of the
// event that produced x (0 for a point no event produced). The first term
// absorbs rounding in the atom's own arithmetic and scales with the model
// (a model scaled by λ gets tolerances scaled by λ); the second covers a
// state located a time resolution past a crossing (and, after a jump, the
// same state mapped by G). Neither has an absolute floor: a ball's apex
// 1e-12 above the floor is not "on the floor".
//
// A tolerance an event gave an atom stays with it while the state stays on
// that boundary (|g| within it), across checkpoints and jumps: the paper's
// automata keep v a located 1e-17 off 0 through a stick phase (G keeps v),
// so the thin set v = 0 must hold there as it did at the event. Atoms of
// the same component bound (v ≥ 0 in C, v ≤ 0 in D) share it; it is
// dropped at the first checkpoint where |g| exceeds it (the ball leaving
// the floor), so it never becomes a floor for later events.
//
// Atoms are numbered C's first (0 … flow_atoms − 1), then D's. The bank keeps
// the values and truths of two checkpoints (the previous and the current
// one) so the engine can ask what changed in between.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "hybrid/state_set.hpp"

namespace hybrid::engine {

inline constexpr double kRoundingRelative = 1e-9;
inline constexpr double kRateSafety = 4.0;

class GuardBank {
 public:
  GuardBank(const StateSet& flow_set, const StateSet& jump_set, int dim, std::optional<double> absolute_tolerance);

  int size() const { return ng_; }
  int flow_atoms() const { return nc_; }
  bool is_flow_atom(int i) const { return i < nc_; }
  bool atom_is_thin(int i) const { return i < nc_ ? flow_set_.atom_is_thin(i) : jump_set_.atom_is_thin(i - nc_); }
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
  // g(x) of every atom into the current checkpoint's values; bounds inline,
  // once per distinct bound (the formula of StateSet::atom_value, so the
  // values are the same doubles).
  void evaluate(const double* x) {
    for (std::size_t u = 0; u < forms_.size(); ++u) form_values_[u] = form_value(forms_[u], x);
    for (int i = 0; i < ng_; ++i) g_[i] = source_[i] >= 0 ? form_values_[source_[i]] : atom_value(i, x);
  }
  static double form_value(const StateSet::BoundForm& f, const double* x) {
    double y = x[f.component];
    if (f.factor >= 0) y = x[f.component] * x[f.factor];
    const double g = f.upper ? f.bound - y : y - f.bound;
    return f.negated ? -g : g;
  }
  // ġ = ±ẏ for g = ±(y − bound), y = x_c or x_c x_f.
  static double form_rate(const StateSet::BoundForm& f, const double* x, const double* xdot) {
    double ydot = xdot[f.component];
    if (f.factor >= 0) ydot = xdot[f.component] * x[f.factor] + x[f.component] * xdot[f.factor];
    const double sign = (f.upper ? -1.0 : 1.0) * (f.negated ? -1.0 : 1.0);
    return sign * ydot;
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

  // Membership at one point with every atom's own tolerance. measure(x, res,
  // rates, pre_jump_rates) evaluates the atoms at x and their tolerances;
  // rates() returns ẋ at x and is called at most once, only when some atom
  // is below its rounding tolerance (an atom that holds needs no tolerance)
  // and res > 0; pre_jump_rates() returns, for a point right after a jump,
  // the atoms' rates at the state before it (an atom of C a hair outside
  // after the jump is as far out as the event's location error made it
  // before), or null.
  template <class Rates, class PreJumpRates>
  void measure(const double* x, double res, Rates&& rates, PreJumpRates&& pre_jump_rates);
  double point_value(int i) const { return pt_g_[i]; }
  double point_tolerance(int i) const { return pt_tol_[i]; }
  bool point_holds(int i) const { return pt_g_[i] >= -pt_tol_[i]; }
  bool point_in_flow_set();
  bool point_in_jump_set();

  // The rate ġ_i = ∇g_i(x) · ẋ of every atom into `out` (size()).
  void rates(const double* x, const double* xdot, std::vector<double>& out) const;
  double rate(int i, const double* x, const double* xdot) const;  // one atom's
  double rounding_tolerance(int i, const double* x) const;

  // A flow segment starts at x, the point of the last measure(): evaluates
  // every atom there, sets the thresholds, and makes x both checkpoints.
  void start_segment(const double* x);

  // The event functions for a back end that locates events: one per set,
  // the set's margin (StateSet::margin) over r_i = g_i − threshold(i), each
  // times a positive scale (1/tol for an atom held down to −tol, else 1: a
  // secant root finder needs the crossing atom, not a tiny constant, to set
  // the margin near its root), so that it crosses 0 exactly when membership
  // changes: C's watched falling
  // (−1: the flow leaves C), D's rising (+1: the flow reaches D). An atom
  // that changes truth without changing membership (a ball's v ≤ 0 at its
  // apex, in D = {h ≤ 0, v ≤ 0} with h > 0) costs the root finder nothing;
  // the engine sees it at the step's end and drops it. A set that is
  // everything or nothing has no root function.
  int root_count() const { return static_cast<int>(root_sets_.size()); }
  static void event_values(const void* bank, double t, const double* x, double* r);
  const int* event_directions() const { return root_directions_.data(); }
  // Whether the back end's flags `roots` report the set of atom i.
  bool root_reported(const int* roots, int i) const {
    const int k = i < nc_ ? flow_root_ : jump_root_;
    return k >= 0 && roots[k] != 0;
  }

  // The atoms watched for grazing, picked by select_watched(moving) after
  // start_segment (moving[c] != 0: the flow moves component c of the point,
  // see Engine::moving_components):
  //  - one per distinct (bound, threshold, direction): the automata repeat
  //    q = 0, v = 0, … in many parts of C and D, and the copies graze
  //    together;
  //  - none for a bound whose components the flow does not move (a mode q,
  //    the jump counter j): such atoms keep their values.
  // Every atom is still compared at every step end (observe), so a wrong
  // "does not move" costs a bracketing, never an event.
  void select_watched(const char* moving);
  int watched_count() const { return static_cast<int>(watched_atom_.size()); }
  int watched_atom(int k) const { return watched_atom_[k]; }
  int watch_of(int i) const { return watch_of_[i]; }  // −1: not watched
  // The atoms a checkpoint looks at (observe, checkpoint_rates, the watched
  // bounds): after select_watched, only the atoms the folded margins read
  // when the components the flow does not move keep their values. The other
  // atoms lie in parts of C and D that the still atoms' truths decide (q = 0
  // false makes C_stick false whatever v and φ do), so their changes cannot
  // alter membership; their values and truths stay those of the segment's
  // start (stale, and read by nobody). A still component that changes after
  // all (bitwise, or with ẋ_c ≠ 0 at a checkpoint) ends this for the rest of
  // the segment: the skipped atoms are evaluated at the last checkpoint and
  // every atom is looked at from there on, as without the restriction.
  bool restricted_to_margins() const { return skip_; }
  // The rates ġ_i at the segment's start (before the first checkpoint) and
  // at each checkpoint, kept here with the values: rate(i) now,
  // previous_rate(i) at the last accepted checkpoint.
  void start_rates(const double* x, const double* xdot);
  void checkpoint_rates(const double* x, const double* xdot);
  double rate(int i) const { return rate_now_[i]; }
  double previous_rate(int i) const { return rate_prev_[i]; }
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
  // just past the change x would be in C and not in D (with D's atoms
  // relaxed by `relax`, one bound per atom valid at both checkpoints): the
  // engine would drop the located change, so it need not locate it.
  bool change_cannot_matter(int i, const std::vector<double>& relax);
  // The observed checkpoint becomes the last one.
  void accept();

  // C at x from the atoms' truths with the segment's thresholds.
  bool flow_set_holds(const double* x);

 private:
  double general_rate(int i, const double* x, const double* xdot) const;
  // select_watched's parts: the watched bounds among `atoms`, and whether the
  // still atoms' truths are unambiguous (no tolerance could flip one).
  void build_watched(const std::vector<int>& atoms);
  bool still_truths_unambiguous() const;
  bool still_components_moved(const double* x, const double* xdot) const;
  void leave_restriction();  // every atom again, from the last checkpoint on
  void carry(int group, double tolerance);
  // After each fold: the atoms (and distinct bounds) the root functions
  // still read, the only ones event_values evaluates (a folded-away atom
  // cannot move the margin, so its value is never needed there).
  void read_by_margins();
  double general_terms(int i, const double* x) const;

  const StateSet& flow_set_;
  const StateSet& jump_set_;
  int nc_ = 0, ng_ = 0;
  int dim_ = 0;
  std::optional<double> absolute_;
  std::vector<int> directions_;                        // per atom: −1 for C's, +1 for D's
  std::vector<int> watched_atom_;                      // per watched bound: its atom (select_watched)
  std::vector<int> still_;                             // atoms of components the flow does not move (select_watched)
  std::vector<int> all_atoms_, all_forms_;             // 0 … size() − 1, 0 … distinct bounds − 1
  std::vector<int> live_atoms_, live_forms_;           // what a checkpoint evaluates (restricted_to_margins)
  std::vector<char> is_live_;                          // per atom: in live_atoms_
  std::vector<int> still_components_;                  // the components the still atoms read
  std::vector<double> start_point_;                    // the segment's start point (start_segment)
  std::vector<double> last_point_, last_xdot_;         // the last checkpoint's point and ẋ, while restricted
  bool skip_ = false;                                  // restricted_to_margins()
  std::vector<double> rate_now_, rate_prev_;           // rate(i), previous_rate(i)
  std::vector<int> carried_groups_;                    // the groups with carried_ > 0
  std::vector<int> group_atom_;                        // per group: one of its atoms (their |g| is the same)
  std::vector<signed char> fixed_;                     // per atom: +1/−1 its truth while still, else 0
  StateSet::MarginProgram flow_margin_, jump_margin_;  // the root functions, folded per segment
  struct RootOp {  // a margin's op, with an atom's distinct bound (or −1) resolved
    StateSet::MarginProgram::Code code;
    int atom, form;
    double value;               // a constant's
    double scale;               // r_i's positive factor (read_by_margins)
    StateSet::BoundForm bound;  // a bound atom's form (a copy: no indirection per call)
  };
  std::vector<RootOp> flow_program_, jump_program_;  // read_by_margins
  mutable std::vector<double> root_stack_;
  double run_root_program(const std::vector<RootOp>& program, const double* x) const;
  std::vector<int> watch_of_;               // per atom: its watched bound, or −1
  std::vector<const StateSet*> root_sets_;  // C and/or D: the sets with a root function
  std::vector<int> root_directions_;        // per root
  int flow_root_ = -1, jump_root_ = -1;     // C's and D's root, or −1
  std::vector<int> root_atoms_;             // the atoms the folded margins read (read_by_margins)
  std::vector<int> root_form_list_;         // the distinct bounds among them
  std::vector<double> pt_g_, pt_tol_;       // the last measured point
  std::vector<double> rates_at_point_;
  std::vector<int> group_;                  // atoms of one component bound share a group (their |g| is the same)
  std::vector<double> carried_;             // per group: the tolerance an event gave it, while |g| stays within
  mutable std::vector<double> probe_;       // general atoms' finite differences
  mutable std::vector<double> form_rates_;  // rates()' scratch: one per distinct bound
  std::vector<double> g_, g_prev_;          // atom values at this and at the previous checkpoint
  std::vector<char> truth_, new_truth_, scratch_truth_;
  std::vector<double> threshold_;
  std::vector<int> band_;  // atoms of C (not thin) that started this segment inside their band (threshold −tol)
  std::vector<StateSet::BoundForm> forms_;  // distinct bound atoms (evaluate)
  std::vector<double> form_values_;
  std::vector<int> source_;  // atom i's entry in forms_, or −1 for a general atom
};

template <class Rates, class PreJumpRates>
void GuardBank::measure(const double* x, double res, Rates&& rates, PreJumpRates&& pre_jump_rates) {
  bool need_rates = false;
  for (int i = 0; i < ng_; ++i) {
    pt_g_[i] = atom_value(i, x);
    if (absolute_) {
      pt_tol_[i] = *absolute_;
      continue;
    }
    pt_tol_[i] = (pt_g_[i] < 0.0 || atom_is_thin(i)) ? rounding_tolerance(i, x) : 0.0;
    const double carried = carried_[group_[i]];
    if (std::abs(pt_g_[i]) <= carried) pt_tol_[i] = std::max(pt_tol_[i], carried);
    need_rates = need_rates || pt_g_[i] < -pt_tol_[i];
  }
  if (absolute_) return;
  if (need_rates && res > 0.0) {
    this->rates(x, rates(), rates_at_point_);
    const std::vector<double>* pre = pre_jump_rates();
    for (int i = 0; i < ng_; ++i) {
      if (pt_g_[i] >= -pt_tol_[i]) continue;
      double rate = std::abs(rates_at_point_[i]);
      if (pre) rate = std::max(rate, std::abs((*pre)[i]));
      pt_tol_[i] += kRateSafety * res * rate;
    }
  }
  for (int i = 0; i < ng_; ++i) {
    if (pt_tol_[i] > 0.0 && std::abs(pt_g_[i]) <= pt_tol_[i]) carry(group_[i], pt_tol_[i]);
  }
}

}  // namespace hybrid::engine
