// One flow segment: from (t_, x_) step by step until TSPAN ends, a located
// change of an atom's truth makes a jump due or leaves C, the integrator
// fails, or the progress callback cancels. Each accepted step is checked at
// k interior points of its dense output and at its end (the checkpoints);
// between two checkpoints the engine assumes at most one change per atom.
#include <sstream>

#include "engine.hpp"

namespace hybrid::engine {

Engine::SegmentEnd Engine::flow_segment() {
  t_segment_start_ = t_;
  guards_.start_segment(set_point(x_.data(), t_), o_.set_tolerance.value_or(1e-9));
  // The guards are not handed to the integrator's own root finder. The
  // engine compares every atom's truth at each step end (and at the interior
  // samples) and brackets a change on the dense output itself, which is all
  // CVODE's rootfinding does too (it compares g at step ends: a double
  // crossing inside one step escapes both); with it, every crossing was
  // located twice, and the apex atom v ≤ 0 of a bouncing ball (irrelevant
  // there: the ball is in C and not in D) once more by CVODE.
  FlowProblem p;
  p.dim = n_;
  p.j = j_;
  p.rhs_context = m_.context;
  p.rhs = m_.flow;
  integ_.start(p, o_, t_, x_.data(), h_.t);

  double prev_t = t_;
  for (;;) {
    const StepReport rep = integ_.advance();
    SegmentEnd why = SegmentEnd::stopped;
    if (step_failed(rep, prev_t, why) || scan_step(rep, prev_t, why) || finish_step(rep, why)) return why;
    prev_t = rep.t;
  }
}

// The step is unusable: the integrator failed (by its failure kind: a
// non-finite f(x) is the flow map's fault, a state_not_finite), its step
// size underflowed, or the state escaped. The message is built only then
// (no stream per step).
bool Engine::step_failed(const StepReport& rep, double prev_t, SegmentEnd& why) {
  const std::span<const double> xr(rep.x, n_);
  if (rep.kind != StepReport::Kind::failure && rep.t > prev_t && finite_and_bounded(xr, o_.max_state_magnitude)) {
    return false;
  }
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
bool Engine::scan_step(const StepReport& rep, double prev_t, SegmentEnd& why) {
  const int k = o_.interior_samples;
  double s_prev = prev_t;
  for (int c = 1; c <= k + 1; ++c) {
    const double s = c <= k ? prev_t + (rep.t - prev_t) * c / (k + 1) : rep.t;
    const double* xs = rep.x;
    if (c <= k) {
      integ_.interpolate(s, xs_.data());
      xs = xs_.data();
    }
    changes_.clear();
    if (guards_.observe(set_point(xs, s)) > 0) collect_changes(s_prev, s);
    for (const Change& ch : changes_) {
      if (stop_at(ch, xs, s, why)) return true;
    }
    guards_.accept();
    s_prev = s;
  }
  return false;
}

// The relevant changes of the interval (s_prev, s], located, earliest first.
void Engine::collect_changes(double s_prev, double s) {
  int changed = 0, last_changed = -1;
  for (int i = 0; i < guards_.size(); ++i) {
    if (guards_.changed(i)) {
      ++changed;
      last_changed = i;
    }
  }
  if (changed == 1 && guards_.relevant_change(last_changed) &&
      guards_.change_cannot_matter(last_changed, o_.set_tolerance.value_or(1e-9))) {
    visit_flows_ = false;  // as the skipped test would: x just past the change is not in D
    return;
  }
  for (int i = 0; i < guards_.size(); ++i) {
    if (guards_.changed(i) && guards_.relevant_change(i)) {
      const Bracket b = locate(i, s_prev, s, guards_.truth(i));
      changes_.push_back({i, b.lo, b.hi, b.lo_moved});
    }
  }
  // At equal times an atom of D first, so the event log names the guard that
  // made the jump due.
  std::sort(changes_.begin(), changes_.end(), [this](const Change& a, const Change& b) {
    return a.hi != b.hi ? a.hi < b.hi : !guards_.is_flow_atom(a.guard) > !guards_.is_flow_atom(b.guard);
  });
}

// Membership just past a located change (xs: the state at the checkpoint s).
// True when the segment ends there: a jump is due, x has left C, or no flow
// is possible at all; false when the flow goes on (e.g. the velocity changes
// sign in mid-air).
bool Engine::stop_at(const Change& ch, const double* xs, double s, SegmentEnd& why) {
  const double tol = o_.set_tolerance.value_or(1e-9);
  ++r_.stats.located_events;
  // At an interior checkpoint xs is xs_, which locate() has overwritten with
  // its last dense-output point (kept as it is: the numbers depend on it).
  const double* xh = xs;
  if (ch.hi != s) {
    integ_.interpolate(ch.hi, xhi_.data());
    xh = xhi_.data();
  }
  const bool in_d = m_.jump_set.contains(set_point(xh, ch.hi), tol);
  const bool in_c = guards_.flow_set_holds(set_point(xh, ch.hi));
  if (!in_d) visit_flows_ = false;
  current_point_ = xh;
  const bool jump_due = in_d && (!in_c || jump_preferred_on_c_and_d());
  if (!jump_due && in_c) return false;
  stop_guard_ = ch.guard;
  stop_lo_ = ch.lo;
  stop_hi_ = ch.hi;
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
bool Engine::finish_step(const StepReport& rep, SegmentEnd& why) {
  t_ = rep.t;
  x_.assign(rep.x, rep.x + n_);
  emit_outputs_before(t_);
  if (rep.kind == StepReport::Kind::stop_reached || t_ >= h_.t) {
    r_.arc.push_back(t_, j_, x_.data());
    why = SegmentEnd::reached_t;
    return true;
  }
  const bool on_output = next_output_ < o_.output_times.size() && o_.output_times[next_output_] == t_;
  if (on_output) ++next_output_;
  if (o_.store_steps || on_output) r_.arc.push_back(t_, j_, x_.data());
  // A visit of C ∩ D ends when the flow leaves D (checked at step ends: a
  // leave-and-return inside one step is one visit).
  if (visit_flows_ && !m_.jump_set.contains(set_point(x_.data(), t_), o_.set_tolerance.value_or(1e-9))) {
    visit_flows_ = false;
  }
  if (!report_progress()) {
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
    integ_.interpolate(t, xs_.data());
    return guards_.atom_value(i, set_point(xs_.data(), t)) - guards_.threshold(i);
  };
  return locate_change(value_at, lo, hi, before);
}

void Engine::emit_outputs_before(double t) {
  const auto& times = o_.output_times;
  while (next_output_ < times.size() && times[next_output_] < t) {
    const double s = times[next_output_++];
    if (s <= r_.arc.end_time().t) continue;
    integ_.interpolate(s, xs_.data());
    r_.arc.push_back(s, j_, xs_.data());
  }
}

}  // namespace hybrid::engine
