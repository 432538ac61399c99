#pragma once
// An advisory lock (flock) on a directory, held for the lifetime of the
// object: hybridsim processes that publish into, or recover, the same
// directory take turns. (A directory lock rather than a lock file: nothing
// is left next to the outputs.)
#include <filesystem>
#include <vector>

namespace hybridsim {

class DirectoryLock {
 public:
  // Blocks until the lock is held. A directory that cannot be opened is
  // left unlocked (the renames themselves are still atomic).
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  DirectoryLock& operator=(DirectoryLock&&) = delete;

  bool held() const { return fd_ >= 0; }
  // Makes the directory's new entries durable (best effort).
  void sync() const;

 private:
  int fd_;
};

// The locks of several directories, taken in one order (sorted canonical
// paths, duplicates once) so that two processes never wait on each other.
std::vector<DirectoryLock> lock_directories(std::vector<std::filesystem::path> dirs);

// fsync of a directory: its new entries made durable (best effort).
void sync_directory(const std::filesystem::path& dir);

// The directory that holds `file` ("." for a bare name).
std::filesystem::path directory_of(const std::filesystem::path& file);

}  // namespace hybridsim
