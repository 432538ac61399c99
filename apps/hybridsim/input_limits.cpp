#include "hybridsim/input_limits.hpp"

#include <sys/stat.h>

#include "hybrid/errors.hpp"

namespace hybridsim {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "of another kind";
}

}  // namespace

void add_input_limit_options(CLI::App& command, InputLimits& limits, bool with_rows) {
  command.add_option("--max-input-bytes", limits.max_bytes, "refuse an input file larger than this (default 1 GiB)")
      ->check(CLI::PositiveNumber);
  if (with_rows) {
    command.add_option("--max-rows", limits.max_rows, "refuse a CSV with more samples than this (default 2e7)")
        ->check(CLI::PositiveNumber);
  }
}

void check_input_file(const std::string& path, const InputLimits& limits, const std::string& what) {
  // stat, not open: opening a FIFO blocks until a writer comes.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  if (!S_ISREG(st.st_mode)) {
    throw hybrid::InvalidArgument(what + "'" + path + "' is " + kind_of(st.st_mode) +
                                  ", not a regular file: refusing to read it");
  }
  const auto bytes = static_cast<std::uint64_t>(st.st_size);
  if (bytes > limits.max_bytes) {
    throw hybrid::InvalidArgument(what + "'" + path + "' has " + std::to_string(bytes) +
                                  " bytes, more than the limit " + std::to_string(limits.max_bytes) +
                                  " (--max-input-bytes raises it)");
  }
}

hybrid::CsvReadLimits csv_read_limits(const InputLimits& limits) {
  return {.max_line_bytes = kMaxLineBytes,
          .max_rows = static_cast<std::size_t>(limits.max_rows),
          .how_to_raise = "--max-rows raises it"};
}

}  // namespace hybridsim
