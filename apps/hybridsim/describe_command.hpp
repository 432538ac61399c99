#pragma once
// `hybridsim describe MODEL`: the state components, the parameters with
// their defaults and meaning, the sets and maps in words (with the paper's
// equation numbers) and as the formulas the simulator evaluates. The model
// catalogue docs/model_catalogue.md is this output for every model
// (scripts/model_catalogue).
#include <ostream>
#include <string>

namespace hybridsim {

int describe_model(const std::string& name, std::ostream& out);

}  // namespace hybridsim
