#include "hybridsim/run_command.hpp"

#include <CLI/CLI.hpp>
#include <fstream>
#include <iomanip>

#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/summary_json.hpp"

namespace hybridsim {

namespace {

constexpr int kBadInput = 2;

struct RunArguments {
  std::string model;
  std::vector<std::string> params;
  std::string x0;
  std::string tspan = "0,10";
  std::string jspan = "0,1000";
  double rtol = hybrid::SimulationOptions{}.rtol;
  double atol = hybrid::SimulationOptions{}.atol;
  double max_step = hybrid::SimulationOptions{}.max_step;
  std::string priority = "jump";
  std::string method = "bdf";
  int interior_samples = 0;
  std::string out_csv;
  std::string summary;
};

void list_models(std::ostream& out) {
  for (const auto& e : hybrid::models::catalogue()) {
    auto m = hybrid::models::make_model(e.name);
    out << e.name << "\n    " << e.summary << "\n    state: ";
    const auto names = m->component_names();
    for (std::size_t i = 0; i < names.size(); ++i) out << (i ? ", " : "") << names[i];
    out << "\n";
    for (const auto& p : m->parameters()) out << "    --param " << p.name << "=" << p.value << "  " << p.description << "\n";
  }
}

int run_model(const RunArguments& a, std::ostream& out) {
  auto model = hybrid::models::make_model(a.model);
  for (const auto& p : a.params) {
    const auto [name, value] = parse_assignment(p, "--param");
    model->set_parameter(name, value);
  }
  const std::vector<double> x0 = a.x0.empty() ? model->default_initial_state()
                                              : parse_initial_state(a.x0, model->component_names(),
                                                                    model->default_initial_state());
  const auto [t0, t1] = parse_time_span(a.tspan);
  const auto [j0, j1] = parse_jump_span(a.jspan);
  hybrid::Horizon horizon{.t0 = t0, .t = t1, .j0 = j0, .j = j1};
  hybrid::SimulationOptions options;
  options.rtol = a.rtol;
  options.atol = a.atol;
  options.max_step = a.max_step;
  options.interior_samples = a.interior_samples;
  options.priority = a.priority == "flow" ? hybrid::Priority::flow : hybrid::Priority::jump;
  options.method = a.method == "adams" ? hybrid::FlowMethod::adams : hybrid::FlowMethod::bdf;

  hybrid::CvodeIntegrator cvode;
  const auto result = model->simulate(x0, horizon, options, cvode);

  if (!a.out_csv.empty()) result.arc.write_csv(a.out_csv);
  const auto summary = summary_json(*model, result);
  if (!a.summary.empty()) {
    std::ofstream f(a.summary);
    if (!f) throw hybrid::InvalidArgument("--summary: cannot write '" + a.summary + "'");
    f << summary.dump(2) << "\n";
  }
  out << std::setprecision(12);
  out << "model        " << model->name() << "\n";
  out << "termination  " << hybrid::to_string(result.cause) << " (" << result.message << ")\n";
  out << "end (t, j)   (" << summary["t_end"].get<double>() << ", " << summary["j_end"].get<long>() << ")\n";
  out << "jumps        " << result.arc.jump_count() << "\n";
  out << "x_end        " << summary["x_end"].dump() << "\n";
  const auto times = result.arc.jump_times();
  const std::size_t shown = std::min<std::size_t>(times.size(), 20);
  for (std::size_t k = 0; k < shown; ++k) out << "jump " << std::setw(7) << k + 1 << " at t = " << times[k] << "\n";
  if (times.size() > shown) out << "... " << times.size() - shown << " more jumps (see --summary)\n";
  return 0;
}

}  // namespace

int hybridsim_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"hybridsim: simulate hybrid systems (flow set C, flow map F, jump set D, jump map G)"};
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "list the models with their state components and parameters");
  RunArguments a;
  auto* run = app.add_subcommand("run", "simulate one model");
  run->add_option("model", a.model, "model name (see 'hybridsim list')")->required();
  run->add_option("--param", a.params, "set a parameter, NAME=VALUE (repeatable)");
  run->add_option("--x0", a.x0, "initial state: v1,v2,... or name=value,... (default: the model's)");
  run->add_option("--tspan", a.tspan, "T0,T1 (default 0,10)");
  run->add_option("--jspan", a.jspan, "J0,J1 (default 0,1000)");
  run->add_option("--rtol", a.rtol, "relative tolerance of the flow integrator");
  run->add_option("--atol", a.atol, "absolute tolerance of the flow integrator");
  run->add_option("--max-step", a.max_step, "largest internal step");
  run->add_option("--priority", a.priority, "rule on C ∩ D: jump or flow")->check(CLI::IsMember({"jump", "flow"}));
  run->add_option("--method", a.method, "CVODE method: bdf or adams")->check(CLI::IsMember({"bdf", "adams"}));
  run->add_option("--interior-samples", a.interior_samples, "guard checks inside each step (double crossings)");
  run->add_option("--out", a.out_csv, "write the solution as CSV (t,j,components)");
  run->add_option("--summary", a.summary, "write a JSON summary");

  if (!args.empty() && args[0] != "list" && args[0] != "run" && args[0].rfind('-', 0) != 0) {
    err << "hybridsim: error: unknown command '" << args[0] << "' (commands: list, run)\n";
    return kBadInput;
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    if (list->parsed()) {
      list_models(out);
      return 0;
    }
    return run_model(a, out);
  } catch (const hybrid::InvalidArgument& e) {
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "hybridsim: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace hybridsim
