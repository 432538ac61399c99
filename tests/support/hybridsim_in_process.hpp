#pragma once
// hybridsim called in-process, as a shell would call the program: exit
// status, stdout and stderr. Shared by tests/apps and tests/plugins.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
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

// Written atomically (a temporary, then rename): CTest runs the cases of one
// executable as parallel processes sharing the working directory.
inline void write_file(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    f << content;
  }
  std::rename(tmp.c_str(), path.c_str());
}

}  // namespace hybrid::test_support
