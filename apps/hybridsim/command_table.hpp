#pragma once
// hybridsim's subcommands, listed once (command_table.cpp): each entry
// declares its subcommand on the program (name, help, options, bound to
// storage the returned Command owns) and says how to run it once parsed.
// The "commands: ..." lists of the messages and the check of the first
// word derive from this table.
#include <CLI/CLI.hpp>

#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hybridsim {

// What a command runs with: the words after "hybridsim" (plugins removed)
// and the program's streams.
struct CommandContext {
  const std::vector<std::string>& args;
  std::ostream& out;
  std::ostream& err;
};

struct Command {
  CLI::App* app = nullptr;   // the subcommand, to ask whether it was parsed
  std::function<int()> run;  // the exit status
};

struct CommandSpec {
  std::string_view name;
  Command (*add)(CLI::App& program, const CommandContext& context);
};

// In the order the messages list them.
std::span<const CommandSpec> command_table();

// "list, describe, run, check, certify, compare, plot, paper, arc".
std::string command_names();

bool is_command(std::string_view word);

}  // namespace hybridsim
