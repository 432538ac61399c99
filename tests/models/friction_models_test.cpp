// The paper's closed loops in models/: coordinates (16) and (31), the
// derivation of (48) in x coordinates, (15), and parameter validation.
#include <gtest/gtest.h>

#include <random>

#include "hybrid/errors.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/models/registry.hpp"

namespace hybrid {
namespace {

using models::FrictionPidParameters;

TEST(FrictionModels, CoordinatesOf16RoundTrip) {
  const FrictionPidParameters p{.kp = 5.94, .ki = 2.16, .kd = 4.5};  // Table 2 (b)
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 1000; ++n) {
    const Vec<3> z{u(rng), u(rng), u(rng)};
    const Vec<3> x = p.x_from_z(z);
    // (16) by hand: σ = −k_i (s − r), φ = −k_p (s − r) − k_i x_c.
    EXPECT_NEAR(x[0], -p.ki * z[1], 1e-14);
    EXPECT_NEAR(x[1], -p.kp * z[1] - p.ki * z[0], 1e-13);
    EXPECT_LT((p.z_from_x(x) - z).norm(), 1e-13);
    EXPECT_LT((p.x_from_z(p.z_from_x(z)) - z).norm(), 1e-13);
  }
}

TEST(FrictionModels, MeasurableStatesOf31AreMassTimesSigmaAndPhi) {
  const FrictionPidParameters p{.m = 2.5};
  const double e = 0.3, xc = -0.7;  // s − r, x_c
  const Vec<3> x = p.x_from_z(Vec<3>{xc, e, 0.0});
  const auto [sigma_o, phi_o] = p.measurable(e, xc);
  EXPECT_NEAR(sigma_o, p.m * x[0], 1e-14);  // (31a)
  EXPECT_NEAR(phi_o, p.m * x[1], 1e-14);    // (31b)
  // and with the un-normalized gains k̄ = m k directly:
  EXPECT_NEAR(sigma_o, -(p.m * p.ki) * e, 1e-14);
  EXPECT_NEAR(phi_o, -(p.m * p.kp) * e - (p.m * p.ki) * xc, 1e-14);
}

TEST(FrictionModels, CleggJumpSetAndMapAre48InXCoordinates) {
  // (48) in z: D ⇔ (s − r) x_c ≤ 0 (and τ ∈ [δ, 2δ]), x_c⁺ = 0. The model
  // writes it in x as σφ − (k_p/k_i)σ² ≤ 0 and φ⁺ = (k_p/k_i)σ; check both
  // against z on random states (the atom equals −k_i² (s − r) x_c).
  models::CleggPid clegg;
  const auto& p = clegg.p;
  const StateSet D = clegg.jump_set();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int n = 0; n < 1000; ++n) {
    const Vec<3> z{u(rng), u(rng), u(rng)};
    const Vec<3> x = p.x_from_z(z);
    const Vec<4> xt{x[0], x[1], x[2], 1.5 * p.delta};
    const double product = z[1] * z[0];  // (s − r) x_c
    if (std::abs(product) > 1e-9) EXPECT_EQ(D.contains(xt), product <= 0.0) << "z = " << z.transpose();
    const double atom = D.atom_value(0, xt.data());
    EXPECT_NEAR(atom, -p.ki * p.ki * product, 1e-12 * (1.0 + std::abs(atom)));
    const Vec<4> xp = clegg.jump(xt);
    const Vec<3> expected = p.x_from_z(Vec<3>{0.0, z[1], z[2]});  // x_c⁺ = 0
    EXPECT_LT((xp.head<3>() - expected).norm(), 1e-12);
    EXPECT_EQ(xp[3], 0.0);
  }
  // Outside the dwell window no reset: τ < δ.
  const Vec<4> early{1.0, -1.0, 0.0, 0.5 * p.delta};
  EXPECT_FALSE(D.contains(early));
}

TEST(FrictionModels, StribeckCurveOf15) {
  const FrictionPidParameters p;
  EXPECT_DOUBLE_EQ(p.stribeck(5e-4), 13.1 * 5e-4);  // linear part, |v| ≤ eps_v
  EXPECT_DOUBLE_EQ(p.stribeck(0.1), (1.0 - 1.0 / 3.0) * 20.0 * 0.1 / (1.0 + 20.0 * 0.1));
  EXPECT_DOUBLE_EQ(p.stribeck(-0.1), -p.stribeck(0.1));
  // docs/paper_notes.md: continuous only for L2 = κ(F_s − F_∞)/(1 + κ ε_v) = 13.0719...
  EXPECT_NEAR(p.continuous_L2(), 13.0719, 1e-4);
  FrictionPidParameters c = p;
  c.L2 = c.continuous_L2();
  EXPECT_NEAR(c.stribeck(c.eps_v), c.stribeck(c.eps_v * (1.0 + 1e-12)), 1e-10);
  EXPECT_GT(std::abs(p.stribeck(p.eps_v) - p.stribeck(p.eps_v * (1.0 + 1e-12))), 2e-5);  // Table 1 jumps by ~2.8e-5
  for (double v : {-5.0, -0.5, -1e-4, 0.0, 1e-4, 0.5, 5.0}) {
    EXPECT_LE(std::abs(p.stribeck(v)), p.Fs);  // Assumption 2
    EXPECT_GE(v * p.stribeck(v), 0.0);
  }
}

TEST(FrictionModels, GainsViolatingHurwitzAreRefusedNamingTheInequality) {
  auto message = [](const char* name, double value) {
    auto m = models::make_model("pid-coulomb");
    try {
      m->set_parameter(name, value);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("kd", 0.5).find("kp kd > ki"), std::string::npos);  // 3·0.5 = 1.5 < 4
  EXPECT_NE(message("kp", -1.0).find("kp > 0"), std::string::npos);
  EXPECT_NE(message("ki", 0.0).find("ki > 0"), std::string::npos);
  EXPECT_NE(message("alpha", 2.0).find("alpha"), std::string::npos);
  EXPECT_EQ(message("kd", 6.4), "");
}

TEST(FrictionModels, CatalogueNamesComponentsAndParametersAreTheContract) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected{
      {"pid-coulomb", {"sigma", "phi", "v"}},
      {"pid-stribeck", {"sigma", "phi", "v"}},
      {"reset-pid-coulomb", {"sigma", "phi", "v", "tau"}},
      {"reset-pid-coulomb-stribeck", {"sigma", "phi", "v", "tau"}},
      {"reset-pid-stribeck", {"sigma", "phi", "v", "b"}},
      {"clegg-pid", {"sigma", "phi", "v", "tau"}}};
  for (const auto& [name, components] : expected) {
    auto m = models::make_model(name);
    EXPECT_EQ(m->component_names(), components) << name;
    std::vector<std::string> params;
    for (const auto& p : m->parameters()) params.push_back(p.name);
    EXPECT_EQ(params,
              (std::vector<std::string>{"kp", "ki", "kd", "Fs", "L2", "eps_v", "Finf", "kappa", "alpha", "delta", "m"}))
        << name;
    EXPECT_EQ(m->parameters()[9].value, 0.01) << name;  // delta default
    ASSERT_TRUE(m->relay().has_value()) << name;
    ASSERT_TRUE(m->distance_to_attractor(m->default_initial_state()).has_value()) << name;
  }
}

}  // namespace
}  // namespace hybrid
