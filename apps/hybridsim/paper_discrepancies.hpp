#pragma once
// report.md's "Where the numbers disagree with the paper": every check
// whose verdict differs from what the paper states, Section 8's counts, and
// the observations that qualify the paper's text.
#include <string>
#include <vector>

#include "hybridsim/paper_lyapunov_section.hpp"
#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

void discrepancies_section(PaperRun& run, const LyapunovResults& lyapunov,
                           const std::vector<std::string>& section8_notes);

}  // namespace hybridsim::paper
