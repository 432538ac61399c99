#pragma once
// "k/N solutions done" on stderr while an ensemble runs. On a terminal the
// line is rewritten in place and erased at the end; forced (--progress)
// into a pipe or file it is one line per update. Updates are at most every
// 200 ms, and the last one (N/N) is always shown.
#include <chrono>
#include <cstddef>
#include <ostream>

#include "hybridsim/run_options.hpp"

namespace hybridsim {

class EnsembleProgress {
 public:
  // `err` is the program's stderr stream; `automatic` shows the line only
  // when it is std::cerr and that is a terminal (never into a test's string
  // stream or a log).
  EnsembleProgress(ProgressMode mode, std::ostream& err, std::size_t total);
  ~EnsembleProgress();
  EnsembleProgress(const EnsembleProgress&) = delete;
  EnsembleProgress& operator=(const EnsembleProgress&) = delete;

  // Not thread-safe: the caller serializes (run_in_parallel's on_done does).
  void done(std::size_t finished);

 private:
  using clock = std::chrono::steady_clock;
  std::ostream& err_;
  std::size_t total_;
  bool enabled_ = false;
  bool terminal_ = false;
  bool shown_ = false;
  clock::time_point last_{};
};

}  // namespace hybridsim
