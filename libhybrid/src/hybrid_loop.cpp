// The hybrid loop (simulate_with.hpp states it): at every point decide
// between a jump and a flow, and end the solution with its termination cause.
#include <sstream>

#include "engine.hpp"

namespace hybrid {

namespace engine {

namespace {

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
    : m_(m), h_(h), o_(o), integ_(integ), n_(m.dim), plan_(plan), rng_(o.seed), guards_(m.flow_set, m.jump_set) {
  xs_.resize(n_);
  xhi_.resize(n_);
  point_.resize(n_ + 2);
}

SimulationResult Engine::run(std::span<const double> x0) {
  r_.arc = HybridArc(n_, m_.component_names);
  r_.guard_names = guards_.names(m_.component_names);
  t_ = h_.t0;
  j_ = h_.j0;
  x_.assign(x0.begin(), x0.end());
  r_.arc.push_back(t_, j_, x_.data());

  const double tol = o_.set_tolerance.value_or(1e-9);
  bool flow_blocked = false;  // the last segment stopped: flow from here is not possible or not wanted
  long zeno_run = 0;
  double last_jump_t = -std::numeric_limits<double>::infinity();
  for (;;) {
    if (!finite_and_bounded(x_, o_.max_state_magnitude)) {
      end(TerminationCause::state_not_finite, "state not finite at t = " + std::to_string(t_));
      break;
    }
    const bool in_c = m_.flow_set.contains(set_point(x_.data(), t_), tol);
    const bool in_d = m_.jump_set.contains(set_point(x_.data(), t_), tol);
    if (!in_d) visit_flows_ = false;
    current_point_ = x_.data();
    if (in_d && (!in_c || flow_blocked || jump_preferred_on_c_and_d())) {
      if (!jump_from_here(flow_blocked, zeno_run, last_jump_t)) break;
      flow_blocked = false;
      continue;
    }
    if (!in_c || flow_blocked) {
      end_without_flow(in_c, flow_blocked);
      break;
    }
    if (t_ >= h_.t) {
      end(TerminationCause::t_reached, "reached the end of TSPAN");
      break;
    }
    const SegmentEnd seg = flow_segment();
    add_segment_stats();
    if (ended_by(seg)) break;
    flow_blocked = true;  // stopped or no_flow: decide at the top
  }
  return std::move(r_);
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
  x_ = ev.x_after;
  r_.events.push_back(std::move(ev));
  ++j_;
  r_.arc.push_back(t_, j_, x_.data());
  visit_flows_ = false;
  stop_guard_ = -1;
  if (!report_progress()) return false;
  if (zeno_run >= o_.zeno_jumps) {
    std::ostringstream os;
    os << zeno_run << " consecutive jumps with at most " << o_.zeno_flow_time
       << " flow time between them, at t = " << t_ << " (zeno_jumps)";
    end(TerminationCause::zeno_suspected, os.str());
    return false;
  }
  return true;
}

// Neither a jump nor a flow is possible from x_.
void Engine::end_without_flow(bool in_c, bool flow_blocked) {
  std::string why = (in_c ? "no flow in C is possible and x is not in D at t = " : "x is in neither C nor D at t = ") +
                    std::to_string(t_) + ", x = " + state_text(m_.component_names, x_);
  if (flow_blocked && stop_guard_ >= 0) why += " (the flow leaves C through " + r_.guard_names[stop_guard_] + ")";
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
  r_.stats.error_test_failures += s.error_test_failures;
  r_.stats.nonlinear_iterations += s.nonlinear_iterations;
  r_.stats.segments += 1;
}

}  // namespace engine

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
  if (model.check_initial) model.check_initial(model.context, x0.data());
  engine::Engine engine(model, horizon, options, integrator, plan);
  return engine.run(x0);
}

}  // namespace hybrid
