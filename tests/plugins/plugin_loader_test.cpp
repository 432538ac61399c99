// hybridsim --plugin, in-process: a one-line plugin is a model like the
// built-in ones; every library the loader refuses gets a one-line error
// naming it and exit status 2. Expected jump times: the counter plugin's
// closed form t_k = k / rate.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "hybridsim/run_command.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::hybridsim;

TEST(Plugin, OneLinePluginIsListedDescribedAndRun) {
  const auto list = hybridsim({"--plugin", COUNTER_PLUGIN, "list"});
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_NE(list.out.find("test-counter"), std::string::npos);
  EXPECT_NE(list.out.find("bouncing_ball"), std::string::npos);  // the built-in ones stay

  const auto describe = hybridsim({"describe", "test-counter"});  // loaded once, stays loaded
  ASSERT_EQ(describe.status, 0) << describe.err;
  EXPECT_NE(describe.out.find("rate"), std::string::npos);

  // rate = 4: jumps at 0.25, 0.5, 0.75 (rtol 1e-10; printed to 12 digits).
  const auto run = hybridsim({"run", "test-counter", "--param", "rate=4", "--tspan", "0,0.9", "--rtol", "1e-10"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("jumps        3"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("at t = 0.25"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("at t = 0.75"), std::string::npos) << run.out;

  // The model's own validate() reaches the user through the plugin.
  const auto bad = hybridsim({"run", "test-counter", "--param", "rate=-1"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("rate must be > 0"), std::string::npos) << bad.err;
}

// A plugin model with f(x, t, j) and a jump set of (t, j) (clock_plugin.cpp):
// one jump at t = pi, then x = 2 sin t, so x(4) = 2 sin 4.
TEST(Plugin, AModelOfHybridTimeRunsThroughAPlugin) {
  const auto run = hybridsim(
      {"--plugin", CLOCK_PLUGIN, "run", "test-hybrid-clock", "--tspan", "0,4", "--rtol", "1e-10", "--atol", "1e-12"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("jumps        1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("at t = 3.14159265"), std::string::npos) << run.out;  // pi, to the printed digits
  const std::string key = "x_end        {\"x\":";
  const auto at = run.out.find(key);
  ASSERT_NE(at, std::string::npos) << run.out;
  // 1e-7: rtol 1e-10 over 4 time units with |x| <= 2 gives a global error
  // ~1e-8 (about 100 rtol |x|, as CVODE's local control allows).
  EXPECT_NEAR(std::stod(run.out.substr(at + key.size())), 2.0 * std::sin(4.0), 1e-7) << run.out;
}

TEST(Plugin, LoadingTheSameLibraryTwiceIsANameClash) {
  const auto r = hybridsim({"--plugin", COUNTER_PLUGIN, "--plugin=" COUNTER_PLUGIN, "list"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'test-counter' is already taken"), std::string::npos) << r.err;
}

struct Refused {
  std::string name;  // the test's name: stable and readable (GoogleTest would print the bytes)
  std::vector<std::string> args;
  std::string message;
};

// GoogleTest prints a parameter it cannot name as its bytes (heap addresses
// included) and CTest keeps that in the test's name: print the words instead.
void PrintTo(const Refused& r, std::ostream* os) {
  *os << "hybridsim";
  // A library by its file name: the build folder is no part of the test.
  for (const auto& word : r.args) *os << " " << word.substr(word.rfind('/') + 1);
}

class PluginRefused : public ::testing::TestWithParam<Refused> {};

TEST_P(PluginRefused, ExitsTwoWithOneLineNamingTheProblem) {
  const auto r = hybridsim(GetParam().args);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PluginRefused,
    ::testing::Values(
        Refused{"MissingFile", {"--plugin", "/no/such/libplugin.so", "list"}, "cannot load"},
        Refused{"NotAPlugin", {"--plugin", NOT_A_PLUGIN, "list"}, "not a libhybrid plugin"},
        Refused{"OtherAbi", {"--plugin", WRONG_ABI_PLUGIN, "list"}, "built for plugin ABI 999"},
        Refused{"RegistrationThrows", {"--plugin", THROWING_PLUGIN, "list"}, "registration failed: no licence server"},
        Refused{"NameTaken", {"--plugin", NAME_CLASH_PLUGIN, "list"}, "model name 'bouncing_ball' is already taken"},
        Refused{"NoModel", {"--plugin", EMPTY_PLUGIN, "list"}, "registers no model"},
        Refused{"PluginWithoutPath", {"list", "--plugin"}, "--plugin needs the path of a shared library"},
        Refused{"PluginEqualsEmpty", {"--plugin=", "list"}, "--plugin needs the path of a shared library"}),
    [](const ::testing::TestParamInfo<Refused>& info) { return info.param.name; });

}  // namespace
