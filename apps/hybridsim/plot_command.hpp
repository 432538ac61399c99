#pragma once
// `hybridsim plot FILE.csv [...] --kind t|j|3d|phase|logdist --out FIG.png|svg`:
// HyEQ-style plots (flows solid, jumps dashed with markers) drawn by
// apps/plot/hybrid_plot.py with Debian's python3-matplotlib.
#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "hybridsim/input_limits.hpp"

namespace hybridsim {

struct PlotArguments {
  std::vector<std::string> files;
  std::string kind = "t", out, components, title;
  InputLimits limits;  // of each CSV, checked before the script reads it
};

CLI::App* add_plot_command(CLI::App& app, PlotArguments& a);
int run_plot(const PlotArguments& a, std::ostream& out);

}  // namespace hybridsim
