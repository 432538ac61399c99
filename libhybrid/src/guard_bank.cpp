#include "hybrid/engine/guard_bank.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hybrid::engine {

namespace {

// "x[1] >= 0" → "velocity >= 0" with the model's component names.
std::string readable_atom_name(std::string name, const std::vector<std::string>& components) {
  for (std::size_t i = 0; i < components.size(); ++i) {
    const std::string token = "x[" + std::to_string(i) + "]";
    for (std::size_t pos = name.find(token); pos != std::string::npos; pos = name.find(token, pos)) {
      name.replace(pos, token.size(), components[i]);
      pos += components[i].size();
    }
  }
  return name;
}

}  // namespace

GuardBank::GuardBank(const StateSet& flow_set, const StateSet& jump_set, int dim,
                     std::optional<double> absolute_tolerance)
    : flow_set_(flow_set),
      jump_set_(jump_set),
      nc_(flow_set.atom_count()),
      ng_(nc_ + jump_set.atom_count()),
      dim_(dim),
      absolute_(absolute_tolerance) {
  directions_.resize(ng_);
  for (int i = 0; i < ng_; ++i) directions_[i] = i < nc_ ? -1 : +1;
  pt_g_.resize(ng_);
  pt_tol_.resize(ng_);
  probe_.resize(dim_);
  g_.resize(ng_);
  g_prev_.resize(ng_);
  truth_.resize(ng_);
  new_truth_.resize(ng_);
  scratch_truth_.resize(std::max(nc_, ng_ - nc_) + 1);  // truths of C's or of D's atoms
  threshold_.assign(ng_, 0.0);
  band_.reserve(nc_);
  // Every atom that is a component or product bound is evaluated inline,
  // and once for all its copies.
  source_.assign(ng_, -1);
  for (int i = 0; i < ng_; ++i) {
    StateSet::BoundForm f;
    const bool bound = i < nc_ ? flow_set.bound_form(i, f) : jump_set.bound_form(i - nc_, f);
    if (!bound) continue;
    const auto same = std::find(forms_.begin(), forms_.end(), f);
    source_[i] = static_cast<int>(same - forms_.begin());
    if (same == forms_.end()) forms_.push_back(f);
  }
  form_values_.resize(forms_.size());
  form_rates_.resize(forms_.size());
  watch_of_.assign(ng_, -1);
  fixed_.assign(ng_, 0);
  still_.reserve(ng_);
  flow_set.fold_margin(fixed_.data(), flow_margin_);  // (until select_watched: nothing folded)
  jump_set.fold_margin(fixed_.data() + nc_, jump_margin_);
  watched_atom_.reserve(ng_);
  root_atoms_.reserve(ng_);
  root_form_list_.reserve(forms_.size());
  // A root function per set that can change membership.
  if (!flow_set.is_everything() && !flow_set.is_nothing()) {
    flow_root_ = static_cast<int>(root_sets_.size());
    root_sets_.push_back(&flow_set_);
    root_directions_.push_back(-1);
  }
  if (!jump_set.is_everything() && !jump_set.is_nothing()) {
    jump_root_ = static_cast<int>(root_sets_.size());
    root_sets_.push_back(&jump_set_);
    root_directions_.push_back(+1);
  }
  read_by_margins();
  // Groups: one per component (or product) bound, whatever its side and
  // sign (x_c ≥ b and x_c ≤ b have the same |g|), one per general atom.
  group_.assign(ng_, -1);
  std::vector<StateSet::BoundForm> group_forms;
  for (int i = 0; i < ng_; ++i) {
    if (source_[i] < 0) {
      group_[i] = static_cast<int>(group_forms.size());
      group_forms.push_back(StateSet::BoundForm{});  // a placeholder no bound equals
      group_forms.back().component = -2 - i;
      continue;
    }
    StateSet::BoundForm key = forms_[source_[i]];
    key.upper = false;
    key.negated = false;
    const auto same = std::find(group_forms.begin(), group_forms.end(), key);
    group_[i] = static_cast<int>(same - group_forms.begin());
    if (same == group_forms.end()) group_forms.push_back(key);
  }
  carried_.assign(group_forms.size(), 0.0);
  carried_groups_.reserve(group_forms.size());
  group_atom_.assign(group_forms.size(), -1);
  for (int i = ng_ - 1; i >= 0; --i) group_atom_[group_[i]] = i;
  all_atoms_.resize(ng_);
  for (int i = 0; i < ng_; ++i) all_atoms_[i] = i;
  live_atoms_ = all_atoms_;
  is_live_.assign(ng_, 1);
  all_forms_.resize(forms_.size());
  for (std::size_t u = 0; u < forms_.size(); ++u) all_forms_[u] = static_cast<int>(u);
  live_forms_ = all_forms_;
  rate_now_.assign(ng_, 0.0);
  rate_prev_.assign(ng_, 0.0);
  start_point_.resize(dim_);
  last_point_.resize(dim_);
  last_xdot_.resize(dim_);
  still_components_.reserve(dim_);
}

void GuardBank::carry(int group, double tolerance) {
  if (!(tolerance > 0.0)) return;
  if (carried_[group] == 0.0) carried_groups_.push_back(group);
  carried_[group] = std::max(carried_[group], tolerance);
}

std::vector<std::string> GuardBank::names(const std::vector<std::string>& components) const {
  std::vector<std::string> out;
  out.reserve(ng_);
  for (int i = 0; i < nc_; ++i) out.push_back("C: " + readable_atom_name(flow_set_.atom_name(i), components));
  for (int i = nc_; i < ng_; ++i) {
    out.push_back("D: " + readable_atom_name(jump_set_.atom_name(i - nc_), components));
  }
  return out;
}

void GuardBank::start_segment(const double* x) {
  skip_ = false;  // until select_watched: every atom
  live_atoms_ = all_atoms_;
  std::fill(is_live_.begin(), is_live_.end(), 1);
  live_forms_ = all_forms_;
  std::copy(x, x + dim_, start_point_.begin());
  evaluate(x);
  band_.clear();
  for (int i = 0; i < ng_; ++i) {
    // C atoms inside their tolerance band at the start count as true (the
    // state is on the boundary of C), and the atoms of C's thin sets
    // (equalities such as v = 0, held only up to rounding) hold down to
    // −tol. The tolerances are the start point's (measure()).
    const double tol = pt_tol_[i];
    const bool thin = i < nc_ && flow_set_.atom_is_thin(i);
    const bool in_band = i < nc_ && g_[i] < 0.0 && g_[i] >= -tol;
    threshold_[i] = (thin || in_band) ? -tol : 0.0;
    truth_[i] = truth(i, g_[i]);
    if (in_band && !thin) band_.push_back(i);
  }
  std::copy(g_.begin(), g_.end(), g_prev_.begin());
  std::copy(truth_.begin(), truth_.end(), new_truth_.begin());  // a skipped atom's entries stay equal
}

[[gnu::hot]] int GuardBank::observe(const double* x) {
  if (skip_ && still_components_moved(x, nullptr)) leave_restriction();
  // The formula of evaluate() for the live atoms (all of them unless
  // restricted_to_margins()): the same doubles.
  // Raw pointers in locals: the truths are chars, and a store through a
  // char may alias anything, so members would be reloaded after each one.
  double* forms = form_values_.data();
  const StateSet::BoundForm* bounds = forms_.data();
  for (const int u : live_forms_) forms[u] = form_value(bounds[u], x);
  const int* source = source_.data();
  const double* threshold = threshold_.data();
  const char* before = truth_.data();
  char* after = new_truth_.data();
  double* g = g_.data();
  int changes = 0;
  for (const int i : live_atoms_) {
    const double value = source[i] >= 0 ? forms[source[i]] : atom_value(i, x);
    g[i] = value;
    const char holds = value >= threshold[i];
    after[i] = holds;
    changes += holds != before[i];
  }
  return changes;
}

void GuardBank::start_rates(const double* x, const double* xdot) {
  rates(x, xdot, rate_prev_);  // every atom: a later leave_restriction() needs them all
  if (skip_) {
    std::copy(x, x + dim_, last_point_.begin());
    std::copy(xdot, xdot + dim_, last_xdot_.begin());
  }
}

[[gnu::hot]] void GuardBank::checkpoint_rates(const double* x, const double* xdot) {
  if (skip_ && still_components_moved(x, xdot)) leave_restriction();
  // Once per live bound, then copied to its atoms (as rates()).
  double* form_rates = form_rates_.data();
  const StateSet::BoundForm* bounds = forms_.data();
  for (const int u : live_forms_) form_rates[u] = form_rate(bounds[u], x, xdot);
  const int* source = source_.data();
  double* rate = rate_now_.data();
  for (const int i : live_atoms_) rate[i] = source[i] >= 0 ? form_rates[source[i]] : general_rate(i, x, xdot);
  if (skip_) {
    std::copy(x, x + dim_, last_point_.begin());
    std::copy(xdot, xdot + dim_, last_xdot_.begin());
  }
}

// Bitwise: a component the flow does not move keeps every bit of its value
// (its Nordsieck columns beyond the first are zero), so any difference, or a
// rate that is not exactly zero, means the probes were wrong.
bool GuardBank::still_components_moved(const double* x, const double* xdot) const {
  for (const int c : still_components_) {
    if (std::bit_cast<std::uint64_t>(x[c]) != std::bit_cast<std::uint64_t>(start_point_[c])) return true;
    if (xdot && !(xdot[c] == 0.0)) return true;
  }
  return false;
}

// The skipped atoms at the last checkpoint (last_point_, last_xdot_), so
// that from there on every atom is compared as if none had been skipped:
// a change of a skipped atom before it could not alter membership (the
// still atoms' truths still held).
void GuardBank::leave_restriction() {
  skip_ = false;
  for (int i = 0; i < ng_; ++i) {
    if (is_live_[i]) continue;
    g_prev_[i] = atom_value(i, last_point_.data());
    truth_[i] = truth(i, g_prev_[i]);
    rate_prev_[i] = rate(i, last_point_.data(), last_xdot_.data());
  }
  live_atoms_ = all_atoms_;
  live_forms_ = all_forms_;
  std::fill(is_live_.begin(), is_live_.end(), 1);
  build_watched(all_atoms_);
}

// Under the engine's one-crossing-per-interval rule every other atom keeps
// its truth over the interval, so just past the change (where the locator
// would put x) C holds iff it holds here, from the same truths. D is tested
// there with the tolerance (atoms relaxed to g ≥ −tol), so its relaxed truths
// must not change either: a D atom in the band at one end only could be
// relaxed-true at the located point. If C holds and relaxed D does not, the
// located change would be dropped ("in C, not in D: flow on").
bool GuardBank::change_cannot_matter(int i, const std::vector<double>& relax) {
  for (int k = nc_; k < ng_; ++k) {
    const bool relaxed = g_[k] >= -relax[k];
    if (k != i && relaxed != (g_prev_[k] >= -relax[k])) return false;
    scratch_truth_[k - nc_] = relaxed || k == i;  // a D atom that turned true is relaxed-true past the change
  }
  if (jump_set_.contains_truths(scratch_truth_.data())) return false;
  return flow_set_.contains_truths(new_truth_.data());
}

[[gnu::hot]] void GuardBank::accept() {
  // A carried tolerance ends where the state leaves its boundary. The atoms
  // of a group have the same |g| (x − b and b − x round alike), so one atom
  // tells; a group none of whose atoms is live is evaluated here.
  for (std::size_t k = 0; k < carried_groups_.size();) {
    const int group = carried_groups_[k];
    const int i = group_atom_[group];
    const double g = is_live_[i] ? g_[i] : atom_value(i, last_point_.data());
    if (std::abs(g) > carried_[group]) {
      carried_[group] = 0.0;
      carried_groups_[k] = carried_groups_.back();
      carried_groups_.pop_back();
    } else {
      ++k;
    }
  }
  rate_now_.swap(rate_prev_);
  // new_truth_ and g_ are rewritten in full at the next checkpoint: swapping
  // is the copy.
  truth_.swap(new_truth_);
  // A band-start atom that has reached g ≥ 0 is an ordinary atom from here
  // on: its next crossing is at 0, not at −tol (else a slip that began a
  // hair below v = 0 would end only at v = −tol, outside D₀). Applied after
  // this interval's events, which happened before.
  for (const int i : band_) {
    if (threshold_[i] < 0.0 && g_[i] >= 0.0) threshold_[i] = 0.0;
  }
  g_prev_.swap(g_);
}

bool GuardBank::point_in_flow_set() {
  for (int i = 0; i < nc_; ++i) scratch_truth_[i] = point_holds(i);
  return flow_set_.contains_truths(scratch_truth_.data());
}

bool GuardBank::point_in_jump_set() {
  for (int i = nc_; i < ng_; ++i) scratch_truth_[i - nc_] = point_holds(i);
  return jump_set_.contains_truths(scratch_truth_.data());
}

void GuardBank::select_watched(const char* moving) {
  still_.clear();
  still_components_.clear();
  for (int i = 0; i < ng_; ++i) {
    fixed_[i] = 0;
    const int u = source_[i];
    if (u < 0) continue;
    const StateSet::BoundForm& f = forms_[u];
    if (moving[f.component] || (f.factor >= 0 && moving[f.factor])) continue;
    still_.push_back(i);
    fixed_[i] = truth_[i] ? 1 : -1;
    for (const int c : {f.component, f.factor}) {
      if (c >= 0 && std::find(still_components_.begin(), still_components_.end(), c) == still_components_.end()) {
        still_components_.push_back(c);
      }
    }
  }
  flow_set_.fold_margin(fixed_.data(), flow_margin_);
  jump_set_.fold_margin(fixed_.data() + nc_, jump_margin_);
  read_by_margins();
  // Restricted to the margins' atoms when there is something to skip and
  // the fold stays valid under every tolerance the segment can apply.
  skip_ = !still_.empty() && static_cast<int>(root_atoms_.size()) < ng_ && still_truths_unambiguous();
  std::fill(is_live_.begin(), is_live_.end(), skip_ ? 0 : 1);
  if (skip_) {
    live_atoms_ = root_atoms_;
    std::sort(live_atoms_.begin(), live_atoms_.end());
    live_forms_ = root_form_list_;
    for (const int i : live_atoms_) is_live_[i] = 1;
    // A carried group is checked on a live atom where it has one.
    for (const int i : live_atoms_) group_atom_[group_[i]] = i;
  }
  build_watched(skip_ ? live_atoms_ : all_atoms_);
}

// C's and D's relaxed memberships (stop_at's D with each atom's tolerance,
// the "cannot matter" test's D relaxed by its rounding) read a still atom
// of D as true where g ≥ −tol. The fold took its truth (g ≥ 0): the two
// agree when every still atom of D that is false lies beyond any tolerance
// it can get in the segment (its rounding, a carried one; its rate is 0).
bool GuardBank::still_truths_unambiguous() const {
  for (const int i : still_) {
    if (i < nc_ || truth_[i]) continue;
    double tol = absolute_ ? *absolute_ : 2.0 * rounding_tolerance(i, start_point_.data());
    tol = std::max(tol, carried_[group_[i]]);
    if (!(g_[i] < -tol)) return false;
  }
  return true;
}

// One watched bound per distinct (bound, threshold, direction) among `atoms`
// that the flow moves.
void GuardBank::build_watched(const std::vector<int>& atoms) {
  watched_atom_.clear();
  std::fill(watch_of_.begin(), watch_of_.end(), -1);
  const auto in_band = [this](int a) { return std::find(band_.begin(), band_.end(), a) != band_.end(); };
  for (const int i : atoms) {
    if (fixed_[i] != 0) continue;  // still
    const int u = source_[i];
    // A band atom's threshold moves to 0 during the segment (accept()), a
    // general atom has no bound to compare: each is its own.
    const bool alone = u < 0 || in_band(i);
    int k = 0;
    for (; k < watched_count() && !alone; ++k) {
      const int a = watched_atom_[k];
      if (source_[a] == u && threshold_[a] == threshold_[i] && directions_[a] == directions_[i] && !in_band(a)) break;
    }
    if (alone) k = watched_count();
    if (k == watched_count()) watched_atom_.push_back(i);
    watch_of_[i] = k;
  }
}

void GuardBank::read_by_margins() {
  root_atoms_.clear();
  root_form_list_.clear();
  const auto add = [this](const StateSet::MarginProgram& program, int offset) {
    for (const StateSet::MarginProgram::Op& op : program.ops) {
      if (op.code != StateSet::MarginProgram::atom) continue;
      const int i = op.atom + offset;
      if (std::find(root_atoms_.begin(), root_atoms_.end(), i) != root_atoms_.end()) continue;
      root_atoms_.push_back(i);
      const int u = source_[i];
      if (u >= 0 && std::find(root_form_list_.begin(), root_form_list_.end(), u) == root_form_list_.end()) {
        root_form_list_.push_back(u);
      }
    }
  };
  if (flow_root_ >= 0) add(flow_margin_, 0);
  if (jump_root_ >= 0) add(jump_margin_, nc_);
  const auto compile = [this](const StateSet::MarginProgram& program, int offset, std::vector<RootOp>& out) {
    out.clear();
    for (const StateSet::MarginProgram::Op& op : program.ops) {
      const int i = op.code == StateSet::MarginProgram::atom ? op.atom + offset : -1;
      // An atom held down to −tol (a thin atom of C, a band start) sits a
      // tiny tol inside for the whole segment: at that size it would pin the
      // min of C's margin next to 0 and leave the root finder's secant steps
      // no slope to work with (a stick phase's v = 0 beside |φ| ≤ F_s: about
      // 40 root-function calls per event). Dividing r_i by tol keeps its sign and
      // makes it O(1); any positive scale per atom leaves the margin's sign,
      // hence its roots, as they were.
      const double tol = i >= 0 ? -threshold_[i] : 0.0;
      const double scale = tol > 1e-250 ? 1.0 / tol : 1.0;
      const int u = i >= 0 ? source_[i] : -1;
      out.push_back({op.code, i, u, op.value, scale, u >= 0 ? forms_[u] : StateSet::BoundForm{}});
    }
    root_stack_.resize(std::max(root_stack_.size(), out.size() + 1));
  };
  compile(flow_margin_, 0, flow_program_);
  compile(jump_margin_, nc_, jump_program_);
}

// One pass per margin over its folded program, each atom's r_i = (g_i −
// threshold(i)) · scale_i computed where the program reads it (g_i with the
// formula of evaluate(), the same double).
inline double GuardBank::run_root_program(const std::vector<RootOp>& program, const double* x) const {
  double* top = root_stack_.data();  // one past the top
  const double* threshold = threshold_.data();
  for (const RootOp& op : program) {
    switch (op.code) {
      case StateSet::MarginProgram::atom: {
        const double g = op.form >= 0 ? form_value(op.bound, x) : atom_value(op.atom, x);
        *top++ = (g - threshold[op.atom]) * op.scale;
        break;
      }
      case StateSet::MarginProgram::constant:
        *top++ = op.value;
        break;
      case StateSet::MarginProgram::min:
        --top;
        top[-1] = std::min(top[-1], top[0]);
        break;
      case StateSet::MarginProgram::max:
        --top;
        top[-1] = std::max(top[-1], top[0]);
        break;
    }
  }
  return top[-1];
}

[[gnu::hot]] void GuardBank::event_values(const void* bank, double, const double* x, double* r) {
  const auto& b = *static_cast<const GuardBank*>(bank);
  // The atoms of components the flow does not move are folded away with
  // their truths (select_watched): they cannot pin the margin at their own
  // value (j ≤ 0 with j = 0 would hold min(t − 0.5, 0) at 0 for every
  // t ≥ 0.5, a flat zero no root finder can place).
  if (b.flow_root_ >= 0) r[b.flow_root_] = b.run_root_program(b.flow_program_, x);
  if (b.jump_root_ >= 0) r[b.jump_root_] = b.run_root_program(b.jump_program_, x);
}

bool GuardBank::flow_set_holds(const double* x) {
  for (int i = 0; i < nc_; ++i) scratch_truth_[i] = truth(i, flow_set_.atom_value(i, x));
  return flow_set_.contains_truths(scratch_truth_.data());
}

}  // namespace hybrid::engine
