#include "hybrid/engine/guard_bank.hpp"

#include <algorithm>
#include <cmath>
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
  root_forms_.resize(forms_.size());
  form_rates_.resize(forms_.size());
  watch_of_.assign(ng_, -1);
  fixed_.assign(ng_, 0);
  still_.reserve(ng_);
  flow_set.fold_margin(fixed_.data(), flow_margin_);  // (until select_watched: nothing folded)
  jump_set.fold_margin(fixed_.data() + nc_, jump_margin_);
  watched_atom_.reserve(ng_);
  root_values_.resize(ng_);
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
}

int GuardBank::observe(const double* x) {
  evaluate(x);
  int changes = 0;
  for (int i = 0; i < ng_; ++i) {
    new_truth_[i] = truth(i, g_[i]);
    changes += new_truth_[i] != truth_[i];
  }
  return changes;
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

void GuardBank::accept() {
  // A carried tolerance ends where the state leaves its boundary.
  for (int i = 0; i < ng_; ++i) {
    double& carried = carried_[group_[i]];
    if (carried > 0.0 && std::abs(g_[i]) > carried) carried = 0.0;
  }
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
  watched_atom_.clear();
  still_.clear();
  for (int i = 0; i < ng_; ++i) {
    watch_of_[i] = -1;
    fixed_[i] = 0;
    const int u = source_[i];
    if (u >= 0) {
      const StateSet::BoundForm& f = forms_[u];
      if (!moving[f.component] && (f.factor < 0 || !moving[f.factor])) {
        still_.push_back(i);
        fixed_[i] = truth_[i] ? 1 : -1;
        continue;
      }
    }
    // A band atom's threshold moves to 0 during the segment (accept()), a
    // general atom has no bound to compare: each is its own.
    const auto in_band = [this](int a) { return std::find(band_.begin(), band_.end(), a) != band_.end(); };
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
  flow_set_.fold_margin(fixed_.data(), flow_margin_);
  jump_set_.fold_margin(fixed_.data() + nc_, jump_margin_);
  read_by_margins();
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
}

void GuardBank::event_values(const void* bank, double, const double* x, double* r) {
  const auto& b = *static_cast<const GuardBank*>(bank);
  double* values = b.root_values_.data();
  double* forms = b.root_forms_.data();
  // Only the atoms the folded margins read, with the formula of
  // evaluate_into (the same doubles): the others are never looked at.
  for (const int u : b.root_form_list_) forms[u] = form_value(b.forms_[u], x);
  for (const int i : b.root_atoms_) {
    values[i] = (b.source_[i] >= 0 ? forms[b.source_[i]] : b.atom_value(i, x)) - b.threshold_[i];
  }
  // The atoms of components the flow does not move are folded away with
  // their truths (select_watched): they cannot pin the margin at their own
  // value (j ≤ 0 with j = 0 would hold min(t − 0.5, 0) at 0 for every
  // t ≥ 0.5, a flat zero no root finder can place).
  if (b.flow_root_ >= 0) r[b.flow_root_] = StateSet::run_margin(b.flow_margin_, values);
  if (b.jump_root_ >= 0) r[b.jump_root_] = StateSet::run_margin(b.jump_margin_, values + b.nc_);
}

bool GuardBank::flow_set_holds(const double* x) {
  for (int i = 0; i < nc_; ++i) scratch_truth_[i] = truth(i, flow_set_.atom_value(i, x));
  return flow_set_.contains_truths(scratch_truth_.data());
}

}  // namespace hybrid::engine
