#pragma once
// Table 2 of the paper: the gains (a), (b), (c), and the eigenvalues of A
// in (17) for each (report.md section and numbers.json["eigenvalues_A"]).
#include <array>
#include <string>
#include <vector>

#include "hybridsim/paper_run.hpp"

namespace hybridsim::paper {

struct Table2Gains {
  std::string name;         // "a", "b", "c"
  std::array<double, 3> k;  // kp, ki, kd
};
const std::vector<Table2Gains>& table2_gains();

void eigenvalue_section(PaperRun& run);

}  // namespace hybridsim::paper
