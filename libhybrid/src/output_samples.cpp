// The extra samples of a flow interval, besides the accepted steps and the
// events: the caller's output_times and the output grid t0 + k·output_step
// (t0: TSPAN's start, so the grids of different runs line up), merged in
// time order and read from the dense output of the current step.
//
// Invariants: a sample is stored only strictly after the last stored one,
// so a grid point that falls on a step end, an event or a jump time (the
// segment's first sample) is not stored twice; each grid time is computed
// as t0 + k·output_step from its index k (no accumulated rounding); nothing
// is allocated here beyond the arc's own growth.
#include "engine.hpp"

namespace hybrid::engine {

double Engine::next_grid_time() const {
  if (!(o_.output_step > 0.0)) return std::numeric_limits<double>::infinity();
  return h_.t0 + static_cast<double>(next_grid_) * o_.output_step;
}

void Engine::emit_outputs_before(double t) {
  const auto& times = o_.output_times;
  for (;;) {
    const double listed = next_output_ < times.size() ? times[next_output_] : std::numeric_limits<double>::infinity();
    const double grid = next_grid_time();
    const double s = std::min(listed, grid);
    if (!(s < t)) return;
    if (listed == s) ++next_output_;
    if (grid == s) ++next_grid_;
    if (s <= r_.arc.end_time().t) continue;  // at or before the last stored sample (a jump time, say)
    integ_.interpolate(s, xs_.data());
    r_.arc.push_back(s, j_, xs_.data());
  }
}

bool Engine::output_due_at(double t) {
  bool due = false;
  if (next_output_ < o_.output_times.size() && o_.output_times[next_output_] == t) {
    ++next_output_;
    due = true;
  }
  if (next_grid_time() == t) {
    ++next_grid_;
    due = true;
  }
  return due;
}

}  // namespace hybrid::engine
