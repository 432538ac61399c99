// Bounded resources (issue 17, item 4): an arc that keeps only the ends of
// its flow intervals reports what the full arc reports; a run without --out
// holds O(jumps) samples whatever its horizon; the input limits and the
// memory budget refuse exactly past the stated numbers. (The hostile inputs
// themselves, /dev/zero, FIFOs, sparse files, are rows of
// bad_input_catalogue_test.cpp and cases of tests/faults/bounded_inputs.sh.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/convergence_metrics.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::ArcRecording;
using hybrid::HybridArc;
using hybrid::test_support::CliRun;
using hybrid::test_support::file_bytes;
using hybrid::test_support::hybridsim;

// One component, x = d: flows with d going 2 → 0.5 → 3 → 0 (j = 0), a jump,
// flows down to 0 (j = 1), a jump, one more point (j = 2). The watch is
// "d > 1", as the summary's settling watch with threshold 1.
void push_example(HybridArc& arc) {
  const double d0[] = {2.0, 1.5, 0.5, 0.7, 3.0, 2.0, 0.9, 0.2, 0.0};
  for (int k = 0; k < 9; ++k) arc.push_back(0.1 * k, 0, &d0[k]);
  const double d1[] = {0.0, 4.0, 1.0, 0.5, 0.0};
  for (int k = 0; k < 5; ++k) arc.push_back(0.8 + 0.1 * k, 1, &d1[k]);
  const double d2 = 0.0;
  arc.push_back(1.2, 2, &d2);
}

bool above_one(std::span<const double> x) { return !(x[0] <= 1.0); }

TEST(ArcRecording, FlowIntervalEndsReportWhatTheFullArcReports) {
  HybridArc full(1, {"d"}), ends(1, {"d"});
  ends.set_recording(ArcRecording::flow_interval_ends);
  push_example(full);
  push_example(ends);
  // By construction: 15 samples pushed; kept, the first and latest of each
  // of the three flow intervals, the third interval being one point: 5.
  EXPECT_EQ(full.size(), 15u);
  EXPECT_EQ(ends.recorded_samples(), 15u);
  EXPECT_EQ(ends.size(), 5u);
  // Exact (no tolerance): the kept samples are copies of pushed ones.
  EXPECT_EQ(ends.jump_count(), full.jump_count());
  EXPECT_EQ(ends.jump_times(), full.jump_times());
  ASSERT_EQ(ends.flow_intervals().size(), full.flow_intervals().size());
  for (std::size_t k = 0; k < full.flow_intervals().size(); ++k) {
    EXPECT_EQ(ends.flow_intervals()[k].t_begin, full.flow_intervals()[k].t_begin);
    EXPECT_EQ(ends.flow_intervals()[k].t_end, full.flow_intervals()[k].t_end);
  }
  EXPECT_EQ(ends.end_time().t, full.end_time().t);
  EXPECT_EQ(ends.end_time().j, full.end_time().j);
  EXPECT_EQ(ends.x(ends.size() - 1)[0], full.x(full.size() - 1)[0]);
  EXPECT_EQ(ends.x(0)[0], full.x(0)[0]);
}

TEST(ArcRecording, TheWatchKeepsTheSettlingTime) {
  HybridArc full(1, {"d"}), ends(1, {"d"});
  ends.set_recording(ArcRecording::flow_interval_ends, above_one);
  push_example(full);
  push_example(ends);
  auto d = [](std::span<const double> x) { return x[0]; };
  // The full arc's: the last sample above 1 is d = 4 at t = 0.9, so the
  // sample after it, t = 1.0 (d = 1).
  const double expected = hybrid::verification::settling_time(full, d, 1.0);
  EXPECT_DOUBLE_EQ(expected, 1.0);  // 4 ulp: t = 0.8 + 0.1·2 is formed in floating point
  EXPECT_EQ(hybrid::verification::settling_time(ends, d, 1.0), expected);
  // Fewer samples than pushed, but each change of d > 1 kept with its neighbour.
  EXPECT_LT(ends.size(), full.size());
  EXPECT_EQ(ends.jump_times(), full.jump_times());
}

// Moreau's loop through the library. The reset PID with Coulomb friction
// (it resets every few hundredths of a second, for ever) on T = 50: with
// flow_interval_ends the run ends where the full-recording run ends (the
// same loop and the same doubles: equal bits), holding at most
// 2 (jumps + 1) samples. PID with Coulomb friction (no resets) over
// 2·10⁶ steps (h = 10⁻³, T = 2000): one flow interval, so exactly its two
// ends are held, against 2·10⁶ + 1 recorded: flat in the horizon.
TEST(ArcRecording, MoreauToALargeHorizonHoldsOnlyTheFlowIntervalEnds) {
  hybrid::MoreauOptions ends_only;
  ends_only.recording = ArcRecording::flow_interval_ends;
  const auto reset = hybrid::models::make_model("reset-pid-coulomb");
  const auto reset_relay = reset->relay();
  ASSERT_TRUE(reset_relay);
  const std::vector<double> x0 = reset->default_initial_state();
  const hybrid::Horizon horizon{.t = 50, .j = 1'000'000};
  const auto small_full = hybrid::simulate_moreau(*reset_relay, x0, horizon, {});
  const auto small_ends = hybrid::simulate_moreau(*reset_relay, x0, horizon, ends_only);
  const auto& f = small_full.simulation.arc;
  const auto& e = small_ends.simulation.arc;
  ASSERT_GT(f.jump_count(), 0) << "the example should reset";
  EXPECT_EQ(e.recorded_samples(), f.size());
  EXPECT_LE(e.size(), 2u * (static_cast<std::size_t>(f.jump_count()) + 1u));
  EXPECT_EQ(e.jump_times(), f.jump_times());
  EXPECT_EQ(e.end_time().t, f.end_time().t);
  for (int i = 0; i < f.dim(); ++i) EXPECT_EQ(e.x(e.size() - 1)[i], f.x(f.size() - 1)[i]) << i;
  EXPECT_EQ(small_ends.multiplier.size(), e.size());
  EXPECT_EQ(small_ends.multiplier.back(), small_full.multiplier.back());

  const auto pid = hybrid::models::make_model("pid-coulomb");
  const auto pid_relay = pid->relay();
  ASSERT_TRUE(pid_relay);
  const auto large = hybrid::simulate_moreau(*pid_relay, pid->default_initial_state(), {.t = 2000, .j = 0}, ends_only);
  const auto& arc = large.simulation.arc;
  EXPECT_EQ(large.simulation.cause, hybrid::TerminationCause::t_reached) << large.simulation.message;
  EXPECT_EQ(arc.recorded_samples(), 2'000'001u);  // x0 and every step (sample_every = 1)
  EXPECT_EQ(arc.size(), 2u);
  EXPECT_EQ(arc.end_time().t, 2000.0);  // t_N = t0 + N h, N = 2·10⁶: 2·10⁶ · 10⁻³ rounds to 2000 exactly
  EXPECT_EQ(large.multiplier.size(), 2u);
}

// The program: a run without --out reports what the run with --out reports
// (the summary, byte for byte, and stdout), holding only the ends.
TEST(RunWithoutOut, TheSummaryIsTheFullRunsSummary) {
  for (const std::vector<std::string>& base : {
           std::vector<std::string>{"run", "reset-pid-coulomb", "--solver", "moreau", "--tspan", "0,30"},
           std::vector<std::string>{"run", "bouncing_ball", "--tspan", "0,5", "--output-step", "0.01"},
       }) {
    std::vector<std::string> with = base, without = base;
    with.insert(with.end(), {"--out", "bounded_full.csv", "--summary", "bounded_full.json"});
    without.insert(without.end(), {"--summary", "bounded_ends.json"});
    const CliRun a = hybridsim(with), b = hybridsim(without);
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_EQ(a.out, b.out) << base[1];
    EXPECT_EQ(file_bytes("bounded_full.json"), file_bytes("bounded_ends.json")) << base[1];
  }
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

constexpr const char* kFourSamples = "t,j,x\n0,0,1\n1,0,2\n1,1,0\n2,1,1\n";  // 5 lines of 6 bytes: 30

TEST(InputLimits, RowAndByteLimitsRefuseExactlyPastTheLimit) {
  write_text("bounded_four.csv", kFourSamples);
  EXPECT_EQ(hybridsim({"arc", "stats", "bounded_four.csv", "--max-rows", "4"}).status, 0);
  const CliRun rows = hybridsim({"arc", "stats", "bounded_four.csv", "--max-rows", "3"});
  EXPECT_EQ(rows.status, 2);
  EXPECT_EQ(rows.err,
            "hybridsim: error: bounded_four.csv:5: more than 3 samples (the row limit; --max-rows raises it)\n");
  // The file is 30 bytes (the literal above).
  EXPECT_EQ(hybridsim({"arc", "stats", "bounded_four.csv", "--max-input-bytes", "30"}).status, 0);
  const CliRun bytes = hybridsim({"arc", "stats", "bounded_four.csv", "--max-input-bytes", "29"});
  EXPECT_EQ(bytes.status, 2);
  EXPECT_EQ(
      bytes.err,
      "hybridsim: error: 'bounded_four.csv' has 30 bytes, more than the limit 29 (--max-input-bytes raises it)\n");
  // A run file: the same limit, named by --config.
  write_text("bounded_run.toml", "model = \"bouncing_ball\"\n");  // 24 bytes
  EXPECT_EQ(hybridsim({"run", "--config", "bounded_run.toml", "--max-input-bytes", "24"}).status, 0);
  const CliRun config = hybridsim({"run", "--config", "bounded_run.toml", "--max-input-bytes", "23"});
  EXPECT_EQ(config.status, 2);
  EXPECT_NE(config.err.find("--config: 'bounded_run.toml' has 24 bytes, more than the limit 23"), std::string::npos)
      << config.err;
}

TEST(MemoryBudget, ResampleRefusesExactlyPastTheEstimate) {
  write_text("bounded_four.csv", kFourSamples);
  // memory_budget.hpp's estimate: on [0, 2] with dt = 0.1, 20 intervals, so
  // 21 grid points plus 2 per jump (1 jump): 23 samples of t, j, x and the
  // grid time, 8 bytes each: 23 · 32 = 736 bytes.
  EXPECT_EQ(hybridsim({"arc", "resample", "bounded_four.csv", "--dt", "0.1", "--memory-budget", "736"}).status, 0);
  const CliRun r = hybridsim({"arc", "resample", "bounded_four.csv", "--dt", "0.1", "--memory-budget", "735"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("would hold about 23 samples of 32 bytes (736 bytes), more than the memory budget of 735 bytes"),
            std::string::npos)
      << r.err;
}

TEST(MemoryBudget, EnsembleCountsTheSolutionsHeldAtOnce) {
  // pid-coulomb (3 components) by Moreau on [0, 100] with h = 10⁻³: 10⁵
  // steps, so 10⁵ + 1 samples of t, j, x and λ: 48 bytes each, 4 800 048
  // bytes per solution; two at once (--threads 2): 9 600 096.
  const std::vector<std::string> base{"run",   "pid-coulomb",   "--solver",  "moreau", "--tspan",
                                      "0,100", "--x0",          "2,0,0",     "--x0",   "1,0,0",
                                      "--out", "bounded_e.csv", "--threads", "2",      "--memory-budget"};
  std::vector<std::string> refused = base, one_thread = base;
  refused.push_back("9600095");
  const CliRun r = hybridsim(refused);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("and 2 solutions at once would hold about 2e+05 samples of 48 bytes (9.6e+06 bytes)"),
            std::string::npos)
      << r.err;
  // One worker holds one solution at a time: 4 800 048 bytes fit.
  one_thread.push_back("4800048");
  one_thread[13] = "1";
  const CliRun ok = hybridsim(one_thread);
  EXPECT_EQ(ok.status, 0) << ok.err;
  for (const char* f : {"bounded_e.0.csv", "bounded_e.1.csv"}) std::remove(f);
}

}  // namespace
