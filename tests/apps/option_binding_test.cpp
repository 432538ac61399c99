// The declarations of `run` bind to the library's option structs
// (apps/hybridsim/option_field.hpp): the command line and a run file write
// hybrid::SimulationOptions / MoreauOptions / ExploreLimits fields
// directly, choice tables map texts to the library's enums, the docs'
// defaults are the library's initializers, and the summary names the
// integrator of the run's method, also for several x0.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybrid/models/registry.hpp"
#include "hybridsim/config_doc.hpp"
#include "hybridsim/option_field.hpp"
#include "hybridsim/run_config.hpp"
#include "hybridsim/run_option_schema.hpp"
#include "hybridsim/run_setup.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::file_bytes;
using hybrid::test_support::hybridsim;

// The expected texts are the definition's: the shortest digits that read
// back, exponent unpadded, the shorter form (fixed on a tie).
TEST(OptionField, ShortestText) {
  EXPECT_EQ(hybridsim::shortest_text(1e-8), "1e-8");
  EXPECT_EQ(hybridsim::shortest_text(1e-10), "1e-10");
  EXPECT_EQ(hybridsim::shortest_text(1e-3), "1e-3");  // not 0.001: one character shorter
  EXPECT_EQ(hybridsim::shortest_text(0.5), "0.5");
  EXPECT_EQ(hybridsim::shortest_text(10.0), "10");  // not 1e1
  EXPECT_EQ(hybridsim::shortest_text(0.0), "0");
  EXPECT_EQ(hybridsim::shortest_text(-2.5), "-2.5");
  EXPECT_EQ(hybridsim::shortest_text(1e20), "1e20");
  EXPECT_EQ(hybridsim::shortest_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(hybridsim::shortest_text(std::numeric_limits<double>::infinity()), "∞");
  EXPECT_EQ(hybridsim::shortest_text(-std::numeric_limits<double>::infinity()), "-∞");
  for (double v : {1e-300, 123.456, 6.02214076e23, std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min()}) {
    EXPECT_EQ(std::strtod(hybridsim::shortest_text(v).c_str(), nullptr), v) << v;
  }
}

// A declaration bound to a library field never spells its default (it
// would drift from the library's initializer); every documented key has a
// default in the table.
TEST(OptionSchema, LibraryFieldsTakeTheirDefaultsFromTheLibrary) {
  int library_fields = 0;
  hybridsim::visit_run_options([&](const hybridsim::OptionInfo& o, const auto& field) {
    if constexpr (requires { field.at.options; }) {
      ++library_fields;
      EXPECT_EQ(o.default_text, "") << o.flag;
      EXPECT_NE(hybridsim::default_text_of(field), "") << o.flag;
    }
    if (!o.key.empty()) {
      EXPECT_FALSE(o.default_text.empty() && hybridsim::default_text_of(field).empty()) << o.key;
    }
  });
  EXPECT_EQ(library_fields, 19);  // 13 of SimulationOptions, 4 of MoreauOptions, 2 of ExploreLimits
  using S = hybrid::SimulationOptions;
  EXPECT_EQ(hybridsim::default_text_of(hybridsim::in_simulation(&S::rtol)),
            hybridsim::shortest_text(hybrid::SimulationOptions{}.rtol));
  EXPECT_EQ(hybridsim::default_text_of(hybridsim::in_simulation(&S::max_step)), "∞");
  EXPECT_EQ(hybridsim::default_text_of(hybridsim::in_moreau(&hybrid::MoreauOptions::h)), "1e-3");
  // An optional number: the unset text while the library leaves it unset.
  EXPECT_EQ(hybridsim::default_text_of(hybridsim::in_simulation(&S::set_tolerance, "scaled per atom")),
            "scaled per atom");
  const std::string t = hybridsim::config_key_table();
  EXPECT_NE(t.find("| `solver.variant` | `algorithm1`, `prox`, `theta` | `prox` | `--moreau-variant` |\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| `explore.max_solutions` | integer > 0 | 1000 | `--max-solutions` |\n"), std::string::npos);
  EXPECT_NE(t.find("| `solver.max_step` | number > 0 | ∞ | `--max-step` |\n"), std::string::npos);
}

// Each table: unique texts, text ↔ value both ways, the default in it.
TEST(OptionSchema, ChoiceTablesMapTextsToValues) {
  std::vector<std::string> choice_flags;
  hybridsim::visit_run_options([&](const hybridsim::OptionInfo& o, const auto& field) {
    if (!field.is_choice()) return;
    choice_flags.push_back(o.flag);
    const auto texts = field.choice_texts();
    EXPECT_EQ(std::set<std::string>(texts.begin(), texts.end()).size(), texts.size()) << o.flag;
    for (const auto& text : texts) {
      ASSERT_NE(field.value_of(text), nullptr) << text;
      EXPECT_EQ(field.text_of(*field.value_of(text)), text) << o.flag;
    }
    EXPECT_EQ(field.value_of("no such choice"), nullptr);
  });
  EXPECT_EQ(choice_flags, (std::vector<std::string>{"--solver", "--method", "--priority", "--jump-selection",
                                                    "--after-last-jump", "--moreau-variant"}));
  // compare reads its --moreau-variant with the library's parser: same names.
  for (const auto& text : hybridsim::declared_choices("--moreau-variant")) {
    EXPECT_EQ(hybrid::to_string(hybrid::moreau_variant_from_string(text)), text);
  }
  EXPECT_EQ(hybridsim::declared_choices("--method"), (std::vector<std::string>{"bdf", "adams"}));
  EXPECT_THROW(hybridsim::declared_choices("--rtol"), std::logic_error);
  EXPECT_THROW(hybridsim::declared_choices("--no-such-flag"), std::logic_error);
}

void expect_library_fields_set(const hybridsim::RunArguments& a) {
  EXPECT_EQ(a.simulation.rtol, 1e-6);
  EXPECT_EQ(a.simulation.max_step, 0.25);
  EXPECT_EQ(a.simulation.interior_samples, 3);
  EXPECT_EQ(a.simulation.method, hybrid::FlowMethod::adams);
  EXPECT_EQ(a.priority, hybrid::Priority::flow);
  EXPECT_EQ(a.simulation.jump_probability, 0.25);
  EXPECT_EQ(a.simulation.seed, 9u);
  EXPECT_EQ(a.simulation.jump_selection, hybrid::JumpSelection::random);
  EXPECT_EQ(a.simulation.set_tolerance, std::optional<double>(1e-7));
  EXPECT_EQ(a.simulation.zeno_jumps, 50);
  EXPECT_EQ(a.simulation.zeno_flow_time, 1e-6);
  EXPECT_EQ(a.simulation.output_step, 0.05);
  EXPECT_EQ(a.simulation.after_last_jump, hybrid::AfterLastJump::stop);
  EXPECT_EQ(a.moreau.h, 2e-3);
  EXPECT_EQ(a.moreau.variant, hybrid::MoreauVariant::theta);
  EXPECT_EQ(a.moreau.theta, 0.75);
  EXPECT_EQ(a.moreau.sample_every, 4);
  EXPECT_TRUE(a.explore);
  EXPECT_TRUE(a.explore_limits.branch_on_priority);
  EXPECT_EQ(a.explore_limits.max_solutions, 3);
  // What was not given keeps the library's default.
  EXPECT_EQ(a.simulation.atol, hybrid::SimulationOptions{}.atol);
  EXPECT_EQ(a.moreau.set_tolerance, hybrid::MoreauOptions{}.set_tolerance);
}

TEST(OptionBinding, CommandLineWritesTheLibrarysFields) {
  hybridsim::RunArguments a;
  CLI::App run{"run"};
  hybridsim::add_run_options(run, a);
  run.parse(
      "bouncing_ball --rtol 1e-6 --max-step 0.25 --interior-samples 3 --method adams --priority flow "
      "--jump-probability 0.25 --seed 9 --jump-selection random --dt 2e-3 --moreau-variant theta "
      "--theta 0.75 --sample-every 4 --explore --explore-priority --max-solutions 3 --set-tolerance 1e-7 "
      "--zeno-jumps 50 --zeno-flow-time 1e-6 --output-step 0.05 --after-last-jump stop",
      false);
  expect_library_fields_set(a);
  hybridsim::RunArguments none;
  CLI::App bare{"run"};
  hybridsim::add_run_options(bare, none);
  bare.parse("bouncing_ball", false);
  EXPECT_FALSE(none.priority.has_value());                  // the model's rule
  EXPECT_FALSE(none.simulation.set_tolerance.has_value());  // scaled per atom
  EXPECT_EQ(none.simulation.method, hybrid::FlowMethod::bdf);
}

TEST(OptionBinding, RunFileWritesTheLibrarysFields) {
  const auto a = hybridsim::parse_run_config(R"(model = "bouncing_ball"
[solver]
rtol = 1e-6
max_step = 0.25
interior_samples = 3
method = "adams"
priority = "flow"
jump_probability = 0.25
seed = 9
jump_selection = "random"
set_tolerance = 1e-7
zeno_jumps = 50
zeno_flow_time = 1e-6
output_step = 0.05
after_last_jump = "stop"
h = 2e-3
variant = "theta"
theta = 0.75
sample_every = 4
[explore]
enabled = true
branch_on_priority = true
max_solutions = 3
)",
                                             hybridsim::ConfigFormat::toml, "bind.toml");
  expect_library_fields_set(a);
  const auto b = hybridsim::parse_run_config(R"({"model": "bouncing_ball"})", hybridsim::ConfigFormat::json, "b.json");
  EXPECT_FALSE(b.priority.has_value());
  EXPECT_FALSE(b.simulation.set_tolerance.has_value());
}

// Unset --priority: the model's own default rule, else jump; a given one wins.
TEST(OptionBinding, PriorityRule) {
  hybridsim::RunArguments a;
  const auto ball = hybrid::models::make_model("bouncing_ball");
  const auto automaton = hybrid::models::make_model("hdelta-coulomb");
  EXPECT_EQ(hybridsim::simulation_options(a, *ball).priority, hybrid::Priority::jump);
  EXPECT_EQ(hybridsim::simulation_options(a, *automaton).priority, hybrid::Priority::model);
  a.priority = hybrid::Priority::flow;
  EXPECT_EQ(hybridsim::simulation_options(a, *ball).priority, hybrid::Priority::flow);
  EXPECT_EQ(hybridsim::simulation_options(a, *automaton).priority, hybrid::Priority::flow);
}

std::string solver_name(std::vector<std::string> args, const std::string& summary) {
  args.insert(args.end(), {"--summary", summary});
  const CliRun r = hybridsim(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(file_bytes(summary))["solver"]["name"];
}

// Before: the ensemble took the name of a fresh integrator, cvode-bdf,
// whatever --method said; and one run from outside C and D (the integrator
// never starts) said cvode-bdf too.
TEST(OptionBinding, SolverNameIsTheRunsMethod) {
  const std::vector<std::string> two{"run", "bouncing_ball", "--tspan", "0,1", "--x0", "1,0", "--x0", "2,0"};
  auto with = [](std::vector<std::string> args, std::initializer_list<std::string> more) {
    args.insert(args.end(), more);
    return args;
  };
  EXPECT_EQ(solver_name(with(two, {"--method", "adams"}), "name_ens_adams.json"), "cvode-adams");
  EXPECT_EQ(solver_name(two, "name_ens_bdf.json"), "cvode-bdf");
  EXPECT_EQ(solver_name(with(two, {"--solver", "odeint"}), "name_ens_odeint.json"), "odeint-dopri5");
  const std::vector<std::string> one{"run", "bouncing_ball", "--tspan", "0,1", "--method", "adams"};
  EXPECT_EQ(solver_name(one, "name_one_adams.json"), "cvode-adams");
  EXPECT_EQ(solver_name(with(one, {"--x0", "-1,1"}), "name_one_outside.json"), "cvode-adams");
}

}  // namespace
