// The choices the hybrid inclusion leaves open, and the caller's say: the
// priority on C ∩ D, the successor of a set-valued G (both as explore()'s
// branch plan asks, or from the options), and the progress callback.
#include <sstream>

#include "engine.hpp"

namespace hybrid::engine {

bool Engine::jump_preferred_on_c_and_d() {
  if (plan_ && plan_->branch_on_priority) {
    // explore(): both choices on C ∩ D are solutions of the inclusion.
    const std::size_t n = plan_->counts.size();
    plan_->counts.push_back(2);
    plan_->kinds.push_back(detail::BranchPlan::Kind::priority);
    const int c = n < plan_->choices.size() ? plan_->choices[n] : default_priority_choice();
    plan_->taken.push_back(c);
    return c == 1;  // 1: jump, 0: flow
  }
  switch (o_.priority) {
    case Priority::jump:
      return true;
    case Priority::flow:
      return false;
    case Priority::model:
      return m_.prefers_jump ? m_.prefers_jump(m_.context, current_point_) : true;
    case Priority::random:
      // One draw per visit of C ∩ D: a visit that chose to flow keeps flowing
      // until it leaves D (visit_flows_ is cleared then) or must jump.
      if (visit_flows_) return false;
      if (uniform() < o_.jump_probability) return true;
      visit_flows_ = true;
      return false;
  }
  return true;
}

int Engine::default_priority_choice() {
  // The first branch explore() follows is the one the options' priority
  // would take (so it is simulate()'s solution).
  const detail::BranchPlan* saved = plan_;
  plan_ = nullptr;
  const bool jump = jump_preferred_on_c_and_d();
  plan_ = const_cast<detail::BranchPlan*>(saved);
  return jump ? 1 : 0;
}

int Engine::choose_successor(int count) {
  if (count > 1 && plan_) {
    const std::size_t n = plan_->counts.size();
    plan_->counts.push_back(count);
    plan_->kinds.push_back(detail::BranchPlan::Kind::successor);
    const int c = std::clamp(n < plan_->choices.size() ? plan_->choices[n] : 0, 0, count - 1);
    plan_->taken.push_back(c);
    return c;
  }
  if (count > 1 && o_.jump_selection == JumpSelection::random) {
    return std::min(count - 1, static_cast<int>(uniform() * count));
  }
  return 0;
}

bool Engine::report_progress() {
  if (!o_.progress) return true;
  SimulationProgress p;
  p.t = t_;
  p.j = j_;
  if (std::isfinite(h_.t)) p.t_fraction = (t_ - h_.t0) / (h_.t - h_.t0);
  if (h_.j != std::numeric_limits<long>::max() && h_.j > h_.j0) {
    p.j_fraction = static_cast<double>(j_ - h_.j0) / static_cast<double>(h_.j - h_.j0);
  }
  if (o_.progress(p)) return true;
  std::ostringstream os;
  os << "cancelled by the progress callback at (t, j) = (" << t_ << ", " << j_ << ")";
  end(TerminationCause::cancelled, os.str());
  return false;
}

}  // namespace hybrid::engine
