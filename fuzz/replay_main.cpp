// Replay driver of the fuzz regression corpus (fuzz/regressions/): feeds
// each file named on the command line to the same LLVMFuzzerTestOneInput
// the libFuzzer target uses, built without libFuzzer, so that any compiler
// (gcc's release build included) runs the corpus as CTest tests.
//
// Each input runs in a child process: a harness reports a failure by
// abort(), a regression may segfault, and either must be told apart from
// the next file's verdict. Exit status 0 when every file ran to the end and
// reached the code under test; 1 otherwise, with one line per file that did
// not (its path, and the signal or exit status).
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "harness_outcome.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr int kSkippedByHarness = 3;  // the child's status for an input the harness did not run

bool read_file(const char* path, std::vector<std::uint8_t>& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

// The child's part: one input, then exit (not _exit: LeakSanitizer checks
// at exit, so a leak fails the replay in a sanitizer build as in libFuzzer).
[[noreturn]] void replay_in_child(const std::vector<std::uint8_t>& bytes) {
  hybrid_fuzz::last_input_exercised = false;
  LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
  std::exit(hybrid_fuzz::last_input_exercised ? 0 : kSkippedByHarness);
}

// Empty when the input passed, else why it did not.
std::string replay(const char* path) {
  std::vector<std::uint8_t> bytes;
  if (!read_file(path, bytes)) return "cannot read the file";
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) return std::string("fork failed: ") + std::strerror(errno);
  if (child == 0) replay_in_child(bytes);
  int status = 0;
  if (waitpid(child, &status, 0) != child) return std::string("waitpid failed: ") + std::strerror(errno);
  if (WIFSIGNALED(status)) {
    return "crashed: signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  }
  const int code = WEXITSTATUS(status);
  if (code == kSkippedByHarness) {
    return "skipped by the harness (it never reached the code under test): not a regression input";
  }
  if (code != 0) return "exit status " + std::to_string(code) + " (a sanitizer report?)";
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE...  (replays each file through LLVMFuzzerTestOneInput)\n", argv[0]);
    return 2;
  }
  int failed = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string problem = replay(argv[k]);
    if (problem.empty()) {
      std::printf("passed: %s\n", argv[k]);
    } else {
      std::printf("FAILED: %s: %s\n", argv[k], problem.c_str());
      ++failed;
    }
  }
  std::printf("%d of %d inputs failed\n", failed, argc - 1);
  return failed == 0 ? 0 : 1;
}
