#pragma once
// Every option of `hybridsim run`, declared once: its command-line flag, its
// key in a run file (table and key), the field that holds it (which gives
// its type, its default and, for a field of a library options struct, its
// range check: that struct's validate()), its choices, its help text and
// whether the summary's "solver" object echoes it.
//
// In the manner of Drake's Serialize(Archive*): visit_run_options(v) calls
// v(info, field) once per option, in the order of the run file's keys,
// where `field` (option_field.hpp) says where the value lives, and each
// consumer is one visitor:
//   - the CLI11 binder (run_options.cpp, add_run_options), whose help lists
//     the options in this order;
//   - the run-file reader (run_config.cpp): key lists, "did you mean",
//     types, choices and ranges; options marked `by_hand` (x0, the horizon,
//     the output paths, ...) have their own reading code there;
//   - the summary's "solver" object (run_setup.cpp, solver_json);
//   - the key table of docs/config.md (config_doc.cpp; CTest
//     docs.config_keys_are_current fails when the doc drifts), whose
//     default column is the field's default value unless the declaration
//     says otherwise (default_text).
//
// To add an option of a simulator, two steps:
//   1. its field in the library's options struct (hybrid::SimulationOptions,
//      hybrid::MoreauOptions or hybrid::ExploreLimits), with its default as
//      the initializer and its range check in that struct's validate();
//   2. one line in the block of the back end that uses it below:
//        v(OptionInfo{.flag = "--my-option", .table = "solver", .key = "my_option",
//                     .help = "...", .type = "number > 0"},
//          in_simulation(&hybrid::SimulationOptions::my_option));
//      (in_moreau(...) or in_explore(...) for the other structs; a choice
//      gives its table, in_simulation(&S::field, {{"text", value}, ...}),
//      and no .type; .echo = "key" puts it in the summary's "solver"
//      object). The field's type is double, int, long, std::uint64_t,
//      bool, std::string, an enum with its choices, or std::optional<double>
//      with what unset means: in_simulation(&S::field, "scaled per atom")
//      (the docs' default; the summary echoes unset as null).
// That gives it a flag, a run-file key with type, choice and range checks,
// its value in the simulator's options (no conversion code: the run hands
// the struct over), its docs row and, with `echo`, its place in the
// summary. What follows is generated or counted, not written: rewrite the
// docs' table with config_doc_tool --write docs/config.md (CTest
// docs.config_keys_are_current), and OptionSchema.FlagsAndKeysAreUnique
// counts one more flag and key.
//
// An option of the program itself (not of a simulator) is a field of
// RunArguments with its default, bound with own(&RunArguments::x).
#include <string>
#include <utility>
#include <vector>

#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/option_field.hpp"
#include "hybridsim/run_options.hpp"

namespace hybridsim {

struct OptionInfo {
  std::string flag = {};          // CLI11 name: "--rtol", "model" (positional); "" = not on the command line
  std::string table = {};         // run file: "solver"; "" = the top level
  std::string key = {};           // run file: "rtol"; "" = not in a run file
  std::string help = {};          // command line
  std::string type = {};          // docs; "" = the choices, as `a`, `b`
  std::string default_text = {};  // docs; "" = the field's default value (default_text_of)
  std::string solver = {};        // the back end that uses it ("" = the engine's flow integrators or all)
  std::string echo = {};          // its key in the summary's "solver" object ("" = not echoed)
  bool by_hand = false;           // run_config.cpp reads this key with its own code
  bool one_value = false;         // CLI: one value per flag (--x0 1,0 MODEL leaves MODEL positional)
  std::string cli_doc = {};       // docs' command line column ("" = `flag`)
  std::string doc_key = {};       // docs' key column ("" = table.key)
};

// The top level of a run file: the model, its parameters and states, the workers.
template <class V>
void visit_top_level_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "model",
               .key = "model",
               .help = "model name (see 'hybridsim list'); optional with --config",
               .type = "string",
               .default_text = "**required**",
               .by_hand = true,
               .cli_doc = "`MODEL`"},
    own(&A::model));
  v(OptionInfo{.flag = "--config",
               .help = "read the run from FILE.toml or FILE.json (docs/config.md); other options override the file"},
    own(&A::config));
  v(OptionInfo{.flag = "--param",
               .key = "parameters",
               .help = "set a parameter, NAME=VALUE (repeatable)",
               .type = "number, or string (a choice parameter, e.g. `reading = \"literal\"`)",
               .default_text = "the model's",
               .by_hand = true,
               .cli_doc = "`--param NAME=VALUE`",
               .doc_key = "parameters.NAME"},
    own(&A::params));
  v(OptionInfo{.flag = "--x0",
               .key = "x0",
               .help = "initial state: v1,v2,... or name=value,... (default: the model's); repeat for several "
                       "solutions, computed in parallel (--threads)",
               .type = "one state, or a list of states (below)",
               .default_text = "the model's initial state",
               .by_hand = true,
               .one_value = true,
               .cli_doc = "`--x0` (repeatable)"},
    own(&A::x0));
  v(OptionInfo{.flag = "--threads",
               .key = "threads",
               .help = "several x0: worker threads (default 0: one per core); results do not depend on it",
               .type = "integer ≥ 0",
               .default_text = "0 (one per core)",
               .by_hand = true},
    own(&A::threads));
  v(OptionInfo{.flag = "--progress,!--no-progress",
               .key = "progress",
               .help = "progress on stderr: one run over 1 s when stderr is a terminal; several x0, \"k/N solutions "
                       "done\" when stderr is a terminal or with --progress (--no-progress: never)",
               .type = "boolean",
               .default_text = "stderr is a terminal",
               .by_hand = true,
               .cli_doc = "`--progress` / `--no-progress`"},
    own(&A::progress));
}

// [horizon]: two texts on the command line, four keys in a file (their
// defaults are in the texts' initializers, "0,10" and "0,1000").
template <class V>
void visit_horizon_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "--tspan", .help = "T0,T1 (default 0,10)"}, own(&A::tspan));
  v(OptionInfo{.flag = "--jspan", .help = "J0,J1 (default 0,1000)"}, own(&A::jspan));
  for (const auto& [k, d] : {std::pair{"t0", "0"}, std::pair{"t", "10"}}) {
    v(OptionInfo{.table = "horizon",
                 .key = k,
                 .type = "number",
                 .default_text = d,
                 .by_hand = true,
                 .cli_doc = "`--tspan T0,T1`"},
      own(&A::tspan));
  }
  for (const auto& [k, d] : {std::pair{"j0", "0"}, std::pair{"j", "1000"}}) {
    v(OptionInfo{.table = "horizon",
                 .key = k,
                 .type = "integer",
                 .default_text = d,
                 .by_hand = true,
                 .cli_doc = "`--jspan J0,J1`"},
      own(&A::jspan));
  }
}

// The back ends' names, as choices of --solver (hybrid/solvers/solver_registry.hpp).
inline std::vector<Choice<std::string>> solver_name_choices() {
  std::vector<Choice<std::string>> choices;
  for (const auto& name : hybrid::solver_names()) choices.push_back({name, name});
  return choices;
}

// [solver] name: the back end (the registry's first is the default).
template <class V>
void visit_backend_option(V& v) {
  v(OptionInfo{.flag = "--solver", .table = "solver", .key = "name", .help = hybrid::solver_choices_text()},
    own(&RunArguments::solver, solver_name_choices()));
}

// [solver], CVODE's own block.
template <class V>
void visit_cvode_options(V& v) {
  using S = hybrid::SimulationOptions;
  using hybrid::FlowMethod;
  v(OptionInfo{.flag = "--method",
               .table = "solver",
               .key = "method",
               .help = "CVODE method: bdf or adams",
               .solver = "cvode"},
    in_simulation(&S::method, {{"bdf", FlowMethod::bdf}, {"adams", FlowMethod::adams}}));
}

// [solver], shared by the flow integrators (cvode, odeint): tolerances and the
// engine's rules on C ∩ D and for a set-valued G.
template <class V>
void visit_engine_options(V& v) {
  using S = hybrid::SimulationOptions;
  using hybrid::AfterLastJump;
  using hybrid::JumpSelection;
  using hybrid::Priority;
  v(OptionInfo{.flag = "--rtol",
               .table = "solver",
               .key = "rtol",
               .help = "relative tolerance of the flow integrator",
               .type = "number in (0, 1)"},
    in_simulation(&S::rtol));
  v(OptionInfo{.flag = "--atol",
               .table = "solver",
               .key = "atol",
               .help = "absolute tolerance of the flow integrator",
               .type = "number > 0"},
    in_simulation(&S::atol));
  v(OptionInfo{.flag = "--max-step",
               .table = "solver",
               .key = "max_step",
               .help = "largest internal step",
               .type = "number > 0"},
    in_simulation(&S::max_step));
  v(OptionInfo{.flag = "--interior-samples",
               .table = "solver",
               .key = "interior_samples",
               .help = "extra guard checks at N points inside each step (a guard entered and left inside one step is "
                       "found without them)",
               .type = "integer ≥ 0"},
    in_simulation(&S::interior_samples));
  v(OptionInfo{.flag = "--set-tolerance",
               .table = "solver",
               .key = "set_tolerance",
               .help = "membership tolerance of every atom of C and D, absolute (default: scaled per atom)",
               .type = "number ≥ 0",
               .echo = "set_tolerance"},
    in_simulation(&S::set_tolerance, "scaled per atom"));
  // Not SimulationOptions::priority: unset (the default) means the model's
  // rule, which is known only once the model is (simulation_options).
  v(OptionInfo{.flag = "--priority",
               .table = "solver",
               .key = "priority",
               .help = "rule on C ∩ D: jump, flow, random (one draw per visit), or model (the model's own rule); "
                       "default: the model's rule if it has one, else jump",
               .default_text = "the model's rule, else `jump`"},
    own(&RunArguments::priority, {{"jump", Priority::jump},
                                  {"flow", Priority::flow},
                                  {"random", Priority::random},
                                  {"model", Priority::model}}));
  v(OptionInfo{.flag = "--jump-probability",
               .table = "solver",
               .key = "jump_probability",
               .help = "random priority: probability of jumping on C ∩ D",
               .type = "number in [0, 1]"},
    in_simulation(&S::jump_probability));
  v(OptionInfo{.flag = "--seed",
               .table = "solver",
               .key = "seed",
               .help = "seed of the random priority and random jump selection",
               .type = "integer ≥ 0 (up to 2⁶³ − 1)"},
    in_simulation(&S::seed));
  v(OptionInfo{.flag = "--jump-selection",
               .table = "solver",
               .key = "jump_selection",
               .help = "successor of a set-valued G: first or random"},
    in_simulation(&S::jump_selection, {{"first", JumpSelection::first}, {"random", JumpSelection::random}}));
  v(OptionInfo{.flag = "--zeno-jumps",
               .table = "solver",
               .key = "zeno_jumps",
               .help = "Zeno suspicion: this many consecutive jumps, at most --zeno-flow-time apart, end the run",
               .type = "integer > 0"},
    in_simulation(&S::zeno_jumps));
  v(OptionInfo{.flag = "--zeno-flow-time",
               .table = "solver",
               .key = "zeno_flow_time",
               .help = "Zeno suspicion: largest flow time between two jumps that counts as consecutive",
               .type = "number ≥ 0"},
    in_simulation(&S::zeno_flow_time));
  v(OptionInfo{.flag = "--output-step",
               .table = "solver",
               .key = "output_step",
               .help = "output grid: samples at T0 + k*DT inside every flow interval, from the dense output (0: none)",
               .type = "number ≥ 0 (0: no grid)",
               .echo = "output_step"},
    in_simulation(&S::output_step));
  v(OptionInfo{.flag = "--after-last-jump",
               .table = "solver",
               .key = "after_last_jump",
               .help = "after the last jump JSPAN allows: flow (on until a jump is due again) or stop (at once, "
                       "HyEQ's rule)",
               .echo = "after_last_jump"},
    in_simulation(&S::after_last_jump, {{"flow", AfterLastJump::flow}, {"stop", AfterLastJump::stop}}));
}

// [solver], Moreau time stepping's own block (echoed in the summary).
template <class V>
void visit_moreau_options(V& v) {
  using M = hybrid::MoreauOptions;
  using hybrid::MoreauVariant;
  v(OptionInfo{.flag = "--dt",
               .table = "solver",
               .key = "h",
               .help = "Moreau: fixed step size",
               .type = "number > 0 (Moreau step)",
               .solver = "moreau",
               .echo = "dt"},
    in_moreau(&M::h));
  v(OptionInfo{.flag = "--moreau-variant",
               .table = "solver",
               .key = "variant",
               .help = "Moreau: algorithm1, prox or theta",
               .solver = "moreau",
               .echo = "variant"},
    in_moreau(&M::variant, choices_of(hybrid::moreau_variant_names())));
  v(OptionInfo{.flag = "--theta",
               .table = "solver",
               .key = "theta",
               .help = "Moreau theta variant: implicitness in [0.5, 1]",
               .type = "number in [0.5, 1]",
               .solver = "moreau",
               .echo = "theta"},
    in_moreau(&M::theta));
  v(OptionInfo{.flag = "--sample-every",
               .table = "solver",
               .key = "sample_every",
               .help = "Moreau: keep every N-th step (jumps always kept)",
               .type = "integer ≥ 1",
               .solver = "moreau",
               .echo = "sample_every"},
    in_moreau(&M::sample_every));
}

// [explore]: every maximal solution of a set-valued G.
template <class V>
void visit_explore_options(V& v) {
  using E = hybrid::ExploreLimits;
  v(OptionInfo{.flag = "--explore",
               .table = "explore",
               .key = "enabled",
               .help = "enumerate every maximal solution of a set-valued G (up to --jspan)",
               .type = "boolean"},
    own(&RunArguments::explore));
  v(OptionInfo{.flag = "--explore-priority",
               .table = "explore",
               .key = "branch_on_priority",
               .help = "with --explore: also branch on flow/jump at C ∩ D",
               .type = "boolean"},
    in_explore(&E::branch_on_priority));
  v(OptionInfo{.flag = "--max-solutions",
               .table = "explore",
               .key = "max_solutions",
               .help = "bound on the solutions --explore returns",
               .type = "integer > 0"},
    in_explore(&E::max_solutions));
}

// [output]: paths, checked against each other by run_config.cpp.
template <class V>
void visit_output_options(V& v) {
  using A = RunArguments;
  v(OptionInfo{.flag = "--out-dir",
               .table = "output",
               .key = "dir",
               .help = "folder for --out and --summary (created; default names solution.csv, summary.json)",
               .type = "string",
               .default_text = "none",
               .by_hand = true},
    own(&A::out_dir));
  v(OptionInfo{.flag = "--out",
               .table = "output",
               .key = "csv",
               .help = "write the solution as CSV (t,j,components); several x0: FILE.<k>.csv",
               .type = "string",
               .default_text = "none (no CSV)",
               .by_hand = true},
    own(&A::out_csv));
  v(OptionInfo{.flag = "--summary",
               .table = "output",
               .key = "summary",
               .help = "write a JSON summary",
               .type = "string",
               .default_text = "none (no summary)",
               .by_hand = true},
    own(&A::summary));
  v(OptionInfo{.flag = "--settle-threshold",
               .table = "output",
               .key = "settle_threshold",
               .help = "settling time threshold on |x|_A (default 1e-3)",
               .type = "number > 0",
               .by_hand = true},
    own(&A::settle_threshold));
  // Bounded resources (command line only: the file is read under the limit).
  v(OptionInfo{.flag = "--memory-budget",
               .help = "refuse a run whose kept arcs would exceed this many bytes (default 4 GiB)"},
    own(&A::memory_budget));
  v(OptionInfo{.flag = "--max-input-bytes",
               .help = "refuse a --config file larger than this many bytes (default 1 GiB)"},
    own(&A::max_input_bytes));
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

// The choices declared for `flag` ("--moreau-variant"), for another
// command's option of the same meaning (compare's); throws std::logic_error
// for an undeclared flag or one that is not a choice.
std::vector<std::string> declared_choices(const std::string& flag);

}  // namespace hybridsim
