#include "hybridsim/output_paths.hpp"

#include <link.h>
#include <sys/stat.h>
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
  // A read-only file is not replaced (the rename would ignore its mode).
  if (fs::exists(path, ec) && access(path.c_str(), W_OK) != 0) {
    throw hybrid::InvalidArgument(option + ": cannot write '" + path + "': " + std::strerror(errno));
  }
}

void refuse_bad_output_words(const std::vector<std::string>& args) {
  static const char* const flags[] = {"--out", "--summary", "--out-dir"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    for (const std::string flag : flags) {
      std::string value;
      if (args[i] == flag) {
        if (i + 1 == args.size()) continue;  // (CLI11 says the value is missing)
        value = args[i + 1];
      } else if (args[i].rfind(flag + "=", 0) == 0) {
        value = args[i].substr(flag.size() + 1);
      } else {
        continue;
      }
      if (value.empty()) throw hybrid::InvalidArgument(flag + ": an empty file name");
      if (value.rfind("--", 0) == 0) {
        throw hybrid::InvalidArgument(flag + " needs a file name, got the flag '" + value + "'");
      }
    }
  }
}

namespace {

// What makes two names one file: the inode of an existing file (hard and
// symbolic links, "./x" and "x" share it), else the absolute path with "."
// / ".." and symbolic links resolved. Computed once per name.
struct FileKey {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string path;
  bool operator==(const FileKey& o) const {
    return exists == o.exists && (exists ? device == o.device && inode == o.inode : path == o.path);
  }
};

FileKey key_of(const std::string& name) {
  FileKey k;
  struct stat st {};
  if (::stat(name.c_str(), &st) == 0) {
    k.exists = true;
    k.device = st.st_dev;
    k.inode = st.st_ino;
  } else {
    std::error_code ec;
    k.path = fs::weakly_canonical(fs::absolute(name, ec), ec).string();
  }
  return k;
}

int add_loaded_object(dl_phdr_info* info, std::size_t, void* data) {
  if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
    static_cast<std::vector<std::string>*>(data)->push_back(info->dlpi_name);
  }
  return 0;
}

// The program and every shared library loaded in it (plugins included).
std::vector<std::string> loaded_objects() {
  std::vector<std::string> objects;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) objects.push_back(exe.string());
  dl_iterate_phdr(add_loaded_object, &objects);
  return objects;
}

}  // namespace

void refuse_overwriting_inputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                               const std::vector<std::string>& inputs) {
  auto skipped = [](const std::string& p) { return p.empty() || p == "-"; };
  std::vector<std::pair<std::string, FileKey>> others;  // {what it is, its key}
  for (const auto& input : inputs) {
    if (!skipped(input)) others.emplace_back("an input of this run ('" + input + "')", key_of(input));
  }
  for (const auto& object : loaded_objects()) {
    others.emplace_back("the program or a library it has loaded ('" + object + "')", key_of(object));
  }
  const std::size_t first_output = others.size();
  for (const auto& [option, path] : outputs) {
    if (skipped(path)) continue;
    const FileKey key = key_of(path);
    for (std::size_t k = 0; k < others.size(); ++k) {
      if (!(others[k].second == key)) continue;
      throw hybrid::InvalidArgument(
          option + ": '" + path + "' is " + others[k].first +
          (k < first_output ? ": writing it would destroy it" : ": each output needs a file of its own"));
    }
    others.emplace_back("also the output of " + option + " ('" + path + "')", key);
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
