#include "hybridsim/child_process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "hybrid/errors.hpp"

namespace hybridsim {

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n \t");
  if (end == std::string::npos) return {};
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1,
                     end + 1 - (begin == std::string::npos ? 0 : begin + 1));
}

ChildResult run_child(std::vector<std::string> argv_s, const std::string& who, const std::string& workdir) {
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  int pipe_fd[2];
  if (pipe2(pipe_fd, O_CLOEXEC) != 0) throw hybrid::InvalidArgument(who + ": pipe: " + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw hybrid::InvalidArgument(who + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);
    dup2(pipe_fd[1], STDERR_FILENO);
    if (!workdir.empty() && chdir(workdir.c_str()) != 0) _exit(126);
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

}  // namespace hybridsim
