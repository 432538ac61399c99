#pragma once
// `hybridsim run --config FILE`: a run described by a TOML or JSON file
// (docs/config.md is the reference). The file is read into the same
// RunArguments the command line fills, in the command line's own form, so
// a file and its equivalent command line run the very same code.
//
// The file is checked on its own, completely, before anything runs: syntax,
// unknown keys (a typo is never ignored), types, and every value with the
// validation the command line applies (SimulationOptions, MoreauOptions,
// Horizon, ExploreLimits, the model's parameters and Ξ̄, output paths) —
// also keys the chosen solver does not use. The first problem throws
// hybrid::InvalidArgument with one line "FILE:LINE:COLUMN: KEY ...".
#include <cstdint>
#include <string>
#include <string_view>

#include "hybridsim/run_options.hpp"

namespace hybridsim {

enum class ConfigFormat { toml, json };

// By the file's extension, .toml or .json (any case).
ConfigFormat config_format_of(const std::string& path);

// Text → checked run; `file` names the file in messages.
RunArguments parse_run_config(std::string_view text, ConfigFormat format, const std::string& file);

// Reads `path` and parses it (format by extension).
// A file past max_bytes, or not a regular file, is refused before it is read
// (input_limits.hpp; `run --max-input-bytes` raises the limit).
RunArguments load_run_config(const std::string& path, std::uint64_t max_bytes = std::uint64_t{1} << 30);

}  // namespace hybridsim
