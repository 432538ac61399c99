#include "hybridsim/atomic_output.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <streambuf>

#include "hybrid/errors.hpp"
#include "hybridsim/directory_lock.hpp"
#include "hybridsim/posix_io.hpp"
#include "hybridsim/publish_record.hpp"

namespace hybridsim {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& target, int error) {
  throw hybrid::InvalidArgument("cannot write '" + target + "': " + std::strerror(error));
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
    if (named) open_named_temporary();
    // A replaced file keeps its permissions, as when it was overwritten.
    if (fd_ >= 0 && fs::is_regular_file(st)) ::fchmod(fd_, static_cast<mode_t>(st.permissions()) & 07777);
    // The temporary's lock says "its writer is alive" to a recovering
    // process (publish_record.hpp); a second descriptor keeps it after the
    // data descriptor is closed, until the file is published or removed.
    if (fd_ >= 0) {
      flock(fd_, LOCK_EX | LOCK_NB);
      lock_fd_ = ::fcntl(fd_, F_DUPFD_CLOEXEC, 0);
    }
  }
  if (fd_ < 0) fail(target_, errno);
  sink_ = std::make_unique<Sink>(fd_);
}

// Under the directory's lock, so that no recovering process sees the new
// name before its lock is taken.
void PendingOutput::open_named_temporary() {
  const DirectoryLock lock(directory_of(target_));
  temp_path_ = temporary_for(target_).string();
  fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int error = errno;
    temp_path_.clear();
    errno = error;
    return;
  }
  flock(fd_, LOCK_EX | LOCK_NB);
}

PendingOutput::~PendingOutput() {
  if (fd_ >= 0) ::close(fd_);
  if (!published_ && !temp_path_.empty()) ::unlink(temp_path_.c_str());
  if (lock_fd_ >= 0) ::close(lock_fd_);  // (after the unlink: the name never looks abandoned while it exists)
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

void PendingOutput::give_name() {
  if (in_place_ || !temp_path_.empty()) return;
  const std::string name = temporary_for(target_).string();
  const std::string proc = "/proc/self/fd/" + std::to_string(fd_);
  if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) != 0) fail(target_, errno);
  temp_path_ = name;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail(target_, errno);
}

void publish_together(const std::vector<PendingOutput*>& files) {
  if (files.empty()) return;
  for (PendingOutput* f : files) f->finish();
  std::vector<fs::path> dirs;
  for (const PendingOutput* f : files) dirs.push_back(directory_of(f->target()));
  const std::vector<DirectoryLock> locks = lock_directories(dirs);
  const TerminationSignalsBlocked blocked;
  // A set that a killed run left half-renamed on these paths is finished
  // first, so that it cannot land on top of this one later.
  for (const fs::path& d : dirs) recover_interrupted_publishes(d);
  // Every unnamed temporary gets a hidden name (this can still fail, e.g. a
  // full directory) before anything is renamed: a failure leaves the
  // previous files in place.
  std::vector<PublishEntry> renamed;
  for (PendingOutput* f : files) {
    f->give_name();
    if (!f->in_place_) renamed.push_back({f->temp_path_, f->target_});
  }
  // One rename is atomic by itself; two or more need the commit record.
  std::optional<PublishRecord> record;
  if (renamed.size() > 1) record.emplace(renamed);
  for (PendingOutput* f : files) f->rename_into_place();
  for (const DirectoryLock& lock : locks) lock.sync();
  if (record) record->retire();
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
