#include "hybridsim/output_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "hybrid/errors.hpp"

namespace hybridsim {

namespace fs = std::filesystem;

void check_writable(const std::string& option, const std::string& path) {
  if (path.empty() || path == "-") return;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw hybrid::InvalidArgument(option + ": '" + path + "' is a directory");
  const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    throw hybrid::InvalidArgument(option + ": cannot write '" + path + "': directory '" + dir.string() +
                                  "' does not exist");
  }
  if (access(dir.c_str(), W_OK) != 0) {
    throw hybrid::InvalidArgument(option + ": cannot write '" + path + "': directory '" + dir.string() +
                                  "' is not writable (" + std::strerror(errno) + ")");
  }
}

void apply_output_dir(const std::string& dir, std::string& out_csv, std::string& summary) {
  if (dir.empty()) return;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw hybrid::InvalidArgument("--out-dir: '" + dir + "' exists and is not a directory");
  }
  fs::create_directories(dir, ec);
  if (ec) throw hybrid::InvalidArgument("--out-dir: cannot create '" + dir + "': " + ec.message());
  if (out_csv.empty() && summary.empty()) {
    out_csv = "solution.csv";
    summary = "summary.json";
  }
  auto inside = [&dir](std::string& p) {
    if (!p.empty() && p != "-" && fs::path(p).is_relative()) p = (fs::path(dir) / p).string();
  };
  inside(out_csv);
  inside(summary);
}

std::string numbered_path(const std::string& path, std::size_t k) {
  const std::string ext = ".csv";
  const bool has_ext = path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  return (has_ext ? path.substr(0, path.size() - ext.size()) : path) + "." + std::to_string(k) + ext;
}

}  // namespace hybridsim
