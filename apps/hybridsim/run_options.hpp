#pragma once
// What `hybridsim run` is asked to do: the options of `run`
// (add_run_options) fill RunArguments, and so does a config file
// (run_config.hpp). The options of the simulators are held in the
// library's own options structs (SimulationOptions, MoreauOptions,
// ExploreLimits), whose initializers are their defaults; the program's own
// options (the model, the spans and states as texts, the outputs) are
// fields here, with their defaults as initializers.
//
// Everything else about an option (flag, run-file key, help, choices,
// checks, docs) is its one declaration in run_option_schema.hpp.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hybrid/explore.hpp"
#include "hybrid/simulation_options.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/input_limits.hpp"
#include "hybridsim/memory_budget.hpp"

namespace hybridsim {

// The progress line: `automatic` shows it only when stderr is a terminal;
// --progress / --no-progress (or `progress` in a config) force it.
enum class ProgressMode { automatic, always, never };

struct RunArguments {
  std::string config;  // --config FILE (empty: none)
  std::string model;
  std::vector<std::string> params;  // NAME=VALUE, each name once, all applied before the model validates them
  std::vector<std::string> x0;      // one text per solution; empty: the model's default state
  std::string tspan = "0,10";
  std::string jspan = "0,1000";
  std::string solver{hybrid::solver_backends().front().name};  // the registry's first back end
  // The flow integrators' options (cvode, odeint). Its `priority` is not
  // read: the option is `priority` below; `progress` is the run's own.
  hybrid::SimulationOptions simulation{};
  // Unset: the model's own default rule if it has one, else jump
  // (simulation_options in run_setup.hpp applies it once the model is known).
  std::optional<hybrid::Priority> priority;
  hybrid::MoreauOptions moreau{};  // --solver moreau; `progress` is the run's own
  bool explore = false;
  hybrid::ExploreLimits explore_limits{};
  std::string out_dir;  // --out-dir: folder of the output files (created), see docs/config.md
  std::string out_csv;
  std::string summary;
  ProgressMode progress = ProgressMode::automatic;
  int threads = 0;  // several x0: worker threads, 0 = std::thread::hardware_concurrency()
  double settle_threshold = 1e-3;
  // Bounded resources: the arcs kept (memory_budget.hpp), the --config file
  // (input_limits.hpp).
  std::uint64_t memory_budget = kDefaultMemoryBudget;
  std::uint64_t max_input_bytes = InputLimits{}.max_bytes;
};

// Declares the options of `run` (run_option_schema.hpp) on `run`, stored
// into `a`. CLI11 writes a variable only when its option is given, which is
// what makes the override rule work (merge_command_line below).
void add_run_options(CLI::App& run, RunArguments& a);

// --config FILE with other options: the file's run, then every option given
// on the command line `run_args` (the words after "run") on top of it. A
// --param adds to the file's parameters (a name given in both takes the
// command line's value); every other option replaces the file's value,
// --x0 the file's whole list of initial states.
RunArguments merge_command_line(RunArguments from_file, const std::vector<std::string>& run_args);

}  // namespace hybridsim
