#include "hybridsim/plot_script.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

#include "hybrid/errors.hpp"
#include "hybridsim/atomic_output.hpp"
#include "hybridsim/child_process.hpp"

namespace hybridsim {

namespace {

namespace fs = std::filesystem;

// The script next to the installed program (../share/hybrid/), else the
// source tree's copy known at build time.
std::string script_path() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "hybrid" / "hybrid_plot.py";
    if (fs::exists(installed)) return installed.string();
  }
  return HYBRID_PLOT_SCRIPT;
}

std::string python() {
  if (const char* p = std::getenv("HYBRID_PYTHON")) return p;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

}  // namespace

void draw_figure(const std::vector<std::string>& args, const std::string& figure) {
  PendingOutput file(figure, /*named=*/true);  // the script writes it by name
  // matplotlib reads the format from the name; the temporary keeps the
  // extension, and --format says it outright (a name without one: png).
  const std::string ext = fs::path(figure).extension().string();
  std::vector<std::string> argv{python(), script_path()};
  argv.insert(argv.end(), {"--out", file.temporary_path(), "--format", ext.size() > 1 ? ext.substr(1) : "png"});
  argv.insert(argv.end(), args.begin(), args.end());
  const ChildResult r = run_child(argv, "plot");
  const std::string where = "plot: " + figure + ": ";
  if (WIFEXITED(r.status) && WEXITSTATUS(r.status) == 127 && r.stderr.empty()) {
    throw hybrid::InvalidArgument(where + "cannot run " + argv[0] + " (install python3-matplotlib)");
  }
  if (!WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0) {
    const std::string line = last_line(r.stderr);
    const std::string how = WIFEXITED(r.status) ? "exited with status " + std::to_string(WEXITSTATUS(r.status))
                                                : "was killed by signal " + std::to_string(WTERMSIG(r.status));
    throw hybrid::InvalidArgument(where + (line.empty() ? argv[0] + " " + how + " without a message" : line));
  }
  publish_together({&file});
}

}  // namespace hybridsim
