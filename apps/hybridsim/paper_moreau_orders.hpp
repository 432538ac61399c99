#pragma once
// The observed orders of the three Moreau variants on pid-coulomb against
// the semi-analytic solution (numbers.json["moreau_orders_pid_coulomb"]).
#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

void moreau_orders_section(PaperRun& run);

}  // namespace hybridsim::paper
