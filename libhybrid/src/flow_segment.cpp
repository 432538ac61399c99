// One flow segment: from (t_, x_) step by step until TSPAN ends, a located
// change of an atom's truth makes a jump due or leaves C, the integrator
// fails, or the progress callback cancels.
//
// Checkpoints: every accepted step's end, the roots a back end that
// locates events reports inside it (CVODE's rootfinding on the atoms, with
// directions: C's atoms falling, D's rising), and k interior points of the
// dense output (interior_samples). At each checkpoint the engine compares
// every atom's truth with the last checkpoint's:
//  - a change the back end reported there is already located (its bracket
//    is the back end's time resolution);
//  - a change it did not report (a function exactly zero at the start,
//    which CVODE marks inactive; every change with Odeint) is bracketed on
//    the dense output (engine/event_locator.hpp);
//  - an atom whose truth did not change may still have entered and left
//    its set in between (a grazing contact, an apex just inside D, two
//    crossings): when its rate at the two checkpoints says it turned back
//    towards the boundary and away (an interior extremum), the extremum is
//    located on the dense output and, if it lies across the boundary, the
//    first crossing before it is a change like the others.
//
// [[gnu::hot]] marks the functions every step runs through (here, in
// guard_bank.cpp and in cvode_integrator.cpp): GCC places them together in
// .text.hot, so a step touches fewer instruction-cache lines beside CVODE's
// own code (1–2 % in time on the raw-CVODE benchmarks, bench/README.md);
// [[gnu::cold]] moves the bookkeeping of failures and events out of the way
// (not the locators, whose loops run per event).
#include <sstream>

#include "engine.hpp"

namespace hybrid::engine {

[[gnu::hot]] Engine::SegmentEnd Engine::flow_segment() {
  t_segment_start_ = t_;
  guards_.start_segment(set_point(x_.data(), t_));  // with the tolerances measured at x_ (hybrid_loop.cpp)
  FlowProblem p;
  p.dim = n_;
  p.j = j_;
  p.rhs_context = m_.context;
  p.rhs = m_.flow;
  guards_.select_watched(moving_components());  // the atoms find_grazing checks
  if (integ_.locates_events()) {
    p.event_count = guards_.root_count();
    // Sets of x alone read the integrator's state as it is: the bank is
    // the root function itself (no extended point to build per call).
    p.event_context = m_.sets_read_hybrid_time ? static_cast<const void*>(this) : &guards_;
    p.events = m_.sets_read_hybrid_time ? &Engine::event_values : &GuardBank::event_values;
    p.event_directions = guards_.event_directions();
  }
  integ_.start(p, o_, t_, x_.data(), h_.t);
  have_start_rates_ = false;

  double prev_t = t_;
  for (;;) {
    const StepReport rep = integ_.advance();
    SegmentEnd why = SegmentEnd::stopped;
    if (rep.kind == StepReport::Kind::root) {
      // A root at or before the last checkpoint carries nothing new: the
      // truths there are known (a change is then seen at the step's end).
      if (rep.t <= prev_t) continue;
      step_width_ = rep.t - rep.step_begin;
      if (checkpoint(prev_t, rep.t, rep.x, rep.roots, why)) return why;
      prev_t = rep.t;
      continue;
    }
    if ((!step_usable(rep, prev_t) && step_failed(rep, prev_t, why)) || scan_step(rep, prev_t, why) ||
        finish_step(rep, why)) {
      return why;
    }
    prev_t = rep.t;
  }
}

// Which components of the point (x, and t, j for sets that read them) the
// flow moves, for the choice of root functions: ẋ_c ≠ 0 at the start or at
// any of up to n short Euler probes along the flow from it, x_{k+1} = x_k +
// τ f(x_k). One probe sees a component whose rate is zero only at the start
// (a ball's height at its apex: ḣ = v = 0, v̇ = −g); k probes see a chain of
// k integrators started at rest. A component none of them moves (a mode q
// with q̇ ≡ 0, the jump counter j) keeps its value for the segment, unless
// its rate depends on the state in a way no probe meets: then its atoms are
// found at step ends and bracketed (guard_bank.hpp), not lost.
const char* Engine::moving_components() {
  const int n = n_;
  const int np = m_.sets_read_hybrid_time ? n + 2 : n;
  moving_.assign(np, 0);
  if (m_.sets_read_hybrid_time) moving_[n] = 1;  // t (j stays)
  std::copy(x_.begin(), x_.end(), probe_x_.begin());
  int still = n;
  for (int k = 0; k < n && still > 0; ++k) {
    m_.flow(m_.context, t_, j_, probe_x_.data(), xdot_.data());
    double xs = 0.0, fs = 0.0;
    for (int c = 0; c < n; ++c) {
      const bool moves = xdot_[c] != 0.0;  // (NaN counts as moving)
      if (moves && !moving_[c]) {
        moving_[c] = 1;
        --still;
      }
      xs = std::max(xs, std::abs(probe_x_[c]));
      fs = std::max(fs, std::abs(xdot_[c]));
    }
    if (!(fs > 0.0) || !std::isfinite(fs)) break;  // an equilibrium (or NaN: moving already)
    const double tau = 1e-3 * (1.0 + xs) / fs;     // a probe that changes x in its leading digits
    for (int c = 0; c < n; ++c) probe_x_[c] += tau * xdot_[c];
  }
  return moving_.data();
}

// The step is unusable: the integrator failed (by its failure kind: a
// non-finite f(x) is the flow map's fault, a state_not_finite), its step
// size underflowed, or the state escaped. The message is built only then
// (no stream per step).
[[gnu::cold]] bool Engine::step_failed(const StepReport& rep, double prev_t, SegmentEnd& why) {
  const std::span<const double> xr(rep.x, n_);
  if (step_usable(rep, prev_t)) return false;
  std::ostringstream os;
  os.precision(10);
  if (rep.kind == StepReport::Kind::failure && rep.failure == FlowFailure::nonfinite_rhs) {
    // CVODE: the rhs returns a recoverable error until it gives up; Odeint:
    // the wrapper stops the step.
    os << "the flow map returned a non-finite value near t = " << rep.t << " (" << rep.message << ")";
    why = SegmentEnd::not_finite;
  } else if (rep.kind == StepReport::Kind::failure) {
    os << rep.message << " at t = " << rep.t;
    const double mag = max_abs(x_);
    os << " (|x| = " << mag << " at the last accepted sample";
    if (mag > 1e6 * (1.0 + max_abs(r_.arc.x(0)))) os << "; the state is growing without bound: finite-time blow-up?";
    os << ")";
    why = SegmentEnd::failure;
  } else if (rep.t <= prev_t) {
    // t + h == t in floating point: the step size underflowed, which for a
    // growing state is a finite-time escape.
    os.precision(17);
    os << "the step size underflowed (t + h == t) at t = " << rep.t << " with |x| = " << max_abs(xr)
       << ": finite-time blow-up?";
    why = SegmentEnd::failure;
  } else {
    os << "state not finite (|x| > max_state_magnitude = " << o_.max_state_magnitude << ") at t = " << rep.t
       << ": finite-time blow-up";
    why = SegmentEnd::not_finite;
  }
  failure_ = os.str();
  return true;
}

// The checkpoints of the step (prev_t, rep.t]: k interior points on the dense
// output, then rep.t itself. True when a located change ends the segment.
[[gnu::hot]] bool Engine::scan_step(const StepReport& rep, double prev_t, SegmentEnd& why) {
  step_width_ = rep.t - rep.step_begin;
  const int k = o_.interior_samples;
  double s_prev = prev_t;
  for (int c = 1; c <= k + 1; ++c) {
    const double s = c <= k ? prev_t + (rep.t - prev_t) * c / (k + 1) : rep.t;
    const double* xs = rep.x;
    if (c <= k) {
      integ_.interpolate(s, xs_.data());  // not xc_: locate() overwrites that
      xs = xs_.data();
    }
    if (checkpoint(s_prev, s, xs, nullptr, why)) return true;
    s_prev = s;
  }
  return false;
}

// One checkpoint s at state xs after s_prev; `roots` (null: none) are the
// back end's root flags at s. True when a change ends the segment.
[[gnu::hot]] bool Engine::checkpoint(double s_prev, double s, const double* xs, const int* roots, SegmentEnd& why) {
  if (!have_start_rates_) {  // the segment's start: its first step's dense output covers it
    integ_.interpolate_derivative(s_prev, xdot_.data());
    guards_.start_rates(set_point(x_.data(), s_prev), set_rate(xdot_.data()));
    have_start_rates_ = true;
  }
  integ_.interpolate_derivative(s, xdot_.data());
  const double* point = set_point(xs, s);  // one copy for both (rates() does not touch it)
  guards_.checkpoint_rates(point, set_rate(xdot_.data()));
  changes_.clear();
  if (guards_.observe(point) > 0) collect_changes(s_prev, s, point, roots);
  checkpoint_width_ = s - s_prev;
  find_grazing(s_prev, s);
  if (!changes_.empty() && stop_at_changes(xs, s, why)) return true;
  guards_.accept();
  return false;
}

// The checkpoint's located changes in time order; true when one ends the
// segment. Out of line: most checkpoints have none.
[[gnu::cold]] bool Engine::stop_at_changes(const double* xs, double s, SegmentEnd& why) {
  if (changes_.size() > 1) {
    // At equal times an atom of D first, so the event log names the guard
    // that made the jump due.
    std::sort(changes_.begin(), changes_.end(), [this](const Change& a, const Change& b) {
      return a.hi != b.hi ? a.hi < b.hi : !guards_.is_flow_atom(a.guard) > !guards_.is_flow_atom(b.guard);
    });
  }
  for (const Change& ch : changes_) {
    if (stop_at(ch, xs, s, why)) return true;
  }
  return false;
}

// The relevant changes of the interval (s_prev, s], located.
[[gnu::cold]] void Engine::collect_changes(double s_prev, double s, const double* point, const int* roots) {
  int changed = 0, last_changed = -1;
  for (int i = 0; i < guards_.size(); ++i) {
    if (guards_.changed(i)) {
      ++changed;
      last_changed = i;
    }
  }
  if (changed == 1 && guards_.relevant_change(last_changed) && change_cannot_matter(last_changed, s)) {
    visit_flows_ = false;  // as the skipped test would: x just past the change is not in D
    return;
  }
  const double res = time_resolution(s, step_width_);
  for (int i = 0; i < guards_.size(); ++i) {
    if (!guards_.changed(i) || !guards_.relevant_change(i)) continue;
    // Located by the back end when its set's root was reported and the atom
    // is at its boundary there (within the location's reach, res · |ġ|, and
    // rounding): s is then the after-crossing end of its bracket. An atom
    // that changed earlier in the interval, away from the root, is
    // bracketed like any other.
    const double reach = kRateSafety * res * std::abs(guards_.rate(i)) + guards_.rounding_tolerance(i, point);
    if (roots && guards_.root_reported(roots, i) && std::abs(guards_.value(i) - guards_.threshold(i)) <= reach) {
      const double lo = std::max(s_prev, s - res);
      changes_.push_back({i, lo, s, lo > s_prev});
    } else {
      const Bracket b = locate(i, s_prev, s, guards_.truth(i));
      changes_.push_back({i, b.lo, b.hi, b.lo_moved});
      ++r_.stats.bracketed_events;
    }
  }
}

// The D atoms relaxed by their tolerances at the two checkpoints, for the
// guard bank's "cannot matter" test (it predicts stop_at's membership test
// just past the change, which uses the tolerance there).
[[gnu::cold]] bool Engine::change_cannot_matter(int i, double s) {
  const double res = time_resolution(s, step_width_);
  for (int k = guards_.flow_atoms(); k < guards_.size(); ++k) {
    if (o_.set_tolerance) {
      relax_[k] = *o_.set_tolerance;
      continue;
    }
    const double drift = std::abs(guards_.value(k) - guards_.previous_value(k));
    const double rate = std::max(std::abs(guards_.previous_rate(k)), std::abs(guards_.rate(k)));
    relax_[k] = kRoundingRelative * (std::abs(guards_.value(k)) + drift) + kRateSafety * res * rate;
  }
  return guards_.change_cannot_matter(i, relax_);
}

// Atoms whose truth did not change between the checkpoints but whose rate
// turned from towards the boundary to away from it (C's atom falling then
// rising, D's rising then falling): the extremum in between is located on
// the rate (a root of ġ on the dense output) and, when it lies across the
// boundary, the first crossing before it is bracketed.
[[gnu::hot]] void Engine::find_grazing(double s_prev, double s) {
  // One atom per watched bound: its copies (the same bound, threshold and
  // direction) graze together; atoms of components the flow does not move
  // keep their values (guard_bank.hpp, select_watched).
  for (int k = 0; k < guards_.watched_count(); ++k) {
    const int i = guards_.watched_atom(k);
    if (guards_.changed(i)) continue;
    const bool flow_atom = guards_.is_flow_atom(i);
    const bool watched = flow_atom ? guards_.truth(i) : !guards_.truth(i);
    if (!watched) continue;
    // u = ±(g − threshold), oriented so that u crossing 0 upwards is the
    // change that matters (D's atom turning true, C's turning false).
    const double sign = flow_atom ? -1.0 : 1.0;
    const double towards = sign * guards_.previous_rate(i), away = -sign * guards_.rate(i);
    double t_ext;
    if (towards > 0.0 && away > 0.0) {
      if (!monotone_rate_may_cross(i, sign)) continue;
      auto rate_at = [&](double t) {
        integ_.interpolate(t, xc_.data());
        integ_.interpolate_derivative(t, xdot_pt_.data());
        return sign * guards_.rate(i, set_point(xc_.data(), t), set_rate(xdot_pt_.data()));
      };
      t_ext = locate_change(rate_at, s_prev, s, true).hi;
    } else {
      if (!hermite_may_peak(i, sign)) continue;
      t_ext = hermite_peak(i, s_prev, s, sign);
      if (!(t_ext > s_prev && t_ext < s)) continue;
    }
    integ_.interpolate(t_ext, xc_.data());
    const double r_ext =
        guards_.atom_value(i, set_point(xc_.data(), t_ext)) - guards_.threshold(i);  // g − threshold: ≥ 0 is true
    // Across the boundary: C's atom false there, D's true.
    if ((r_ext >= 0.0) == flow_atom) continue;
    const Bracket b = locate(i, s_prev, t_ext, guards_.truth(i));
    for (int a = 0; a < guards_.size(); ++a) {
      if (guards_.watch_of(a) == k) changes_.push_back({a, b.lo, b.hi, b.lo_moved});
    }
    ++r_.stats.bracketed_events;
    ++r_.stats.grazing_events;
  }
}

// Two extrema of u = sign (g − threshold) between the checkpoints leave its
// rate with one sign at both: the cubic Hermite interpolant of u from the
// values and rates there (event_locator.hpp) says where a maximum across
// the boundary can be. The time to probe, or NaN.
double Engine::hermite_peak(int i, double s_prev, double s, double sign) const {
  const double w = s - s_prev;
  const double sigma = hermite_maximum(sign * (guards_.previous_value(i) - guards_.threshold(i)),
                                       sign * (guards_.value(i) - guards_.threshold(i)),
                                       sign * guards_.previous_rate(i) * w, sign * guards_.rate(i) * w);
  return s_prev + sigma * w;  // NaN stays NaN
}

// Membership just past a located change (xs: the state at the checkpoint s).
// True when the segment ends there: a jump is due, x has left C, or no flow
// is possible at all; false when the flow goes on (e.g. the velocity changes
// sign in mid-air).
[[gnu::cold]] bool Engine::stop_at(const Change& ch, const double* xs, double s, SegmentEnd& why) {
  ++r_.stats.located_events;
  const double* xh = xs;
  if (ch.hi != s) {
    integ_.interpolate(ch.hi, xhi_.data());
    xh = xhi_.data();
  }
  // D with every atom's tolerance at xh (its rate from the dense output);
  // C by the segment's truths (its thresholds), as the change was found.
  const double res = time_resolution(ch.hi, step_width_);
  guards_.measure(
      set_point(xh, ch.hi), res,
      [&] {
        integ_.interpolate_derivative(ch.hi, xdot_pt_.data());
        return set_rate(xdot_pt_.data());
      },
      [] { return static_cast<const std::vector<double>*>(nullptr); });
  const bool in_d = guards_.point_in_jump_set();
  const bool in_c = guards_.flow_set_holds(set_point(xh, ch.hi));
  if (!in_d) visit_flows_ = false;
  current_point_ = xh;
  const bool jump_due = in_d && (!in_c || jump_preferred_on_c_and_d());
  if (!jump_due && in_c) return false;
  stop_guard_ = ch.guard;
  stop_lo_ = ch.lo;
  stop_hi_ = ch.hi;
  point_res_ = res;
  if (!in_c && ((ch.lo == t_segment_start_ && !ch.lo_moved) || same_state(xh, x_.data()))) {
    // The flow leaves C before the state has moved by more than rounding
    // (points where x still rounds to x0 keep g = 0 exactly): no flow is
    // possible from x.
    why = SegmentEnd::no_flow;
    return true;
  }
  if (!in_c && !in_d) {
    // The flow leaves C where no jump is possible: the solution ends at the
    // last point inside C (the before-crossing end of the bracket), never
    // stored outside C as if it had flowed there (docs/numerics.md).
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
  why = SegmentEnd::stopped;
  return true;
}

// The step is accepted: store it, and end the segment at TSPAN's end or on
// cancellation.
[[gnu::hot]] bool Engine::finish_step(const StepReport& rep, SegmentEnd& why) {
  t_ = rep.t;
  x_.assign(rep.x, rep.x + n_);
  if (outputs_listed_) emit_outputs_before(t_);
  if (rep.kind == StepReport::Kind::stop_reached || t_ >= h_.t) {
    r_.arc.push_back(t_, j_, x_.data());
    why = SegmentEnd::reached_t;
    return true;
  }
  const bool on_output = outputs_listed_ && output_due_at(t_);
  if (o_.store_steps || on_output) r_.arc.push_back(t_, j_, x_.data());
  // A visit of C ∩ D ends when the flow leaves D (checked at step ends: a
  // leave-and-return inside one step is one visit).
  if (visit_flows_) {
    guards_.measure(
        set_point(x_.data(), t_), time_resolution(t_, step_width_), [&] { return set_rate(xdot_.data()); },
        [] { return static_cast<const std::vector<double>*>(nullptr); });
    if (!guards_.point_in_jump_set()) visit_flows_ = false;
  }
  if (o_.progress && !report_progress()) {
    if (!o_.store_steps) r_.arc.push_back(t_, j_, x_.data());
    why = SegmentEnd::cancelled;
    return true;
  }
  return false;
}

// Guard i's change of truth on [lo, hi], on the dense output, measured from
// the atom's threshold (so 0 is the boundary).
Bracket Engine::locate(int i, double lo, double hi, bool before) {
  auto value_at = [&](double t) {
    integ_.interpolate(t, xc_.data());
    return guards_.atom_value(i, set_point(xc_.data(), t)) - guards_.threshold(i);
  };
  return locate_change(value_at, lo, hi, before);
}

}  // namespace hybrid::engine
