#pragma once
// Hybrid time (t, j): ordinary time t and jump count j.
// A hybrid time domain is a union of flow intervals [t_j, t_{j+1}] × {j}.

namespace hybrid {

struct HybridTime {
  double t = 0.0;
  long j = 0;
  friend bool operator==(const HybridTime&, const HybridTime&) = default;
};

// One flow interval [t_begin, t_end] × {j} of a hybrid time domain.
// t_begin == t_end for a j at which the solution jumps again at once.
struct FlowInterval {
  long j = 0;
  double t_begin = 0.0;
  double t_end = 0.0;
  double length() const { return t_end - t_begin; }
};

}  // namespace hybrid
