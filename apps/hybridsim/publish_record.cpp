#include "hybridsim/publish_record.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <set>

#include "hybrid/errors.hpp"
#include "hybridsim/directory_lock.hpp"
#include "hybridsim/posix_io.hpp"
#include "hybridsim/publish_record_text.hpp"

namespace hybridsim {

namespace {

namespace fs = std::filesystem;

constexpr const char* kCommitPrefix = ".hybridsim-commit.";
constexpr const char* kPreparePrefix = ".hybridsim-prepare.";

std::string unique_suffix() {
  static std::atomic<unsigned long> counter{0};
  return std::to_string(getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

fs::path canonical_directory(const fs::path& file) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(fs::absolute(directory_of(file)), ec);
  return ec ? fs::absolute(directory_of(file)) : d;
}

// Writes `text` to `path` durably: a temporary, fsync, rename, directory
// fsync. Returns 0 or the errno of the failure (nothing left behind).
int write_durably(const fs::path& path, const std::string& text) {
  const fs::path temp = temporary_for(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  int error = write_all(fd, text.data(), text.size());
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(temp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temp.c_str());
    return error;
  }
  sync_directory(directory_of(path));
  return 0;
}

std::optional<PublishRecordContents> read_record(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parse_publish_record(text);  // not ours, or not a whole record: left alone
}

// Step 3 and 4 for a committed set: the renames still due (a temporary that
// is gone was renamed already), then the records. Returns false, leaving the
// records for a later attempt, when a rename fails.
bool finish_committed(const PublishRecordContents& record) {
  std::set<fs::path> dirs;
  for (const auto& f : record.files) {
    if (::rename(f.temporary.c_str(), f.target.c_str()) != 0 && errno != ENOENT) return false;
    dirs.insert(directory_of(f.target));
  }
  for (const fs::path& d : dirs) sync_directory(d);
  for (const fs::path& p : record.prepares) ::unlink(p.c_str());
  ::unlink(record.commit.c_str());
  return true;
}

// A prepare record without its commit record: the set never committed.
void discard_uncommitted(const PublishRecordContents& record, const fs::path& prepare) {
  for (const auto& f : record.files) ::unlink(f.temporary.c_str());
  ::unlink(prepare.c_str());
}

// An flock that can be taken means its writer is gone (see the header).
void remove_if_abandoned(const fs::path& temp) {
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return;
  if (flock(fd, LOCK_EX | LOCK_NB) == 0) ::unlink(temp.c_str());  // (holding the lock: no writer can take it meanwhile)
  ::close(fd);
}

}  // namespace

fs::path temporary_for(const fs::path& target) {
  return directory_of(target) /
         ("." + target.filename().string() + ".hybridsim-" + unique_suffix() + ".tmp" + target.extension().string());
}

bool is_hybridsim_temporary(const std::string& name) {
  static const std::regex pattern(R"(^\..*\.hybridsim-[0-9]+-[0-9]+\.tmp[^/]*$)");
  return std::regex_match(name, pattern);
}

PublishRecord::PublishRecord(const std::vector<PublishEntry>& entries) {
  const std::string id = unique_suffix();
  const fs::path first_dir = canonical_directory(entries.front().target);
  commit_ = first_dir / (kCommitPrefix + id);
  std::set<fs::path> other_dirs;
  PublishRecordContents contents;
  contents.commit = commit_;
  for (const PublishEntry& e : entries) {
    contents.files.push_back({fs::absolute(e.temporary), fs::absolute(e.target)});
    const fs::path d = canonical_directory(e.target);
    if (d != first_dir) other_dirs.insert(d);
  }
  for (const fs::path& d : other_dirs) contents.prepares.push_back(d / (kPreparePrefix + id));
  const std::string text = publish_record_text(contents);
  const auto fail = [&](int error) {
    throw hybrid::InvalidArgument("cannot write '" + entries.front().target.string() + "': " + std::strerror(error));
  };
  for (const fs::path& path : contents.prepares) {
    if (const int e = write_durably(path, text); e != 0) fail(e);  // (the destructor removes those written)
    prepares_.push_back(path);
  }
  if (const int e = write_durably(commit_, text); e != 0) fail(e);
  committed_ = true;
}

PublishRecord::~PublishRecord() {
  // Not committed: the prepares written so far name a set that will never be.
  // Committed but not retired (a rename failed): the records stay, so that
  // the next publish or reader finishes the set.
  if (!committed_) {
    for (const fs::path& p : prepares_) ::unlink(p.c_str());
  }
}

void PublishRecord::retire() {
  if (retired_ || !committed_) return;
  for (const fs::path& p : prepares_) ::unlink(p.c_str());
  ::unlink(commit_.c_str());
  retired_ = true;
}

void recover_interrupted_publishes(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> commits, prepares, temporaries;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_hybridsim_temporary(name)) {
      temporaries.push_back(e.path());
    } else if (starts_with(name, kCommitPrefix)) {
      commits.push_back(e.path());
    } else if (starts_with(name, kPreparePrefix)) {
      prepares.push_back(e.path());
    }
  }
  std::set<fs::path> still_named;  // temporaries of records that stay
  const auto keep = [&](const PublishRecordContents& record) {
    for (const auto& f : record.files) still_named.insert(f.temporary.filename());
  };
  for (const fs::path& c : commits) {
    if (const auto record = read_record(c); record && !finish_committed(*record)) keep(*record);
  }
  for (const fs::path& p : prepares) {
    const auto record = read_record(p);
    if (!record) continue;
    if (!fs::exists(record->commit, ec)) {
      discard_uncommitted(*record, p);
    } else if (!finish_committed(*record)) {
      keep(*record);
    }
  }
  for (const fs::path& t : temporaries) {
    if (!still_named.count(t.filename())) remove_if_abandoned(t);
  }
}

void recover_before_reading(const fs::path& file) {
  const fs::path dir = directory_of(file);
  const DirectoryLock lock(dir);
  if (lock.held()) recover_interrupted_publishes(dir);
}

}  // namespace hybridsim
