// The one declaration per option (apps/hybridsim/run_option_schema.hpp), the
// solver registry and the command table: what derives from them agrees with
// what hybridsim did before they existed (the texts below are the literals
// the code used to spell out), and the one thread pool keeps its promises.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybrid/parallel_for.hpp"
#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/command_table.hpp"
#include "hybridsim/config_doc.hpp"
#include "hybridsim/run_option_schema.hpp"
#include "hybridsim/run_setup.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::hybridsim;

TEST(OptionSchema, FlagsAndKeysAreUnique) {
  std::set<std::string> flags, keys;
  hybridsim::visit_run_options([&](const hybridsim::OptionInfo& o, auto) {
    if (!o.flag.empty()) {
      EXPECT_TRUE(flags.insert(o.flag).second) << o.flag;
    }
    // A block's back end is a registered one.
    if (!o.solver.empty()) {
      EXPECT_NO_THROW(hybrid::solver_backend(o.solver)) << o.solver;
    }
    if (!o.key.empty()) {
      EXPECT_TRUE(keys.insert(o.table + "." + o.key).second) << o.table << "." << o.key;
    }
  });
  // What add_run_options declared by hand before the schema (29 flags, 30
  // keys), and issue 14's five: --set-tolerance, --zeno-jumps,
  // --zeno-flow-time, --output-step, --after-last-jump; issue 17's
  // --memory-budget and --max-input-bytes (command line only: no key).
  EXPECT_EQ(flags.size(), 36u);
  EXPECT_EQ(keys.size(), 35u);  // the rows of docs/config.md's key table
}

TEST(OptionSchema, EveryFlagIsInTheHelpOfRun) {
  const CliRun r = hybridsim({"run", "--help"});
  ASSERT_EQ(r.status, 0) << r.err;
  hybridsim::visit_run_options([&](const hybridsim::OptionInfo& o, auto) {
    if (o.flag.empty() || o.flag == "model") return;
    const std::string first = o.flag.substr(0, o.flag.find(','));
    EXPECT_NE(r.out.find(first), std::string::npos) << first;
    if (!o.help.empty()) {
      EXPECT_NE(r.out.find(o.help.substr(0, 20)), std::string::npos) << o.help;
    }
  });
}

TEST(OptionSchema, KeyTableRowsAsTheDocHadThem) {
  const std::string t = hybridsim::config_key_table();
  EXPECT_NE(t.find("| `solver.rtol` | number in (0, 1) | 1e-8 | `--rtol` |\n"), std::string::npos) << t;
  EXPECT_NE(t.find("| `solver.name` | `cvode`, `odeint`, `moreau` | `cvode` | `--solver` |\n"), std::string::npos);
  EXPECT_NE(t.find("| `horizon.j` | integer | 1000 | `--jspan J0,J1` |\n"), std::string::npos);
  EXPECT_NE(t.find("| `solver.h` | number > 0 (Moreau step) | 1e-3 | `--dt` |\n"), std::string::npos);
  // An optional number: its unset text, not a number (SimulationOptions::set_tolerance).
  EXPECT_NE(t.find("| `solver.set_tolerance` | number ≥ 0 | scaled per atom | `--set-tolerance` |\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| `solver.after_last_jump` | `flow`, `stop` | `flow` | `--after-last-jump` |\n"),
            std::string::npos);
  EXPECT_NE(t.find("| `solver.output_step` | number ≥ 0 (0: no grid) | 0 | `--output-step` |\n"), std::string::npos);
}

// The summary's "solver" object: the integrator's name, how it locates
// events (the registry's event_locator), and the options the schema echoes
// for the back end: the Moreau options for moreau, the engine's
// set_tolerance (null: unset, scaled per atom), output_step and
// after_last_jump for a flow integrator.
TEST(OptionSchema, SummaryEchoesTheBackEndsOptions) {
  hybridsim::RunArguments a;
  a.solver = "moreau";
  a.moreau.h = 2e-3;
  const auto m = hybridsim::solver_json(a, "moreau");
  EXPECT_EQ(m, (nlohmann::json{{"name", "moreau"},
                               {"event_locator", "time-stepping"},
                               {"variant", "prox"},
                               {"dt", 2e-3},
                               {"theta", 0.5},
                               {"sample_every", 1}}));
  a.solver = "cvode";
  EXPECT_EQ(hybridsim::solver_json(a, "cvode-bdf"), (nlohmann::json{{"name", "cvode-bdf"},
                                                                    {"event_locator", "cvode-rootfinding"},
                                                                    {"set_tolerance", nullptr},
                                                                    {"output_step", 0.0},
                                                                    {"after_last_jump", "flow"}}));
  a.solver = "odeint";
  a.simulation.set_tolerance = 1e-7;
  a.simulation.output_step = 0.05;
  a.simulation.after_last_jump = hybrid::AfterLastJump::stop;
  EXPECT_EQ(hybridsim::solver_json(a, "odeint-dopri5"), (nlohmann::json{{"name", "odeint-dopri5"},
                                                                        {"event_locator", "engine-bracketing"},
                                                                        {"set_tolerance", 1e-7},
                                                                        {"output_step", 0.05},
                                                                        {"after_last_jump", "stop"}}));
}

TEST(SolverRegistry, NamesKindsAndHelp) {
  EXPECT_EQ(hybrid::solver_names(), (std::vector<std::string>{"cvode", "odeint", "moreau"}));
  // How each locates events (issue 14, item 7: the help says what the code does).
  EXPECT_EQ(hybrid::solver_choices_text(),
            "cvode (BDF or Adams; events located by CVODE's rootfinding), odeint (Dormand-Prince; events bracketed by "
            "the engine on its dense output), or moreau (relay inclusions; time-stepping, no event location)");
  EXPECT_EQ(hybrid::solver_backend("cvode").event_locator, "cvode-rootfinding");
  EXPECT_EQ(hybrid::solver_backend("odeint").event_locator, "engine-bracketing");
  EXPECT_EQ(hybrid::solver_backend("moreau").event_locator, "time-stepping");
  EXPECT_EQ(hybrid::solver_backend("moreau").kind, hybrid::SolverKind::time_stepping);
  EXPECT_EQ(hybrid::solver_backend("cvode").make_integrator()->name(), "cvode-bdf");
  EXPECT_EQ(hybrid::solver_backend("odeint").make_integrator()->name(), "odeint-dopri5");
  EXPECT_THROW(hybrid::solver_backend("euler"), hybrid::InvalidArgument);
}

TEST(CommandTable, NamesInTheMessagesOrder) {
  EXPECT_EQ(hybridsim::command_names(), "list, describe, run, check, certify, compare, plot, paper, arc");
  EXPECT_TRUE(hybridsim::is_command("paper"));
  EXPECT_FALSE(hybridsim::is_command("frobnicate"));
}

TEST(CommandTable, ProgramHelpNamesHybridsimAndPlugin) {
  const CliRun r = hybridsim({"--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("hybridsim"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--plugin"), std::string::npos) << r.out;
  for (const auto& c : hybridsim::command_table()) EXPECT_NE(r.out.find(std::string(c.name)), std::string::npos);
}

TEST(ParallelFor, EveryIndexOnceAndDoneCounted) {
  for (int workers : {1, 2, 5}) {
    std::vector<int> hits(37, 0);
    std::size_t last_done = 0;
    const auto started = hybrid::parallel_for(hits.size(), workers, [&](std::size_t i) { ++hits[i]; },
                                              {.on_done = [&](std::size_t done) { last_done = done; }, .stop = {}});
    EXPECT_EQ(last_done, hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i) {
      EXPECT_EQ(hits[i], 1) << i;
      EXPECT_TRUE(started[i]) << i;
    }
  }
}

// Runs 5 and 9 fail: the error of 5 is rethrown for any thread count.
TEST(ParallelFor, SmallestFailingIndexWins) {
  for (int workers : {1, 2, 4}) {
    try {
      hybrid::parallel_for(20, workers, [](std::size_t i) {
        if (i == 5 || i == 9) throw std::runtime_error("run " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "run 5");
    }
  }
}

TEST(ParallelFor, StopStartsNoMoreRuns) {
  std::atomic<int> ran{0};
  const auto started =
      hybrid::parallel_for(10, 1, [&](std::size_t) { ++ran; }, {.on_done = {}, .stop = [&] { return ran >= 3; }});
  EXPECT_EQ(ran, 3);
  EXPECT_TRUE(started[2]);
  EXPECT_FALSE(started[3]);
}

TEST(ParallelFor, WorkerCount) {
  EXPECT_EQ(hybrid::resolved_worker_count(8, 3), 3);
  EXPECT_EQ(hybrid::resolved_worker_count(2, 0), 1);
  EXPECT_GE(hybrid::resolved_worker_count(0, 100), 1);
}

}  // namespace
