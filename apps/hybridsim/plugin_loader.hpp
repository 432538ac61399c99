#pragma once
// `hybridsim --plugin LIB.so ...`: loads user model libraries (see
// hybrid/models/plugin.hpp) before the command line is parsed, so that
// list, describe, run, check and compare see their models.
#include <string>
#include <vector>

namespace hybridsim {

// Removes every `--plugin PATH` / `--plugin=PATH` from `args` (they may come
// before or after the command) and loads each library in order. Throws
// hybrid::InvalidArgument naming the library: not found or not loadable
// (dlerror), not a libhybrid plugin, built for another plugin ABI, or a
// model/certificate name already taken.
void load_plugins(std::vector<std::string>& args);

}  // namespace hybridsim
