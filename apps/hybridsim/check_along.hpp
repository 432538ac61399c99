#pragma once
// `hybridsim check MODEL --lyapunov NAME --along X0 [--along X0 ...]`: the
// certificate along the model's solutions from the given initial states
// instead of on samples of C and D. Relay inclusions are time-stepped
// (Moreau, --dt, --moreau-variant), the other models event-driven (CVODE,
// --rtol, --atol); each step's rise of V is compared with what the data's
// own error allows for it (verification/arc_allowances.hpp,
// solvers/moreau_error_estimate.hpp) plus V's rounding (1e-12 of the largest
// V at the initial states). Verdict holds / fails / undecided (no step).
#include <ostream>

#include "hybrid/runnable_model.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybridsim/check_command.hpp"

namespace hybridsim {

int along_check_report(const CheckArguments& a, const hybrid::RunnableModel& model,
                       const hybrid::verification::Certificate& V, std::ostream& out);

}  // namespace hybridsim
