#include "hybridsim/run_command.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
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
#include "hybridsim/paper_command.hpp"
#include "hybridsim/plot_command.hpp"
#include "hybridsim/summary_json.hpp"

namespace hybridsim {

namespace {

constexpr int kBadInput = 2;
constexpr int kInterrupted = 130;  // 128 + SIGINT, what a shell reports for Ctrl-C

// Set by SIGINT while an event-driven simulation runs; the progress callback
// sees it and cancels the run (TerminationCause::cancelled), after which the
// outputs are written and the exit status is 130.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT flag must be async-signal-safe");

extern "C" void on_sigint(int) { g_interrupted.store(true); }

// Installs the SIGINT handler for the lifetime of a simulation and restores
// the previous disposition afterwards (in-process callers, e.g. a fuzzer,
// keep their own handler). SA_RESETHAND: a second Ctrl-C kills at once.
class SigintScope {
 public:
  SigintScope() {
    g_interrupted.store(false);
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    installed_ = sigaction(SIGINT, &sa, &previous_) == 0;
  }
  ~SigintScope() {
    if (installed_) sigaction(SIGINT, &previous_, nullptr);
  }
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  struct sigaction previous_ {};
  bool installed_ = false;
};

// Bad output paths are found before a run, not after it: the directory of
// `path` must exist and be writable.
void check_writable(const std::string& option, const std::string& path) {
  if (path.empty() || path == "-") return;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw hybrid::InvalidArgument(option + ": '" + path + "' is a directory");
  const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    throw hybrid::InvalidArgument(option + ": cannot write '" + path + "': directory '" + dir.string() +
                                  "' does not exist");
  }
  if (access(dir.c_str(), W_OK) != 0) {
    throw hybrid::InvalidArgument(option + ": cannot write '" + path + "': directory '" + dir.string() +
                                  "' is not writable (" + std::strerror(errno) + ")");
  }
}

// HyEQ: a solution from x0 outside C ∪ D is the single point x0
// (left_C_and_D). That is not an error (the empty_sets model shows it), but
// it is almost always a mistake on the command line: warn on one line.
void warn_outside_C_and_D(const hybrid::StateSet& C, const hybrid::StateSet& D, double tol,
                          const std::vector<std::string>& names, const std::vector<double>& x0, std::ostream& err) {
  if (C.contains(x0.data(), tol) || D.contains(x0.data(), tol)) return;
  std::ostringstream os;
  os << std::setprecision(12) << "(";
  for (std::size_t i = 0; i < x0.size(); ++i) os << (i ? ", " : "") << names[i] << " = " << x0[i];
  os << ")";
  err << "hybridsim: warning: x0 " << os.str()
      << " is outside C and D: the solution is the single point x0 (left_C_and_D)\n";
}

struct RunArguments {
  std::string model;
  std::vector<std::string> params;
  std::string x0;
  std::string tspan = "0,10";
  std::string jspan = "0,1000";
  double rtol = hybrid::SimulationOptions{}.rtol;
  double atol = hybrid::SimulationOptions{}.atol;
  double max_step = hybrid::SimulationOptions{}.max_step;
  std::string priority;  // empty: the model's default, else jump
  std::string method = "bdf";
  int interior_samples = 0;
  std::string out_csv;
  std::string summary;
  std::uint64_t seed = 0;
  double jump_probability = 0.5;
  std::string jump_selection = "first";
  bool explore = false;
  bool explore_priority = false;
  long max_solutions = 1000;
  bool progress = true;
  std::string solver = "cvode";
  double dt = 1e-3;
  std::string moreau_variant = "prox";
  double theta = 0.5;
  long sample_every = 1;
  double settle_threshold = 1e-3;
};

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
    out << e.name << "\n    " << e.summary << "\n    state: ";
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
    if (!a.out_csv.empty()) {
      std::string path = a.out_csv;
      const auto dot = path.rfind(".csv");
      path = (dot == std::string::npos ? path : path.substr(0, dot)) + "." + std::to_string(k) + ".csv";
      s.result.arc.write_csv(path);
    }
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
  return g_interrupted.load() ? kInterrupted : 0;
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
               const RunArguments& a, std::ostream& out) {
  const auto relay = model.relay();
  if (!relay) {
    throw hybrid::InvalidArgument("--solver moreau needs a relay inclusion; " + model.name() +
                                  " has a single-valued flow (use cvode or odeint)");
  }
  hybrid::MoreauOptions o;
  o.h = a.dt;
  o.variant = hybrid::moreau_variant_from_string(a.moreau_variant);
  o.theta = a.theta;
  o.sample_every = a.sample_every;
  const auto r = hybrid::simulate_moreau(*relay, x0, horizon, o);
  nlohmann::json summary = summary_json(model, r.simulation, a.settle_threshold);
  summary["solver"] = {{"name", "moreau"}, {"variant", a.moreau_variant}, {"dt", a.dt}, {"theta", a.theta},
                       {"sample_every", a.sample_every}, {"steps_outside_C", r.steps_outside_C}};
  write_outputs(model, r.simulation, summary, a, out);
  return 0;
}

int describe_model(const std::string& name, std::ostream& out) {
  auto m = hybrid::models::make_model(name);
  out << name << ": " << m->summary() << "\n\nstate components (in --x0 order):\n";
  for (const auto& c : m->component_names()) out << "  " << c << "\n";
  out << "\nparameters (defaults):\n";
  for (const auto& p : m->parameters()) out << "  " << p.name << " = " << p.text() << "  " << p.description << "\n";
  if (const auto r = m->relay()) {
    out << "\nrelay inclusion x' in f(x) - B F Sign(c'x), F = " << r->F << " (time-stepped: --solver moreau)\n";
    out << "C = " << r->flow_set.describe() << "\nD = " << r->jump_set.describe() << "\n";
  } else {
    const auto e = m->erased();
    out << "\nC = " << e.flow_set.describe() << "\nD = " << e.jump_set.describe() << "\n";
  }
  if (m->default_priority()) out << "priority on C and D: the model's own rule (--priority model)\n";
  return 0;
}

int run_model(const RunArguments& a, std::ostream& out, std::ostream& err) {
  auto model = hybrid::models::make_model(a.model);
  for (const auto& p : a.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw hybrid::InvalidArgument("--param: expected NAME=VALUE, got '" + p + "'");
    const std::string name = p.substr(0, eq), text = p.substr(eq + 1);
    if (text == "nan" || text == "NaN" || text == "NAN") throw hybrid::InvalidArgument("--param " + name + ": NaN is not allowed");
    model->set_parameter_text(name, text);
  }
  const std::vector<double> x0 = a.x0.empty() ? model->default_initial_state()
                                              : parse_initial_state(a.x0, model->component_names(),
                                                                    model->default_initial_state());
  const auto [t0, t1] = parse_time_span(a.tspan);
  const auto [j0, j1] = parse_jump_span(a.jspan);
  hybrid::Horizon horizon{.t0 = t0, .t = t1, .j0 = j0, .j = j1};
  if (!(a.settle_threshold > 0.0) || !std::isfinite(a.settle_threshold)) {
    throw hybrid::InvalidArgument("--settle-threshold = " + std::to_string(a.settle_threshold) +
                                  " is invalid: must be a finite number > 0");
  }
  check_writable("--out", a.out_csv);
  check_writable("--summary", a.summary);
  hybrid::SimulationOptions options;
  options.rtol = a.rtol;
  options.atol = a.atol;
  options.max_step = a.max_step;
  options.interior_samples = a.interior_samples;
  options.priority = a.priority == "flow"     ? hybrid::Priority::flow
                     : a.priority == "random" ? hybrid::Priority::random
                     : a.priority == "model"  ? hybrid::Priority::model
                                              : hybrid::Priority::jump;
  if (a.priority.empty()) options.priority = model->default_priority().value_or(hybrid::Priority::jump);
  options.seed = a.seed;
  options.jump_probability = a.jump_probability;
  options.jump_selection = a.jump_selection == "random" ? hybrid::JumpSelection::random : hybrid::JumpSelection::first;
  ProgressLine progress(a.progress);
  // SIGINT (Ctrl-C) cancels the run through the progress callback.
  options.progress = [&progress](const hybrid::SimulationProgress& p) {
    return !g_interrupted.load(std::memory_order_relaxed) && progress(p);
  };
  options.method = a.method == "adams" ? hybrid::FlowMethod::adams : hybrid::FlowMethod::bdf;

  if (a.solver == "moreau") {
    // MoreauOptions has no progress callback: a Moreau run cannot be
    // cancelled, so SIGINT keeps its default action there.
    if (const auto relay = model->relay()) {
      warn_outside_C_and_D(relay->flow_set, relay->jump_set, hybrid::MoreauOptions{}.set_tolerance,
                           model->component_names(), x0, err);
    }
    return run_moreau(*model, x0, horizon, a, out);
  }
  if (!model->relay()) {
    const hybrid::ErasedModel erased = model->erased();
    // The model's own refusal (e.g. outside Ξ̄ of an automaton) comes first: an error, not a warning.
    if (erased.check_initial) erased.check_initial(erased.context, x0.data());
    warn_outside_C_and_D(erased.flow_set, erased.jump_set, options.set_tolerance, model->component_names(), x0, err);
  }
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
  if (result.cause == hybrid::TerminationCause::cancelled && g_interrupted.load()) {
    err << "hybridsim: interrupted (SIGINT) at (t, j) = (" << std::setprecision(12) << result.arc.end_time().t << ", "
        << result.arc.end_time().j << "): wrote the solution so far\n";
    return kInterrupted;
  }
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
  run->add_option("--priority", a.priority,
                  "rule on C ∩ D: jump, flow, random (one draw per visit), or model (the model's own rule); "
                  "default: the model's rule if it has one, else jump")
      ->check(CLI::IsMember({"jump", "flow", "random", "model"}));
  run->add_flag("--explore-priority", a.explore_priority, "with --explore: also branch on flow/jump at C ∩ D");
  run->add_option("--jump-probability", a.jump_probability, "random priority: probability of jumping on C ∩ D");
  run->add_option("--seed", a.seed, "seed of the random priority and random jump selection")
      ->check(CLI::Validator(
          [](std::string& text) {
            // CLI11 would wrap "-1" around to 2^64 - 1.
            return text.find('-') == std::string::npos ? std::string()
                                                       : "must be an integer >= 0, got '" + text + "'";
          },
          "UINT"));
  run->add_option("--jump-selection", a.jump_selection, "successor of a set-valued G: first or random")
      ->check(CLI::IsMember({"first", "random"}));
  run->add_flag("--explore", a.explore, "enumerate every maximal solution of a set-valued G (up to --jspan)");
  run->add_option("--max-solutions", a.max_solutions, "bound on the solutions --explore returns");
  run->add_flag("--progress,!--no-progress", a.progress,
                "progress line on stderr for runs over 1 s when stderr is a terminal (default on)");
  run->add_option("--solver", a.solver,
                  "cvode (event location by rootfinding), odeint (Dormand-Prince), or moreau (relay inclusions)")
      ->check(CLI::IsMember({"cvode", "odeint", "moreau"}));
  run->add_option("--dt", a.dt, "Moreau: fixed step size");
  run->add_option("--moreau-variant", a.moreau_variant, "Moreau: algorithm1, prox or theta")
      ->check(CLI::IsMember({"algorithm1", "prox", "theta"}));
  run->add_option("--theta", a.theta, "Moreau theta variant: implicitness in [0.5, 1]");
  run->add_option("--sample-every", a.sample_every, "Moreau: keep every N-th step (jumps always kept)");
  run->add_option("--settle-threshold", a.settle_threshold, "settling time threshold on |x|_A (default 1e-3)");
  run->add_option("--method", a.method, "CVODE method: bdf or adams")->check(CLI::IsMember({"bdf", "adams"}));
  run->add_option("--interior-samples", a.interior_samples, "guard checks inside each step (double crossings)");
  run->add_option("--out", a.out_csv, "write the solution as CSV (t,j,components)");
  run->add_option("--summary", a.summary, "write a JSON summary");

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
    return run_model(a, out, err);
  } catch (const hybrid::InvalidArgument& e) {
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "hybridsim: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace hybridsim
