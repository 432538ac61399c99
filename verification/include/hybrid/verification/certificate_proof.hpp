#pragma once
// Proofs of a certificate's flow and jump conditions on whole regions, from
// a model's declared piecewise-affine data and V's quadratic pieces
// (hybrid/piecewise_affine.hpp), with rigorous arithmetic (region_prover.hpp):
//
//   flow, for each flow piece (A, b, B) and each piece (H, h, h0) of V whose
//   regions meet:  (2Hx + h)ᵀ(Ax + b + B w) + W(x) ≤ tolerance
//   jump, for each jump piece (R, s), piece j of V at x and piece l at the
//   successor:     V_l(Rx + s) − V_j(x) ≤ tolerance   on the piece ∩ V_j ∩ (R·+s)⁻¹(V_l)
//
// each as one quadratic form built first (with outward rounding, so that
// what cancels in exact arithmetic cancels here up to the last bit), then
// bounded on the region ∩ box. A condition is proved when every region is
// proved and at least one is not empty; it fails at a point where the
// form's rigorous lower bound exceeds the tolerance and the model's own
// code agrees (the point is in C or D and its violation there, in floating
// point, exceeds the tolerance too: `Confirmation`); otherwise it is
// undecided, with the cells left.
//
// The proof is about the declared data: check_*_declaration compares it
// with the model and V on samples first (what `hybridsim check --prove`
// does, refusing a declaration that disagrees).
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hybrid/piecewise_affine.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/region_prover.hpp"

namespace hybrid::verification {

// W in ⟨∇V, f⟩ ≤ −W(x): a quadratic form (c v² of the paper) plus a
// multiple of V (a plugin's --rate c: c V).
struct ProofRate {
  std::optional<QuadraticForm> form{};
  double times_V = 0.0;
};

// One region: a flow piece with a piece of V (`after` empty), or a jump
// piece with the pieces of V before and after the jump.
struct RegionProof {
  std::string piece, before, after;
  RegionProofResult result;
};

struct ConditionProof {
  RegionProofResult::Verdict verdict = RegionProofResult::Verdict::undecided;
  int regions = 0;        // pairs (triples for jumps) formed
  int empty_regions = 0;  // of them, empty on the box
  long boxes = 0, undecided_boxes = 0;
  double undecided_volume = 0.0;  // summed over the regions, each in its free components
  // The regions that were not empty, in the order proved (the last one is
  // the counterexample's when the verdict is fails).
  std::vector<RegionProof> proofs{};
  double checked_value = 0.0;  // the model's floating-point violation at the counterexample
};

// x is in the model's set and its violation there (the model's and V's own
// code, floating point) exceeds the tolerance: `value` gets it.
using Confirmation = std::function<bool(std::span<const double> x, double& value)>;

// V as a function of the state from its pieces: the value and gradient of
// the first piece containing x (membership slack 1e-9), the gradients of
// all of them as the generalized gradient (what the proof takes at a
// state in several pieces); NaN outside every piece.
Certificate certificate_of_pieces(const PiecewiseQuadratic& V, std::string name);

// Throws InvalidArgument for data of the wrong sizes, non-finite entries,
// or V's and the model's dimensions that differ.
void validate_declaration(const PiecewiseAffine& model, const PiecewiseQuadratic& V);

ConditionProof prove_flow_condition(const PiecewiseAffine& model, const PiecewiseQuadratic& V, const ProofRate& rate,
                                    const Box& box, const Confirmation& confirm, const RegionProofOptions& options);
ConditionProof prove_jump_condition(const PiecewiseAffine& model, const PiecewiseQuadratic& V, const Box& box,
                                    const Confirmation& confirm, const RegionProofOptions& options);

// The declared condition against the model's, at samples of C (resp. D):
// every sample must be in a declared piece and in a piece of V, V's pieces
// must give V's value there, and the largest declared condition over the
// pieces containing x must equal `violation(x)` (the sampled check's, with
// relative = false) within 1e-7 of the size of its terms: rounding is
// ~1e-15 of it, a wrong coefficient O(1). `problem` is empty when all agree.
struct DeclarationCheck {
  long samples = 0;
  double worst_mismatch = 0.0;  // relative to the terms' size
  std::string problem{};
};
DeclarationCheck check_flow_declaration(const PiecewiseAffine& model, const PiecewiseQuadratic& V,
                                        const ProofRate& rate, const StateFunction& value, const StateSamples& samples,
                                        const ViolationFunction& violation);
DeclarationCheck check_jump_declaration(const PiecewiseAffine& model, const PiecewiseQuadratic& V,
                                        const StateFunction& value, const StateSamples& samples,
                                        const ViolationFunction& violation);

}  // namespace hybrid::verification
