// `hybridsim certify`: certificates searched by semidefinite programming
// (CSDP) and proved. Expected results from analysis:
//  - (23): on a slip mode V is a quadratic in (σ, φ − qF, v) with
//    AᵀP + PA ⪯ −e₃e₃ᵀ (decay v²); the least such P is the solution of the
//    Lyapunov equation AᵀP + PA = −e₃e₃ᵀ, unique as A is Hurwitz, and P of
//    (25b) solves it with −c e₃e₃ᵀ (docs/paper_notes.md, checked identity),
//    so the search returns P (25b) / c, c = 2 (kp kd − ki) = 30.4; in stick
//    ⟨∇V, f⟩ = σ ∂_φV forces V flat on the band, which gives (27) / c;
//  - (44): (47) is in the piecewise-quadratic family (its dead zone and |σ|
//    are hinges at φ = ±F_s, σ = 0), so a certificate exists (Prop. 4);
//  - (23)+(36): the loop hunts (a limit cycle with v ≢ 0, Section 6.1):
//    along it V would fall by ∫ v² > 0 per period and not rise at jumps,
//    so no certificate exists and the exact SDP is infeasible;
//  - (23) with one quadratic per mode: σ ∂_φV = 0 on the stick band makes
//    V flat in φ there, and then the jump D1 (V(q = 1) = … + (φ − F)² ≤ V(q = 0))
//    fails for φ > F: infeasible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hybridsim/run_command.hpp"

namespace {

struct Result {
  int status;
  nlohmann::json json;
  std::string err;
};

Result certify(std::vector<std::string> args) {
  args.insert(args.begin(), "certify");
  std::ostringstream out, err;
  const int status = hybridsim::hybridsim_main(args, out, err);
  Result r{status, nullptr, err.str()};
  if (status != 2) r.json = nlohmann::json::parse(out.str());
  return r;
}

double entry(const nlohmann::json& piece, const char* m, int i, int j) { return piece[m][i][j].get<double>(); }

TEST(Certify, FindsTheLyapunovFunctionOfTheCoulombAutomatonAndItIsPTwentyFiveOverC) {
  const auto r = certify({"hdelta-coulomb"});
  ASSERT_EQ(r.status, 0) << r.err << r.json.dump(1);
  EXPECT_EQ(r.json["verdict"], "found");
  EXPECT_TRUE(r.json["proved"].get<bool>());
  EXPECT_EQ(r.json["proof"]["verdict"], "proved");
  const double kp = 3.0, ki = 4.0, kd = 6.4, c = 2.0 * (kp * kd - ki), Fs = 1.0;
  // (σ, φ, v) block of the q = 1 piece against P (25b) / c; the linear
  // term −2 F_s φ / c and the constant F_s² / c of (φ − F_s)².
  const auto& slip = r.json["certificate"][0];
  ASSERT_EQ(slip["region"], "q = 1");
  const double P25[3][3] = {{kd / ki, 0.0, -1.0}, {0.0, 1.0, 0.0}, {-1.0, 0.0, kp}};
  // SDP accuracy: CSDP's relative tolerances are 1e-9; 1e-6 of the entries.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(c * entry(slip, "H", i, j), P25[i][j], 1e-6) << i << "," << j;
  }
  EXPECT_NEAR(c * slip["h"][1].get<double>(), -2.0 * Fs, 1e-6);
  EXPECT_NEAR(c * slip["h0"].get<double>(), Fs * Fs, 1e-6);
  // Stick, on the band |φ| ≤ F_s: (k_d/k_i) σ² / c alone (flat in φ).
  const auto& band = r.json["certificate"][3];
  ASSERT_EQ(band["region"].get<std::string>().find("q = 0, phi >= -1"), 0u) << band["region"];
  EXPECT_NEAR(c * entry(band, "H", 0, 0), kd / ki, 1e-6);
  EXPECT_NEAR(c * entry(band, "H", 1, 1), 0.0, 1e-6);
  EXPECT_NEAR(c * band["h"][1].get<double>(), 0.0, 1e-6);
}

TEST(Certify, FindsOneForTheResetStribeckAutomaton) {
  const auto r = certify({"hdelta-reset-stribeck"});
  ASSERT_EQ(r.status, 0) << r.err << r.json.dump(1);
  EXPECT_EQ(r.json["verdict"], "found");
  EXPECT_EQ(r.json["proof"]["flow"]["verdict"], "proved");
  EXPECT_EQ(r.json["proof"]["jump"]["verdict"], "proved");
}

TEST(Certify, NoneExistsWhereTheLoopHunts) {
  const auto r = certify({"hdelta-stribeck-limit"});
  ASSERT_EQ(r.status, 1) << r.err << r.json.dump(1);
  EXPECT_EQ(r.json["verdict"], "infeasible");
  EXPECT_FALSE(r.json["sdp"]["relaxed"].get<bool>());  // from the exact problem
  EXPECT_LT(r.json["sdp"]["farkas_residual"].get<double>(), 1e-6);
}

TEST(Certify, OneQuadraticPerModeCannotCertifyTheStickMode) {
  const auto r = certify({"hdelta-coulomb", "--family", "quadratic"});
  ASSERT_EQ(r.status, 1) << r.err << r.json.dump(1);
  EXPECT_EQ(r.json["verdict"], "infeasible");
}

TEST(Certify, BadInputIsStatus2) {
  EXPECT_EQ(certify({"pid-stribeck"}).status, 2);  // no piecewise-affine data
  EXPECT_EQ(certify({"pid-coulomb"}).status, 2);   // no certificate search
  EXPECT_EQ(certify({"hdelta-coulomb", "--family", "cubic"}).status, 2);
  EXPECT_EQ(certify({"hdelta-coulomb", "--tolerance", "inf"}).status, 2);
  EXPECT_EQ(certify({"hdelta-coulomb", "--samples", "0"}).status, 2);
  setenv("HYBRID_CSDP", "/nonexistent/csdp", 1);
  const auto missing = certify({"hdelta-coulomb"});
  unsetenv("HYBRID_CSDP");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("coinor-csdp"), std::string::npos) << missing.err;
}

}  // namespace
