#pragma once
// write(2) until every byte is written, shared by the output writers.
#include <unistd.h>

#include <cerrno>
#include <cstddef>

namespace hybridsim {

// A full write of [data, data + n): retries partial writes and EINTR.
// Returns 0 or the errno of the failure.
inline int write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return w < 0 ? errno : EIO;  // (0 bytes for a nonzero request: treat as an I/O error)
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

}  // namespace hybridsim
