#pragma once
// `hybridsim arc ...`: operations on solution CSV files (the t,j,<components>
// format `run --out` writes): resample, restrict, select, stats, closeness.
#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybridsim/input_limits.hpp"
#include "hybridsim/memory_budget.hpp"

namespace hybridsim {

struct ArcArguments {
  std::string input, other, out;
  double dt = 0.0;
  std::string policy = "both";
  std::vector<double> t_range, j_range;
  std::vector<std::string> components;
  double tau = 1e300;
  InputLimits limits;
  std::uint64_t memory_budget = kDefaultMemoryBudget;
};

struct ArcCommands {
  CLI::App* resample = nullptr;
  CLI::App* restrict = nullptr;
  CLI::App* select = nullptr;
  CLI::App* stats = nullptr;
  CLI::App* closeness = nullptr;
};

ArcCommands add_arc_commands(CLI::App& app, ArcArguments& a);
// `args` starts with "arc": the message for a missing or unknown arc
// command (CLI11's own is less clear), or "" when the words may be parsed.
std::string arc_word_problem(const std::vector<std::string>& args);

// A solution CSV as every command reads it: a regular file within the input
// limits (input_limits.hpp), read_csv's format, then a hybrid time domain
// (finite t, j >= 0, neither going back).
hybrid::HybridArc read_solution_csv(const std::string& path, const InputLimits& limits = {});

// Runs the parsed arc subcommand; returns false when none was parsed.
bool run_arc_command(const ArcCommands& c, const ArcArguments& a, std::ostream& out);

}  // namespace hybridsim
