// A full disk for one process, by LD_PRELOAD: once HYBRID_FAULT_BYTES bytes
// have been written to regular files, write(2) and friends fail with ENOSPC
// (after a short write that ends exactly at the limit, as a real full disk
// does); with HYBRID_FAULT_FSYNC=1, fsync(2) of a regular file fails with
// ENOSPC too (delayed allocation: the data was accepted, the disk is full at
// writeback). Pipes, terminals and devices are not counted, so the error
// message still reaches stderr.
#include <dlfcn.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>

extern "C" {

static long long g_budget = -1;  // bytes left; -1: no limit
static int g_fail_fsync = 0;

__attribute__((constructor)) static void read_limits(void) {
  const char* bytes = getenv("HYBRID_FAULT_BYTES");
  if (bytes != nullptr) g_budget = atoll(bytes);
  const char* fs = getenv("HYBRID_FAULT_FSYNC");
  g_fail_fsync = fs != nullptr && fs[0] == '1';
}

static int is_regular(int fd) {
  struct stat st;
  return fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
}

// How many of `n` bytes may still be written to fd (n when unlimited).
static size_t allowed(int fd, size_t n) {
  if (g_budget < 0 || !is_regular(fd)) return n;
  return static_cast<long long>(n) <= g_budget ? n : static_cast<size_t>(g_budget);
}

static void spend(int fd, ssize_t written) {
  if (written > 0 && g_budget >= 0 && is_regular(fd)) g_budget -= written;
}

ssize_t write(int fd, const void* buf, size_t n) {
  static ssize_t (*real)(int, const void*, size_t) = nullptr;
  if (real == nullptr) real = reinterpret_cast<ssize_t (*)(int, const void*, size_t)>(dlsym(RTLD_NEXT, "write"));
  const size_t ok = allowed(fd, n);
  if (n > 0 && ok == 0) {
    errno = ENOSPC;
    return -1;
  }
  const ssize_t w = real(fd, buf, ok);
  spend(fd, w);
  return w;
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  static ssize_t (*real)(int, const struct iovec*, int) = nullptr;
  if (real == nullptr) real = reinterpret_cast<ssize_t (*)(int, const struct iovec*, int)>(dlsym(RTLD_NEXT, "writev"));
  size_t total = 0;
  for (int i = 0; i < count; ++i) total += iov[i].iov_len;
  if (allowed(fd, total) < total) {
    // Simplest faithful failure: the first part that fits, through write().
    return count > 0 ? write(fd, iov[0].iov_base, iov[0].iov_len) : 0;
  }
  const ssize_t w = real(fd, iov, count);
  spend(fd, w);
  return w;
}

static int fsync_fails(int fd) { return g_fail_fsync && is_regular(fd); }

int fsync(int fd) {
  static int (*real)(int) = nullptr;
  if (real == nullptr) real = reinterpret_cast<int (*)(int)>(dlsym(RTLD_NEXT, "fsync"));
  if (fsync_fails(fd)) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd);
}

int fdatasync(int fd) {
  static int (*real)(int) = nullptr;
  if (real == nullptr) real = reinterpret_cast<int (*)(int)>(dlsym(RTLD_NEXT, "fdatasync"));
  if (fsync_fails(fd)) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd);
}

}  // extern "C"
