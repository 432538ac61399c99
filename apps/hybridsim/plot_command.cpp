#include "hybridsim/plot_command.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>

#include "hybrid/errors.hpp"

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

int run_plot_script(const std::vector<std::string>& args, std::ostream& log) {
  // fork/exec with an argument vector: no shell, so file names need no quoting.
  std::vector<std::string> argv_s{python(), script_path()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("plot: fork failed");
  if (pid == 0) {
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (rc == 127) log << "plot: cannot run " << argv_s[0] << " (install python3-matplotlib)\n";
  return rc;
}

CLI::App* add_plot_command(CLI::App& app, PlotArguments& a) {
  auto* c = app.add_subcommand("plot", "HyEQ-style plots of solution CSV files (matplotlib)");
  c->add_option("files", a.files, "solution CSV files")->required();
  c->add_option("--kind", a.kind, "t, j, 3d, phase or logdist")
      ->check(CLI::IsMember({"t", "j", "3d", "phase", "logdist"}));
  c->add_option("--out", a.out, "figure file (.png or .svg)")->required();
  c->add_option("--components", a.components, "components, comma separated (phase: two)");
  c->add_option("--title", a.title, "figure title");
  return c;
}

int run_plot(const PlotArguments& a, std::ostream& out) {
  for (const auto& f : a.files) {
    if (!fs::exists(f)) throw hybrid::InvalidArgument("plot: no such file '" + f + "'");
  }
  std::vector<std::string> args{"--kind", a.kind, "--out", a.out};
  if (!a.components.empty()) args.insert(args.end(), {"--components", a.components});
  if (!a.title.empty()) args.insert(args.end(), {"--title", a.title});
  args.insert(args.end(), a.files.begin(), a.files.end());
  const int rc = run_plot_script(args, out);
  return rc == 0 ? 0 : 1;
}

}  // namespace hybridsim
