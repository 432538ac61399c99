// Model names at the command line: kebab-case names, the snake_case ones of
// before accepted as aliases by every command that takes a model (run,
// describe, check, compare, config files), listed next to the name; output
// uses the catalogue name. describe prints the sets with the component
// names, as the event log does.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::hybridsim;

TEST(ModelNames, ListShowsTheAliasNextToTheName) {
  const CliRun r = hybridsim({"list"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("bouncing-ball (alias: bouncing_ball)\n", 0), 0u) << r.out;  // the first model
  EXPECT_NE(r.out.find("\nbranching-reset (alias: branching_reset)\n"), std::string::npos);
  EXPECT_NE(r.out.find("\nhdelta-coulomb\n"), std::string::npos);  // no alias: the name alone
}

TEST(ModelNames, DescribeByAliasPrintsTheCatalogueNameAndComponentNames) {
  const CliRun alias = hybridsim({"describe", "bouncing_ball"});
  const CliRun name = hybridsim({"describe", "bouncing-ball"});
  ASSERT_EQ(alias.status, 0) << alias.err;
  EXPECT_EQ(alias.out, name.out);
  EXPECT_EQ(alias.out.rfind("bouncing-ball: ", 0), 0u) << alias.out;
  EXPECT_NE(alias.out.find("C = height >= 0\nD = (height <= 0 and velocity <= 0)\n"), std::string::npos) << alias.out;
  // The automata's timer window, as the event log names it.
  const CliRun automaton = hybridsim({"describe", "hdelta-coulomb"});
  EXPECT_NE(automaton.out.find("and tau >= 0.01)"), std::string::npos) << automaton.out;
  EXPECT_EQ(automaton.out.find("x[4]"), std::string::npos) << automaton.out;
}

TEST(ModelNames, RunAndConfigAcceptTheAliasAndSummarizeTheName) {
  const CliRun run = hybridsim({"run", "ramp_reset", "--tspan", "0,1", "--summary", "names_ramp.json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream("names_ramp.json"))["model"], "ramp-reset");
  std::ofstream("names_cfg.toml") << "model = \"constant_flow\"\nhorizon = { t = 1 }\n";
  const CliRun config = hybridsim({"run", "--config", "names_cfg.toml", "--summary", "names_cfg.json"});
  ASSERT_EQ(config.status, 0) << config.err;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream("names_cfg.json"))["model"], "constant-flow");
}

TEST(ModelNames, UnknownModelListsTheCatalogueNames) {
  const CliRun r = hybridsim({"run", "no_such_model"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown model 'no_such_model' (known: bouncing-ball, reset-everywhere, ramp-reset, "),
            std::string::npos)
      << r.err;
}

}  // namespace
