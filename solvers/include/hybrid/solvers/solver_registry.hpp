#pragma once
// The back ends by name: what a program offers as `--solver NAME` (or
// `solver.name` in a run file). Listed once here, so that choices, help
// texts and dispatch cannot disagree; a new back end is one entry in
// solver_registry.cpp.
//
// Two kinds: a flow integrator with event location drives the hybrid
// engine (flow set C, jump set D, any model); time-stepping (Moreau) works
// on relay inclusions only (set-valued friction), with its own options.
//
// How each back end locates events (SolverBackend::event_locator, echoed as
// "event_locator" in a run summary's "solver" object):
//   "cvode-rootfinding"  cvode: the atoms of C and D are CVODE root functions
//                        (CVodeRootInit, with directions: an atom of C is
//                        watched for turning false, an atom of D for turning
//                        true) and CVODE locates their sign changes;
//   "engine-bracketing"  odeint (no rootfinding of its own): the engine
//                        compares the atoms' truths at step ends and
//                        brackets a change on the dense output
//                        (Anderson–Björck);
//   "time-stepping"      moreau: no event location; the resets and the
//                        relay are evaluated at the start of each fixed step.
// For both flow integrators the engine also checks each step for a guard
// that enters and leaves its set inside the step (from the guard's
// derivative at the step's ends, located on the dense output): grazing
// contacts and double crossings are found with default options.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hybrid/flow_integrator.hpp"

namespace hybrid {

enum class SolverKind {
  flow_integrator,  // engine + FlowIntegrator: every model with C, F, D, G
  time_stepping,    // simulate_moreau: relay inclusions only
};

struct SolverBackend {
  std::string_view name;           // "cvode"
  std::string_view description;    // "BDF or Adams; events located by CVODE's rootfinding" (for help texts)
  std::string_view event_locator;  // "cvode-rootfinding", "engine-bracketing", "time-stepping" (above)
  SolverKind kind;
  // flow_integrator only: a fresh integrator (an integrator holds the
  // state of one run; one per run, one per thread). Null for time stepping.
  std::unique_ptr<FlowIntegrator> (*make_integrator)();
  // flow_integrator only: the integrator's name in a run with `options`
  // ("cvode-adams"), which a summary reports before or without a start.
  std::string (*integrator_name)(const SimulationOptions& options);
};

// In the order programs list them (the first is the default).
std::span<const SolverBackend> solver_backends();

// The entry of `name`; throws InvalidArgument listing the known names.
const SolverBackend& solver_backend(std::string_view name);

// "cvode", "odeint", "moreau" (for a choice check).
std::vector<std::string> solver_names();

// "cvode (BDF or Adams; ...), odeint (Dormand-Prince; ...), or moreau (...)":
// each name with its description.
std::string solver_choices_text();

}  // namespace hybrid
