#pragma once
// A memory budget checked before allocation: an output grid (`arc resample
// --dt`, `run --output-step`), Moreau's samples ((T - t0)/h steps) and an
// ensemble (its solutions running at once) are estimated from their sizes
// and refused, naming the estimate and the budget, when they would not fit.
// The default is a fixed 4 GiB (not a fraction of this machine's memory: the
// same command is refused or run alike everywhere); --memory-budget changes it.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

#include "hybrid/horizon.hpp"

namespace hybridsim {

struct RunArguments;  // run_options.hpp (which takes its default budget from here)

inline constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t{4} << 30;  // 4 GiB

// --memory-budget on a command other than run (run's is in run_option_schema.hpp).
void add_memory_budget_option(CLI::App& command, std::uint64_t& budget);

// Bytes one sample of an arc of dimension `dim` holds: t, j and the state,
// 8 bytes each (HybridArc's three vectors).
double arc_sample_bytes(int dim);

// Throws hybrid::InvalidArgument when `samples` of `bytes_per_sample` exceed
// `budget`: "<what> would hold about S samples of B bytes (E bytes), more
// than the memory budget of M bytes (--memory-budget raises it)<hint>".
void check_memory_budget(const std::string& what, double samples, double bytes_per_sample, std::uint64_t budget,
                         const std::string& hint = "");

// The arcs `run` will keep, before it starts: with --out, each solution keeps
// its output grid (flow integrators with --output-step) or Moreau's
// samples; `concurrent` solutions (the ensemble's worker threads) are held
// at once. Without --out a run keeps only the ends of its flow intervals
// (nothing to check).
void check_run_memory(const RunArguments& a, int dim, const hybrid::Horizon& horizon, std::size_t concurrent);

}  // namespace hybridsim
