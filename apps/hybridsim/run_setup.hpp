#pragma once
// From RunArguments to what the simulators take, with the command line's
// checks and messages: shared by one run (run_command.cpp) and several
// (ensemble_run.cpp), so that solution k of an ensemble is exactly the
// single run from the same x0.
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hybrid/runnable_model.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/run_options.hpp"

namespace hybridsim {

// make_model(a.model) with a.params, all applied before the model's
// validation sees them (RunnableModel::set_parameters); a name given twice
// is refused.
std::unique_ptr<hybrid::RunnableModel> configured_model(const RunArguments& a);

// Every simulator's options, also those the chosen back end does not use
// (--dt with cvode): a run file's reader checks every key it is given, and
// the same value gets the same verdict on the command line.
void validate_simulator_options(const RunArguments& a);

// One state per --x0 (the model's default state when there is none).
std::vector<std::vector<double>> initial_states(const RunArguments& a, const hybrid::RunnableModel& model);

// The horizon of --tspan and --jspan. For a flow integrator it also refuses
// an output grid (--output-step) of more than 10⁷ samples on a bounded TSPAN.
hybrid::Horizon run_horizon(const RunArguments& a);

// The run's SimulationOptions (a.simulation) with the priority rule: the
// --priority given, else the model's own default rule, else jump. Without
// a progress callback (the caller adds its own).
hybrid::SimulationOptions simulation_options(const RunArguments& a, const hybrid::RunnableModel& model);

// The name a flow integrator of `backend` gives itself when it runs with
// `options` ("cvode-bdf", "cvode-adams", "odeint-dopri5"): a fresh
// integrator says its default's, so it is started once on x' = 0 first.
// `options` must have passed validate().
std::string flow_integrator_name(const hybrid::SolverBackend& backend, const hybrid::SimulationOptions& options);

// Before a run from x0: the model's own refusal (an automaton's Ξ̄) is an
// error; x0 outside C ∪ D is a one-line warning on `err` (HyEQ: the
// solution is the single point x0; legitimate, but almost always a
// mistake on the command line). `label` names the state ("x0", "x0[3]").
void check_initial_state(const hybrid::RunnableModel& model, const RunArguments& a, const std::vector<double>& x0,
                         const std::string& label, std::ostream& err);

// A time-stepping back end (Moreau) runs relay inclusions only: the
// model's relay view, or InvalidArgument naming the flow integrators.
std::optional<hybrid::ErasedRelayModel> require_relay(const hybrid::RunnableModel& model, const RunArguments& a);

// The "solver" object of a summary: the back end's integrator name
// ("cvode-bdf", "moreau") and the options the schema echoes for it.
nlohmann::json solver_json(const RunArguments& a, const std::string& integrator_name);

}  // namespace hybridsim
