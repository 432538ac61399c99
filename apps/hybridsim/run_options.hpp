#pragma once
// What `hybridsim run` is asked to do, as the command line gives it: the
// options of `run` (add_run_options) fill RunArguments, and so does a
// config file (run_config.hpp). Values stay in the command line's form
// (texts for spans and states) so that both go through the same checks.
//
// A field's initializer is the option's default; everything else about an
// option (flag, run-file key, help, checks, docs) is its one declaration in
// run_option_schema.hpp.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/simulation_options.hpp"
#include "hybrid/solvers/solver_registry.hpp"

namespace hybridsim {

// The progress line: `automatic` shows it only when stderr is a terminal;
// --progress / --no-progress (or `progress` in a config) force it.
enum class ProgressMode { automatic, always, never };

struct RunArguments {
  std::string config;  // --config FILE (empty: none)
  std::string model;
  std::vector<std::string> params;  // NAME=VALUE, applied in order (the last one of a name wins)
  std::vector<std::string> x0;      // one text per solution; empty: the model's default state
  std::string tspan = "0,10";
  std::string jspan = "0,1000";
  double rtol = hybrid::SimulationOptions{}.rtol;
  double atol = hybrid::SimulationOptions{}.atol;
  double max_step = hybrid::SimulationOptions{}.max_step;
  std::string priority;  // empty: the model's default, else jump
  std::string method = "bdf";
  int interior_samples = 0;
  std::string out_dir;  // --out-dir: folder of the output files (created), see docs/config.md
  std::string out_csv;
  std::string summary;
  std::uint64_t seed = 0;
  double jump_probability = 0.5;
  std::string jump_selection = "first";
  bool explore = false;
  bool explore_priority = false;
  long max_solutions = 1000;
  ProgressMode progress = ProgressMode::automatic;
  int threads = 0;  // several x0: worker threads, 0 = std::thread::hardware_concurrency()
  std::string solver{hybrid::solver_backends().front().name};  // the registry's first back end
  double dt = 1e-3;
  std::string moreau_variant = "prox";
  double theta = 0.5;
  long sample_every = 1;
  double settle_threshold = 1e-3;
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
