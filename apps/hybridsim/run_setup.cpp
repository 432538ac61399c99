#include "hybridsim/run_setup.hpp"

#include <cmath>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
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
  for (const auto& p : a.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw hybrid::InvalidArgument("--param: expected NAME=VALUE, got '" + p + "'");
    const std::string name = p.substr(0, eq), text = p.substr(eq + 1);
    if (text == "nan" || text == "NaN" || text == "NAN")
      throw hybrid::InvalidArgument("--param " + name + ": NaN is not allowed");
    model->set_parameter_text(name, text);
  }
  return model;
}

std::vector<std::vector<double>> initial_states(const RunArguments& a, const hybrid::RunnableModel& model) {
  if (a.x0.empty()) return {model.default_initial_state()};
  std::vector<std::vector<double>> states;
  for (const auto& text : a.x0) {
    states.push_back(parse_initial_state(text, model.component_names(), model.default_initial_state()));
  }
  return states;
}

hybrid::Horizon run_horizon(const RunArguments& a) {
  const auto [t0, t1] = parse_time_span(a.tspan);
  const auto [j0, j1] = parse_jump_span(a.jspan);
  return {.t0 = t0, .t = t1, .j0 = j0, .j = j1};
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

void warn_outside_C_and_D(const hybrid::StateSet& C, const hybrid::StateSet& D, double tol,
                          const std::vector<std::string>& names, const std::vector<double>& x0,
                          const std::string& label, std::ostream& err, const hybrid::Horizon& horizon) {
  // Sets of hybrid time are evaluated at (x0, t0, j0) (state_set.hpp).
  std::vector<double> point = x0;
  point.push_back(horizon.t0);
  point.push_back(static_cast<double>(horizon.j0));
  if (C.contains(point.data(), tol) || D.contains(point.data(), tol)) return;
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
      warn_outside_C_and_D(relay->flow_set, relay->jump_set, hybrid::MoreauOptions{}.set_tolerance,
                           model.component_names(), x0, label, err, run_horizon(a));
    }
    return;
  }
  if (model.relay()) return;
  const hybrid::ErasedModel erased = model.erased();
  // The model's own refusal comes first: an error, not a warning.
  if (erased.check_initial) erased.check_initial(erased.context, x0.data());
  warn_outside_C_and_D(erased.flow_set, erased.jump_set, hybrid::SimulationOptions{}.set_tolerance.value_or(1e-9),
                       model.component_names(), x0, label, err, run_horizon(a));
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
  nlohmann::json j{{"name", integrator_name}};
  // The options the schema echoes for this back end (Moreau: dt, variant,
  // theta, sample_every); a choice as its text.
  visit_run_options([&](const OptionInfo& o, const auto& field) {
    if (o.echo.empty() || o.solver != a.solver) return;
    using F = std::decay_t<decltype(field)>;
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
