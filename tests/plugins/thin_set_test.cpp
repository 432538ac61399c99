// Sampled checks on plugin domains whose C or D is thin (thin_set_plugin.cpp):
// the samplers project onto the thin parts the sets' formulas show, so the
// check compares samples there instead of drawing candidates that are never
// accepted; and it still fails where the certificate fails.
#include <gtest/gtest.h>

#include <cmath>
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

// --along on a plugin model (CVODE): z halves at every τ = T = 1, V = z²
// decreases in flow and at the jumps (holds; jumps at t = 1, ..., 4 before
// t = 4.5). With gain 2 the first jump raises V from z(1)² to 4 z(1)², z(1)
// = 1.5 e^{-1}, by 3 (1.5 e^{-1})² = 3 e^{-2} V(x0): fails at the jump steps,
// the largest excess that one (the next ones start from a larger z but
// z(2)² = 4 e^{-2} z(1)² < z(1)²), to CVODE's accuracy.
TEST(ThinSetPlugin, AlongSolutionsOfAPluginModel) {
  const auto ok = thin({"check", "test-timer-halving", "--lyapunov", "Vtimer", "--along", "1.5,0", "--tspan", "0,4.5"});
  ASSERT_EQ(ok.status, 0) << ok.err << ok.out;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["verdict"], "holds");
  EXPECT_EQ(j["jump_steps"], 4);
  const auto bad = thin({"check", "test-timer-halving", "--lyapunov", "Vtimer", "--along", "1.5,0", "--tspan", "0,3",
                         "--param", "gain=2"});
  EXPECT_EQ(bad.status, 1) << bad.err << bad.out;
  const auto b = nlohmann::json::parse(bad.out);
  EXPECT_EQ(b["verdict"], "fails");
  EXPECT_NEAR(b["jump_worst_excess"].get<double>(), 3.0 * std::exp(-2.0), 1e-6);
  EXPECT_EQ(b["jump_where"]["t"], 1.0);
}

// --prove on a plugin model that declares its piecewise-affine data: with
// gain 0.5 both conditions hold on the whole box (⟨∇V, f⟩ = −2z², V(g) − V =
// −0.75 z²); with gain 2 the jump condition fails by 3 z² at a state of D
// (τ = T), and the model without a declaration (test-sliding-line) is refused.
TEST(ThinSetPlugin, APluginModelIsProvedFromItsDeclaration) {
  const auto ok = thin({"check", "test-timer-halving", "--lyapunov", "Vtimer", "--prove", "--samples", "2000"});
  ASSERT_EQ(ok.status, 0) << ok.err << ok.out;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["verdict"], "proved");
  EXPECT_EQ(j["jump"]["verdict"], "proved");
  const auto bad = thin(
      {"check", "test-timer-halving", "--lyapunov", "Vtimer", "--prove", "--param", "gain=2", "--samples", "2000"});
  ASSERT_EQ(bad.status, 1) << bad.err << bad.out;
  const auto b = nlohmann::json::parse(bad.out);
  EXPECT_EQ(b["flow"]["verdict"], "proved");
  const auto& c = b["jump"]["counterexample"];
  const auto x = c["state"].get<std::vector<double>>();
  EXPECT_EQ(x[1], 1.0);  // τ = T
  EXPECT_NEAR(c["checked_value"].get<double>(), 3.0 * x[0] * x[0], 1e-12);
  const auto none = thin({"check", "test-sliding-line", "--lyapunov", "Vline", "--prove", "--samples", "2000"});
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("declares no piecewise-affine structure"), std::string::npos) << none.err;
}

// certify on a plugin model: with gain 0.5 the least certificate of the
// family is V = z²/2 (⟨∇V, f⟩ = −z² exactly; V(g) − V = −3z²/8 ≤ 0), found
// and proved; with gain 2 every V = p z² grows at jumps (by 3 p z²), so the
// search is infeasible.
TEST(ThinSetPlugin, APluginModelIsCertified) {
  const auto ok = thin({"certify", "test-timer-halving"});
  ASSERT_EQ(ok.status, 0) << ok.err << ok.out;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["verdict"], "found");
  EXPECT_TRUE(j["proved"].get<bool>());
  EXPECT_NEAR(j["certificate"][0]["H"][0][0].get<double>(), 0.5, 1e-6);
  const auto bad = thin({"certify", "test-timer-halving", "--param", "gain=2"});
  ASSERT_EQ(bad.status, 1) << bad.err << bad.out;
  EXPECT_EQ(nlohmann::json::parse(bad.out)["verdict"], "infeasible");
}

}  // namespace
