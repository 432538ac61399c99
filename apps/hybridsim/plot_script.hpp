#pragma once
// The plot script (apps/plot/hybrid_plot.py) as a child process: the figure
// is drawn into a temporary next to its target and published only when the
// script succeeded (atomic_output.hpp), and a failure of the script is one
// error line, its own last line of stderr (not a traceback).
#include <string>
#include <vector>

namespace hybridsim {

// Runs the script with `args` plus --out and --format for `figure`; throws
// hybrid::InvalidArgument naming the figure when it cannot run or fails.
// The interpreter is $HYBRID_PYTHON, else /usr/bin/python3 (Debian's, which
// has python3-matplotlib), else python3 from PATH.
void draw_figure(const std::vector<std::string>& args, const std::string& figure);

}  // namespace hybridsim
