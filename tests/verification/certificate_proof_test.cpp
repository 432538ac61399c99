// Proofs of Lyapunov conditions from declared piecewise-affine data
// (verification/certificate_proof.hpp), on systems whose conditions have
// closed forms:
//   x' = A x, A = [[−1, 2], [−2, −1]], V = |x|²: ⟨∇V, Ax⟩ = −2|x|² exactly
//   (the rotation part cancels), so W = c|x|² holds iff c ≤ 2;
//   x⁺ = ρ x on D = {x₀ ≥ 0}: V(ρx) − V(x) = (ρ² − 1)|x|² ≤ 0 iff |ρ| ≤ 1.
#include <gtest/gtest.h>

#include "hybrid/errors.hpp"
#include "hybrid/verification/certificate_proof.hpp"

namespace {

using namespace hybrid;
using namespace hybrid::verification;
using Verdict = RegionProofResult::Verdict;

PiecewiseAffine spiral(double rho) {
  Eigen::MatrixXd A(2, 2);
  A << -1, 2, -2, -1;
  PiecewiseAffine m{2, {{"all", Region(2), A, Eigen::VectorXd::Zero(2)}}, {}, {}};
  m.jumps.push_back(
      {"x0 >= 0", Region(2).at_least(0, 0.0), rho * Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2)});
  return m;
}

PiecewiseQuadratic squared_norm() {
  return {2, {{"all", Region(2), {Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2), 0.0}}}};
}

ProofRate rate(double c) {
  QuadraticForm w = QuadraticForm::zero(2);
  w.H = c * Eigen::MatrixXd::Identity(2, 2);
  return {w, 0.0};
}

const Box kBox{{-2.0, -2.0}, {2.0, 2.0}};

TEST(CertificateProof, TheRateOfTheClosedFormIsProvedAndAnyLargerOneFails) {
  const auto m = spiral(0.5);
  const auto proved = prove_flow_condition(m, squared_norm(), rate(2.0), kBox, {}, {});
  EXPECT_EQ(proved.verdict, Verdict::proved);
  EXPECT_EQ(proved.regions, 1);
  const auto fails = prove_flow_condition(m, squared_norm(), rate(2.01), kBox, {}, {});
  ASSERT_EQ(fails.verdict, Verdict::fails);
  const auto& x = fails.proofs.back().result.counterexample;
  const double expected = 0.01 * (x[0] * x[0] + x[1] * x[1]);  // (c − 2)|x|²
  EXPECT_LE(fails.proofs.back().result.value.lo, expected * (1 + 1e-12));
  EXPECT_GE(fails.proofs.back().result.value.hi, expected * (1 - 1e-12));
  // The same rate written as c V.
  EXPECT_EQ(prove_flow_condition(m, squared_norm(), ProofRate{std::nullopt, 2.0}, kBox, {}, {}).verdict,
            Verdict::proved);
}

TEST(CertificateProof, JumpsThatShrinkAreProvedThoseThatGrowFail) {
  EXPECT_EQ(prove_jump_condition(spiral(0.5), squared_norm(), kBox, {}, {}).verdict, Verdict::proved);
  EXPECT_EQ(prove_jump_condition(spiral(-1.0), squared_norm(), kBox, {}, {}).verdict, Verdict::proved);  // ρ² = 1
  const auto grows = prove_jump_condition(spiral(1.1), squared_norm(), kBox, {}, {});
  ASSERT_EQ(grows.verdict, Verdict::fails);
  EXPECT_GE(grows.proofs.back().result.counterexample[0], 0.0);  // in D
}

TEST(CertificateProof, AModelConfirmationIsAskedBeforeAFailure) {
  int asked = 0;
  const Confirmation refuse = [&asked](std::span<const double>, double& value) {
    ++asked;
    value = 0.0;
    return false;
  };
  const auto r = prove_jump_condition(spiral(1.1), squared_norm(), kBox, refuse, {.max_boxes = 200});
  EXPECT_EQ(r.verdict, Verdict::undecided);
  EXPECT_GT(asked, 0);
}

TEST(CertificateProof, NothingButEmptyRegionsIsUndecided) {
  // D = {x₀ ≥ 3} misses the box: no jump condition was decided anywhere.
  auto m = spiral(1.1);
  m.jumps[0].region = Region(2).at_least(0, 3.0);
  const auto r = prove_jump_condition(m, squared_norm(), kBox, {}, {});
  EXPECT_EQ(r.verdict, Verdict::undecided);
  EXPECT_EQ(r.empty_regions, r.regions);
}

TEST(CertificateProof, TheDeclarationIsComparedWithTheModel) {
  const auto m = spiral(0.5);
  StateSamples samples{2, {0.5, -1.0, 1.5, 0.25, -0.7, 0.3}, 3, "test"};
  const StateFunction V = [](std::span<const double> x) { return x[0] * x[0] + x[1] * x[1]; };
  // The true condition of x' = Ax with W = 2|x|²: 0.
  const ViolationFunction truth = [](std::span<const double>) { return 0.0; };
  EXPECT_TRUE(check_flow_declaration(m, squared_norm(), rate(2.0), V, samples, truth).problem.empty());
  // A declared decay of −0.5 in place of −1 changes the condition to
  // x₀² ≠ 0 at these samples: refused.
  auto wrong = m;
  wrong.flows[0].A(0, 0) = -0.5;
  EXPECT_FALSE(check_flow_declaration(wrong, squared_norm(), rate(2.0), V, samples, truth).problem.empty());
  // A state in no declared piece.
  auto partial = m;
  partial.flows[0].region = Region(2).at_least(0, 0.0);
  EXPECT_NE(check_flow_declaration(partial, squared_norm(), rate(2.0), V, samples, truth).problem.find("no declared"),
            std::string::npos);
  // V's pieces must give V.
  const StateFunction other = [](std::span<const double> x) { return 2.0 * x[0] * x[0] + x[1] * x[1]; };
  EXPECT_FALSE(check_flow_declaration(m, squared_norm(), rate(2.0), other, samples, truth).problem.empty());
  // Jumps: V(0.5 x) − V(x) = −0.75 |x|² at the samples in D.
  StateSamples in_d{2, {0.5, -1.0, 1.5, 0.25}, 2, "test"};
  const ViolationFunction jump_truth = [](std::span<const double> x) { return -0.75 * (x[0] * x[0] + x[1] * x[1]); };
  EXPECT_TRUE(check_jump_declaration(m, squared_norm(), V, in_d, jump_truth).problem.empty());
  EXPECT_FALSE(check_jump_declaration(spiral(0.6), squared_norm(), V, in_d, jump_truth).problem.empty());
}

TEST(CertificateProof, RefusesDataOfTheWrongShape) {
  auto m = spiral(0.5);
  m.flows[0].b = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(validate_declaration(m, squared_norm()), InvalidArgument);
  m = spiral(0.5);
  m.jumps[0].R(0, 0) = std::nan("");
  EXPECT_THROW(validate_declaration(m, squared_norm()), InvalidArgument);
  auto V = squared_norm();
  V.dim = 3;
  EXPECT_THROW(validate_declaration(spiral(0.5), V), InvalidArgument);
  EXPECT_THROW(prove_flow_condition(spiral(0.5), squared_norm(), rate(1.0), Box{{0.0}, {1.0}}, {}, {}),
               InvalidArgument);
}

}  // namespace
