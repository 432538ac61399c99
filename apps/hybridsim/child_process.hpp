#pragma once
// Running a helper program (the plot script, the SDP solver): fork/exec with
// an argument vector (no shell, so file names need no quoting), stdout to
// /dev/null, stderr captured (its last 64 KiB). Exit status 127 with an
// empty stderr: the program could not be started.
#include <string>
#include <vector>

namespace hybridsim {

struct ChildResult {
  int status = 0;      // waitpid status
  std::string stderr;  // its tail
};

// `who` names the caller in the errors of fork and pipe.
// `workdir` not empty: the child runs there.
ChildResult run_child(std::vector<std::string> argv, const std::string& who, const std::string& workdir = "");

// The last nonempty line of a text (a traceback ends with the exception,
// sys.exit(message) prints just the message).
std::string last_line(const std::string& text);

}  // namespace hybridsim
