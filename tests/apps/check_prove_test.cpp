// `hybridsim check --prove`: the paper's conditions decided on the whole box
// [−3, 3] (τ ∈ [0, 2δ], modes enumerated). Expected verdicts: proved where
// the paper proves them (Prop. 1 for V (25) on (17), with v = 0; Prop. 3 on
// (30); Prop. 2 for V̄ (27) on (23); Prop. 4 for V̄ₑ (47) on (44)); fails
// where the analysis says they fail: V̄∞ (37) on (23)+(36) in the stick
// band F∞ < |φ| ≤ F_s, where ⟨∇V̄∞, f⟩ = 2 (|φ| − F∞) sign(φ) σ, and V̂ (35)
// on C_stick of (33), where ⟨∇V̂, f̂⟩ = 2 σ φ̂ (docs/paper_notes.md).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hybridsim/run_command.hpp"

namespace {

struct Result {
  int status;
  nlohmann::json json;
  std::string err;
};

Result prove(std::vector<std::string> args) {
  args.insert(args.begin(), "check");
  args.push_back("--prove");
  args.push_back("--samples");
  args.push_back("3000");
  std::ostringstream out, err;
  const int status = hybridsim::hybridsim_main(args, out, err);
  Result r{status, nullptr, err.str()};
  if (status != 2) r.json = nlohmann::json::parse(out.str());
  return r;
}

void expect_proved(const Result& r, bool has_jumps) {
  ASSERT_EQ(r.status, 0) << r.err << r.json.dump(1);
  EXPECT_EQ(r.json["verdict"], "proved");
  EXPECT_EQ(r.json["flow"]["verdict"], "proved");
  EXPECT_EQ(r.json["flow"]["undecided_boxes"], 0);
  EXPECT_LT(r.json["flow"]["empty_regions"].get<int>(), r.json["flow"]["regions"].get<int>());  // not vacuous
  if (has_jumps) {
    EXPECT_EQ(r.json["jump"]["verdict"], "proved");
    EXPECT_LT(r.json["jump"]["empty_regions"].get<int>(), r.json["jump"]["regions"].get<int>());
  } else {
    EXPECT_TRUE(r.json["jump"].is_null());
  }
  // The declaration agreed with the model on every sample (rounding only).
  EXPECT_GT(r.json["declaration_check"]["flow_samples"].get<long>(), 0);
  EXPECT_LT(r.json["declaration_check"]["worst_mismatch"].get<double>(), 1e-12);
}

TEST(CheckProve, ThePaperPropositionsAreProvedOnTheWholeBox) {
  expect_proved(prove({"pid-coulomb", "--lyapunov", "V25"}), false);            // Prop. 1, v = 0 included
  expect_proved(prove({"reset-pid-coulomb", "--lyapunov", "V25"}), true);       // Prop. 3
  expect_proved(prove({"hdelta-coulomb", "--lyapunov", "Vbar27"}), true);       // Prop. 2
  expect_proved(prove({"hdelta-reset-stribeck", "--lyapunov", "Ve47"}), true);  // Prop. 4
  // Prop. 3 holds for every α in [0, 1].
  expect_proved(prove({"reset-pid-coulomb", "--lyapunov", "V25", "--param", "alpha=0.3"}), true);
  // Other gains of Table 2 (b): c = 2 (kp kd − ki) > 0 still.
  expect_proved(prove({"hdelta-coulomb", "--lyapunov", "Vbar27", "--param", "kp=5.94", "--param", "ki=2.16", "--param",
                       "kd=4.5"}),
                true);
}

TEST(CheckProve, VbarInfinityFailsInTheStickBand) {
  const auto r = prove({"hdelta-stribeck-limit", "--lyapunov", "Vinf37"});
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.json["verdict"], "fails");
  const auto& c = r.json["flow"]["counterexample"];
  const auto x = c["state"].get<std::vector<double>>();
  const double Finf = 1.0 / 3.0, Fs = 1.0;
  EXPECT_EQ(x[2], 0.0);  // stick: v = 0, q = 0
  EXPECT_EQ(x[3], 0.0);
  EXPECT_GT(std::abs(x[1]), Finf);
  EXPECT_LE(std::abs(x[1]), Fs);
  const double closed_form = 2.0 * (std::abs(x[1]) - Finf) * (x[1] > 0 ? 1.0 : -1.0) * x[0];
  EXPECT_LE(c["value"][0].get<double>(), closed_form * (1 + 1e-12));
  EXPECT_GE(c["value"][1].get<double>(), closed_form * (1 - 1e-12));
  EXPECT_NEAR(c["checked_value"].get<double>(), closed_form, 1e-12 * (1 + closed_form));
}

TEST(CheckProve, VhatFailsOnCStick) {
  const auto r = prove({"hdelta-reset-coulomb-shifted", "--lyapunov", "Vhat35"});
  ASSERT_EQ(r.status, 1) << r.err;
  const auto& c = r.json["flow"]["counterexample"];
  const auto x = c["state"].get<std::vector<double>>();
  EXPECT_EQ(x[2], 0.0);  // C_stick: v = 0, q = 0, a φ̂ ≤ 0
  EXPECT_EQ(x[3], 0.0);
  EXPECT_LE(x[5] * x[1], 0.0);
  const double closed_form = 2.0 * x[0] * x[1];  // 2 σ φ̂ (c v² = 0 there)
  EXPECT_GT(closed_form, 0.0);
  EXPECT_LE(c["value"][0].get<double>(), closed_form * (1 + 1e-12));
  EXPECT_GE(c["value"][1].get<double>(), closed_form * (1 - 1e-12));
}

TEST(CheckProve, ATooLargeRateFailsWhereTheIdentityLeavesNoRoom) {
  // ⟨∇V̄, f⟩ = −c v² exactly in slip (28a): any rate above c fails there.
  const auto r = prove({"hdelta-coulomb", "--lyapunov", "Vbar27", "--rate", "30.5"});  // c = 30.4
  ASSERT_EQ(r.status, 1) << r.err;
  const auto x = r.json["flow"]["counterexample"]["state"].get<std::vector<double>>();
  EXPECT_NE(x[3], 0.0);  // in slip
  EXPECT_NEAR(r.json["flow"]["counterexample"]["checked_value"].get<double>(), 0.1 * x[2] * x[2], 1e-9);
}

TEST(CheckProve, TheBudgetLeavesItUndecidedWithTheCellsLeft) {
  const auto r = prove({"hdelta-reset-stribeck", "--lyapunov", "Ve47", "--prove-boxes", "50"});
  ASSERT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.json["verdict"], "undecided");
  EXPECT_GT(r.json["jump"]["undecided_boxes"].get<long>(), 0);
  EXPECT_GT(r.json["jump"]["undecided_volume"].get<double>(), 0.0);
  ASSERT_TRUE(r.json["jump"].contains("undecided"));
  EXPECT_FALSE(r.json["jump"]["undecided"][0]["examples"].empty());
}

TEST(CheckProve, ABoxOfTheUsersOwn) {
  // V̂ (35) on C_stick fails wherever σ φ̂ > 0: with σ kept ≥ 0.5 and φ̂ in
  // a's half-line the counterexample is in the smaller box; with σ = 0 the
  // stick condition is 2 σ φ̂ = 0 and the flow condition is proved.
  const auto r = prove({"hdelta-reset-coulomb-shifted", "--lyapunov", "Vhat35", "--box", "sigma=0.5,2"});
  ASSERT_EQ(r.status, 1) << r.err;
  const auto x = r.json["flow"]["counterexample"]["state"].get<std::vector<double>>();
  EXPECT_GE(x[0], 0.5);
  EXPECT_LE(x[0], 2.0);
  EXPECT_EQ(r.json["box"]["lo"][0], 0.5);
  const auto zero = prove({"hdelta-reset-coulomb-shifted", "--lyapunov", "Vhat35", "--box", "sigma=0,0"});
  ASSERT_EQ(zero.status, 0) << zero.err << zero.json.dump(1);
  for (const char* bad : {"sigma=2,1", "sigma=0", "omega=0,1", "sigma=nan,1"}) {
    EXPECT_EQ(prove({"hdelta-reset-coulomb-shifted", "--lyapunov", "Vhat35", "--box", bad}).status, 2) << bad;
  }
}

TEST(CheckProve, ModelsWithoutDeclaredStructureAreRefused) {
  // ψ of (15) in the loop's flow is not declared: no proof, a clear refusal.
  const auto r = prove({"pid-stribeck", "--lyapunov", "V25"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("declares no piecewise-affine structure"), std::string::npos) << r.err;
  EXPECT_EQ(prove({"pid-coulomb", "--lyapunov", "V25", "--prove-boxes", "0"}).status, 2);
  EXPECT_EQ(prove({"pid-coulomb", "--lyapunov", "V25", "--along", "1,0,0"}).status, 2);
}

}  // namespace
