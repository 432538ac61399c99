#pragma once
// A certificate searched by semidefinite programming, for a model with
// declared piecewise-affine data and a CertificateSearch
// (hybrid/piecewise_affine.hpp):
//
//   V = ẑᵀ Z_P ẑ on each region P of the partition, ẑ = (the search's
//   components, 1). Family `quadratic`: one Z per mode (the regions that
//   fix the same discrete components share it). `piecewise-quadratic`:
//   per mode Z₀ plus, for each breakpoint x_i = c that the mode's regions
//   split at, a hinge (x_i − c)₊ (mᵀẑ): continuous across the breakpoints
//   by construction, and containing dead zones (dz_F(φ)² = (φ − F)₊² +
//   (−F − φ)₊²) and |σ| = −σ + 2 σ₊, so (27) and (47) are in it.
//
// Conditions, each on a region that meets the search box, and globally on
// that region (the S-procedure: Q ≤ 0 on {ℓ_k ≥ 0} follows from −Q = S +
// Σ μ_kl ℓ_k ℓ_l with S ⪰ 0, μ ≥ 0, ℓ₀ = 1 included):
//   flow  ⟨∇V_P, A x + b + B w⟩ + decay(x) ≤ 0 on each flow piece ∩ P, at
//         the corners of the inputs' range over the box;
//   jump  V_l(R x + s) − V_j(x) ≤ 0 on each jump piece ∩ P_j ∩ (R·+s)⁻¹(P_l);
//   V_P ≥ 0 on P ∩ each flow and jump piece (C and D, not all of P: (47) is
//   negative outside Ξ̄), and V_P ≤ 0 on P ∩ each region of the attractor.
// Objective: the smallest Σ_P trace Z_P (with the decay fixing V's scale,
// the least certificate: on a linear mode the solution of the Lyapunov
// equation). Strict constraints are taken closed. What the solver returns
// is not a proof: certify proves it (certificate_proof.hpp).
#include <string>
#include <vector>

#include "hybrid/piecewise_affine.hpp"
#include "hybrid/verification/sdp_problem.hpp"

namespace hybrid::verification {

enum class CertificateFamily { quadratic, piecewise_quadratic };

struct CertificateSdp {
  SdpProblem sdp;
  int dim = 0;
  std::vector<int> components{};
  struct Piece {
    std::string name;
    Region region;
    // Z_P = Σ (coefficient · y_variable) at (row, col) and (col, row).
    struct Term {
      int variable;  // 1-based, as in SdpProblem
      int row, col;
      double coefficient;
    };
    std::vector<Term> terms{};
  };
  std::vector<Piece> pieces{};
  int modes = 0, breakpoints = 0;
  int flow_conditions = 0, jump_conditions = 0, positivity_conditions = 0, attractor_conditions = 0;
  int relaxation_variable = 0;  // t of the relaxed problem (0: not relaxed)
};

// `relaxation_price` > 0: every condition's S + t I ⪰ 0 with t ≥ 0, and
// relaxation_price · t added to the objective. The conditions of the
// paper's automata have no strictly feasible point (the identities of
// (28a), and ⟨∇V, f⟩ = σ ∂_φV in stick, which asks ∂_φV = 0 on the stick
// band), where interior-point solvers stall (CSDP: "lack of progress");
// with t the problem has an interior. The price is a penalty, not exact: a
// V smaller in trace can be bought with t > 0, the more so the smaller V's
// scale (1/c), so certify raises it until t is at the solver's accuracy. An
// infeasibility is only reported from the problem without t (price 0).
//
// Throws InvalidArgument when the model has no CertificateSearch, a region
// of the partition straddles a breakpoint of its mode, or the search's
// components, box or decay do not fit the model.
CertificateSdp certificate_sdp(const PiecewiseAffine& model, CertificateFamily family, double relaxation_price = 0.0);

// V from the solver's y.
PiecewiseQuadratic certificate_from_solution(const CertificateSdp& s, const std::vector<double>& y);

}  // namespace hybrid::verification
