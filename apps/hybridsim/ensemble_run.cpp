#include "hybridsim/ensemble_run.hpp"
#include "hybridsim/json_text.hpp"

#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "hybrid/errors.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/atomic_output.hpp"
#include "hybridsim/ensemble_progress.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/parallel_runs.hpp"
#include "hybridsim/run_setup.hpp"
#include "hybridsim/sigint_scope.hpp"
#include "hybridsim/summary_json.hpp"

namespace hybridsim {

namespace {

// What is kept of solution k once its CSV is written (the arc is not: an
// ensemble of long runs must not hold every arc in memory).
struct Finished {
  nlohmann::json entry;  // its element of the summary's "solutions"
  std::string line;      // its line on stdout
  // Its CSV, written but not yet in place: every CSV and the summary are
  // published together at the end (atomic_output.hpp). An error opening it
  // is kept here and thrown on the calling thread.
  std::unique_ptr<PendingOutput> csv;
  std::string csv_error;
};

// Past this many solutions the CSVs wait as named temporaries, closed,
// rather than as open unnamed ones (the usual limit is 1024 descriptors).
constexpr std::size_t kManyPendingFiles = 64;

nlohmann::json named_state(const std::vector<std::string>& names, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = x[i];
  return j;
}

// Everything the solutions share, made and checked on the calling thread
// before any of them starts.
struct Ensemble {
  const RunArguments& a;
  const std::vector<std::vector<double>>& states;
  const hybrid::SolverBackend& backend;
  hybrid::Horizon horizon;
  // One model instance per solution, made here on the calling thread (the
  // catalogue is not promised to be safe to use from several threads).
  std::vector<std::unique_ptr<hybrid::RunnableModel>> models;
  hybrid::SimulationOptions options;
  std::optional<hybrid::MoreauOptions> moreau;  // time stepping only
  std::vector<std::string> names;
  std::string integrator_name;

  Ensemble(const RunArguments& args, const std::vector<std::vector<double>>& x0s, std::ostream& err)
      : a(args), states(x0s), backend(hybrid::solver_backend(args.solver)), horizon(run_horizon(args)) {
    horizon.validate();
    for (std::size_t k = 0; k < states.size(); ++k) models.push_back(configured_model(a));
    const hybrid::RunnableModel& model = *models[0];
    options = simulation_options(a, model);
    // SIGINT (Ctrl-C) cancels the running solutions through the callback;
    // the scheduler starts no new ones.
    options.progress = [](const hybrid::SimulationProgress&) { return !interrupted(); };
    options.validate();
    if (backend.kind == hybrid::SolverKind::time_stepping) {
      moreau = a.moreau;
      moreau->progress = options.progress;  // SIGINT cancels running Moreau solutions too
      moreau->validate();
      require_relay(model, a);
      integrator_name = a.solver;
    } else {
      // Not a fresh integrator's name: that is its default method's.
      integrator_name = flow_integrator_name(backend, options);
    }
    for (std::size_t k = 0; k < states.size(); ++k) {
      check_initial_state(model, a, states[k], "x0[" + std::to_string(k) + "]", err);
    }
    for (std::size_t k = 0; k < states.size() && !a.out_csv.empty(); ++k) {
      check_writable("--out", numbered_path(a.out_csv, k));
    }
    names = model.component_names();
  }

  // Without --out a solution's arc is not written: it keeps only what is
  // reported (summary_json.hpp), watched through its own model.
  template <class Options>
  Options recording_for(Options o, const hybrid::RunnableModel& m) const {
    if (a.out_csv.empty()) {
      o.recording = hybrid::ArcRecording::flow_interval_ends;
      o.recording_watch = settling_watch(m, a.settle_threshold);
    }
    return o;
  }

  // Solution k, on a worker thread: its own model and its own integrator,
  // as the single run from the same x0 has.
  Finished solve(std::size_t k) const {
    const hybrid::RunnableModel& m = *models[k];
    hybrid::SimulationResult result;
    std::optional<long> steps_outside_C;
    if (moreau) {
      auto r = hybrid::simulate_moreau(*m.relay(), states[k], horizon, recording_for(*moreau, m));
      steps_outside_C = r.steps_outside_C;
      result = std::move(r.simulation);
    } else {
      const std::unique_ptr<hybrid::FlowIntegrator> integrator = backend.make_integrator();
      result = m.simulate(states[k], horizon, recording_for(options, m), *integrator);
    }
    nlohmann::json e = summary_json(m, result, a.settle_threshold);
    // Said once for the whole ensemble, at the top of the summary.
    e.erase("model");
    e.erase("parameters");
    e["index"] = k;
    e["x0"] = named_state(names, states[k]);
    if (steps_outside_C) e["steps_outside_C"] = *steps_outside_C;
    Finished done;
    if (!a.out_csv.empty()) {
      const std::string path = numbered_path(a.out_csv, k);
      try {
        const bool many = states.size() > kManyPendingFiles;
        done.csv = std::make_unique<PendingOutput>(path, many);
        result.arc.write_csv(done.csv->stream());
        if (many) done.csv->finish();
      } catch (const std::exception& error) {
        done.csv.reset();
        done.csv_error = error.what();
      }
      e["csv"] = path;
    } else {
      e["csv"] = nullptr;
    }
    std::ostringstream line;
    line << std::setprecision(12) << "  " << k << ": " << hybrid::to_string(result.cause) << ", "
         << result.arc.jump_count() << " jumps, ends at (t, j) = (" << result.arc.end_time().t << ", "
         << result.arc.end_time().j << ")\n";
    done.entry = std::move(e);
    done.line = line.str();
    return done;
  }
};

// The summary (model, parameters, solver, solutions, not_run) and stdout.
void write_ensemble(const Ensemble& ens, std::vector<std::optional<Finished>>& finished,
                    std::vector<std::size_t>& not_run, std::ostream& out) {
  const RunArguments& a = ens.a;
  const hybrid::RunnableModel& model = *ens.models[0];
  const std::size_t n = finished.size();
  nlohmann::json summary;
  summary["model"] = model.name();
  summary["parameters"] = nlohmann::json::object();
  for (const auto& p : model.parameters()) {
    summary["parameters"][p.name] = p.choices.empty() ? nlohmann::json(p.value) : nlohmann::json(p.text());
  }
  summary["solver"] = solver_json(a, ens.integrator_name);
  summary["solutions"] = nlohmann::json::array();
  for (std::size_t k = 0; k < n; ++k) {
    if (finished[k]) {
      summary["solutions"].push_back(finished[k]->entry);
    } else {
      not_run.push_back(k);
    }
  }
  if (!not_run.empty()) summary["not_run"] = not_run;  // after Ctrl-C: never started
  std::vector<PendingOutput*> files;
  for (auto& f : finished) {
    if (f && !f->csv_error.empty()) throw hybrid::InvalidArgument(f->csv_error);
    if (f && f->csv) files.push_back(f->csv.get());
  }
  std::optional<PendingOutput> json;
  if (!a.summary.empty()) {
    json.emplace(a.summary).stream() << json_text(summary) << "\n";
    files.push_back(&*json);
  }
  publish_together(files);
  out << "model        " << model.name() << "\n";
  out << "solutions    " << n << "\n";
  for (std::size_t k = 0; k < n; ++k)
    out << (finished[k] ? finished[k]->line : "  " + std::to_string(k) + ": not run\n");
}

}  // namespace

int run_ensemble(const RunArguments& a, const std::vector<std::vector<double>>& states, std::ostream& out,
                 std::ostream& err) {
  const std::size_t n = states.size();
  if (a.explore) {
    throw hybrid::InvalidArgument("--explore takes one initial state, got " + std::to_string(n) +
                                  " (run the states one by one)");
  }
  const int threads = worker_threads(a.threads, n);
  const Ensemble ens(a, states, err);
  std::vector<std::optional<Finished>> finished(n);

  SigintScope sigint;
  EnsembleProgress progress(a.progress, err, n);
  run_in_parallel(
      n, threads, [&](std::size_t k) { finished[k] = ens.solve(k); },
      {.on_done = [&progress](std::size_t done) { progress.done(done); }, .stop = [] { return interrupted(); }});

  std::vector<std::size_t> not_run;
  write_ensemble(ens, finished, not_run, out);
  std::size_t cancelled = 0;
  for (const auto& f : finished) cancelled += f && f->entry["termination"] == "cancelled";
  // As for one run: 130 only when Ctrl-C actually cut the work short.
  if (interrupted() && (cancelled > 0 || !not_run.empty())) {
    err << "hybridsim: interrupted (SIGINT): wrote " << n - not_run.size() << " of " << n << " solutions (" << cancelled
        << " cancelled, " << not_run.size() << " not started)\n";
    return kInterrupted;
  }
  return 0;
}

}  // namespace hybridsim
