#pragma once
// `hybridsim run` once its options are known (command line, or a run file
// with the command line on top): one solution (or every one with
// --explore), or several x0 (ensemble_run.hpp). The back end comes from
// hybrid::solver_backend(a.solver): a flow integrator drives the engine,
// time stepping (Moreau) needs a relay inclusion.
#include <ostream>

#include "hybridsim/run_options.hpp"

namespace hybridsim {

// The exit status: 0, or 130 after Ctrl-C. Bad input throws
// hybrid::InvalidArgument before anything is written.
int run_model(RunArguments a, std::ostream& out, std::ostream& err);

}  // namespace hybridsim
