#pragma once
// Step allowances (lyapunov_check.hpp, StepAllowance) for checks of a
// certificate along event-driven data: how much V may rise over one step
// k → k + 1 because the step's state is not exact.
//
// The integrator accepts a step when its local error estimate e passes
// ‖e‖_WRMS ≤ 1 with weights w_i = rtol |x_i| + atol (CVODE's test, and
// Odeint's controlled steppers' with the same weights), so |e_i| ≤ √n w_i.
// The exact flow from x_k does not raise a certificate's V, so V(x_{k+1})
// exceeds V(x_k) by at most V's first-order change over e:
//
//     allowance_k = κ √n Σ_i max(|∂_iV(x_k)|, |∂_iV(x_{k+1})|) w_i,
//     w_i = rtol max(|x_k,i|, |x_{k+1},i|) + atol,
//
// the largest over the vertices of a generalized gradient. κ (default 10)
// covers the estimate's own error: the test is on an estimate of the local
// error, asymptotically exact but not a bound; one order of magnitude is the
// margin codes of this kind state for it. An output sample between steps
// (an event, an output grid point) comes from the integrator's dense output,
// whose error is of the same order. A jump step k → k + 1 has the located
// event state x_k, within this same error of the exact one; g is exact, so
// the jump allowance is the same expression.
#include "hybrid/verification/lyapunov_check.hpp"

namespace hybrid::verification {

// Throws InvalidArgument unless rtol, atol are finite and >= 0 (not both 0)
// and kappa finite and >= 1, or when V has no V.
StepAllowance integration_error_allowance(const Certificate& V, double rtol, double atol, double kappa = 10.0);

}  // namespace hybrid::verification
