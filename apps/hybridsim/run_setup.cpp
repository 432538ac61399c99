#include "hybridsim/run_setup.hpp"

#include "hybrid/engine/guard_bank.hpp"

#include <cmath>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/run_option_schema.hpp"

namespace hybridsim {

std::unique_ptr<hybrid::RunnableModel> configured_model(const RunArguments& a) {
  auto model = hybrid::models::make_model(a.model);
  // All of them, then the model's validation once (the verdict does not
  // depend on their order).
  model->set_parameters(parameter_assignments(a.params, "--param"));
  return model;
}

void validate_simulator_options(const RunArguments& a) {
  a.simulation.validate();
  a.moreau.validate();
  a.explore_limits.validate();
}

std::vector<std::vector<double>> initial_states(const RunArguments& a, const hybrid::RunnableModel& model) {
  if (a.x0.empty()) return {model.default_initial_state()};
  std::vector<std::vector<double>> states;
  for (const auto& text : a.x0) {
    states.push_back(parse_initial_state(text, model.component_names(), model.default_initial_state()));
  }
  return states;
}

namespace {

// An output grid finer than this on a bounded TSPAN is refused before the
// run: 10⁷ samples are already ~0.5 GB of CSV, and a mistyped step (1e-12
// for 1e-2) would otherwise end in an out-of-memory crash hours later.
constexpr double kMaxGridSamples = 1e7;

void check_output_grid(double output_step, const hybrid::Horizon& h) {
  if (!(output_step > 0.0) || !std::isfinite(h.t) || !std::isfinite(h.t0)) return;  // validate() or no bound
  const double samples = (h.t - h.t0) / output_step;
  if (!(samples > kMaxGridSamples)) return;
  std::ostringstream os;
  os << "output_step = " << output_step << " is invalid: TSPAN [" << h.t0 << ", " << h.t << "] would hold " << samples
     << " grid samples (at most 1e7: give a larger step)";
  throw hybrid::InvalidArgument(os.str());
}

// The model's sets at x0 before the run, f(): whatever their code throws
// (even an InvalidArgument: a set has no way to refuse x0) it throws again
// in the run, which ends that solution with model_error
// (hybrid/model_error.hpp): nullopt, and no warning is due.
template <class F>
std::optional<bool> unless_the_model_throws(F&& f) {
  try {
    return f();
  } catch (...) {
    return std::nullopt;
  }
}

// The model's own check of x0: InvalidArgument is its refusal (bad input,
// exit 2); anything else is a fault the run reports (false).
bool initial_check_ran(const hybrid::ErasedModel& erased, const std::vector<double>& x0) {
  try {
    erased.check_initial(erased.context, x0.data());
    return true;
  } catch (const hybrid::InvalidArgument&) {
    throw;
  } catch (...) {
    return false;
  }
}

}  // namespace

hybrid::Horizon run_horizon(const RunArguments& a) {
  const auto [t0, t1] = parse_time_span(a.tspan);
  const auto [j0, j1] = parse_jump_span(a.jspan);
  const hybrid::Horizon h{.t0 = t0, .t = t1, .j0 = j0, .j = j1};
  if (hybrid::solver_backend(a.solver).kind == hybrid::SolverKind::flow_integrator) {
    check_output_grid(a.simulation.output_step, h);
  }
  return h;
}

hybrid::SimulationOptions simulation_options(const RunArguments& a, const hybrid::RunnableModel& model) {
  hybrid::SimulationOptions options = a.simulation;
  options.priority = a.priority ? *a.priority : model.default_priority().value_or(hybrid::Priority::jump);
  return options;
}

std::string flow_integrator_name(const hybrid::SolverBackend& backend, const hybrid::SimulationOptions& options) {
  return backend.integrator_name(options);
}

namespace {

// x0 ∈ C ∪ D as the engine's first test decides it: each atom with its own
// tolerance (hybrid/engine/guard_bank.hpp; a given x0 has no event's rate
// allowance), or --set-tolerance for every atom when given.
// Sets of hybrid time are evaluated at (x0, t0, j0) (state_set.hpp).
bool in_c_or_d(const hybrid::StateSet& C, const hybrid::StateSet& D, std::optional<double> absolute,
               const std::vector<double>& x0, const hybrid::Horizon& horizon) {
  std::vector<double> point = x0;
  if (C.reads_hybrid_time() || D.reads_hybrid_time()) {
    point.push_back(horizon.t0);
    point.push_back(static_cast<double>(horizon.j0));
  }
  hybrid::engine::GuardBank bank(C, D, static_cast<int>(point.size()), absolute);
  bank.measure(
      point.data(), 0.0, [] { return static_cast<const double*>(nullptr); },
      [] { return static_cast<const std::vector<double>*>(nullptr); });
  return bank.point_in_flow_set() || bank.point_in_jump_set();
}

void warn_outside_C_and_D(bool inside, const std::vector<std::string>& names, const std::vector<double>& x0,
                          const std::string& label, std::ostream& err) {
  if (inside) return;
  std::ostringstream os;
  os << std::setprecision(12) << "(";
  for (std::size_t i = 0; i < x0.size(); ++i) os << (i ? ", " : "") << names[i] << " = " << x0[i];
  os << ")";
  err << "hybridsim: warning: " << label << " " << os.str()
      << " is outside C and D: the solution is the single point x0 (left_C_and_D)\n";
}

}  // namespace

void check_initial_state(const hybrid::RunnableModel& model, const RunArguments& a, const std::vector<double>& x0,
                         const std::string& label, std::ostream& err) {
  if (hybrid::solver_backend(a.solver).kind == hybrid::SolverKind::time_stepping) {
    if (const auto relay = model.relay()) {
      const double tol = hybrid::MoreauOptions{}.set_tolerance;  // Moreau's membership: one absolute tolerance
      const auto inside = unless_the_model_throws(
          [&] { return relay->flow_set.contains(x0.data(), tol) || relay->jump_set.contains(x0.data(), tol); });
      if (inside) warn_outside_C_and_D(*inside, model.component_names(), x0, label, err);
    }
    return;
  }
  if (model.relay()) return;
  const hybrid::ErasedModel erased = model.erased();
  // The model's own refusal comes first: an error, not a warning; so does
  // a bad option (the warning reads set_tolerance: a NaN would warn first).
  if (erased.check_initial && !initial_check_ran(erased, x0)) return;
  a.simulation.validate();
  const hybrid::Horizon horizon = run_horizon(a);
  const auto inside = unless_the_model_throws(
      [&] { return in_c_or_d(erased.flow_set, erased.jump_set, a.simulation.set_tolerance, x0, horizon); });
  if (!inside) return;
  warn_outside_C_and_D(*inside, model.component_names(), x0, label, err);
}

std::optional<hybrid::ErasedRelayModel> require_relay(const hybrid::RunnableModel& model, const RunArguments& a) {
  auto relay = model.relay();
  if (!relay) {
    std::string flow;
    for (const auto& b : hybrid::solver_backends()) {
      if (b.kind == hybrid::SolverKind::flow_integrator) flow += (flow.empty() ? "" : " or ") + std::string(b.name);
    }
    throw hybrid::InvalidArgument("--solver " + a.solver + " needs a relay inclusion; " + model.name() +
                                  " has a single-valued flow (use " + flow + ")");
  }
  return relay;
}

nlohmann::json solver_json(const RunArguments& a, const std::string& integrator_name) {
  const hybrid::SolverBackend& backend = hybrid::solver_backend(a.solver);
  nlohmann::json j{{"name", integrator_name}, {"event_locator", std::string(backend.event_locator)}};
  // The options the schema echoes for this back end: its own block (Moreau:
  // dt, variant, theta, sample_every) and, for a flow integrator, the
  // engine's (set_tolerance, output_step, after_last_jump); a choice as its
  // text, an unset optional number as null.
  const bool flow_integrator = backend.kind == hybrid::SolverKind::flow_integrator;
  visit_run_options([&](const OptionInfo& o, const auto& field) {
    if (o.echo.empty() || (o.solver.empty() ? !flow_integrator : o.solver != a.solver)) return;
    using F = std::decay_t<decltype(field)>;
    if constexpr (is_optional_number_v<typename F::value_type>) {
      const auto& v = field.of(a);
      j[o.echo] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
      return;
    }
    if constexpr (std::is_same_v<typename F::value_type, typename F::choice_type>) {
      if (field.is_choice()) {
        j[o.echo] = field.text_of(field.of(a));
        return;
      }
    }
    if constexpr (std::is_arithmetic_v<typename F::value_type> || std::is_same_v<typename F::value_type, std::string>) {
      j[o.echo] = field.of(a);
    } else {
      throw std::logic_error("the option " + o.flag + " cannot be echoed");
    }
  });
  return j;
}

}  // namespace hybridsim
