#include "hybridsim/run_options.hpp"

#include "hybrid/errors.hpp"

namespace hybridsim {

void add_run_options(CLI::App& run, RunArguments& a) {
  // Not required by CLI11: with --config the model may come from the file
  // (run_command.cpp says what is missing).
  run.add_option("model", a.model, "model name (see 'hybridsim list'); optional with --config");
  run.add_option("--config", a.config,
                 "read the run from FILE.toml or FILE.json (docs/config.md); other options override the file");
  run.add_option("--param", a.params, "set a parameter, NAME=VALUE (repeatable)");
  // One value per --x0 (allow_extra_args(false)), so `--x0 1,0 MODEL` still
  // reads MODEL as the model; repeated, it gives several solutions.
  run.add_option("--x0", a.x0,
                 "initial state: v1,v2,... or name=value,... (default: the model's); repeat for several "
                 "solutions, computed in parallel (--threads)")
      ->allow_extra_args(false);
  run.add_option("--tspan", a.tspan, "T0,T1 (default 0,10)");
  run.add_option("--jspan", a.jspan, "J0,J1 (default 0,1000)");
  run.add_option("--rtol", a.rtol, "relative tolerance of the flow integrator");
  run.add_option("--atol", a.atol, "absolute tolerance of the flow integrator");
  run.add_option("--max-step", a.max_step, "largest internal step");
  run.add_option("--priority", a.priority,
                 "rule on C ∩ D: jump, flow, random (one draw per visit), or model (the model's own rule); "
                 "default: the model's rule if it has one, else jump")
      ->check(CLI::IsMember({"jump", "flow", "random", "model"}));
  run.add_flag("--explore-priority", a.explore_priority, "with --explore: also branch on flow/jump at C ∩ D");
  run.add_option("--jump-probability", a.jump_probability, "random priority: probability of jumping on C ∩ D");
  run.add_option("--seed", a.seed, "seed of the random priority and random jump selection")
      ->check(CLI::Validator(
          [](std::string& text) {
            // CLI11 would wrap "-1" around to 2^64 - 1.
            return text.find('-') == std::string::npos ? std::string()
                                                       : "must be an integer >= 0, got '" + text + "'";
          },
          "UINT"));
  run.add_option("--jump-selection", a.jump_selection, "successor of a set-valued G: first or random")
      ->check(CLI::IsMember({"first", "random"}));
  run.add_flag("--explore", a.explore, "enumerate every maximal solution of a set-valued G (up to --jspan)");
  run.add_option("--max-solutions", a.max_solutions, "bound on the solutions --explore returns");
  run.add_flag_function(
      "--progress,!--no-progress",
      [&a](std::int64_t n) { a.progress = n > 0 ? ProgressMode::always : n < 0 ? ProgressMode::never : a.progress; },
      "progress on stderr: one run over 1 s when stderr is a terminal; several x0, \"k/N solutions done\" "
      "when stderr is a terminal or with --progress (--no-progress: never)");
  run.add_option("--threads", a.threads,
                 "several x0: worker threads (default 0: one per core); results do not depend on it");
  run.add_option("--solver", a.solver,
                 "cvode (event location by rootfinding), odeint (Dormand-Prince), or moreau (relay inclusions)")
      ->check(CLI::IsMember({"cvode", "odeint", "moreau"}));
  run.add_option("--dt", a.dt, "Moreau: fixed step size");
  run.add_option("--moreau-variant", a.moreau_variant, "Moreau: algorithm1, prox or theta")
      ->check(CLI::IsMember({"algorithm1", "prox", "theta"}));
  run.add_option("--theta", a.theta, "Moreau theta variant: implicitness in [0.5, 1]");
  run.add_option("--sample-every", a.sample_every, "Moreau: keep every N-th step (jumps always kept)");
  run.add_option("--settle-threshold", a.settle_threshold, "settling time threshold on |x|_A (default 1e-3)");
  run.add_option("--method", a.method, "CVODE method: bdf or adams")->check(CLI::IsMember({"bdf", "adams"}));
  run.add_option("--interior-samples", a.interior_samples, "guard checks inside each step (double crossings)");
  run.add_option("--out-dir", a.out_dir,
                 "folder for --out and --summary (created; default names solution.csv, summary.json)");
  run.add_option("--out", a.out_csv, "write the solution as CSV (t,j,components); several x0: FILE.<k>.csv");
  run.add_option("--summary", a.summary, "write a JSON summary");
}

RunArguments merge_command_line(RunArguments from_file, const std::vector<std::string>& run_args) {
  const std::vector<std::string> file_params = from_file.params;
  // Parse the same words again, this time into the file's values: only
  // the options actually given overwrite them. The first parse (in
  // hybridsim_main) has already accepted these words.
  CLI::App again{"hybridsim run"};
  add_run_options(again, from_file);
  std::vector<std::string> reversed(run_args.rbegin(), run_args.rend());
  again.parse(reversed);
  if (again.get_option("--param")->count() > 0) {
    from_file.params.insert(from_file.params.begin(), file_params.begin(), file_params.end());
  }
  return from_file;
}

}  // namespace hybridsim
