#include "hybridsim/plot_script.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "hybrid/errors.hpp"
#include "hybridsim/atomic_output.hpp"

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

// The last nonempty line of a child's stderr (a traceback ends with the
// exception, sys.exit(message) prints just the message).
std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n \t");
  if (end == std::string::npos) return {};
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1,
                     end + 1 - (begin == std::string::npos ? 0 : begin + 1));
}

struct ChildResult {
  int status = 0;      // waitpid status
  std::string stderr;  // its tail (at most 64 KiB are kept)
};

// fork/exec with an argument vector (no shell, so file names need no
// quoting); stdout to /dev/null (the script prints the temporary's name),
// stderr captured. Exit status 127: exec failed.
ChildResult run_child(std::vector<std::string> argv_s) {
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  int pipe_fd[2];
  if (pipe2(pipe_fd, O_CLOEXEC) != 0) throw hybrid::InvalidArgument(std::string("plot: pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw hybrid::InvalidArgument(std::string("plot: fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);
    dup2(pipe_fd[1], STDERR_FILENO);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  ::close(pipe_fd[1]);
  ChildResult r;
  std::array<char, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    r.stderr.append(buf.data(), static_cast<std::size_t>(n));
    if (r.stderr.size() > (1u << 16)) r.stderr.erase(0, r.stderr.size() - (1u << 16));
  }
  ::close(pipe_fd[0]);
  while (waitpid(pid, &r.status, 0) < 0 && errno == EINTR) {
  }
  return r;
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
  const ChildResult r = run_child(argv);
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
