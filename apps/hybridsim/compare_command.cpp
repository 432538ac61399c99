#include "hybridsim/compare_command.hpp"
#include "hybridsim/json_text.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "hybrid/arc_operations.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/explore.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/representation_check.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/run_option_schema.hpp"
#include "hybridsim/strict_options.hpp"

namespace hybridsim {

namespace {

// The values a free automaton component is searched over.
std::vector<double> search_values(const std::string& name, double dwell) {
  if (name == "q") return {-1.0, 0.0, 1.0};
  if (name == "a" || name == "b") return {-1.0, 1.0};
  if (name == "tau") return {0.0, 0.5 * dwell, dwell, 1.5 * dwell, 2.0 * dwell};
  throw hybrid::InvalidArgument("compare: the automaton's component '" + name +
                                "' is neither shared with the inclusion nor a searchable logic/timer variable");
}

double parameter_value(const hybrid::RunnableModel& m, const std::string& name, double fallback) {
  for (const auto& p : m.parameters()) {
    if (p.name == name) return p.value;
  }
  return fallback;
}

}  // namespace

CLI::App* add_compare_command(CLI::App& app, CompareArguments& a) {
  auto* c = app.add_subcommand("compare", "representation check: a relay inclusion (Moreau) vs an automaton (CVODE)");
  c->add_option("--inclusion", a.inclusion, "relay inclusion model, e.g. pid-coulomb")->required();
  c->add_option("--automaton", a.automaton, "automaton model, e.g. hdelta-coulomb")->required();
  c->add_option("--x0", a.x0, "initial state in the inclusion's components")->required();
  c->add_option("--tspan", a.tspan, "T0,T1 (default 0,20)");
  c->add_option("--param", a.params, "NAME=VALUE for both models (where the parameter exists)");
  add_value_option(*c, "--dt", a.dt, "Moreau step");
  // The same choices as run's --moreau-variant (run_option_schema.hpp).
  c->add_option("--moreau-variant", a.moreau_variant, "algorithm1, prox or theta")
      ->check(CLI::IsMember(declared_choices("--moreau-variant")));
  add_value_option(*c, "--theta", a.theta, "theta variant: implicitness in [0.5, 1]");
  add_value_option(*c, "--tau", a.tau, "hybrid-time window of the (tau, eps)-closeness (default: all)");
  add_value_option(*c, "--rtol", a.rtol, "automaton rtol (default 1e-10)");
  add_value_option(*c, "--atol", a.atol, "automaton atol (default 1e-12)");
  return c;
}

namespace {

// --param NAME=VALUE on both models, where the parameter exists (on one at
// least): each model gets its share at once, validated once.
void apply_parameters(const std::vector<std::string>& params, hybrid::RunnableModel& inclusion,
                      hybrid::RunnableModel& automaton) {
  const auto assignments = parameter_assignments(params, "--param");
  for (const auto& [name, text] : assignments) {
    bool used = false;
    for (auto* m : {&inclusion, &automaton}) {
      for (const auto& info : m->parameters()) used = used || info.name == name;
    }
    if (!used) throw hybrid::InvalidArgument("--param: neither model has a parameter '" + name + "'");
  }
  for (auto* m : {&inclusion, &automaton}) {
    std::vector<std::pair<std::string, std::string>> own;
    for (const auto& [name, text] : assignments) {
      for (const auto& info : m->parameters()) {
        if (info.name == name) own.emplace_back(name, text);
      }
    }
    m->set_parameters(own);
  }
}

// The automaton's components shared by name with the inclusion (compared)
// and its own ones (searched over their grids).
struct ComponentMatch {
  std::vector<int> shared_inc, shared_aut, free_aut;
};

ComponentMatch match_components(const std::vector<std::string>& inc_names, const std::vector<std::string>& aut_names) {
  ComponentMatch m;
  for (int k = 0; k < static_cast<int>(aut_names.size()); ++k) {
    int found = -1;
    for (int i = 0; i < static_cast<int>(inc_names.size()); ++i) {
      if (inc_names[i] == aut_names[k]) found = i;
    }
    if (found >= 0) {
      m.shared_inc.push_back(found);
      m.shared_aut.push_back(k);
    } else {
      m.free_aut.push_back(k);
    }
  }
  if (m.shared_inc.empty()) throw hybrid::InvalidArgument("compare: the two models share no component names");
  return m;
}

// Every automaton solution (CVODE, all branches) from each candidate: the
// shared components from x0, the free ones over their grids.
std::vector<hybrid::verification::AutomatonCandidate> automaton_candidates(const CompareArguments& a,
                                                                           const hybrid::RunnableModel& automaton,
                                                                           const ComponentMatch& m,
                                                                           const std::vector<double>& x0,
                                                                           const hybrid::Horizon& horizon) {
  const auto aut_names = automaton.component_names();
  const double dwell = parameter_value(automaton, "dwell", 0.01);
  std::vector<std::vector<double>> grids;
  for (int k : m.free_aut) grids.push_back(search_values(aut_names[k], dwell));
  hybrid::SimulationOptions so;
  so.priority = automaton.default_priority().value_or(hybrid::Priority::jump);
  so.rtol = a.rtol;
  so.atol = a.atol;
  so.max_step = 2e-3;
  hybrid::CvodeIntegrator cvode;
  const hybrid::ErasedModel erased = automaton.erased();
  std::vector<hybrid::verification::AutomatonCandidate> candidates;
  std::vector<std::size_t> index(grids.size(), 0);
  for (bool more = true; more;) {
    std::vector<double> xa(aut_names.size(), 0.0);
    for (std::size_t s = 0; s < m.shared_aut.size(); ++s) xa[m.shared_aut[s]] = x0[m.shared_inc[s]];
    for (std::size_t f = 0; f < m.free_aut.size(); ++f) xa[m.free_aut[f]] = grids[f][index[f]];
    hybrid::verification::AutomatonCandidate c;
    c.initial_state = xa;
    try {
      for (auto& s : hybrid::explore_erased(erased, xa, horizon, so, cvode, {.max_solutions = 64}).solutions) {
        c.solutions.push_back(std::move(s.result));
      }
    } catch (const hybrid::InvalidArgument&) {
      // outside the automaton's constraint set: no solution from this candidate
    }
    candidates.push_back(std::move(c));
    more = false;
    for (std::size_t f = 0; f < index.size(); ++f) {
      if (++index[f] < grids[f].size()) {
        more = true;
        break;
      }
      index[f] = 0;
    }
  }
  return candidates;
}

nlohmann::json report_json(const CompareArguments& a, const std::vector<std::string>& names,
                           const std::vector<std::string>& aut_names,
                           const hybrid::verification::RepresentationReport& rep) {
  nlohmann::json j;
  j["inclusion"] = a.inclusion;
  j["automaton"] = a.automaton;
  j["dt"] = a.dt;
  j["moreau_variant"] = a.moreau_variant;
  j["compared_components"] = names;
  j["candidates"] = rep.candidates;
  j["solutions"] = rep.solutions;
  j["complete"] = rep.complete;
  j["ended_early"] = rep.ended_early;
  j["message"] = rep.message;
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["sup_distance"] = finite(rep.sup_distance);
  j["tau_eps"] = finite(rep.closeness.epsilon);
  j["tau"] = a.tau;
  nlohmann::json matched = nlohmann::json::object();
  for (std::size_t k = 0; k < rep.matched.size(); ++k) matched[aut_names[k]] = rep.matched[k];
  j["matched"] = matched;
  return j;
}

}  // namespace

int run_compare(const CompareArguments& a, std::ostream& out) {
  auto inclusion = hybrid::models::make_model(a.inclusion);
  auto automaton = hybrid::models::make_model(a.automaton);
  apply_parameters(a.params, *inclusion, *automaton);
  const auto relay = inclusion->relay();
  if (!relay)
    throw hybrid::InvalidArgument("--inclusion " + a.inclusion + " is not a relay inclusion (use e.g. pid-coulomb)");
  if (automaton->relay())
    throw hybrid::InvalidArgument("--automaton " + a.automaton + " is a relay inclusion, not an automaton");

  const auto inc_names = inclusion->component_names();
  const auto aut_names = automaton->component_names();
  const std::vector<double> x0 = parse_initial_state(a.x0, inc_names, inclusion->default_initial_state());
  const auto [t0, T] = parse_time_span(a.tspan);
  const ComponentMatch m = match_components(inc_names, aut_names);

  hybrid::MoreauOptions mo;
  mo.h = a.dt;
  mo.variant = hybrid::moreau_variant_from_string(a.moreau_variant);
  mo.theta = a.theta;
  const hybrid::Horizon horizon{.t0 = t0, .t = T, .j = 100000};
  const auto incl = hybrid::simulate_moreau(*relay, x0, horizon, mo);
  std::vector<std::string> names;
  for (int i : m.shared_inc) names.push_back(inc_names[i]);
  const hybrid::HybridArc incl_shared = hybrid::select_components(incl.simulation.arc, m.shared_inc);

  const auto candidates = automaton_candidates(a, *automaton, m, x0, horizon);
  const auto project = [&](std::span<const double> xa, std::span<double> xi) {
    for (std::size_t s = 0; s < m.shared_aut.size(); ++s) xi[s] = xa[m.shared_aut[s]];
  };
  const auto rep = hybrid::verification::compare_representation(incl_shared, candidates, project, T, a.tau);
  out << json_text(report_json(a, names, aut_names, rep)) << "\n";
  return rep.complete > 0 ? 0 : 1;
}

}  // namespace hybridsim
