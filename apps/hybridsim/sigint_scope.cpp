#include "hybridsim/sigint_scope.hpp"

#include <atomic>

namespace hybridsim {

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT flag must be async-signal-safe");

extern "C" void on_sigint(int) { g_interrupted.store(true); }

}  // namespace

bool interrupted() { return g_interrupted.load(std::memory_order_relaxed); }

SigintScope::SigintScope() {
  g_interrupted.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  installed_ = sigaction(SIGINT, &sa, &previous_) == 0;
}

SigintScope::~SigintScope() {
  if (installed_) sigaction(SIGINT, &previous_, nullptr);
}

}  // namespace hybridsim
