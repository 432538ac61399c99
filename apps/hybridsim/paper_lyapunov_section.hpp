#pragma once
// The Lyapunov sections of `hybridsim paper`: every certificate checked on
// samples of C and D, then along the solutions of the figures
// (numbers.json["lyapunov_checks"], ["lyapunov_along_solutions"]).
#include <nlohmann/json.hpp>

#include "hybridsim/paper_coulomb.hpp"
#include "hybridsim/paper_run.hpp"
#include "hybridsim/paper_stribeck.hpp"

namespace hybridsim::paper {

struct LyapunovResults {
  json sampled, along;
};

LyapunovResults lyapunov_section(PaperRun& run, const CoulombSolutions& coulomb, const StribeckSolutions& stribeck);

}  // namespace hybridsim::paper
