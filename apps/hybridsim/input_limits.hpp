#pragma once
// Bounded reading of user files (solution CSVs of `arc` and `plot`, run
// files of `run --config`): a file is refused before it is read when it is
// not a regular file (/dev/zero, a FIFO, a directory: no size to check, and
// a device may never end) or when it is larger than max_bytes; a CSV is
// also refused at its (max_rows + 1)-th sample and at a line longer than
// kMaxLineBytes, so memory stays bounded by the limits whatever the file
// holds. `--max-input-bytes` and `--max-rows` raise the limits.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "hybrid/hybrid_arc.hpp"

namespace hybridsim {

struct InputLimits {
  std::uint64_t max_bytes = std::uint64_t{1} << 30;  // 1 GiB
  std::uint64_t max_rows = 20'000'000;               // ~1 GiB of full-precision CSV at three components
};

// A line of a solution CSV: a header of thousands of component names, or a
// row of thousands of full-precision numbers, is well below this.
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;  // 1 MiB

// --max-input-bytes and --max-rows on a command that reads files.
void add_input_limit_options(CLI::App& command, InputLimits& limits, bool with_rows = true);

// Throws hybrid::InvalidArgument (prefixed by `what`, e.g. "--config: ")
// when `path` is not a regular file or is larger than limits.max_bytes. A
// missing file is left to the caller's own "cannot open" message.
void check_input_file(const std::string& path, const InputLimits& limits, const std::string& what = "");

// read_csv's limits for these input limits.
hybrid::CsvReadLimits csv_read_limits(const InputLimits& limits);

}  // namespace hybridsim
