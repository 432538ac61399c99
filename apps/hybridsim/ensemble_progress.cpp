#include "hybridsim/ensemble_progress.hpp"

#include <unistd.h>

#include <iostream>
#include <string>

namespace hybridsim {

EnsembleProgress::EnsembleProgress(ProgressMode mode, std::ostream& err, std::size_t total) : err_(err), total_(total) {
  terminal_ = &err == &std::cerr && isatty(STDERR_FILENO);
  enabled_ = mode == ProgressMode::always || (mode == ProgressMode::automatic && terminal_);
}

EnsembleProgress::~EnsembleProgress() {
  if (shown_ && terminal_) err_ << "\r" << std::string(40, ' ') << "\r" << std::flush;
}

void EnsembleProgress::done(std::size_t finished) {
  if (!enabled_) return;
  const auto now = clock::now();
  if (finished < total_ && shown_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  shown_ = true;
  err_ << (terminal_ ? "\r" : "") << finished << "/" << total_ << " solutions done" << (terminal_ ? "   " : "\n")
       << std::flush;
}

}  // namespace hybridsim
