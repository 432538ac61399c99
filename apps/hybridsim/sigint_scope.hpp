#pragma once
// Ctrl-C during `hybridsim run`: SIGINT sets a flag that the simulations'
// progress callbacks (and the ensemble's scheduler) read; the run then ends
// as `cancelled`, the outputs so far are written, and the exit status is 130.
#include <csignal>

namespace hybridsim {

inline constexpr int kInterrupted = 130;  // 128 + SIGINT, what a shell reports for Ctrl-C

// True once SIGINT has arrived inside a SigintScope (cleared when one starts).
bool interrupted();

// Installs the SIGINT handler for the lifetime of a simulation and restores
// the previous disposition afterwards (in-process callers, e.g. a fuzzer,
// keep their own handler). SA_RESETHAND: a second Ctrl-C kills at once.
class SigintScope {
 public:
  SigintScope();
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  struct sigaction previous_ {};
  bool installed_ = false;
};

}  // namespace hybridsim
