#pragma once
// The SDP of a certificate search (verification/sdp_problem.hpp) solved by
// CSDP (Debian package coinor-csdp), run as a program on SDPA files in a
// temporary folder with its own param.csdp (so a user's param.csdp in the
// working folder cannot change the result).
//
// CSDP's "dual" is the SDPA form min aᵀy, Σ y_i F_i − F_0 ⪰ 0 that the
// search writes; its exit status 2 ("dual infeasible") comes with X ⪰ 0,
// tr(F_i X) = 0, tr(F_0 X) > 0: then every y would give 0 ≤ tr((Σ y_i F_i −
// F_0) X) = −tr(F_0 X) < 0, so no certificate of the family exists. That
// Farkas certificate is checked in floating point before `infeasible` is
// reported.
#include <string>
#include <vector>

#include "hybrid/verification/sdp_problem.hpp"

namespace hybridsim {

struct SdpSolution {
  enum class Status { solved, infeasible, failed };
  Status status = Status::failed;
  int code = -1;  // CSDP's exit status
  std::vector<double> y{};
  // Infeasible: max_i |tr(F_i X)| / tr(F_0 X) and the least eigenvalue of X
  // over its largest entry (both ≈ 0 for a certificate).
  double farkas_residual = 0.0, farkas_least_eigenvalue = 0.0;
  std::string message{};
};

// The program: $HYBRID_CSDP, else csdp on PATH.
SdpSolution solve_with_csdp(const hybrid::verification::SdpProblem& problem);

}  // namespace hybridsim
