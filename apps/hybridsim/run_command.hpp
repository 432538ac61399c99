#pragma once
// hybridsim's commands, callable in-process (the tests do) with the exit
// status as the return value: 0 success, 2 bad input (one-line message on
// `err`), 1 a failure of the program itself.
#include <ostream>
#include <string>
#include <vector>

namespace hybridsim {

int hybridsim_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace hybridsim
