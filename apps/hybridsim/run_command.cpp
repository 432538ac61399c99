#include "hybridsim/run_command.hpp"
#include "hybridsim/describe_command.hpp"
#include "hybridsim/plugin_loader.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "hybrid/errors.hpp"
#include "hybrid/explore.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"
#include "hybridsim/arc_command.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/check_command.hpp"
#include "hybridsim/compare_command.hpp"
#include "hybridsim/ensemble_run.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/parallel_runs.hpp"
#include "hybridsim/paper_command.hpp"
#include "hybridsim/plot_command.hpp"
#include "hybridsim/run_config.hpp"
#include "hybridsim/run_options.hpp"
#include "hybridsim/run_setup.hpp"
#include "hybridsim/sigint_scope.hpp"
#include "hybridsim/summary_json.hpp"

namespace hybridsim {

namespace {

constexpr int kBadInput = 2;

// A one-line progress indicator on stderr, shown only when the run takes
// more than a second and stderr is a terminal (never in logs or pipes).
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)), start_(clock::now()) {}
  ~ProgressLine() {
    if (shown_) std::cerr << "\r" << std::string(60, ' ') << "\r" << std::flush;
  }
  bool operator()(const hybrid::SimulationProgress& p) {
    if (!enabled_) return true;
    const auto now = clock::now();
    if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200)) return true;
    last_ = now;
    shown_ = true;
    std::cerr << "\rt " << std::fixed << std::setprecision(1) << 100.0 * p.t_fraction << "%  j "
              << 100.0 * p.j_fraction << "%  (t = " << std::setprecision(4) << p.t << ", j = " << p.j << ")   "
              << std::flush;
    return true;
  }

 private:
  using clock = std::chrono::steady_clock;
  bool enabled_;
  bool shown_ = false;
  clock::time_point start_, last_{};
};

void list_models(std::ostream& out) {
  for (const auto& e : hybrid::models::catalogue()) {
    auto m = hybrid::models::make_model(e.name);
    out << e.name;
    for (std::size_t i = 0; i < e.aliases.size(); ++i) out << (i ? ", " : " (alias: ") << e.aliases[i];
    out << (e.aliases.empty() ? "" : ")") << "\n    " << e.summary << "\n    state: ";
    const auto names = m->component_names();
    for (std::size_t i = 0; i < names.size(); ++i) out << (i ? ", " : "") << names[i];
    out << "\n";
    for (const auto& p : m->parameters()) out << "    --param " << p.name << "=" << p.text() << "  " << p.description << "\n";
  }
}

// Every maximal solution of a set-valued jump map: one CSV per solution
// (FILE.csv → FILE.<k>.csv) and a summary with one entry per solution.
int explore_model(const hybrid::RunnableModel& model, const std::vector<double>& x0, const hybrid::Horizon& horizon,
                  const hybrid::SimulationOptions& options, hybrid::FlowIntegrator& integrator, const RunArguments& a,
                  std::ostream& out) {
  const auto ex = hybrid::explore_erased(model.erased(), x0, horizon, options, integrator,
                                         {.max_solutions = a.max_solutions, .branch_on_priority = a.explore_priority});
  nlohmann::json j;
  j["model"] = model.name();
  j["truncated"] = ex.truncated;
  j["message"] = ex.message;
  j["solutions"] = nlohmann::json::array();
  for (std::size_t k = 0; k < ex.solutions.size(); ++k) {
    const auto& s = ex.solutions[k];
    nlohmann::json e = summary_json(model, s.result);
    e["choices"] = s.choices;
    j["solutions"].push_back(e);
    if (!a.out_csv.empty()) s.result.arc.write_csv(numbered_path(a.out_csv, k));
  }
  if (!a.summary.empty()) {
    std::ofstream f(a.summary);
    if (!f) throw hybrid::InvalidArgument("--summary: cannot write '" + a.summary + "'");
    f << j.dump(2) << "\n";
  }
  out << "model        " << model.name() << "\n";
  out << "solutions    " << ex.solutions.size() << (ex.truncated ? " (truncated: " : " (") << ex.message << ")\n";
  for (std::size_t k = 0; k < ex.solutions.size(); ++k) {
    const auto& r = ex.solutions[k].result;
    out << "  " << k << ": " << hybrid::to_string(r.cause) << ", " << r.arc.jump_count() << " jumps, ends at t = "
        << r.arc.end_time().t << "\n";
  }
  return interrupted() ? kInterrupted : 0;
}

void write_outputs(const hybrid::RunnableModel& model, const hybrid::SimulationResult& result, nlohmann::json summary,
                   const RunArguments& a, std::ostream& out) {
  if (!a.out_csv.empty()) result.arc.write_csv(a.out_csv);
  if (!a.summary.empty()) {
    std::ofstream f(a.summary);
    if (!f) throw hybrid::InvalidArgument("--summary: cannot write '" + a.summary + "'");
    f << summary.dump(2) << "\n";
  }
  out << std::setprecision(12);
  out << "model        " << model.name() << "\n";
  out << "termination  " << hybrid::to_string(result.cause) << " (" << result.message << ")\n";
  out << "end (t, j)   (" << summary["t_end"].get<double>() << ", " << summary["j_end"].get<long>() << ")\n";
  out << "jumps        " << result.arc.jump_count() << "\n";
  out << "x_end        " << summary["x_end"].dump() << "\n";
  if (summary.contains("dist_A_end")) out << "dist_A_end   " << summary["dist_A_end"].get<double>() << "\n";
  const auto times = result.arc.jump_times();
  const std::size_t shown = std::min<std::size_t>(times.size(), 20);
  for (std::size_t k = 0; k < shown; ++k) out << "jump " << std::setw(7) << k + 1 << " at t = " << times[k] << "\n";
  if (times.size() > shown) out << "... " << times.size() - shown << " more jumps (see --summary)\n";
}

// Relay inclusions (set-valued friction): Moreau time-stepping.
int run_moreau(const hybrid::RunnableModel& model, const std::vector<double>& x0, const hybrid::Horizon& horizon,
               const RunArguments& a, const std::function<bool(const hybrid::SimulationProgress&)>& progress,
               std::ostream& out, std::ostream& err) {
  const auto relay = model.relay();
  if (!relay) {
    throw hybrid::InvalidArgument("--solver moreau needs a relay inclusion; " + model.name() +
                                  " has a single-valued flow (use cvode or odeint)");
  }
  hybrid::MoreauOptions mo = moreau_options(a);
  mo.progress = progress;  // SIGINT cancels through it (every 4096 steps)
  SigintScope sigint;
  const auto r = hybrid::simulate_moreau(*relay, x0, horizon, mo);
  nlohmann::json summary = summary_json(model, r.simulation, a.settle_threshold);
  summary["solver"] = solver_json(a, "moreau");
  summary["solver"]["steps_outside_C"] = r.steps_outside_C;
  write_outputs(model, r.simulation, summary, a, out);
  if (r.simulation.cause == hybrid::TerminationCause::cancelled && interrupted()) {
    err << "hybridsim: interrupted (SIGINT) at t = " << std::setprecision(12) << r.simulation.arc.end_time().t
        << ": wrote the solution so far\n";
    return kInterrupted;
  }
  return 0;
}

int run_model(RunArguments a, std::ostream& out, std::ostream& err) {
  auto model = configured_model(a);
  const auto states = initial_states(a, *model);
  const hybrid::Horizon horizon = run_horizon(a);
  if (!(a.settle_threshold > 0.0) || !std::isfinite(a.settle_threshold)) {
    throw hybrid::InvalidArgument("--settle-threshold = " + std::to_string(a.settle_threshold) +
                                  " is invalid: must be a finite number > 0");
  }
  worker_threads(a.threads, states.size());  // refuses --threads < 0 also for one run
  apply_output_dir(a.out_dir, a.out_csv, a.summary);
  check_writable("--out", a.out_csv);
  check_writable("--summary", a.summary);
  if (states.size() > 1) return run_ensemble(a, states, out, err);

  // One initial state: the run as it has always been.
  const std::vector<double>& x0 = states[0];
  hybrid::SimulationOptions options = simulation_options(a, *model);
  ProgressLine progress(a.progress != ProgressMode::never);
  // SIGINT (Ctrl-C) cancels the run through the progress callback.
  options.progress = [&progress](const hybrid::SimulationProgress& p) { return !interrupted() && progress(p); };

  check_initial_state(*model, a, x0, "x0", err);
  if (a.solver == "moreau") return run_moreau(*model, x0, horizon, a, options.progress, out, err);
  hybrid::CvodeIntegrator cvode;
  hybrid::OdeintIntegrator odeint;
  hybrid::FlowIntegrator& integrator = a.solver == "odeint" ? static_cast<hybrid::FlowIntegrator&>(odeint) : cvode;
  SigintScope sigint;
  if (a.explore) {
    const int status = explore_model(*model, x0, horizon, options, integrator, a, out);
    if (status == kInterrupted) err << "hybridsim: interrupted (SIGINT): wrote the solutions found so far\n";
    return status;
  }
  const auto result = model->simulate(x0, horizon, options, integrator);

  nlohmann::json summary = summary_json(*model, result, a.settle_threshold);
  summary["solver"] = {{"name", integrator.name()}};
  write_outputs(*model, result, summary, a, out);
  if (result.cause == hybrid::TerminationCause::cancelled && interrupted()) {
    err << "hybridsim: interrupted (SIGINT) at (t, j) = (" << std::setprecision(12) << result.arc.end_time().t << ", "
        << result.arc.end_time().j << "): wrote the solution so far\n";
    return kInterrupted;
  }
  return 0;
}

}  // namespace

int hybridsim_main(const std::vector<std::string>& raw_args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> args = raw_args;
  try {
    load_plugins(args);  // before parsing: the plugins' models are valid names
  } catch (const hybrid::InvalidArgument& e) {
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  }
  CLI::App app{"hybridsim: simulate hybrid systems (flow set C, flow map F, jump set D, jump map G)"};
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "list the models with their state components and parameters");
  RunArguments a;
  auto* run = app.add_subcommand("run", "simulate one model, from one or several initial states");
  add_run_options(*run, a);

  if (args.empty()) {
    err << "hybridsim: error: a command is required "
           "(commands: list, describe, run, check, compare, plot, paper, arc; see --help)\n";
    return kBadInput;
  }
  if (args[0] != "list" && args[0] != "run" && args[0] != "arc" && args[0] != "compare" &&
      args[0] != "plot" && args[0] != "paper" && args[0] != "describe" && args[0] != "check" && args[0].rfind('-', 0) != 0) {
    err << "hybridsim: error: unknown command '" << args[0] << "' (commands: list, describe, run, check, compare, plot, paper, arc)\n";
    return kBadInput;
  }
  if (args[0] == "arc") {
    static const char* const arc_names[] = {"resample", "restrict", "select", "stats", "closeness"};
    const bool known = args.size() > 1 && std::find(std::begin(arc_names), std::end(arc_names), args[1]) !=
                                               std::end(arc_names);
    if (args.size() == 1 || (!known && args[1].rfind('-', 0) != 0)) {
      err << "hybridsim: error: " << (args.size() == 1 ? std::string("arc needs a command")
                                                       : "unknown arc command '" + args[1] + "'")
          << " (arc commands: resample, restrict, select, stats, closeness)\n";
      return kBadInput;
    }
  }
  std::string describe_name;
  auto* describe = app.add_subcommand("describe", "a model's components, parameters, sets and maps");
  describe->add_option("model", describe_name, "model name")->required();
  PlotArguments plot_args;
  auto* plot = add_plot_command(app, plot_args);
  PaperArguments paper_args;
  auto* paper = add_paper_command(app, paper_args);
  CheckArguments check_args;
  auto* check = add_check_command(app, check_args);
  CompareArguments compare_args;
  auto* compare = add_compare_command(app, compare_args);
  ArcArguments arc_args;
  const ArcCommands arc_commands = add_arc_commands(app, arc_args);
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
    if (run_arc_command(arc_commands, arc_args, out)) return 0;
    if (compare->parsed()) return run_compare(compare_args, out);
    if (check->parsed()) return run_check(check_args, out);
    if (describe->parsed()) return describe_model(describe_name, out);
    if (plot->parsed()) return run_plot(plot_args, out);
    if (paper->parsed()) return run_paper(paper_args, out);
    if (a.config.empty()) {
      // (An empty MODEL is given, and then an unknown model.)
      if (run->get_option("model")->count() == 0) {
        throw hybrid::InvalidArgument("run needs a model: hybridsim run MODEL [options] (or --config FILE)");
      }
      return run_model(a, out, err);
    }
    // The file's run, then the command line's options on top of it.
    const auto run_word = std::find(args.begin(), args.end(), "run");
    return run_model(merge_command_line(load_run_config(a.config), {run_word + 1, args.end()}), out, err);
  } catch (const hybrid::InvalidArgument& e) {
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "hybridsim: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace hybridsim
