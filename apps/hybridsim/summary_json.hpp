#pragma once
// The machine-readable summary of one run (--summary FILE.json).
#include <nlohmann/json.hpp>

#include "hybrid/runnable_model.hpp"

namespace hybridsim {

// Keys: model, parameters, termination, message, t_end, j_end, jumps,
// jump_times, x_end (object by component name), stats.
nlohmann::json summary_json(const hybrid::RunnableModel& model, const hybrid::SimulationResult& result);

}  // namespace hybridsim
