#pragma once
// Every option of `hybridsim run`, declared once: its command-line flag, its
// key in a run file (table and key), its type (the field's), its default
// (the field's initial value in RunArguments; the text below is what the
// docs say), its choices, the library check of its range, its help text and
// whether the summary's "solver" object echoes it.
//
// In the manner of Drake's Serialize(Archive*): visit_run_options(v) calls
// v(info, &RunArguments::field) once per option, in the order of the run
// file's keys, and each consumer is one visitor:
//   - the CLI11 binder (run_options.cpp, add_run_options), whose help lists
//     the options in this order;
//   - the run-file reader (run_config.cpp): key lists, "did you mean",
//     types, choices and ranges; options marked `by_hand` (x0, the horizon,
//     the output paths, ...) have their own reading code there;
//   - the summary's "solver" object (run_setup.cpp, solver_json);
//   - the key table of docs/config.md (config_doc.cpp; CTest
//     docs.config_keys_are_current fails when the doc drifts).
//
// To add an option: its field (with its default) in RunArguments, and one
// v(OptionInfo{...}, &RunArguments::field) line in the block of the back
// end that uses it below. That gives it a flag, a run-file key with type,
// choice and range checks, its row in docs/config.md (regenerate with
// config_doc_tool --write docs/config.md) and, with `echo`, its place in
// the summary. Only what the simulators take from it is code of its own:
// one line in base_simulation_options or moreau_options (run_setup.cpp),
// where the command line's text becomes the library's type.
#include <string>
#include <utility>
#include <vector>

#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/run_options.hpp"

namespace hybridsim {

// Which library check a value passes (alone, the other options at their
// defaults): the one the command line reaches for the same value.
enum class OptionCheck {
  none,
  simulation,  // hybrid::SimulationOptions::validate()
  moreau,      // hybrid::MoreauOptions::validate()
  explore,     // hybrid::ExploreLimits::validate()
};

struct OptionInfo {
  std::string flag = {};   // CLI11 name: "--rtol", "model" (positional); "" = not on the command line
  std::string table = {};  // run file: "solver"; "" = the top level
  std::string key = {};    // run file: "rtol"; "" = not in a run file
  std::string help = {};   // command line
  std::string type = {};   // docs; "" = the choices, as `a`, `b`
  std::string default_text = {};  // docs
  std::vector<std::string> choices = {};
  OptionCheck check = OptionCheck::none;
  std::string solver = {};   // the back end that uses it ("" = the engine's flow integrators or all)
  std::string echo = {};     // its key in the summary's "solver" object ("" = not echoed)
  bool by_hand = false;      // run_config.cpp reads this key with its own code
  bool one_value = false;    // CLI: one value per flag (--x0 1,0 MODEL leaves MODEL positional)
  std::string cli_doc = {};  // docs' command line column ("" = `flag`)
  std::string doc_key = {};  // docs' key column ("" = table.key)
};

// The top level of a run file: the model, its parameters and states, the workers.
template <class V>
void visit_top_level_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "model", .key = "model", .help = "model name (see 'hybridsim list'); optional with --config",
               .type = "string", .default_text = "**required**", .by_hand = true, .cli_doc = "`MODEL`"},
    &A::model);
  v(OptionInfo{.flag = "--config",
               .help = "read the run from FILE.toml or FILE.json (docs/config.md); other options override the file"},
    &A::config);
  v(OptionInfo{.flag = "--param", .key = "parameters", .help = "set a parameter, NAME=VALUE (repeatable)",
               .type = "number, or string (a choice parameter, e.g. `reading = \"literal\"`)",
               .default_text = "the model's", .by_hand = true, .cli_doc = "`--param NAME=VALUE`",
               .doc_key = "parameters.NAME"},
    &A::params);
  v(OptionInfo{.flag = "--x0", .key = "x0",
               .help = "initial state: v1,v2,... or name=value,... (default: the model's); repeat for several "
                       "solutions, computed in parallel (--threads)",
               .type = "one state, or a list of states (below)", .default_text = "the model's initial state",
               .by_hand = true, .one_value = true, .cli_doc = "`--x0` (repeatable)"},
    &A::x0);
  v(OptionInfo{.flag = "--threads", .key = "threads",
               .help = "several x0: worker threads (default 0: one per core); results do not depend on it",
               .type = "integer ≥ 0", .default_text = "0 (one per core)", .by_hand = true},
    &A::threads);
  v(OptionInfo{.flag = "--progress,!--no-progress", .key = "progress",
               .help = "progress on stderr: one run over 1 s when stderr is a terminal; several x0, \"k/N solutions "
                       "done\" when stderr is a terminal or with --progress (--no-progress: never)",
               .type = "boolean", .default_text = "stderr is a terminal", .by_hand = true,
               .cli_doc = "`--progress` / `--no-progress`"},
    &A::progress);
}

// [horizon]: two texts on the command line, four keys in a file.
template <class V>
void visit_horizon_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "--tspan", .help = "T0,T1 (default 0,10)"}, &A::tspan);
  v(OptionInfo{.flag = "--jspan", .help = "J0,J1 (default 0,1000)"}, &A::jspan);
  for (const auto& [k, d] : {std::pair{"t0", "0"}, std::pair{"t", "10"}}) {
    v(OptionInfo{.table = "horizon", .key = k, .type = "number", .default_text = d, .by_hand = true,
                 .cli_doc = "`--tspan T0,T1`"},
      &A::tspan);
  }
  for (const auto& [k, d] : {std::pair{"j0", "0"}, std::pair{"j", "1000"}}) {
    v(OptionInfo{.table = "horizon", .key = k, .type = "integer", .default_text = d, .by_hand = true,
                 .cli_doc = "`--jspan J0,J1`"},
      &A::jspan);
  }
}

// [solver] name: the back end (hybrid/solvers/solver_registry.hpp).
template <class V>
void visit_backend_option(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "--solver", .table = "solver", .key = "name", .help = hybrid::solver_choices_text(),
               .default_text = "`" + std::string(hybrid::solver_backends().front().name) + "`",
               .choices = hybrid::solver_names()},
    &A::solver);
}

// [solver], CVODE's own block.
template <class V>
void visit_cvode_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "--method", .table = "solver", .key = "method", .help = "CVODE method: bdf or adams",
               .default_text = "`bdf`", .choices = {"bdf", "adams"}, .solver = "cvode"},
    &A::method);
}

// [solver], shared by the flow integrators (cvode, odeint): tolerances and the
// engine's rules on C ∩ D and for a set-valued G.
template <class V>
void visit_engine_options(V& v) {
  using A = RunArguments;
  using C = OptionCheck;
  v(OptionInfo{.flag = "--rtol", .table = "solver", .key = "rtol", .help = "relative tolerance of the flow integrator",
               .type = "number in (0, 1)", .default_text = "1e-8", .check = C::simulation},
    &A::rtol);
  v(OptionInfo{.flag = "--atol", .table = "solver", .key = "atol", .help = "absolute tolerance of the flow integrator",
               .type = "number > 0", .default_text = "1e-10", .check = C::simulation},
    &A::atol);
  v(OptionInfo{.flag = "--max-step", .table = "solver", .key = "max_step", .help = "largest internal step",
               .type = "number > 0", .default_text = "∞", .check = C::simulation},
    &A::max_step);
  v(OptionInfo{.flag = "--interior-samples", .table = "solver", .key = "interior_samples",
               .help = "guard checks inside each step (double crossings)", .type = "integer ≥ 0",
               .default_text = "0", .check = C::simulation},
    &A::interior_samples);
  v(OptionInfo{.flag = "--priority", .table = "solver", .key = "priority",
               .help = "rule on C ∩ D: jump, flow, random (one draw per visit), or model (the model's own rule); "
                       "default: the model's rule if it has one, else jump",
               .default_text = "the model's rule, else `jump`", .choices = {"jump", "flow", "random", "model"}},
    &A::priority);
  v(OptionInfo{.flag = "--jump-probability", .table = "solver", .key = "jump_probability",
               .help = "random priority: probability of jumping on C ∩ D", .type = "number in [0, 1]",
               .default_text = "0.5", .check = C::simulation},
    &A::jump_probability);
  v(OptionInfo{.flag = "--seed", .table = "solver", .key = "seed",
               .help = "seed of the random priority and random jump selection",
               .type = "integer ≥ 0 (up to 2⁶³ − 1)", .default_text = "0"},
    &A::seed);
  v(OptionInfo{.flag = "--jump-selection", .table = "solver", .key = "jump_selection",
               .help = "successor of a set-valued G: first or random", .default_text = "`first`",
               .choices = {"first", "random"}},
    &A::jump_selection);
}

// [solver], Moreau time stepping's own block (echoed in the summary).
template <class V>
void visit_moreau_options(V& v) {
  using A = RunArguments;
  using C = OptionCheck;
  v(OptionInfo{.flag = "--dt", .table = "solver", .key = "h", .help = "Moreau: fixed step size",
               .type = "number > 0 (Moreau step)", .default_text = "1e-3", .check = C::moreau, .solver = "moreau",
               .echo = "dt"},
    &A::dt);
  v(OptionInfo{.flag = "--moreau-variant", .table = "solver", .key = "variant",
               .help = "Moreau: algorithm1, prox or theta", .default_text = "`prox`",
               .choices = {"algorithm1", "prox", "theta"}, .solver = "moreau", .echo = "variant"},
    &A::moreau_variant);
  v(OptionInfo{.flag = "--theta", .table = "solver", .key = "theta",
               .help = "Moreau theta variant: implicitness in [0.5, 1]", .type = "number in [0.5, 1]",
               .default_text = "0.5", .check = C::moreau, .solver = "moreau", .echo = "theta"},
    &A::theta);
  v(OptionInfo{.flag = "--sample-every", .table = "solver", .key = "sample_every",
               .help = "Moreau: keep every N-th step (jumps always kept)", .type = "integer ≥ 1",
               .default_text = "1", .check = C::moreau, .solver = "moreau", .echo = "sample_every"},
    &A::sample_every);
}

// [explore]: every maximal solution of a set-valued G.
template <class V>
void visit_explore_options(V& v) {
  using A = RunArguments;
  using C = OptionCheck;
  v(OptionInfo{.flag = "--explore", .table = "explore", .key = "enabled",
               .help = "enumerate every maximal solution of a set-valued G (up to --jspan)", .type = "boolean",
               .default_text = "false"},
    &A::explore);
  v(OptionInfo{.flag = "--explore-priority", .table = "explore", .key = "branch_on_priority",
               .help = "with --explore: also branch on flow/jump at C ∩ D", .type = "boolean",
               .default_text = "false"},
    &A::explore_priority);
  v(OptionInfo{.flag = "--max-solutions", .table = "explore", .key = "max_solutions",
               .help = "bound on the solutions --explore returns", .type = "integer > 0", .default_text = "1000",
               .check = C::explore},
    &A::max_solutions);
}

// [output]: paths, checked against each other by run_config.cpp.
template <class V>
void visit_output_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "--out-dir", .table = "output", .key = "dir",
               .help = "folder for --out and --summary (created; default names solution.csv, summary.json)",
               .type = "string", .default_text = "none", .by_hand = true},
    &A::out_dir);
  v(OptionInfo{.flag = "--out", .table = "output", .key = "csv",
               .help = "write the solution as CSV (t,j,components); several x0: FILE.<k>.csv", .type = "string",
               .default_text = "none (no CSV)", .by_hand = true},
    &A::out_csv);
  v(OptionInfo{.flag = "--summary", .table = "output", .key = "summary", .help = "write a JSON summary",
               .type = "string", .default_text = "none (no summary)", .by_hand = true},
    &A::summary);
  v(OptionInfo{.flag = "--settle-threshold", .table = "output", .key = "settle_threshold",
               .help = "settling time threshold on |x|_A (default 1e-3)", .type = "number > 0",
               .default_text = "1e-3", .by_hand = true},
    &A::settle_threshold);
}

// Every option, in the run file's order (the order of its key lists, of
// the docs' table and of `run --help`).
template <class V>
void visit_run_options(V&& v) {
  visit_top_level_options(v);
  visit_horizon_options(v);
  visit_backend_option(v);
  visit_cvode_options(v);
  visit_engine_options(v);
  visit_moreau_options(v);
  visit_explore_options(v);
  visit_output_options(v);
}

// The declaration of `flag` ("--moreau-variant"), for another command's
// option of the same meaning (compare's choices); throws std::logic_error
// for an undeclared flag.
OptionInfo declared_option(const std::string& flag);

}  // namespace hybridsim
