// The simulation loop of simulate_with.hpp, compiled once for all models.
//
// Event detection tracks the truth value of every guard atom, not its sign:
// an atom a ≥ 0 of C matters when it turns false (the flow leaves C), an atom
// of D when it turns true (the flow reaches D). Sets are monotone formulas of
// their atoms (negations live in the atoms), so no other change can alter
// membership. This is the trigger rule that makes the CVODE pitfalls harmless:
//  - a guard exactly zero at the start is "true" and is not an event until it
//    goes negative (a ball restarted on the floor moving up triggers nothing);
//  - a post-jump state a hair outside C (within set_tolerance) counts as on
//    the boundary: moving inwards triggers nothing, moving outwards is "no
//    flow possible";
//  - a guard identically zero never changes truth.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "hybrid/simulate_with.hpp"

namespace hybrid {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Root-time resolution, as CVODE's (NUMERICS.md): it degrades with |t|.
double time_resolution(double t, double width) { return 100.0 * kEps * (std::abs(t) + std::abs(width)); }

double guard_value(const ErasedModel& m, int flow_atoms, int i, const double* x) {
  return i < flow_atoms ? m.flow_set.atom_value(i, x) : m.jump_set.atom_value(i - flow_atoms, x);
}

bool finite_and_bounded(std::span<const double> x, double bound) {
  return std::all_of(x.begin(), x.end(), [bound](double v) { return std::isfinite(v) && std::abs(v) <= bound; });
}

double max_abs(std::span<const double> x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

std::string state_text(const std::vector<std::string>& names, std::span<const double> x) {
  std::ostringstream os;
  os.precision(17);
  os << "(";
  for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << names[i] << " = " << x[i];
  os << ")";
  return os.str();
}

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

class Engine {
 public:
  Engine(const ErasedModel& m, const Horizon& h, const SimulationOptions& o, FlowIntegrator& integ,
         detail::BranchPlan* plan)
      : m_(m), h_(h), o_(o), integ_(integ), n_(m.dim), plan_(plan), rng_(o.seed) {
    nc_ = m.flow_set.atom_count();
    ng_ = nc_ + m.jump_set.atom_count();
    g_.resize(ng_);
    truth_.resize(ng_);
    threshold_.assign(ng_, 0.0);
    c_truth_.resize(std::max(nc_, ng_ - nc_) + 1);  // scratch truths of C's or D's atoms
    new_truth_.resize(ng_);
    g_prev_.resize(ng_);
    xs_.resize(n_);
    xhi_.resize(n_);
    band_.reserve(nc_);
    // The evaluation plan of eval_guards: every atom that is a component or
    // product bound is evaluated inline, and once for all its copies (the
    // automata repeat q = 0, v = 0, ... in several parts of C and D, and Ξ̄
    // in both); the others go through atom_value.
    source_.assign(ng_, -1);
    for (int i = 0; i < ng_; ++i) {
      StateSet::BoundForm f;
      const bool bound = i < nc_ ? m.flow_set.bound_form(i, f) : m.jump_set.bound_form(i - nc_, f);
      if (!bound) continue;
      const auto same = std::find(forms_.begin(), forms_.end(), f);
      source_[i] = static_cast<int>(same - forms_.begin());
      if (same == forms_.end()) forms_.push_back(f);
    }
    form_values_.resize(forms_.size());
  }

  SimulationResult run(std::span<const double> x0);

 private:
  enum class SegmentEnd { reached_t, stopped, no_flow, failure, not_finite, cancelled };

  bool jump_preferred_on_c_and_d();
  // Samples at the requested output times strictly before t (dense output of
  // the current step; times at or before the last stored sample are skipped).
  void emit_outputs_before(double t) {
    const auto& times = o_.output_times;
    while (next_output_ < times.size() && times[next_output_] < t) {
      const double s = times[next_output_++];
      if (s <= r_.arc.end_time().t) continue;
      integ_.interpolate(s, xs_.data());
      r_.arc.push_back(s, j_, xs_.data());
    }
  }
  std::size_t next_output_ = 0;
  int default_priority_choice();
  const double* current_point_ = nullptr;  // the state the C ∩ D rule is asked about
  int choose_successor(int count);
  bool report_progress();
  // Portable uniform draw in [0, 1): 53 random bits of a mt19937_64 (the
  // standard distributions differ between library implementations).
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  SegmentEnd flow_segment();
  // Locates the change of guard i's truth on [lo, hi] (truth `before` at lo,
  // its negation at hi); returns the bracket with hi just past the change.
  struct Bracket {
    double lo, hi;
    bool lo_moved;  // some point after the initial lo still had the old truth
  };
  Bracket locate(int i, double lo, double hi, bool before);
  // Atom i holds when g ≥ threshold_[i]: 0, except for an atom of C that a
  // segment starts inside its tolerance band (−tol ≤ g < 0) or that belongs
  // to an equality, which holds down to −tol (the start counts as on the
  // boundary; a thin set is held only up to rounding).
  bool atom_truth(int i, double g) const { return g >= threshold_[i]; }
  // C at x from the atoms' truths with those thresholds.
  bool in_flow_set(const double* x) {
    for (int i = 0; i < nc_; ++i) c_truth_[i] = atom_truth(i, m_.flow_set.atom_value(i, x));
    return m_.flow_set.contains_truths(c_truth_.data());
  }
  bool relevant_change(int i, bool before, bool after) const {
    return i < nc_ ? (before && !after) : (!before && after);
  }
  // Atom i alone changed truth between the last checkpoint (g_prev_) and this
  // one (g_, new_truth_). Under the engine's one-crossing-per-interval rule
  // every other atom keeps its truth over the interval, so just past the
  // change (where locate() would put x) C holds iff it holds here, from the
  // same truths. D is tested there with the tolerance (atoms relaxed to
  // g ≥ −tol), so its relaxed truths must not change either: a D atom in
  // the band at one end only could be relaxed-true at the located point.
  // If C holds and relaxed D does not, the located change would be dropped
  // ("in C, not in D: flow on"), so it need not be located at all.
  bool change_cannot_matter(int i) {
    const double tol = o_.set_tolerance;
    for (int k = nc_; k < ng_; ++k) {
      const bool relaxed = g_[k] >= -tol;
      if (k != i && relaxed != (g_prev_[k] >= -tol)) return false;
      c_truth_[k - nc_] = relaxed || k == i;  // a D atom that turned true is relaxed-true past the change
    }
    if (m_.jump_set.contains_truths(c_truth_.data())) return false;
    return m_.flow_set.contains_truths(new_truth_.data());
  }
  // Equal up to a few ulps per component: the flow has not moved x.
  bool same_state(const double* a, const double* b) const {
    for (int i = 0; i < n_; ++i) {
      if (std::abs(a[i] - b[i]) > 8.0 * kEps * std::max(1.0, std::abs(b[i]))) return false;
    }
    return true;
  }
  // g_[i] = guard_value(i, x) for every atom, bounds inline (the formula of
  // StateSet::atom_value, so the values are the same doubles).
  void eval_guards(const double* x) {
    const std::size_t nf = forms_.size();
    for (std::size_t u = 0; u < nf; ++u) {
      const StateSet::BoundForm& f = forms_[u];
      double y = x[f.component];
      if (f.factor >= 0) y = x[f.component] * x[f.factor];
      const double g = f.upper ? f.bound - y : y - f.bound;
      form_values_[u] = f.negated ? -g : g;
    }
    for (int i = 0; i < ng_; ++i) g_[i] = source_[i] >= 0 ? form_values_[source_[i]] : guard_value(m_, nc_, i, x);
  }
  std::string readable(const std::string& atom) const { return readable_atom_name(atom, m_.component_names); }
  void end(TerminationCause c, std::string msg) {
    r_.cause = c;
    r_.message = std::move(msg);
  }
  void add_segment_stats() {
    const SolverStats s = integ_.segment_stats();
    r_.stats.steps += s.steps;
    r_.stats.rhs_evaluations += s.rhs_evaluations;
    r_.stats.guard_evaluations += s.guard_evaluations;
    r_.stats.error_test_failures += s.error_test_failures;
    r_.stats.nonlinear_iterations += s.nonlinear_iterations;
    r_.stats.segments += 1;
  }

  const ErasedModel& m_;
  const Horizon& h_;
  const SimulationOptions& o_;
  FlowIntegrator& integ_;
  const int n_;
  detail::BranchPlan* plan_;
  std::mt19937_64 rng_;
  bool visit_flows_ = false;  // Priority::random: this visit of C ∩ D chose to flow
  int nc_ = 0, ng_ = 0;
  std::vector<double> g_, g_prev_;  // atom values at this and at the previous checkpoint
  std::vector<char> truth_, new_truth_, c_truth_;
  std::vector<double> threshold_;
  std::vector<int> band_;  // atoms of C (not thin) that started this segment inside their band (threshold −tol)
  std::vector<StateSet::BoundForm> forms_;  // distinct bound atoms (eval_guards)
  std::vector<double> form_values_;
  std::vector<int> source_;  // atom i's entry in forms_, or −1 for a general atom
  std::vector<double> xs_, xhi_;

  SimulationResult r_;
  double t_ = 0.0;
  long j_ = 0;
  std::vector<double> x_;
  // Set by the segment that stopped: guard, bracket.
  int stop_guard_ = -1;
  double stop_lo_ = 0.0, stop_hi_ = 0.0;
  std::string failure_;
};

SimulationResult Engine::run(std::span<const double> x0) {
  r_.arc = HybridArc(n_, m_.component_names);
  for (int i = 0; i < nc_; ++i) r_.guard_names.push_back("C: " + readable(m_.flow_set.atom_name(i)));
  for (int i = nc_; i < ng_; ++i) r_.guard_names.push_back("D: " + readable(m_.jump_set.atom_name(i - nc_)));
  t_ = h_.t0;
  j_ = h_.j0;
  x_.assign(x0.begin(), x0.end());
  r_.arc.push_back(t_, j_, x_.data());

  const double tol = o_.set_tolerance;
  bool flow_blocked = false;
  long zeno_run = 0;
  double last_jump_t = -std::numeric_limits<double>::infinity();
  std::vector<double> successors;

  for (;;) {
    if (!finite_and_bounded(x_, o_.max_state_magnitude)) {
      end(TerminationCause::state_not_finite, "state not finite at t = " + std::to_string(t_));
      break;
    }
    const bool in_c = m_.flow_set.contains(x_.data(), tol);
    const bool in_d = m_.jump_set.contains(x_.data(), tol);
    if (!in_d) visit_flows_ = false;
    current_point_ = x_.data();
    if (in_d && (!in_c || flow_blocked || jump_preferred_on_c_and_d())) {
      if (j_ >= h_.j) {
        std::ostringstream os;
        os << "a jump was due at t = " << t_ << " but j = " << j_ << " is the end of JSPAN";
        end(TerminationCause::j_reached, os.str());
        break;
      }
      successors.clear();
      m_.jump(m_.context, x_.data(), successors);
      const int count = static_cast<int>(successors.size() / static_cast<std::size_t>(n_));
      if (count == 0) {
        end(TerminationCause::left_C_and_D,
            "x is in D but the jump map returned no successor at t = " + std::to_string(t_));
        break;
      }
      const int chosen = choose_successor(count);
      EventRecord ev;
      ev.t = t_;
      ev.j = j_;
      ev.guard = flow_blocked ? stop_guard_ : -1;
      ev.bracket_lo = flow_blocked ? stop_lo_ : t_;
      ev.bracket_hi = flow_blocked ? stop_hi_ : t_;
      ev.x_before = x_;
      ev.successor = chosen;
      ev.successor_count = count;
      ev.x_after.assign(successors.begin() + chosen * n_, successors.begin() + (chosen + 1) * n_);
      zeno_run = (t_ - last_jump_t <= o_.zeno_flow_time) ? zeno_run + 1 : 1;
      last_jump_t = t_;
      if (!finite_and_bounded(ev.x_after, o_.max_state_magnitude)) {
        r_.events.push_back(std::move(ev));
        end(TerminationCause::state_not_finite,
            "the jump map returned a non-finite state at t = " + std::to_string(t_));
        break;
      }
      x_ = ev.x_after;
      r_.events.push_back(std::move(ev));
      ++j_;
      r_.arc.push_back(t_, j_, x_.data());
      flow_blocked = false;
      visit_flows_ = false;
      stop_guard_ = -1;
      if (!report_progress()) break;
      if (zeno_run >= o_.zeno_jumps) {
        std::ostringstream os;
        os << zeno_run << " consecutive jumps with at most " << o_.zeno_flow_time
           << " flow time between them, at t = " << t_ << " (zeno_jumps)";
        end(TerminationCause::zeno_suspected, os.str());
        break;
      }
      continue;
    }
    if (!in_c || flow_blocked) {
      std::string why = (in_c ? "no flow in C is possible and x is not in D at t = " : "x is in neither C nor D at t = ") +
                        std::to_string(t_) + ", x = " + state_text(m_.component_names, x_);
      if (flow_blocked && stop_guard_ >= 0) why += " (the flow leaves C through " + r_.guard_names[stop_guard_] + ")";
      end(TerminationCause::left_C_and_D, why);
      break;
    }
    if (t_ >= h_.t) {
      end(TerminationCause::t_reached, "reached the end of TSPAN");
      break;
    }
    const SegmentEnd seg = flow_segment();
    add_segment_stats();
    if (seg == SegmentEnd::reached_t) {
      end(TerminationCause::t_reached, "reached the end of TSPAN");
      break;
    }
    if (seg == SegmentEnd::failure) {
      end(TerminationCause::solver_failure, failure_);
      break;
    }
    if (seg == SegmentEnd::not_finite) {
      end(TerminationCause::state_not_finite, failure_);
      break;
    }
    if (seg == SegmentEnd::cancelled) break;
    flow_blocked = true;  // stopped or no_flow: decide at the top
  }
  return std::move(r_);
}

bool Engine::jump_preferred_on_c_and_d() {
  if (plan_ && plan_->branch_on_priority) {
    // explore(): both choices on C ∩ D are solutions of the inclusion.
    const std::size_t n = plan_->counts.size();
    plan_->counts.push_back(2);
    plan_->kinds.push_back(detail::BranchPlan::Kind::priority);
    const int c = n < plan_->choices.size() ? plan_->choices[n] : default_priority_choice();
    plan_->taken.push_back(c);
    return c == 1;  // 1: jump, 0: flow
  }
  switch (o_.priority) {
    case Priority::jump: return true;
    case Priority::flow: return false;
    case Priority::model: return m_.prefers_jump ? m_.prefers_jump(m_.context, current_point_) : true;
    case Priority::random:
      // One draw per visit of C ∩ D: a visit that chose to flow keeps flowing
      // until it leaves D (visit_flows_ is cleared then) or must jump.
      if (visit_flows_) return false;
      if (uniform() < o_.jump_probability) return true;
      visit_flows_ = true;
      return false;
  }
  return true;
}

int Engine::default_priority_choice() {
  // The first branch explore() follows is the one the options' priority
  // would take (so it is simulate()'s solution).
  const detail::BranchPlan* saved = plan_;
  plan_ = nullptr;
  const bool jump = jump_preferred_on_c_and_d();
  plan_ = const_cast<detail::BranchPlan*>(saved);
  return jump ? 1 : 0;
}

int Engine::choose_successor(int count) {
  if (count > 1 && plan_) {
    const std::size_t n = plan_->counts.size();
    plan_->counts.push_back(count);
    plan_->kinds.push_back(detail::BranchPlan::Kind::successor);
    const int c = std::clamp(n < plan_->choices.size() ? plan_->choices[n] : 0, 0, count - 1);
    plan_->taken.push_back(c);
    return c;
  }
  if (count > 1 && o_.jump_selection == JumpSelection::random) {
    return std::min(count - 1, static_cast<int>(uniform() * count));
  }
  return 0;
}

bool Engine::report_progress() {
  if (!o_.progress) return true;
  SimulationProgress p;
  p.t = t_;
  p.j = j_;
  if (std::isfinite(h_.t)) p.t_fraction = (t_ - h_.t0) / (h_.t - h_.t0);
  if (h_.j != std::numeric_limits<long>::max() && h_.j > h_.j0) {
    p.j_fraction = static_cast<double>(j_ - h_.j0) / static_cast<double>(h_.j - h_.j0);
  }
  if (o_.progress(p)) return true;
  std::ostringstream os;
  os << "cancelled by the progress callback at (t, j) = (" << t_ << ", " << j_ << ")";
  end(TerminationCause::cancelled, os.str());
  return false;
}

Engine::SegmentEnd Engine::flow_segment() {
  const double tol = o_.set_tolerance;
  const double t_start = t_;
  // The engine decides on g ≥ threshold, never on a product glo·ghi, so tiny
  // guard values (NUMERICS.md: CVODE 6.4.1's test underflows for them) need
  // no scaling.
  eval_guards(x_.data());
  for (int i = 0; i < ng_; ++i) {
    // Atoms of C inside the tolerance band count as true: the state is on the
    // boundary of C (see the file comment).
    // C atoms inside the band at the start, and the atoms of C's thin sets
    // (equalities such as v = 0, held only up to rounding), hold down to −tol.
    const bool thin = i < nc_ && m_.flow_set.atom_is_thin(i);
    threshold_[i] = (i < nc_ && (thin || (g_[i] < 0.0 && g_[i] >= -tol))) ? -tol : 0.0;
    truth_[i] = atom_truth(i, g_[i]);
  }
  band_.clear();
  for (int i = 0; i < nc_; ++i) {
    if (threshold_[i] < 0.0 && !m_.flow_set.atom_is_thin(i)) band_.push_back(i);
  }
  // The guards are not handed to the integrator's own root finder. The
  // engine compares every atom's truth at each step end (and at the interior
  // samples) and brackets a change on the dense output itself, which is all
  // CVODE's rootfinding does too (it compares g at step ends: a double
  // crossing inside one step escapes both); with it, every crossing was
  // located twice, and the apex atom v ≤ 0 of a bouncing ball (irrelevant
  // there: the ball is in C and not in D) once more by CVODE.
  FlowProblem p;
  p.dim = n_;
  p.guard_count = 0;
  p.rhs_context = m_.context;
  p.rhs = m_.flow;
  integ_.start(p, o_, t_, x_.data(), h_.t);
  std::copy(g_.begin(), g_.end(), g_prev_.begin());

  double prev_t = t_;
  const int k = o_.interior_samples;
  for (;;) {
    StepReport rep = integ_.advance();
    if (rep.kind == StepReport::Kind::failure &&
        (rep.message.find("RHSFUNC") != std::string::npos || rep.message.find("RHS_NOT_FINITE") != std::string::npos)) {
      // The integrators flag a non-finite f(x) (CVODE: the rhs returns a
      // recoverable error until it gives up; Odeint: the wrapper stops): the
      // flow map is not finite there, a state_not_finite, not a solver bug.
      std::ostringstream os;
      os.precision(10);
      os << "the flow map returned a non-finite value near t = " << rep.t << " (" << rep.message << ")";
      failure_ = os.str();
      return SegmentEnd::not_finite;
    }
    if (rep.kind == StepReport::Kind::failure) {
      std::ostringstream os;
      os.precision(10);
      os << rep.message << " at t = " << rep.t;
      const double mag = max_abs(x_);
      os << " (|x| = " << mag << " at the last accepted sample";
      if (mag > 1e6 * (1.0 + max_abs(r_.arc.x(0)))) os << "; the state is growing without bound: finite-time blow-up?";
      os << ")";
      failure_ = os.str();
      return SegmentEnd::failure;
    }
    if (rep.t <= prev_t) {
      // t + h == t in floating point: the step size underflowed, which for a
      // growing state is a finite-time escape.
      std::ostringstream os;
      os.precision(17);
      os << "the step size underflowed (t + h == t) at t = " << rep.t << " with |x| = " << max_abs(std::span<const double>(rep.x, n_))
         << ": finite-time blow-up?";
      failure_ = os.str();
      return SegmentEnd::failure;
    }
    const std::span<const double> xr(rep.x, n_);
    if (!finite_and_bounded(xr, o_.max_state_magnitude)) {
      std::ostringstream os;
      os.precision(10);
      os << "state not finite (|x| > max_state_magnitude = " << o_.max_state_magnitude << ") at t = " << rep.t
         << ": finite-time blow-up";
      failure_ = os.str();
      return SegmentEnd::not_finite;
    }
    if (rep.kind == StepReport::Kind::crossing) ++r_.stats.integrator_roots;
    bool crossing_explained = false;
    // Checkpoints: k interior points of (prev_t, rep.t) on the dense output,
    // then rep.t itself.
    double s_prev = prev_t;
    for (int c = 1; c <= k + 1; ++c) {
      const double s = c <= k ? prev_t + (rep.t - prev_t) * c / (k + 1) : rep.t;
      const double* xs = rep.x;
      if (c <= k) {
        integ_.interpolate(s, xs_.data());
        xs = xs_.data();
      }
      eval_guards(xs);
      struct Change { int guard; double lo, hi; bool lo_moved; };
      std::vector<Change> changes;
      int changed = 0, last_changed = -1;
      for (int i = 0; i < ng_; ++i) {
        new_truth_[i] = atom_truth(i, g_[i]);
        if (new_truth_[i] != truth_[i]) {
          ++changed;
          last_changed = i;
        }
      }
      const bool skip = changed == 1 && relevant_change(last_changed, truth_[last_changed], new_truth_[last_changed]) &&
                        change_cannot_matter(last_changed);
      if (skip) visit_flows_ = false;  // as the skipped test would: x just past the change is not in D
      for (int i = 0; i < ng_ && changed > 0 && !skip; ++i) {
        if (new_truth_[i] != truth_[i] && relevant_change(i, truth_[i], new_truth_[i])) {
          const Bracket b = locate(i, s_prev, s, truth_[i]);
          changes.push_back({i, b.lo, b.hi, b.lo_moved});
        }
      }
      if (!changes.empty()) crossing_explained = true;
      // Earliest first; at equal times an atom of D first, so the event log
      // names the guard that made the jump due.
      std::sort(changes.begin(), changes.end(), [this](const Change& a, const Change& b) {
        return a.hi != b.hi ? a.hi < b.hi : (a.guard >= nc_) > (b.guard >= nc_);
      });
      for (const Change& ch : changes) {
        ++r_.stats.located_events;
        const double* xh = xs;
        if (ch.hi != s) {
          integ_.interpolate(ch.hi, xhi_.data());
          xh = xhi_.data();
        }
        const bool in_d = m_.jump_set.contains(xh, tol);
        const bool in_c0 = in_flow_set(xh);
        if (!in_d) visit_flows_ = false;
        current_point_ = xh;
        const bool jump_due = in_d && (!in_c0 || jump_preferred_on_c_and_d());
        if (!jump_due && in_c0) continue;  // e.g. velocity changes sign in mid-air
        stop_guard_ = ch.guard;
        stop_lo_ = ch.lo;
        stop_hi_ = ch.hi;
        if (!in_c0 && ((ch.lo == t_start && !ch.lo_moved) || same_state(xh, x_.data()))) {
          // The flow leaves C before the state has moved by more than
          // rounding (points where x still rounds to x0 keep g = 0 exactly):
          // no flow is possible from x.
          return SegmentEnd::no_flow;
        }
        if (!in_c0 && !in_d) {
          // The flow leaves C where no jump is possible: the solution ends at
          // the last point inside C (the before-crossing end of the bracket),
          // never stored outside C as if it had flowed there (NUMERICS.md).
          integ_.interpolate(ch.lo, xhi_.data());
          t_ = ch.lo;
          x_.assign(xhi_.begin(), xhi_.end());
        } else {
          t_ = ch.hi;
          x_.assign(xh, xh + n_);
        }
        emit_outputs_before(t_);
        if (t_ > r_.arc.end_time().t) {
          r_.arc.push_back(t_, j_, x_.data());
        } else {  // the bracket's end is the last stored sample: keep it as is
          const auto last = r_.arc.x(r_.arc.size() - 1);
          x_.assign(last.begin(), last.end());
        }
        return SegmentEnd::stopped;
      }
      // new_truth_ and g_ are rewritten in full at the next checkpoint:
      // swapping is the copy.
      truth_.swap(new_truth_);
      // A band-start atom that has reached g ≥ 0 is an ordinary atom from
      // here on: its next crossing is at 0, not at −tol (else a slip that
      // began a hair below v = 0 would end only at v = −tol, outside D₀).
      // Applied after this interval's events, which happened before.
      for (const int i : band_) {
        if (threshold_[i] < 0.0 && g_[i] >= 0.0) threshold_[i] = 0.0;
      }
      g_prev_.swap(g_);
      s_prev = s;
    }
    if (rep.kind == StepReport::Kind::crossing && !crossing_explained) ++r_.stats.ignored_redetections;
    t_ = rep.t;
    x_.assign(rep.x, rep.x + n_);
    emit_outputs_before(t_);
    if (rep.kind == StepReport::Kind::stop_reached || t_ >= h_.t) {
      r_.arc.push_back(t_, j_, x_.data());
      return SegmentEnd::reached_t;
    }
    const bool on_output = next_output_ < o_.output_times.size() && o_.output_times[next_output_] == t_;
    if (on_output) ++next_output_;
    if (o_.store_steps || on_output) r_.arc.push_back(t_, j_, x_.data());
    // A visit of C ∩ D ends when the flow leaves D (checked at step ends: a
    // leave-and-return inside one step is one visit).
    if (visit_flows_ && !m_.jump_set.contains(x_.data(), tol)) visit_flows_ = false;
    if (!report_progress()) {
      if (!o_.store_steps) r_.arc.push_back(t_, j_, x_.data());
      return SegmentEnd::cancelled;
    }
    prev_t = rep.t;
  }
}

Engine::Bracket Engine::locate(int i, double lo, double hi, bool before) {
  // Anderson–Björck (regula falsi that scales the retained end's value by
  // m = 1 − g_new/g_replaced when the same end is retained twice, so both
  // ends converge superlinearly) on the dense output, keeping the invariant
  // truth(lo) == before, truth(hi) == !before. Bisection only when a value is
  // exactly zero or not finite, or when two iterations did not halve the
  // bracket (Illinois with a forced bisection every fourth step spent about
  // 36 dense-output evaluations per event). Returns hi: the after-crossing
  // end (NUMERICS.md).
  const double res = time_resolution(hi, hi - lo);
  auto value_at = [&](double t) {  // relative to the atom's threshold, so 0 is the boundary
    integ_.interpolate(t, xs_.data());
    return guard_value(m_, nc_, i, xs_.data()) - threshold_[i];
  };
  double ghi = value_at(hi);
  double glo = value_at(lo);
  int side = 0;  // which end the last iteration replaced: −1 lo, +1 hi
  bool lo_moved = false;
  // Bracket widths one and two iterations back.
  double width1 = std::numeric_limits<double>::infinity(), width2 = width1;
  for (int it = 0; it < 200 && hi - lo > res; ++it) {
    const double width = hi - lo;
    double t = 0.5 * (lo + hi);
    const bool stalled = width > 0.5 * width2;
    const bool secant_ok = !stalled && std::isfinite(glo) && std::isfinite(ghi) && glo != 0.0 && ghi != 0.0 &&
                           (glo < 0.0) != (ghi < 0.0);
    if (secant_ok) {
      t = hi - ghi * (hi - lo) / (ghi - glo);
      const double margin = 0.5 * res;
      t = std::clamp(t, lo + margin, hi - margin);
    }
    const double gt = value_at(t);
    if ((gt >= 0.0) == before) {
      if (side == -1) {  // lo replaced again: scale the retained g(hi)
        const double m = 1.0 - gt / glo;
        ghi *= m > 0.0 ? m : 0.5;
      }
      lo = t;
      glo = gt;
      lo_moved = true;
      side = -1;
    } else {
      if (side == +1) {
        const double m = 1.0 - gt / ghi;
        glo *= m > 0.0 ? m : 0.5;
      }
      hi = t;
      ghi = gt;
      side = +1;
    }
    width2 = width1;
    width1 = width;
  }
  return {lo, hi, lo_moved};
}

}  // namespace

SimulationResult simulate_erased(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                                 const SimulationOptions& options, FlowIntegrator& integrator) {
  return detail::simulate_planned(model, x0, horizon, options, integrator, nullptr);
}

SimulationResult detail::simulate_planned(const ErasedModel& model, std::span<const double> x0,
                                          const Horizon& horizon, const SimulationOptions& options,
                                          FlowIntegrator& integrator, BranchPlan* plan) {
  options.validate();
  horizon.validate();
  if (static_cast<int>(x0.size()) != model.dim) {
    throw InvalidArgument("x0 has " + std::to_string(x0.size()) + " components but the model has dimension " +
                          std::to_string(model.dim));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw InvalidArgument("x0 component " + model.component_names[i] + " = " + std::to_string(x0[i]) +
                            " is not finite");
    }
  }
  if (model.check_initial) model.check_initial(model.context, x0.data());
  Engine engine(model, horizon, options, integrator, plan);
  return engine.run(x0);
}

}  // namespace hybrid
