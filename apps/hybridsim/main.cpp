#include <iostream>

#include "hybridsim/atomic_output.hpp"
#include "hybridsim/run_command.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const int status = hybridsim::hybridsim_main(args, std::cout, std::cerr);
  // What went to stdout is part of the result (`list > models.txt`): a
  // full disk or a closed stdout is an error, not exit 0. (After an error
  // the one line about it has been said.)
  const std::string problem = hybridsim::standard_output_problem(std::cout);
  if (status == 0 && !problem.empty()) {
    std::cerr << "hybridsim: error: " << problem << "\n";
    return 2;
  }
  return status;
}
