// The same command twice gives byte-identical output files: one event-driven
// run (CVODE, bouncing ball) and one Moreau run (reset PID with Coulomb
// friction). hybridsim's ensembles (several --x0) give the same files with
// --threads 1 and --threads 2, for every solver. The library's Moreau
// ensembles over 1 and 2 threads are tests/solvers/ensemble_test.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/run_command.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::file_bytes;

// Runs `args` twice, the k-th time with --out PREFIX.k.csv --summary
// PREFIX.k.json, and compares the two runs' files byte by byte.
void expect_identical_runs(const std::string& prefix, std::vector<std::string> args) {
  std::string stdout_of[2];
  for (int k = 0; k < 2; ++k) {
    const std::string csv = prefix + "." + std::to_string(k) + ".csv",
                      json = prefix + "." + std::to_string(k) + ".json";
    std::remove(csv.c_str());
    std::remove(json.c_str());
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", csv, "--summary", json, "--no-progress"});
    std::ostringstream out, err;
    ASSERT_EQ(hybridsim::hybridsim_main(a, out, err), 0) << err.str();
    stdout_of[k] = out.str();
  }
  for (const char* ext : {".csv", ".json"}) {
    const std::string a = file_bytes(prefix + ".0" + ext), b = file_bytes(prefix + ".1" + ext);
    ASSERT_GT(a.size(), 100u) << prefix << ext << " is suspiciously small";
    ASSERT_EQ(a.size(), b.size()) << prefix << ext << ": the two runs wrote files of different sizes";
    std::size_t first = 0;
    while (first < a.size() && a[first] == b[first]) ++first;
    EXPECT_EQ(first, a.size()) << prefix << ext << ": first differing byte at offset " << first;
  }
  EXPECT_EQ(stdout_of[0], stdout_of[1]);
}

TEST(Determinism, EventDrivenRunIsByteIdentical) {
  expect_identical_runs("determinism_ball", {"run", "bouncing_ball", "--param", "restitution=0.7", "--x0", "height=2",
                                             "--tspan", "0,10", "--jspan", "0,50"});
}

TEST(Determinism, MoreauRunIsByteIdentical) {
  expect_identical_runs("determinism_moreau",
                        {"run", "reset-pid-coulomb", "--solver", "moreau", "--dt", "1e-3", "--tspan", "0,5"});
}

TEST(Determinism, RandomPriorityWithASeedIsByteIdentical) {
  expect_identical_runs("determinism_random", {"run", "ramp_reset", "--param", "ceiling=2", "--x0", "0.5", "--priority",
                                               "random", "--seed", "7", "--tspan", "0,30"});
}

// Several initial states: the same command with --threads 1 and --threads
// 2 writes byte-identical CSVs (one per state) and summaries. Enough states
// that both workers take several, in an order that depends on timing.
void expect_thread_count_does_not_matter(const std::string& prefix, std::vector<std::string> args,
                                         const std::vector<std::string>& states) {
  for (const auto& x : states) args.insert(args.end(), {"--x0", x});
  std::string stdout_of[2];
  const char* threads[2] = {"1", "2"};
  for (int r = 0; r < 2; ++r) {
    const std::string out = prefix + ".t" + threads[r];
    for (std::size_t k = 0; k < states.size(); ++k) std::remove((out + "." + std::to_string(k) + ".csv").c_str());
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--threads", threads[r], "--out", out + ".csv", "--summary", out + ".json", "--no-progress"});
    std::ostringstream o, e;
    ASSERT_EQ(hybridsim::hybridsim_main(a, o, e), 0) << e.str();
    stdout_of[r] = o.str();
  }
  std::vector<std::string> files;
  for (std::size_t k = 0; k < states.size(); ++k) files.push_back("." + std::to_string(k) + ".csv");
  for (const auto& suffix : files) {
    const std::string a = file_bytes(prefix + ".t1" + suffix), b = file_bytes(prefix + ".t2" + suffix);
    ASSERT_GT(a.size(), 100u) << prefix << suffix << " is suspiciously small";
    EXPECT_TRUE(a == b) << prefix << suffix << ": --threads 1 and --threads 2 differ";
  }
  // The summaries name their own CSVs (".t1." / ".t2."): compare them with
  // the names made equal.
  std::string s1 = file_bytes(prefix + ".t1.json"), s2 = file_bytes(prefix + ".t2.json");
  for (std::size_t p = 0; (p = s2.find(prefix + ".t2.", p)) != std::string::npos;)
    s2.replace(p, prefix.size() + 4, prefix + ".t1.");
  EXPECT_GT(s1.size(), 100u);
  EXPECT_TRUE(s1 == s2) << prefix << ": the summaries differ";
  EXPECT_EQ(stdout_of[0], stdout_of[1]);
}

const std::vector<std::string> kBallStates = {"1,0", "2,0", "0.5,1", "3,-1", "1.5,2", "2.5,0", "0.2,0", "4,0"};

TEST(Determinism, CvodeEnsembleDoesNotDependOnTheThreadCount) {
  expect_thread_count_does_not_matter("determinism_ens_cvode",
                                      {"run", "bouncing_ball", "--tspan", "0,5", "--jspan", "0,40"}, kBallStates);
}

TEST(Determinism, OdeintEnsembleDoesNotDependOnTheThreadCount) {
  expect_thread_count_does_not_matter(
      "determinism_ens_odeint", {"run", "bouncing_ball", "--solver", "odeint", "--tspan", "0,5", "--jspan", "0,40"},
      kBallStates);
}

TEST(Determinism, MoreauEnsembleDoesNotDependOnTheThreadCount) {
  expect_thread_count_does_not_matter(
      "determinism_ens_moreau", {"run", "reset-pid-coulomb", "--solver", "moreau", "--dt", "2e-3", "--tspan", "0,2"},
      {"2,0,0,0", "1,0.5,0,0", "-1,0,0,0", "0.5,-0.5,0,0", "1.5,0,0.1,0", "-2,1,0,0"});
}

TEST(Determinism, RandomPriorityEnsembleDoesNotDependOnTheThreadCount) {
  expect_thread_count_does_not_matter(
      "determinism_ens_random",
      {"run", "ramp_reset", "--param", "ceiling=2", "--priority", "random", "--seed", "7", "--tspan", "0,30"},
      {"0.5", "0.1", "1.5", "0.9", "1.2"});
}

}  // namespace
