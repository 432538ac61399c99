#pragma once
// `hybridsim check`: the sampled counterexample refined by a local search in
// the set (verification/counterexample_refinement.hpp), as the JSON object
// `flow_refined` / `jump_refined` of the report.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybrid/state_set.hpp"
#include "hybrid/verification/counterexample_refinement.hpp"

namespace hybridsim {

struct RefinementSetting {
  const hybrid::verification::ViolationFunction& violation;
  const hybrid::StateSet& set;
  const hybrid::verification::Box& box;
  std::vector<int> discrete;   // modes: held
  int surface_component = -1;  // a relay's y = x[i]: held where a start has y = 0 (the switching surface)
  std::vector<std::string> names;
};

// The best search from the report's worst samples: {"state", "value",
// "sample_value", "from", "evaluations", "mode" (held components by name),
// "active_atoms", "holding_atoms"} and "model_error" if user code threw.
// `value` is the violation at the point found; null JSON when the report has
// no samples.
nlohmann::json refined_counterexample(const hybrid::verification::CheckReport& report, const RefinementSetting& s,
                                      double& value);

}  // namespace hybridsim
