#include "hybridsim/run_single.hpp"
#include "hybridsim/json_text.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "hybrid/errors.hpp"
#include "hybrid/explore.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/atomic_output.hpp"
#include "hybridsim/ensemble_run.hpp"
#include "hybridsim/memory_budget.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/parallel_runs.hpp"
#include "hybridsim/run_setup.hpp"
#include "hybridsim/sigint_scope.hpp"
#include "hybridsim/summary_json.hpp"

namespace hybridsim {

namespace {

// More pending files than this are written to named temporaries (closed
// until published) rather than held open as unnamed ones: --explore may
// find max_solutions = 1000 solutions, near the usual limit of 1024
// descriptors.
constexpr std::size_t kManyPendingFiles = 64;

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
    std::cerr << "\rt " << std::fixed << std::setprecision(1) << 100.0 * p.t_fraction << "%  j " << 100.0 * p.j_fraction
              << "%  (t = " << std::setprecision(4) << p.t << ", j = " << p.j << ")   " << std::flush;
    return true;
  }

 private:
  using clock = std::chrono::steady_clock;
  bool enabled_;
  bool shown_ = false;
  clock::time_point start_, last_{};
};

// Every maximal solution of a set-valued jump map: one CSV per solution
// (FILE.csv → FILE.<k>.csv) and a summary with one entry per solution.
int explore_model(const hybrid::RunnableModel& model, const std::vector<double>& x0, const hybrid::Horizon& horizon,
                  const hybrid::SimulationOptions& options, hybrid::FlowIntegrator& integrator, const RunArguments& a,
                  std::ostream& out) {
  const auto ex = hybrid::explore_erased(model.erased(), x0, horizon, options, integrator, a.explore_limits);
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
  }
  // Every CSV and the summary are published as one set.
  std::vector<std::unique_ptr<PendingOutput>> files;
  const bool many = ex.solutions.size() > kManyPendingFiles;  // named temporaries: no descriptor each
  if (!a.out_csv.empty()) {
    for (std::size_t k = 0; k < ex.solutions.size(); ++k) {
      files.push_back(std::make_unique<PendingOutput>(numbered_path(a.out_csv, k), many));
      ex.solutions[k].result.arc.write_csv(files.back()->stream());
      if (many) files.back()->finish();
    }
  }
  if (!a.summary.empty()) {
    files.push_back(std::make_unique<PendingOutput>(a.summary));
    files.back()->stream() << json_text(j) << "\n";
  }
  std::vector<PendingOutput*> set;
  for (const auto& f : files) set.push_back(f.get());
  publish_together(set);
  out << "model        " << model.name() << "\n";
  out << "solutions    " << ex.solutions.size() << (ex.truncated ? " (truncated: " : " (") << ex.message << ")\n";
  for (std::size_t k = 0; k < ex.solutions.size(); ++k) {
    const auto& r = ex.solutions[k].result;
    out << "  " << k << ": " << hybrid::to_string(r.cause) << ", " << r.arc.jump_count()
        << " jumps, ends at t = " << r.arc.end_time().t << "\n";
  }
  return interrupted() ? kInterrupted : 0;
}

void write_outputs(const hybrid::RunnableModel& model, const hybrid::SimulationResult& result, nlohmann::json summary,
                   const RunArguments& a, std::ostream& out) {
  // The CSV and the summary: written first, then renamed into place together.
  std::optional<PendingOutput> csv, json;
  if (!a.out_csv.empty()) result.arc.write_csv(csv.emplace(a.out_csv).stream());
  if (!a.summary.empty()) json.emplace(a.summary).stream() << json_text(summary) << "\n";
  std::vector<PendingOutput*> set;
  for (auto* f : {&csv, &json}) {
    if (*f) set.push_back(&**f);
  }
  publish_together(set);
  out << std::setprecision(12);
  out << "model        " << model.name() << "\n";
  out << "termination  " << hybrid::to_string(result.cause) << " (" << result.message << ")\n";
  out << "end (t, j)   (" << summary["t_end"].get<double>() << ", " << summary["j_end"].get<long>() << ")\n";
  out << "jumps        " << result.arc.jump_count() << "\n";
  out << "x_end        " << json_text(summary["x_end"], -1) << "\n";
  if (summary.contains("dist_A_error")) {
    out << "dist_A_end   none: the model's |x|_A threw (" << summary["dist_A_error"].get<std::string>() << ")\n";
  } else if (summary.contains("dist_A_end")) {
    out << "dist_A_end   " << summary["dist_A_end"].get<double>() << "\n";
  }
  const auto times = result.arc.jump_times();
  const std::size_t shown = std::min<std::size_t>(times.size(), 20);
  for (std::size_t k = 0; k < shown; ++k) out << "jump " << std::setw(7) << k + 1 << " at t = " << times[k] << "\n";
  if (times.size() > shown) out << "... " << times.size() - shown << " more jumps (see --summary)\n";
}

// Relay inclusions (set-valued friction): Moreau time-stepping.
int run_moreau(const hybrid::RunnableModel& model, const std::vector<double>& x0, const hybrid::Horizon& horizon,
               const RunArguments& a, const std::function<bool(const hybrid::SimulationProgress&)>& progress,
               std::ostream& out, std::ostream& err) {
  const auto relay = require_relay(model, a);
  hybrid::MoreauOptions mo = a.moreau;
  mo.progress = progress;   // SIGINT cancels through it (every 4096 steps)
  if (a.out_csv.empty()) {  // no arc written: keep only what is reported (summary_json.hpp)
    mo.recording = hybrid::ArcRecording::flow_interval_ends;
    mo.recording_watch = settling_watch(model, a.settle_threshold);
  }
  SigintScope sigint;
  const auto r = hybrid::simulate_moreau(*relay, x0, horizon, mo);
  nlohmann::json summary = summary_json(model, r.simulation, a.settle_threshold);
  summary["solver"] = solver_json(a, a.solver);
  summary["solver"]["steps_outside_C"] = r.steps_outside_C;
  write_outputs(model, r.simulation, summary, a, out);
  if (r.simulation.cause == hybrid::TerminationCause::cancelled && interrupted()) {
    err << "hybridsim: interrupted (SIGINT) at t = " << std::setprecision(12) << r.simulation.arc.end_time().t
        << ": wrote the solution so far\n";
    return kInterrupted;
  }
  return 0;
}

// A flow integrator with event location (cvode, odeint): one solution, or
// every one with --explore.
int run_flow(const hybrid::RunnableModel& model, const std::vector<double>& x0, const hybrid::Horizon& horizon,
             const hybrid::SimulationOptions& options, const hybrid::SolverBackend& backend, const RunArguments& a,
             std::ostream& out, std::ostream& err) {
  const std::unique_ptr<hybrid::FlowIntegrator> integrator = backend.make_integrator();
  SigintScope sigint;
  if (a.explore) {
    const int status = explore_model(model, x0, horizon, options, *integrator, a, out);
    if (status == kInterrupted) err << "hybridsim: interrupted (SIGINT): wrote the solutions found so far\n";
    return status;
  }
  const auto result = model.simulate(x0, horizon, options, *integrator);

  nlohmann::json summary = summary_json(model, result, a.settle_threshold);
  // The name for these options, also when the integrator never started
  // (x0 outside C and D): as the ensemble's summary says it.
  summary["solver"] = solver_json(a, flow_integrator_name(backend, options));
  write_outputs(model, result, summary, a, out);
  if (result.cause == hybrid::TerminationCause::cancelled && interrupted()) {
    err << "hybridsim: interrupted (SIGINT) at (t, j) = (" << std::setprecision(12) << result.arc.end_time().t << ", "
        << result.arc.end_time().j << "): wrote the solution so far\n";
    return kInterrupted;
  }
  return 0;
}

// Every file the run may write, for refuse_overwriting_inputs: FILE.<k>.csv
// for several states or --explore (as many as it may find, up to a bound
// that keeps the check cheap), FILE itself for one solution.
std::vector<std::pair<std::string, std::string>> output_files(const RunArguments& a, std::size_t states) {
  std::vector<std::pair<std::string, std::string>> files;
  const std::size_t numbered =
      a.explore ? static_cast<std::size_t>(std::clamp<long>(a.explore_limits.max_solutions, 1, 10000)) : states;
  if (!a.out_csv.empty() && numbered > 1) {
    for (std::size_t k = 0; k < numbered; ++k) files.emplace_back("--out", numbered_path(a.out_csv, k));
  } else if (!a.out_csv.empty()) {
    files.emplace_back("--out", a.explore ? numbered_path(a.out_csv, 0) : a.out_csv);
  }
  files.emplace_back("--summary", a.summary);
  return files;
}

}  // namespace

int run_model(RunArguments a, std::ostream& out, std::ostream& err) {
  auto model = configured_model(a);
  const auto states = initial_states(a, *model);
  const hybrid::Horizon horizon = run_horizon(a);
  if (!(a.settle_threshold > 0.0) || !std::isfinite(a.settle_threshold)) {
    throw hybrid::InvalidArgument("--settle-threshold = " + std::to_string(a.settle_threshold) +
                                  " is invalid: must be a finite number > 0");
  }
  const int workers = worker_threads(a.threads, states.size());  // refuses --threads < 0 also for one run
  apply_output_dir(a.out_dir, a.out_csv, a.summary);
  check_writable("--out", a.out_csv);
  check_writable("--summary", a.summary);
  refuse_overwriting_inputs(output_files(a, states.size()), {a.config});
  check_run_memory(a, static_cast<int>(model->component_names().size()), horizon, static_cast<std::size_t>(workers));
  if (states.size() > 1) return run_ensemble(a, states, out, err);

  // One initial state: the run as it has always been.
  const std::vector<double>& x0 = states[0];
  hybrid::SimulationOptions options = simulation_options(a, *model);
  ProgressLine progress(a.progress != ProgressMode::never);
  // SIGINT (Ctrl-C) cancels the run through the progress callback.
  options.progress = [&progress](const hybrid::SimulationProgress& p) { return !interrupted() && progress(p); };
  if (a.out_csv.empty() && !a.explore) {  // no arc written: keep only what is reported (summary_json.hpp)
    options.recording = hybrid::ArcRecording::flow_interval_ends;
    options.recording_watch = settling_watch(*model, a.settle_threshold);
  }

  check_initial_state(*model, a, x0, "x0", err);
  const hybrid::SolverBackend& backend = hybrid::solver_backend(a.solver);
  if (backend.kind == hybrid::SolverKind::time_stepping)
    return run_moreau(*model, x0, horizon, a, options.progress, out, err);
  return run_flow(*model, x0, horizon, options, backend, a, out, err);
}

}  // namespace hybridsim
