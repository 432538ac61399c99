// The same command twice gives byte-identical output files: one event-driven
// run (CVODE, bouncing ball) and one Moreau run (reset PID with Coulomb
// friction). Ensembles over 1 and 2 threads are tests/solvers/ensemble_test.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/run_command.hpp"

namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << "missing " << path;
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Runs `args` twice, the k-th time with --out PREFIX.k.csv --summary
// PREFIX.k.json, and compares the two runs' files byte by byte.
void expect_identical_runs(const std::string& prefix, std::vector<std::string> args) {
  std::string stdout_of[2];
  for (int k = 0; k < 2; ++k) {
    const std::string csv = prefix + "." + std::to_string(k) + ".csv", json = prefix + "." + std::to_string(k) + ".json";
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
  expect_identical_runs("determinism_moreau", {"run", "reset-pid-coulomb", "--solver", "moreau", "--dt", "1e-3",
                                               "--tspan", "0,5"});
}

TEST(Determinism, RandomPriorityWithASeedIsByteIdentical) {
  expect_identical_runs("determinism_random", {"run", "ramp_reset", "--param", "ceiling=2", "--x0", "0.5",
                                               "--priority", "random", "--seed", "7", "--tspan", "0,30"});
}

}  // namespace
