#pragma once
// Section 8 of the paper in `hybridsim paper`: the reset PIDs (30) and (39)
// with the gains (b) and (c) of Table 2 (Figs. 29-32), their resets and
// |x|_A at the horizon (numbers.json["resets_gains_bc"]).
#include <string>
#include <vector>

#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

// Returns what disagrees with Section 8's text or qualifies it, one line
// each, for the report's discrepancies.
std::vector<std::string> gains_bc_section(PaperRun& run);

}  // namespace hybridsim::paper
