#pragma once
// `hybridsim run` with several initial states (--x0 repeated, or a list in
// a config file): one solution per state, computed in parallel over
// --threads workers, written as FILE.<k>.csv (k from 0, in the order the
// states were given) and one summary listing every solution.
//
// The files are byte-identical whatever the thread count, and solution k is
// byte-identical to `hybridsim run` from the k-th state alone: every
// solution gets its own model instance and its own integrator, exactly as a
// single run does, so nothing can carry over from the solutions computed
// before it on the same thread. (CvodeIntegrator keeps its memory block
// between runs and today's CVodeReInit resets it fully, so one integrator
// per thread gives the same bytes now; a fresh one keeps it so.)
#include <ostream>
#include <vector>

#include "hybridsim/run_options.hpp"

namespace hybridsim {

// `states` has at least two entries, already parsed from a.x0. Returns the
// exit status (0, or 130 after Ctrl-C). Bad input throws
// hybrid::InvalidArgument before any run starts.
int run_ensemble(const RunArguments& a, const std::vector<std::vector<double>>& states, std::ostream& out,
                 std::ostream& err);

}  // namespace hybridsim
