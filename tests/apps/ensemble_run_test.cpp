// hybridsim run with several initial states (--x0 repeated, or a list in a
// config file): solution k is byte for byte the single run from the k-th
// state, with every solver; one summary lists them all; a single --x0 keeps
// the old file names. (Thread-count independence: determinism_test.cpp.)
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/run_command.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::file_bytes;
using hybrid::test_support::hybridsim;

// Runs `base` with every state of `states` at once (--threads 2), then
// from each state alone, and compares the CSVs byte by byte.
void expect_ensemble_equals_single_runs(const std::string& prefix, const std::vector<std::string>& base,
                                        const std::vector<std::string>& states) {
  std::vector<std::string> many = base;
  for (const auto& x : states) many.insert(many.end(), {"--x0", x});
  many.insert(many.end(), {"--threads", "2", "--out", prefix + ".csv", "--summary", prefix + ".json"});
  for (std::size_t k = 0; k < states.size(); ++k) std::remove((prefix + "." + std::to_string(k) + ".csv").c_str());
  const CliRun r = hybridsim(many);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(file_bytes(prefix + ".json"));
  ASSERT_EQ(summary["solutions"].size(), states.size());
  for (std::size_t k = 0; k < states.size(); ++k) {
    const std::string single = prefix + "_single" + std::to_string(k);
    std::vector<std::string> one = base;
    one.insert(one.end(), {"--x0", states[k], "--out", single + ".csv", "--summary", single + ".json"});
    const CliRun s = hybridsim(one);
    ASSERT_EQ(s.status, 0) << s.err;
    const std::string csv = prefix + "." + std::to_string(k) + ".csv";
    const std::string a = file_bytes(csv), b = file_bytes(single + ".csv");
    ASSERT_GT(a.size(), 50u);
    EXPECT_TRUE(a == b) << csv << " differs from the single run from x0 = " << states[k];
    // The summary's entry says what the single run's summary says.
    const auto e = summary["solutions"][k];
    const auto j = nlohmann::json::parse(file_bytes(single + ".json"));
    EXPECT_EQ(e["index"], k);
    EXPECT_EQ(e["csv"], csv);
    EXPECT_EQ(e["termination"], j["termination"]);
    EXPECT_EQ(e["jumps"], j["jumps"]);
    EXPECT_EQ(e["x_end"], j["x_end"]);
    EXPECT_EQ(e["jump_times"], j["jump_times"]);
    EXPECT_TRUE(e.contains("x0"));
  }
}

TEST(EnsembleRun, CvodeSolutionsEqualSingleRuns) {
  expect_ensemble_equals_single_runs("ens_cvode", {"run", "bouncing_ball", "--tspan", "0,4", "--jspan", "0,30"},
                                     {"1,0", "height=2", "0.5,1", "3,-1"});
}

TEST(EnsembleRun, OdeintSolutionsEqualSingleRuns) {
  expect_ensemble_equals_single_runs(
      "ens_odeint", {"run", "bouncing_ball", "--solver", "odeint", "--tspan", "0,4", "--jspan", "0,30"},
      {"1,0", "2,0", "0.5,1"});
}

TEST(EnsembleRun, MoreauSolutionsEqualSingleRuns) {
  expect_ensemble_equals_single_runs(
      "ens_moreau", {"run", "reset-pid-coulomb", "--solver", "moreau", "--dt", "2e-3", "--tspan", "0,2"},
      {"2,0,0,0", "1,0.5,0,0", "-1,0,0,0"});
}

TEST(EnsembleRun, SummaryListsEverySolutionWithItsInitialState) {
  const CliRun r = hybridsim(
      {"run", "bouncing_ball", "--x0", "1,0", "--x0", "height=2", "--jspan", "0,3", "--summary", "ens_summary.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(file_bytes("ens_summary.json"));
  EXPECT_EQ(j["model"], "bouncing-ball");  // run by its alias, summarized under its catalogue name
  EXPECT_EQ(j["solver"]["name"], "cvode-bdf");
  ASSERT_EQ(j["solutions"].size(), 2u);
  EXPECT_EQ(j["solutions"][1]["x0"]["height"], 2.0);
  EXPECT_EQ(j["solutions"][1]["x0"]["velocity"], 0.0);  // the model's default for the component not named
  EXPECT_EQ(j["solutions"][0]["termination"], "j_reached");
  EXPECT_EQ(j["solutions"][0]["jumps"], 3);
  EXPECT_TRUE(j["solutions"][0]["csv"].is_null());  // no --out
  EXPECT_NE(r.out.find("solutions    2"), std::string::npos) << r.out;
}

TEST(EnsembleRun, ConfigListGivesTheSameFilesAsRepeatedX0) {
  {
    std::ofstream f("ens_list.toml");
    f << "model = \"bouncing_ball\"\nx0 = [[1, 0], {height = 2}]\nhorizon = { t = 4, j = 30 }\n"
         "[output]\ncsv = \"ens_list_file.csv\"\n";
  }
  ASSERT_EQ(hybridsim({"run", "--config", "ens_list.toml"}).status, 0);
  ASSERT_EQ(hybridsim({"run", "bouncing_ball", "--x0", "1,0", "--x0", "height=2", "--tspan", "0,4", "--jspan", "0,30",
                       "--out", "ens_list_cli.csv"})
                .status,
            0);
  for (const char* k : {"0", "1"}) {
    EXPECT_EQ(file_bytes(std::string("ens_list_file.") + k + ".csv"),
              file_bytes(std::string("ens_list_cli.") + k + ".csv"));
  }
}

TEST(EnsembleRun, OneX0KeepsTheOldFileNames) {
  std::remove("ens_one.csv");
  std::remove("ens_one.0.csv");
  ASSERT_EQ(hybridsim({"run", "bouncing_ball", "--x0", "1,0", "--jspan", "0,2", "--out", "ens_one.csv"}).status, 0);
  EXPECT_TRUE(std::ifstream("ens_one.csv").good());
  EXPECT_FALSE(std::ifstream("ens_one.0.csv").good());
}

TEST(EnsembleRun, ProgressLineOnlyWhenAskedOrOnATerminal) {
  const std::vector<std::string> base = {"run",  "bouncing_ball", "--x0",    "1,0", "--x0",      "2,0",
                                         "--x0", "3,0",           "--jspan", "0,2", "--threads", "2"};
  auto with = [&](const char* flag) {
    auto a = base;
    if (*flag) a.push_back(flag);
    return hybridsim(a);
  };
  const CliRun forced = with("--progress");
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_NE(forced.err.find("3/3 solutions done"), std::string::npos) << forced.err;
  // A string stream is not a terminal: nothing by default, nothing with --no-progress.
  EXPECT_EQ(with("").err, "");
  EXPECT_EQ(with("--no-progress").err, "");
}

TEST(EnsembleRun, BadInputBeforeAnyRun) {
  std::remove("ens_bad.0.csv");
  CliRun r = hybridsim({"run", "bouncing_ball", "--x0", "1,0", "--x0", "1,0,3", "--out", "ens_bad.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the model has 2 components, got 3 values"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream("ens_bad.0.csv").good()) << "nothing runs when one state is bad";
  r = hybridsim({"run", "hdelta-coulomb", "--x0", "2,0,0,0,0", "--x0", "2,0,0,0.5,0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("outside the constraint set Xi"), std::string::npos) << r.err;
  r = hybridsim({"run", "bouncing_ball", "--x0", "1,0", "--x0", "2,0", "--threads", "-1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--threads = -1 is invalid"), std::string::npos) << r.err;
  r = hybridsim({"run", "branching_reset", "--explore", "--x0", "0", "--x0", "1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--explore takes one initial state, got 2"), std::string::npos) << r.err;
}

TEST(EnsembleRun, OutsideCAndDWarnsPerState) {
  const CliRun r = hybridsim({"run", "bouncing_ball", "--x0", "1,0", "--x0", "-1,1", "--jspan", "0,2"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: x0[1] (height = -1, velocity = 1) is outside C and D"), std::string::npos) << r.err;
}

}  // namespace
