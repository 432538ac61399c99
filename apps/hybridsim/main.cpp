#include <iostream>

#include "hybridsim/run_command.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return hybridsim::hybridsim_main(args, std::cout, std::cerr);
}
