#pragma once
// The back ends by name: what a program offers as `--solver NAME` (or
// `solver.name` in a run file). Listed once here, so that choices, help
// texts and dispatch cannot disagree; a new back end is one entry in
// solver_registry.cpp.
//
// Two kinds: a flow integrator with event location drives the hybrid
// engine (flow set C, jump set D, any model); time-stepping (Moreau) works
// on relay inclusions only (set-valued friction), with its own options.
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
  std::string_view name;         // "cvode"
  std::string_view description;  // "BDF or Adams; events located on its dense output" (for help texts)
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

// "cvode (BDF or Adams; events located on its dense output), odeint (Dormand-Prince), or
// moreau (relay inclusions)".
std::string solver_choices_text();

}  // namespace hybrid
