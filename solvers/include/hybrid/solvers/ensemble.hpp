#pragma once
// Ensembles of Moreau runs: one relay model, many initial states, run on
// several threads (parameter and initial-condition sweeps, basin estimates).
//
// Each run is exactly simulate_moreau(model, initial_states[i], horizon,
// options): the result vector is in input order and bit-for-bit the same
// whatever the thread count, because runs share nothing mutable (every run
// builds its own stepper, buffers and arc; see ensemble.cpp for why the
// shared model is safe to read concurrently).
//
// Requirement on the model: its callbacks (smooth_flow, jump, the StateSet
// atoms, pid->psi) are called concurrently from several threads, so they
// must not write shared state. Every model in hybrid::models is a const,
// pure function of x; a user model with mutable scratch is not.
#include <vector>

#include "hybrid/horizon.hpp"
#include "hybrid/relay_model.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybrid {

// options.progress, when set, is passed to every run unchanged: it is called
// from the worker threads, concurrently (so it must be thread-safe), with
// the progress of the run that calls it, and returning false cancels that
// run only (its result ends with TerminationCause::cancelled). A caller who
// wants to stop the whole ensemble returns false from every call once it
// has decided to, e.g. from an std::atomic<bool> flag.
//
// threads: number of worker threads; 0 selects
// std::thread::hardware_concurrency() (1 when unknown). More threads than
// runs are not started. threads == 1 runs everything on the calling thread.
// The scheduling is hybrid::parallel_for's (hybrid/parallel_for.hpp), the
// one hybridsim's several x0 use too.
//
// Throws InvalidArgument, before any run starts, for threads < 0, invalid
// options or horizon, or an initial state of the wrong dimension or with a
// non-finite component (the message names its index). A model that throws
// ends its own run only, with TerminationCause::model_error
// (hybrid/model_error.hpp); the other runs go on. Any other exception thrown
// by a run is rethrown after all workers have stopped; when several runs
// fail, the one with the smallest index wins, so the error too does not
// depend on the thread count.
std::vector<MoreauResult> simulate_moreau_ensemble(const ErasedRelayModel& model,
                                                   const std::vector<std::vector<double>>& initial_states,
                                                   const Horizon& horizon, const MoreauOptions& options,
                                                   int threads = 0);

}  // namespace hybrid
