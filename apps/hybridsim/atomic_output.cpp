#include "hybridsim/atomic_output.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <streambuf>

#include "hybrid/errors.hpp"

namespace hybridsim {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& target, int error) {
  throw hybrid::InvalidArgument("cannot write '" + target + "': " + std::strerror(error));
}

// A full write(2) of [data, data + n): retries partial writes and EINTR.
// Returns 0 or the errno of the failure.
int write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return w < 0 ? errno : EIO;  // (0 bytes for a nonzero request: treat as an I/O error)
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

// A unique hidden name next to the target, keeping its extension:
// DIR/.NAME.<pid>-<n>.tmp<ext>.
std::string temporary_name(const fs::path& target) {
  static std::atomic<unsigned long> counter{0};
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return (dir / ("." + target.filename().string() + "." + std::to_string(getpid()) + "-" +
                 std::to_string(counter.fetch_add(1)) + ".tmp" + target.extension().string()))
      .string();
}

fs::path directory_of(const std::string& target) {
  const fs::path p(target);
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

// A symbolic link is written through (the file it names is replaced), as
// std::ofstream always did.
std::string resolve_link(const std::string& target) {
  std::error_code ec;
  if (!fs::is_symlink(target, ec)) return target;
  const fs::path resolved = fs::weakly_canonical(target, ec);
  return ec ? target : resolved.string();
}

// Blocks the catchable termination signals for the few system calls that
// make a set of files visible (none of them takes long).
class TerminationSignalsBlocked {
 public:
  TerminationSignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~TerminationSignalsBlocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  TerminationSignalsBlocked(const TerminationSignalsBlocked&) = delete;
  TerminationSignalsBlocked& operator=(const TerminationSignalsBlocked&) = delete;

 private:
  sigset_t previous_;
};

// flock on a directory: released when the descriptor is closed.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) return;  // (unlocked: the renames themselves are still atomic)
    while (flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);  // unlocks
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  // The new names on disk too (best effort: the files are already in place).
  void sync() const {
    if (fd_ >= 0) ::fsync(fd_);
  }

 private:
  int fd_;
};

}  // namespace

// A stream over a file descriptor that keeps the errno of the first failed
// write (std::ofstream loses it, and reports a full disk only at close).
struct PendingOutput::Sink : std::streambuf {
  explicit Sink(int fd) : fd(fd), stream(this) { setp(buffer.data(), buffer.data() + buffer.size()); }
  int overflow(int c) override {
    if (!drain()) return traits_type::eof();
    if (c != traits_type::eof()) {
      *pptr() = static_cast<char>(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  bool drain() {
    if (error == 0) error = write_all(fd, pbase(), static_cast<std::size_t>(pptr() - pbase()));
    setp(buffer.data(), buffer.data() + buffer.size());
    return error == 0;
  }
  int fd;
  int error = 0;
  std::array<char, 1 << 16> buffer{};
  std::ostream stream;
};

PendingOutput::PendingOutput(std::string target, bool named) : target_(resolve_link(target)) {
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (fs::is_directory(st)) throw hybrid::InvalidArgument("cannot write '" + target_ + "': it is a directory");
  // A read-only file is not replaced (rename(2) would ignore its mode).
  if (fs::is_regular_file(st) && access(target_.c_str(), W_OK) != 0) fail(target_, errno);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    in_place_ = true;  // a device or a FIFO: nothing to rename over
    fd_ = ::open(target_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  } else {
    if (!named && access("/proc/self/fd", X_OK) == 0) {
      fd_ = ::open(directory_of(target_).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
      // No O_TMPFILE on this file system: a named temporary instead.
      if (fd_ < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) named = true;
    } else {
      named = true;
    }
    if (named) {
      temp_path_ = temporary_name(target_);
      fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ < 0) temp_path_.clear();
    }
    // A replaced file keeps its permissions, as when it was overwritten.
    if (fd_ >= 0 && fs::is_regular_file(st)) ::fchmod(fd_, static_cast<mode_t>(st.permissions()) & 07777);
  }
  if (fd_ < 0) fail(target_, errno);
  sink_ = std::make_unique<Sink>(fd_);
}

PendingOutput::~PendingOutput() {
  if (fd_ >= 0) ::close(fd_);
  if (!published_ && !temp_path_.empty()) ::unlink(temp_path_.c_str());
}

std::ostream& PendingOutput::stream() { return sink_->stream; }

void PendingOutput::finish() {
  if (finished_) return;
  sink_->stream.flush();
  if (sink_->error != 0) fail(target_, sink_->error);
  if (!sink_->stream) fail(target_, EIO);
  if (::fsync(fd_) != 0 && !(in_place_ && (errno == EINVAL || errno == EROFS || errno == ENOTSUP))) {
    fail(target_, errno);
  }
  // An unnamed temporary must stay open until it has a name (publish).
  if (!temp_path_.empty() || in_place_) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail(target_, errno);
  }
  finished_ = true;
}

void PendingOutput::rename_into_place() {
  if (in_place_) {
    published_ = true;
    return;
  }
  if (::rename(temp_path_.c_str(), target_.c_str()) != 0) fail(target_, errno);
  published_ = true;
}

void publish_together(const std::vector<PendingOutput*>& files) {
  if (files.empty()) return;
  for (PendingOutput* f : files) f->finish();
  const DirectoryLock lock(directory_of(files.front()->target()));
  const TerminationSignalsBlocked blocked;
  // First every unnamed temporary gets a hidden name (this can still fail,
  // e.g. a full directory), then every rename: a failure leaves the
  // previous files in place.
  for (PendingOutput* f : files) {
    if (f->in_place_ || !f->temp_path_.empty()) continue;
    const std::string name = temporary_name(f->target_);
    const std::string proc = "/proc/self/fd/" + std::to_string(f->fd_);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) != 0) fail(f->target_, errno);
    f->temp_path_ = name;
    const int fd = f->fd_;
    f->fd_ = -1;
    if (::close(fd) != 0) fail(f->target_, errno);
  }
  for (PendingOutput* f : files) f->rename_into_place();
  lock.sync();
}

void write_file_atomically(const std::string& target, const std::function<void(std::ostream&)>& write) {
  PendingOutput file(target);
  write(file.stream());
  publish_together({&file});
}

std::string standard_output_problem(std::ostream& out) {
  errno = 0;
  out.flush();
  const bool stream_failed = !out;
  const int stream_errno = errno;
  errno = 0;
  const bool stdio_failed = std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!stream_failed && !stdio_failed) return {};
  const int e = errno != 0 ? errno : stream_errno;
  return std::string("cannot write standard output: ") + (e != 0 ? std::strerror(e) : "write error");
}

}  // namespace hybridsim
