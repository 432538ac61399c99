// Issue 14's run options on the command line and in run files, and the
// summary fields that go with them: --output-step (solver.output_step),
// --after-last-jump (solver.after_last_jump), --set-tolerance,
// --zeno-jumps, --zeno-flow-time; the summary's "zeno_time_estimate" and
// the solver object's "event_locator".
//
// Expected values: the bouncing ball's closed form (models/bouncing_ball.hpp;
// γ = 9.81, λ = 0.8, from (1, 0)): impact k at t_k, t₁ = √(2/γ),
// t_{k+1} = t_k + 2λᵏv₁/γ, v₁ = γt₁.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybridsim/summary_json.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::file_bytes;
using hybrid::test_support::hybridsim;

double impact_time(int k) {
  const double g = 9.81, lambda = 0.8, t1 = std::sqrt(2.0 / g), v1 = g * t1;
  double t = t1;
  for (int i = 1; i < k; ++i) t += 2.0 * std::pow(lambda, i) * v1 / g;
  return t;
}

// hybridsim run ARGS --summary FILE: the summary (the run must succeed).
nlohmann::json run_summary(std::vector<std::string> args, const std::string& summary) {
  std::remove(summary.c_str());
  args.insert(args.begin(), "run");
  args.insert(args.end(), {"--summary", summary});
  const CliRun r = hybridsim(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(file_bytes(summary));
}

// The event times agree with the closed form to 1e-8 at CVODE's default
// tolerances (bouncing_ball_test.cpp bounds them so at rtol 1e-10; here
// rtol 1e-10 is given too).
constexpr double kEventTolerance = 1e-8;
const std::vector<std::string> kBall{"bouncing_ball", "--x0",  "1,0",    "--jspan", "0,3",
                                     "--rtol",        "1e-10", "--atol", "1e-12"};

std::vector<std::string> ball_with(std::initializer_list<std::string> more) {
  std::vector<std::string> args = kBall;
  args.insert(args.end(), more);
  return args;
}

TEST(AfterLastJumpOption, StopEndsAtTheThirdImpactFlowAtTheFourth) {
  const auto stop = run_summary(ball_with({"--after-last-jump", "stop"}), "alj_stop.json");
  EXPECT_EQ(stop["termination"], "j_reached");
  EXPECT_NEAR(stop["t_end"].get<double>(), impact_time(3), kEventTolerance);
  EXPECT_EQ(stop["j_end"], 3);
  EXPECT_NE(stop["message"].get<std::string>().find("after_last_jump = stop"), std::string::npos) << stop["message"];
  EXPECT_EQ(stop["solver"]["after_last_jump"], "stop");
  const auto flow = run_summary(kBall, "alj_flow.json");  // the default
  EXPECT_EQ(flow["termination"], "j_reached");
  EXPECT_NEAR(flow["t_end"].get<double>(), impact_time(4), kEventTolerance);
  EXPECT_EQ(flow["j_end"], 3);
  EXPECT_EQ(flow["solver"]["after_last_jump"], "flow");
}

// The grid's samples are in the CSV: t = k·0.01 for every k·0.01 inside
// the flights (t_k, t_{k+1}), k = 0..3 (with t_0 = 0) — all of (0, t_4)
// but the impact times, none of which is a grid time.
TEST(OutputStepOption, CsvHoldsEveryGridTimeAndTheSummaryEchoesTheStep) {
  std::remove("grid_cli.csv");
  const auto s = run_summary(ball_with({"--output-step", "0.01", "--out", "grid_cli.csv"}), "grid_cli.json");
  EXPECT_EQ(s["solver"]["output_step"], 0.01);
  const auto arc = hybrid::HybridArc::read_csv("grid_cli.csv");
  const long last = static_cast<long>(std::floor(impact_time(4) / 0.01));  // 221
  long found = 0;
  for (long k = 1; k <= last; ++k) {
    bool present = false;
    for (std::size_t i = 0; i < arc.size() && !present; ++i) present = arc.t(i) == k * 0.01;
    found += present;
  }
  EXPECT_EQ(found, last);
  const auto none = run_summary(kBall, "grid_none.json");
  EXPECT_EQ(none["solver"]["output_step"], 0.0);
  // The grid is read from the dense output, the integrator never stops at
  // it: the same steps and events, plus the 221 grid samples.
  EXPECT_EQ(s["samples"].get<long>(), none["samples"].get<long>() + last);
  EXPECT_EQ(s["stats"]["steps"], none["stats"]["steps"]);
}

// A run file's solver.output_step and solver.after_last_jump give the run
// the command line gives (the same CSV bytes).
TEST(OutputStepOption, RunFileKeysGiveTheCommandLinesRun) {
  {
    std::ofstream f("grid_cfg.toml");
    f << "model = \"bouncing_ball\"\nx0 = [1, 0]\n[horizon]\nj = 3\n[solver]\nrtol = 1e-10\natol = 1e-12\n"
         "output_step = 0.01\nafter_last_jump = \"stop\"\n[output]\ncsv = \"grid_cfg.csv\"\n";
  }
  const CliRun from_file = hybridsim({"run", "--config", "grid_cfg.toml"});
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  const CliRun from_cli =
      hybridsim({"run", "bouncing_ball", "--x0", "1,0", "--jspan", "0,3", "--rtol", "1e-10", "--atol", "1e-12",
                 "--output-step", "0.01", "--after-last-jump", "stop", "--out", "grid_cli_same.csv"});
  ASSERT_EQ(from_cli.status, 0) << from_cli.err;
  EXPECT_EQ(file_bytes("grid_cfg.csv"), file_bytes("grid_cli_same.csv"));
  EXPECT_EQ(from_file.out, from_cli.out);
}

TEST(SetToleranceOption, EchoedAsANumberOrNullWhenUnset) {
  EXPECT_TRUE(run_summary(kBall, "settol_unset.json")["solver"]["set_tolerance"].is_null());
  EXPECT_EQ(run_summary(ball_with({"--set-tolerance", "1e-7"}), "settol_set.json")["solver"]["set_tolerance"], 1e-7);
  {
    std::ofstream f("settol_cfg.json");
    f << R"({"model": "bouncing_ball", "solver": {"set_tolerance": 0}})";
  }
  const CliRun r = hybridsim({"run", "--config", "settol_cfg.json", "--summary", "settol_cfg_summary.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(file_bytes("settol_cfg_summary.json"))["solver"]["set_tolerance"], 0.0);
}

// Zeno suspicion from the command line: 5 consecutive jumps at most 1 s
// apart. The flights after the first impact last 2λᵏv₁/γ ≤ 0.73 s, so the
// 5th impact (the first counts as one: nothing before it) ends the run there.
TEST(ZenoOptions, FiveJumpsAtMostOneSecondApartEndTheRunAtTheFifthImpact) {
  const auto s = run_summary({"bouncing_ball", "--x0", "1,0", "--rtol", "1e-10", "--atol", "1e-12", "--zeno-jumps", "5",
                              "--zeno-flow-time", "1"},
                             "zeno_cli.json");
  EXPECT_EQ(s["termination"], "zeno_suspected");
  EXPECT_EQ(s["jumps"], 5);
  EXPECT_NEAR(s["t_end"].get<double>(), impact_time(5), kEventTolerance);
  EXPECT_NE(s["message"].get<std::string>().find("5 consecutive jumps"), std::string::npos) << s["message"];
}

// "event_locator" names how the back end found the events
// (hybrid/solvers/solver_registry.hpp), for each --solver.
TEST(SummaryFields, EventLocatorOfEachBackEnd) {
  EXPECT_EQ(run_summary(kBall, "loc_cvode.json")["solver"]["event_locator"], "cvode-rootfinding");
  EXPECT_EQ(run_summary(ball_with({"--solver", "odeint"}), "loc_odeint.json")["solver"]["event_locator"],
            "engine-bracketing");
  EXPECT_EQ(run_summary({"pid-coulomb", "--solver", "moreau", "--tspan", "0,0.1"},
                        "loc_moreau.json")["solver"]["event_locator"],
            "time-stepping");
  // Several x0: said once, in the ensemble's solver object.
  EXPECT_EQ(run_summary({"bouncing_ball", "--tspan", "0,1", "--x0", "1,0", "--x0", "2,0"},
                        "loc_ens.json")["solver"]["event_locator"],
            "cvode-rootfinding");
}

// zeno_time_estimate: null for a run that did not end zeno_suspected (the
// result's NaN), the number the result holds otherwise.
TEST(SummaryFields, ZenoTimeEstimateIsNullOrTheResultsNumber) {
  EXPECT_TRUE(run_summary(kBall, "zeno_null.json")["zeno_time_estimate"].is_null());
  const auto model = hybrid::models::make_model("bouncing_ball");
  hybrid::CvodeIntegrator cvode;
  auto r = model->simulate(std::vector<double>{1.0, 0.0}, {.t = 1.0, .j = 3}, {}, cvode);
  EXPECT_TRUE(std::isnan(r.zeno_time_estimate)) << "t_reached: no estimate";
  EXPECT_TRUE(hybridsim::summary_json(*model, r)["zeno_time_estimate"].is_null());
  r.zeno_time_estimate = 4.0;  // as the engine fills it when a run ends zeno_suspected
  EXPECT_EQ(hybridsim::summary_json(*model, r)["zeno_time_estimate"], 4.0);
}

}  // namespace
