#pragma once
// The state one `hybridsim paper` run shares between its sections: the
// settings, the output folder and report.md being written (Report), and
// numbers.json being filled. Each section (listed in paper_command.cpp) appends its
// part of report.md in the paper's order and its keys of numbers.json.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <vector>

#include "hybrid/models/friction_pid.hpp"
#include "hybridsim/paper_report.hpp"
#include "hybridsim/paper_simulation.hpp"

namespace hybridsim::paper {

using nlohmann::json;

struct PaperRun {
  PaperRun(const std::filesystem::path& out, bool quick, std::ostream& log);
  Settings s;
  Report rep;
  json numbers;
  const hybrid::models::FrictionPidParameters pa;  // Table 1 = Table 2 (a)

  std::ostringstream& md() { return rep.md(); }
  // numbers.json["figures"][f.id], once the figure has all its CSVs and PNGs.
  void add_figure(const Figure& f);
  // numbers.json["run"], then DIR/numbers.json and DIR/report.md.
  void write_files();
};

// The five initial conditions (σ, φ, v) of the Coulomb figures (Figs. 4, 7,
// 10, 12-14, 16, and through (16) those of Figs. 29 and 31).
const std::vector<hybrid::Vec<3>>& coulomb_initial_conditions();
// σ0 of the five Stribeck initial conditions (Figs. 5, 8, 19-21, 24).
const std::vector<double>& stribeck_sigma0();
// (σ0, φ0, 0) at rest with the integrator state x_c = 0: φ0 = (kp/ki) σ0 by (16).
hybrid::Vec<3> stribeck_initial_state(double sigma0, const hybrid::models::FrictionPidParameters& pa);

}  // namespace hybridsim::paper
