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

// What a run without --out records (it writes no arc): the ends of each flow
// interval, and the samples where |x|_A crosses settle_threshold, so the
// summary and stdout are those of the full arc ("samples" counts every
// sample recorded) in memory that grows with the jumps, not the horizon.
hybrid::ArcWatch settling_watch(const hybrid::RunnableModel& model, double settle_threshold);

}  // namespace hybridsim
