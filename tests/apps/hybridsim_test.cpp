// hybridsim in-process: output files, summary keys, and the one-line errors
// with exit status 2 for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hybridsim/run_command.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::hybridsim;

void expect_bad_input(const std::vector<std::string>& args, const std::string& mentions) {
  const CliRun r = hybridsim(args);
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

TEST(Hybridsim, ListShowsModelsAndParameters) {
  const CliRun r = hybridsim({"list"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("bouncing_ball"), std::string::npos);
  EXPECT_NE(r.out.find("--param restitution=0.8"), std::string::npos);
}

TEST(Hybridsim, RunWritesSummaryAndCsv) {
  const CliRun r =
      hybridsim({"run", "bouncing_ball", "--param", "restitution=0.5", "--x0", "height=2", "--tspan", "0,10", "--jspan",
                 "0,3", "--rtol", "1e-10", "--atol", "1e-12", "--out", "ball.csv", "--summary", "ball.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f("ball.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["model"], "bouncing-ball");  // run by its alias, summarized under its catalogue name
  EXPECT_EQ(j["termination"], "j_reached");
  EXPECT_EQ(j["jumps"], 3);
  EXPECT_EQ(j["j_end"], 3);
  ASSERT_EQ(j["jump_times"].size(), 3u);
  // Closed form: t1 = sqrt(2 h0 / g) with h0 = 2; the second impact follows
  // after a flight of 2 λ v1 / g (λ = 0.5).
  const double t1 = std::sqrt(2.0 * 2.0 / 9.81), v1 = 9.81 * t1;
  EXPECT_NEAR(j["jump_times"][0].get<double>(), t1, 1e-8);
  EXPECT_NEAR(j["jump_times"][1].get<double>(), t1 + 2.0 * 0.5 * v1 / 9.81, 1e-8);
  EXPECT_TRUE(j["x_end"].contains("height"));
  EXPECT_TRUE(j["x_end"].contains("velocity"));
  EXPECT_EQ(j["parameters"]["restitution"], 0.5);
  std::ifstream csv("ball.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,j,height,velocity");
}

TEST(Hybridsim, BadInputIsOneLineWithStatus2) {
  expect_bad_input({"run", "no_such_model"}, "unknown model 'no_such_model'");
  expect_bad_input({"run", "bouncing_ball", "--param", "mass=1"}, "no parameter 'mass'");
  expect_bad_input({"run", "bouncing_ball", "--param", "gravity=-1"}, "gravity");
  expect_bad_input({"run", "bouncing_ball", "--x0", "1,0,3"}, "2 components, got 3");
  expect_bad_input({"run", "bouncing_ball", "--x0", "nan,0"}, "NaN");
  expect_bad_input({"run", "bouncing_ball", "--x0", "speed=1"}, "unknown component 'speed'");
  expect_bad_input({"run", "bouncing_ball", "--tspan", "1,1"}, "empty");
  expect_bad_input({"run", "bouncing_ball", "--tspan", "5,1"}, "reversed");
  expect_bad_input({"run", "bouncing_ball", "--jspan", "3,1"}, "jspan");
  expect_bad_input({"run", "bouncing_ball", "--rtol", "-1"}, "rtol");
  expect_bad_input({"run", "bouncing_ball", "--priority", "sideways"}, "priority");
  expect_bad_input({"run"}, "model");
  expect_bad_input({"frobnicate"}, "frobnicate");
}

TEST(Hybridsim, ExploreWritesOneEntryPerSolution) {
  // branching_reset with J = 3 has J + 1 = 4 maximal solutions (see
  // models/elementary_systems.hpp): three end left_C_and_D, one j_reached.
  const CliRun r = hybridsim({"run", "branching_reset", "--explore", "--jspan", "0,3", "--tspan", "0,10", "--summary",
                              "explore.json", "--out", "explore.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f("explore.json");
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j["solutions"].size(), 4u);
  EXPECT_FALSE(j["truncated"].get<bool>());
  int left = 0;
  for (const auto& s : j["solutions"]) left += s["termination"] == "left_C_and_D";
  EXPECT_EQ(left, 3);
  EXPECT_TRUE(std::ifstream("explore.3.csv").good());
}

TEST(Hybridsim, RandomPrioritySameSeedSameJumps) {
  auto jumps = [](const char* seed) {
    const CliRun r = hybridsim({"run", "ramp_reset", "--param", "ceiling=2", "--x0", "0.5", "--priority", "random",
                                "--seed", seed, "--tspan", "0,30", "--summary", "random.json"});
    EXPECT_EQ(r.status, 0) << r.err;
    std::ifstream f("random.json");
    return nlohmann::json::parse(f)["jump_times"];
  };
  EXPECT_EQ(jumps("11"), jumps("11"));
  EXPECT_NE(jumps("11"), jumps("12"));
}

TEST(Hybridsim, FirefliesRunAsAnInterconnection) {
  const CliRun r = hybridsim({"run", "fireflies", "--tspan", "0,7", "--summary", "fireflies.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f("fireflies.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["jumps"], 11);  // derived in tests/solvers/interconnection_test.cpp
  EXPECT_NEAR(j["jump_times"][8].get<double>(), 4.242093555, 1e-8);
  EXPECT_EQ(j["x_end"]["j_firefly1"], 11.0);
}

TEST(Hybridsim, OdeintSolverGivesTheSameImpacts) {
  auto first_impact = [](const char* solver) {
    const CliRun r = hybridsim({"run", "bouncing_ball", "--solver", solver, "--rtol", "1e-10", "--atol", "1e-12",
                                "--jspan", "0,3", "--summary", "solver.json"});
    EXPECT_EQ(r.status, 0) << r.err;
    std::ifstream f("solver.json");
    return nlohmann::json::parse(f)["jump_times"][2].get<double>();
  };
  // Both within 1e-8 of the closed form (tests/solvers/odeint_agreement_test.cpp).
  EXPECT_NEAR(first_impact("odeint"), first_impact("cvode"), 1e-8);
}

TEST(Hybridsim, MoreauRunsThePaperModelsWithDistanceToA) {
  for (const char* model : {"pid-coulomb", "pid-stribeck", "reset-pid-coulomb", "reset-pid-coulomb-stribeck",
                            "reset-pid-stribeck", "clegg-pid"}) {
    for (const char* variant : {"algorithm1", "prox", "theta"}) {
      const CliRun r = hybridsim({"run", model, "--solver", "moreau", "--dt", "1e-3", "--moreau-variant", variant,
                                  "--tspan", "0,5", "--sample-every", "10", "--summary", "moreau.json"});
      ASSERT_EQ(r.status, 0) << model << " " << variant << ": " << r.err;
      std::ifstream f("moreau.json");
      const auto j = nlohmann::json::parse(f);
      EXPECT_EQ(j["termination"], "t_reached") << model;
      EXPECT_NEAR(j["t_end"].get<double>(), 5.0, 1e-12);
      // |x|_A of (19) from x_end by hand.
      const double s = j["x_end"]["sigma"], p = j["x_end"]["phi"], v = j["x_end"]["v"];
      const double dz = std::max(0.0, std::abs(p) - 1.0);
      EXPECT_NEAR(j["dist_A_end"].get<double>(), std::sqrt(s * s + v * v + dz * dz), 1e-12) << model;
    }
  }
  // A relay inclusion cannot be event-driven: a clear error, status 2.
  expect_bad_input({"run", "pid-coulomb", "--solver", "cvode"}, "--solver moreau");
  expect_bad_input({"run", "bouncing_ball", "--solver", "moreau"}, "relay inclusion");
  expect_bad_input({"run", "pid-coulomb", "--solver", "moreau", "--param", "kd=0.1"}, "kp kd > ki");
  expect_bad_input({"run", "pid-coulomb", "--solver", "moreau", "--dt", "0"}, "h = 0");
}

TEST(Hybridsim, ArcCommandsWorkOnSolutionFiles) {
  ASSERT_EQ(hybridsim({"run", "bouncing_ball", "--jspan", "0,3", "--out", "arc_a.csv"}).status, 0);
  ASSERT_EQ(
      hybridsim({"run", "bouncing_ball", "--jspan", "0,3", "--param", "gravity=9.9", "--out", "arc_b.csv"}).status, 0);
  const CliRun stats = hybridsim({"arc", "stats", "arc_a.csv"});
  ASSERT_EQ(stats.status, 0) << stats.err;
  const auto s = nlohmann::json::parse(stats.out);
  EXPECT_EQ(s["jumps"], 3);
  ASSERT_EQ(s["flow_lengths"].size(), 4u);
  // First flight t1 = sqrt(2/9.81) (closed form), to the default rtol.
  EXPECT_NEAR(s["flow_lengths"][0].get<double>(), std::sqrt(2.0 / 9.81), 1e-6);
  const CliRun same = hybridsim({"arc", "closeness", "arc_a.csv", "arc_a.csv"});
  ASSERT_EQ(same.status, 0) << same.err;
  EXPECT_EQ(nlohmann::json::parse(same.out)["epsilon"], 0.0);
  const CliRun diff = hybridsim({"arc", "closeness", "arc_a.csv", "arc_b.csv"});
  EXPECT_GT(nlohmann::json::parse(diff.out)["epsilon"].get<double>(), 0.0);
  const CliRun grid = hybridsim({"arc", "resample", "arc_a.csv", "--dt", "0.1", "--policy", "after"});
  ASSERT_EQ(grid.status, 0) << grid.err;
  EXPECT_EQ(grid.out.substr(0, 20), "t,j,height,velocity\n");
  const CliRun sel = hybridsim({"arc", "select", "arc_a.csv", "--components", "velocity"});
  EXPECT_EQ(sel.out.substr(0, 13), "t,j,velocity\n");
  expect_bad_input({"arc", "stats", "no_such_file.csv"}, "no_such_file.csv");
  expect_bad_input({"arc", "select", "arc_a.csv", "--components", "mass"}, "mass");
}

TEST(Hybridsim, CompareReportsTheRepresentationCheck) {
  const CliRun r = hybridsim({"compare", "--inclusion", "pid-coulomb", "--automaton", "hdelta-coulomb", "--x0", "2,0,0",
                              "--dt", "1e-3", "--moreau-variant", "theta", "--tspan", "0,10"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"sup_distance", "tau_eps", "matched", "candidates", "ended_early"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["candidates"], 15);  // q0 ∈ {−1, 0, 1} × 5 values of tau0
  // Moreau θ = ½ at h = 1e-3 is within ~1e-4 of the exact solution
  // (tests/verification/representation_test.cpp measures 3e-5 at the
  // automaton's samples); a wrong match would be O(1) away.
  EXPECT_LT(j["sup_distance"].get<double>(), 1e-3);
  expect_bad_input({"compare", "--inclusion", "hdelta-coulomb", "--automaton", "pid-coulomb", "--x0", "2,0,0"},
                   "not a relay inclusion");
}

TEST(Hybridsim, AutomataRefuseStatesOutsideXi) {
  expect_bad_input({"run", "hdelta-coulomb", "--x0", "2,0,0,0.5,0"}, "outside the constraint set");
  expect_bad_input({"run", "hdelta-reset-coulomb", "--x0", "2,-1,0,0,0.02,1"}, "outside the constraint set");
  expect_bad_input({"run", "hdelta-reset-coulomb", "--param", "reading=sometimes"}, "deterministic|literal");
}

TEST(Hybridsim, HelpIsNotAnError) {
  const CliRun r = hybridsim({"run", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--priority"), std::string::npos);
}

}  // namespace
