// Sampled checks on plugin domains whose C or D is thin (thin_set_plugin.cpp):
// the samplers project onto the thin parts the sets' formulas show, so the
// check compares samples there instead of drawing candidates that are never
// accepted; and it still fails where the certificate fails.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;

CliRun thin(std::vector<std::string> args) {
  static bool loaded = false;
  if (!loaded) args.insert(args.begin(), {"--plugin", THIN_SET_PLUGIN});
  loaded = true;
  return hybrid::test_support::hybridsim(args);
}

// D = {τ ≥ T} on the box τ ∈ [0, T] is {τ = T}: every jump sample has
// τ = T, and V(g) − V = (0.25 − 1) z² ≤ 0 holds (gain 0.5).
TEST(ThinSetPlugin, AJumpSetThinByTheBoxIsSampledOnItsEdge) {
  const auto r = thin({"check", "test-timer-halving", "--lyapunov", "Vtimer", "--samples", "2000"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "holds");
  EXPECT_EQ(j["jump_samples"], 2000);
  EXPECT_EQ(j["jump_counterexample"][1], 1.0);  // τ = T
  EXPECT_EQ(j["flow_samples"], 2000);
}

// gain 2: V(g) − V = 3 z² > 0 wherever z ≠ 0 in D, relative (V(g) − V)/(1 +
// V) = 3 z²/(1 + z²), at most 3·4/5 = 2.4 at |z| = 2.
TEST(ThinSetPlugin, AThinJumpSetStillFailsAFailingCertificate) {
  const auto r =
      thin({"check", "test-timer-halving", "--lyapunov", "Vtimer", "--param", "gain=2", "--samples", "2000"});
  EXPECT_EQ(r.status, 1) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "fails");
  EXPECT_GT(j["jump_max"].get<double>(), 2.0);
  EXPECT_LE(j["jump_max"].get<double>(), 2.4);
}

// C = {y = 0} ∪ {x ≥ 1} in the box [−2, 2]²: without the projection only
// x ≥ 1 (a quarter of the box) would be sampled; with it, part of the
// samples lie on y = 0 with x < 1. D = ∅: no jump condition, no jump samples.
TEST(ThinSetPlugin, AnEqualityOfTheFlowSetIsSampled) {
  const auto r = thin({"check", "test-sliding-line", "--lyapunov", "Vline", "--samples", "4000"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "holds");
  EXPECT_EQ(j["flow_samples"], 4000);
  EXPECT_EQ(j["jump_samples"], 0);
  EXPECT_TRUE(j["jump_max"].is_null());
}

}  // namespace
