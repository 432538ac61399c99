#pragma once
// hybridsim called in-process, as a shell would call the program: exit
// status, stdout and stderr. Shared by tests/apps and tests/plugins.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/run_command.hpp"

namespace hybrid::test_support {

struct CliRun {
  int status;
  std::string out, err;
};

inline CliRun hybridsim(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = hybridsim::hybridsim_main(args, out, err);
  return {status, out.str(), err.str()};
}

// The whole file as bytes (a missing file fails the test and reads as "").
inline std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << "missing " << path;
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace hybrid::test_support
