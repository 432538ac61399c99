// The hybrid loop (simulate_with.hpp states it): at every point decide
// between a jump and a flow, and end the solution with its termination cause.
#include <optional>
#include <sstream>

#include "engine.hpp"
#include "hybrid/model_error.hpp"

namespace hybrid {

namespace engine {

namespace {

// The limit of the jump times t_k, extrapolated from the last three jumps
// with positive flow time between them: for gaps shrinking geometrically
// (Δ_k = r Δ_{k−1}, r < 1, a Zeno solution such as the bouncing ball's)
// t_∞ = t_k + Δ_k r / (1 − r) (Aitken's Δ²). When the last jumps are at one
// instant, that instant; NaN when the gaps do not shrink.
double zeno_time_estimate(const std::vector<EventRecord>& events) {
  if (events.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double last = events.back().t;
  if (events.size() >= 2 && events[events.size() - 2].t == last) return last;
  double t[3];
  int found = 0;
  for (std::size_t k = events.size(); k-- > 0 && found < 3;) {
    if (found == 0 || events[k].t < t[found - 1]) t[found++] = events[k].t;
  }
  if (found < 3) return std::numeric_limits<double>::quiet_NaN();
  const double gap = t[0] - t[1], previous_gap = t[1] - t[2];
  const double ratio = gap / previous_gap;
  if (!(ratio > 0.0 && ratio < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return t[0] + gap * ratio / (1.0 - ratio);
}

// The last kGaps gaps between jump times shrink, each by a ratio in (0, 1):
// the jumps accumulate like a Zeno solution's.
constexpr int kGaps = 6;
bool jumps_accumulate(const std::vector<EventRecord>& events) {
  if (events.size() < static_cast<std::size_t>(kGaps + 1)) return false;
  double later_gap = std::numeric_limits<double>::infinity();
  for (std::size_t k = events.size() - 1; k + kGaps >= events.size(); --k) {
    const double gap = events[k].t - events[k - 1].t;
    if (!(gap > 0.0 && gap < std::numeric_limits<double>::infinity())) return false;
    if (later_gap != std::numeric_limits<double>::infinity() && !(later_gap < gap)) return false;
    later_gap = gap;
  }
  return true;
}

std::string state_text(const std::vector<std::string>& names, std::span<const double> x) {
  std::ostringstream os;
  os.precision(17);
  os << "(";
  for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << names[i] << " = " << x[i];
  os << ")";
  return os.str();
}

}  // namespace

Engine::Engine(const ErasedModel& m, const Horizon& h, const SimulationOptions& o, FlowIntegrator& integ,
               detail::BranchPlan* plan)
    : m_(m),
      h_(h),
      o_(o),
      integ_(integ),
      n_(m.dim),
      plan_(plan),
      rng_(o.seed),
      guards_(m.flow_set, m.jump_set, m.dim + (m.sets_read_hybrid_time ? 2 : 0), o.set_tolerance) {
  for (auto* v : {&xs_, &xhi_, &xc_, &xdot_, &xdot_pt_, &pre_jump_x_, &probe_x_}) v->resize(n_);
  for (auto* v : {&point_, &pre_jump_point_, &root_point_, &rate_point_}) v->resize(n_ + 2);
  for (auto* v : {&rates_pt_, &relax_, &pre_jump_rates_}) v->resize(guards_.size());
  outputs_listed_ = !o.output_times.empty() || o.output_step > 0.0;
}

void Engine::measure_current_point() {
  guards_.measure(
      set_point(x_.data(), t_), point_res_,
      [&] {
        m_.flow(m_.context, t_, j_, x_.data(), xdot_pt_.data());
        return set_rate(xdot_pt_.data());
      },
      [&]() -> const std::vector<double>* {
        if (!after_jump_) return nullptr;
        m_.flow(m_.context, t_, j_ - 1, pre_jump_x_.data(), xdot_.data());  // before the jump: j − 1
        guards_.rates(set_point(pre_jump_x_.data(), t_, pre_jump_point_, j_ - 1), set_rate(xdot_.data()),
                      pre_jump_rates_);
        return &pre_jump_rates_;
      });
}

SimulationResult Engine::run(std::span<const double> x0) {
  r_.arc = HybridArc(n_, m_.component_names);
  r_.arc.set_recording(o_.recording, o_.recording_watch);
  r_.guard_names = guards_.names(m_.component_names);
  t_ = h_.t0;
  j_ = h_.j0;
  x_.assign(x0.begin(), x0.end());
  r_.arc.push_back(t_, j_, x_.data());
  if (o_.after_last_jump == AfterLastJump::stop && j_ >= h_.j) {
    // HyEQ's rule with j0 = J: no jump is allowed, and nothing follows one.
    end(TerminationCause::j_reached,
        "j = " + std::to_string(j_) + " is the end of JSPAN: the solution is x0 alone (after_last_jump = stop)");
    return std::move(r_);
  }

  point_res_ = 0.0;  // x0 was given, not located: only rounding tolerances
  after_jump_ = false;
  // Faults contained (model_error.hpp): whatever user code throws, from
  // here or through the integrator, ends this solution only, with the
  // samples stored so far. Zero-cost: the try block costs nothing per step.
  try {
    decide_and_advance();
  } catch (...) {
    end_by_model_error();
  }
  return std::move(r_);
}

// The user code threw: model_error with its message. A flow segment that
// was running still counts in the statistics (its steps were taken).
void Engine::end_by_model_error() {
  end(TerminationCause::model_error, current_exception_message());
  if (segment_open_) add_segment_stats();
  segment_open_ = false;
}

// The loop of simulate_with.hpp from the current point until the solution
// ends (r_.cause says why).
void Engine::decide_and_advance() {
  bool flow_blocked = false;  // the last segment stopped: flow from here is not possible or not wanted
  long zeno_run = 0;
  double last_jump_t = -std::numeric_limits<double>::infinity();
  for (;;) {
    if (!finite_and_bounded(x_, o_.max_state_magnitude)) {
      end(TerminationCause::state_not_finite, "state not finite at t = " + std::to_string(t_));
      break;
    }
    measure_current_point();
    const bool in_c = guards_.point_in_flow_set();
    const bool in_d = guards_.point_in_jump_set();
    if (!in_d) visit_flows_ = false;
    current_point_ = x_.data();
    if (in_d && (!in_c || flow_blocked || jump_preferred_on_c_and_d())) {
      if (!jump_from_here(flow_blocked, zeno_run, last_jump_t)) break;
      flow_blocked = false;
      continue;
    }
    if (!in_c || flow_blocked) {
      if (!ended_in_accumulation()) end_without_flow(in_c, flow_blocked);
      break;
    }
    if (t_ >= h_.t) {
      end(TerminationCause::t_reached, "reached the end of TSPAN");
      break;
    }
    segment_open_ = true;
    const SegmentEnd seg = flow_segment();
    segment_open_ = false;
    add_segment_stats();
    if (ended_by(seg)) break;
    flow_blocked = true;  // stopped or no_flow: decide at the top
    after_jump_ = false;  // x_ is the located point (stop_at set point_res_)
  }
}

// x_ ∈ D and a jump is due: x_ ← G(x_), j_ ← j_ + 1, logged. False when the
// solution ends here (JSPAN, no successor, a non-finite successor, Zeno,
// cancelled).
bool Engine::jump_from_here(bool flow_blocked, long& zeno_run, double& last_jump_t) {
  if (j_ >= h_.j) {
    std::ostringstream os;
    os << "a jump was due at t = " << t_ << " but j = " << j_ << " is the end of JSPAN";
    end(TerminationCause::j_reached, os.str());
    return false;
  }
  successors_.clear();
  m_.jump(m_.context, t_, j_, x_.data(), successors_);
  const int count = static_cast<int>(successors_.size() / static_cast<std::size_t>(n_));
  if (count == 0) {
    end(TerminationCause::left_C_and_D,
        "x is in D but the jump map returned no successor at t = " + std::to_string(t_));
    return false;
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
  ev.x_after.assign(successors_.begin() + chosen * n_, successors_.begin() + (chosen + 1) * n_);
  // Zeno suspicion counts consecutive jumps with at most zeno_flow_time between them.
  zeno_run = (t_ - last_jump_t <= o_.zeno_flow_time) ? zeno_run + 1 : 1;
  last_jump_t = t_;
  if (!finite_and_bounded(ev.x_after, o_.max_state_magnitude)) {
    r_.events.push_back(std::move(ev));
    end(TerminationCause::state_not_finite, "the jump map returned a non-finite state at t = " + std::to_string(t_));
    return false;
  }
  // The next point's tolerances: the event's time resolution (0 for a jump
  // from a segment's start, which no location made) and the state before.
  if (!flow_blocked) point_res_ = 0.0;
  pre_jump_x_ = x_;
  after_jump_ = point_res_ > 0.0;
  x_ = ev.x_after;
  r_.events.push_back(std::move(ev));
  ++j_;
  r_.arc.push_back(t_, j_, x_.data());
  visit_flows_ = false;
  stop_guard_ = -1;
  if (!report_progress()) return false;
  if (zeno_run >= o_.zeno_jumps) {
    r_.zeno_time_estimate = zeno_time_estimate(r_.events);
    std::ostringstream os;
    os.precision(10);
    os << zeno_run << " consecutive jumps with at most " << o_.zeno_flow_time
       << " flow time between them, at t = " << t_
       << " (zeno_jumps); the jump times converge to t = " << r_.zeno_time_estimate;
    end(TerminationCause::zeno_suspected, os.str());
    return false;
  }
  if (o_.after_last_jump == AfterLastJump::stop && j_ >= h_.j) {
    // HyEQ's rule: the solution ends right after jump J (no flow after it).
    std::ostringstream os;
    os << "j = " << j_ << " is the end of JSPAN: the solution stops right after that jump, at t = " << t_
       << " (after_last_jump = stop)";
    end(TerminationCause::j_reached, os.str());
    return false;
  }
  return true;
}

// No flow is possible right after jumps whose times accumulate: a Zeno
// solution whose flights have shrunk below what the integrator resolves (a
// ball's apex below atol: its height is then rounding noise, which leaves
// C). That is the Zeno limit reached numerically, not a state outside C and
// D: zeno_suspected, with the extrapolated limit.
bool Engine::ended_in_accumulation() {
  if (r_.events.empty() || !jumps_accumulate(r_.events)) return false;
  const std::size_t n = r_.events.size();
  const double last_gap = r_.events[n - 1].t - r_.events[n - 2].t;
  if (!(t_ - r_.events.back().t <= last_gap)) return false;
  r_.zeno_time_estimate = zeno_time_estimate(r_.events);
  std::ostringstream os;
  os.precision(10);
  os << "no flow is possible at t = " << t_ << " after " << n << " jumps whose times accumulate (the last " << kGaps
     << " gaps shrink, the last " << last_gap << "): the flow between jumps is below the integrator's resolution; "
     << "the jump times converge to t = " << r_.zeno_time_estimate;
  end(TerminationCause::zeno_suspected, os.str());
  return true;
}

void Engine::event_values(const void* engine, double t, const double* x, double* r) {
  const auto& e = *static_cast<const Engine*>(engine);
  GuardBank::event_values(&e.guards_, t, e.set_point(x, t, e.root_point_, e.j_), r);
}

// Neither a jump nor a flow is possible from x_. The message names only
// what holds at the state it prints: the atoms of C that fail there, or
// the atom of C whose crossing stopped the flow.
void Engine::end_without_flow(bool in_c, bool flow_blocked) {
  std::string why = (in_c ? "no flow in C is possible and x is not in D at t = " : "x is in neither C nor D at t = ") +
                    std::to_string(t_) + ", x = " + state_text(m_.component_names, x_);
  if (!in_c) {
    std::string failing;
    for (int i = 0; i < guards_.flow_atoms(); ++i) {
      if (!guards_.point_holds(i)) failing += (failing.empty() ? "" : ", ") + r_.guard_names[i];
    }
    if (!failing.empty()) why += " (false there: " + failing + ")";
  } else if (flow_blocked && stop_guard_ >= 0 && guards_.is_flow_atom(stop_guard_)) {
    why += " (the flow leaves C through " + r_.guard_names[stop_guard_] + ")";
  }
  end(TerminationCause::left_C_and_D, why);
}

// The segment's end as a termination cause; false when the loop goes on
// (the segment stopped at an event, or no flow was possible).
bool Engine::ended_by(SegmentEnd seg) {
  switch (seg) {
    case SegmentEnd::reached_t:
      end(TerminationCause::t_reached, "reached the end of TSPAN");
      return true;
    case SegmentEnd::failure:
      end(TerminationCause::solver_failure, failure_);
      return true;
    case SegmentEnd::not_finite:
      end(TerminationCause::state_not_finite, failure_);
      return true;
    case SegmentEnd::cancelled:
      return true;  // report_progress() set the cause
    case SegmentEnd::stopped:
    case SegmentEnd::no_flow:
      return false;
  }
  return false;
}

void Engine::add_segment_stats() {
  const SolverStats s = integ_.segment_stats();
  r_.stats.steps += s.steps;
  r_.stats.rhs_evaluations += s.rhs_evaluations;
  r_.stats.guard_evaluations += s.guard_evaluations;
  r_.stats.integrator_roots += s.integrator_roots;
  r_.stats.error_test_failures += s.error_test_failures;
  r_.stats.nonlinear_iterations += s.nonlinear_iterations;
  r_.stats.segments += 1;
}

}  // namespace engine

namespace {

// The model's check of x0: InvalidArgument is its refusal (bad input, for
// the caller); any other exception is a fault of the check itself, whose
// message this returns. nullopt: x0 accepted.
std::optional<std::string> initial_check_fault(const ErasedModel& model, std::span<const double> x0) {
  try {
    model.check_initial(model.context, x0.data());
    return std::nullopt;
  } catch (const InvalidArgument&) {
    throw;
  } catch (...) {
    return current_exception_message();
  }
}

// The solution of a model whose initial-state check threw: x0 alone.
SimulationResult x0_alone_by_fault(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                                   std::string message) {
  SimulationResult r;
  r.arc = HybridArc(model.dim, model.component_names);
  r.arc.push_back(horizon.t0, horizon.j0, x0.data());
  r.cause = TerminationCause::model_error;
  r.message = std::move(message);
  return r;
}

}  // namespace

SimulationResult simulate_erased(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                                 const SimulationOptions& options, FlowIntegrator& integrator) {
  return detail::simulate_planned(model, x0, horizon, options, integrator, nullptr);
}

SimulationResult detail::simulate_planned(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                                          const SimulationOptions& options, FlowIntegrator& integrator,
                                          BranchPlan* plan) {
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
  if (model.check_initial) {
    if (auto fault = initial_check_fault(model, x0)) return x0_alone_by_fault(model, x0, horizon, std::move(*fault));
  }
  engine::Engine engine(model, horizon, options, integrator, plan);
  return engine.run(x0);
}

}  // namespace hybrid
