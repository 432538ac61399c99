#pragma once
// The machine-readable summary of one run (--summary FILE.json).
#include <nlohmann/json.hpp>

#include "hybrid/runnable_model.hpp"

namespace hybridsim {

// Keys: model, parameters, termination, message, t_end, j_end, jumps,
// jump_times, x_end (object by component name), samples, stats; for models
// with an attractor also dist_A_end, settling_time (to settle_threshold).
nlohmann::json summary_json(const hybrid::RunnableModel& model, const hybrid::SimulationResult& result,
                            double settle_threshold = 1e-3);

}  // namespace hybridsim
