#pragma once
// Event location: the time at which a guard's truth changes, bracketed on
// the dense output of the last step.
//
// The truth of an atom is g(t) ≥ 0 (g measured from the atom's threshold, so
// 0 is the boundary). locate_change(g, lo, hi, before) takes a bracket whose
// ends have truth `before` at lo and its negation at hi and shrinks it, with
// that invariant kept, to the root-time resolution. The engine takes hi, the
// after-crossing end, as the event time (docs/numerics.md: a state stored
// before the crossing would re-detect it after the restart).
//
// A template on the guard callable, so the engine's dense-output lambda is
// inlined into the iteration.
#include <algorithm>
#include <cmath>
#include <limits>

namespace hybrid::engine {

// Root-time resolution, as CVODE's (docs/numerics.md): it degrades with |t|.
inline double time_resolution(double t, double width) {
  return 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t) + std::abs(width));
}

struct Bracket {
  double lo, hi;
  bool lo_moved;  // some point after the initial lo still had the old truth
};

// Anderson–Björck (regula falsi that scales the retained end's value by
// m = 1 − g_new/g_replaced when the same end is retained twice, so both ends
// converge superlinearly). Bisection only when a value is exactly zero or not
// finite, or when two iterations did not halve the bracket (Illinois with a
// forced bisection every fourth step spent about 36 dense-output evaluations
// per event). At most 200 iterations: bisection alone reaches the resolution
// from any double bracket well before that.
template <class Guard>
Bracket locate_change(Guard&& g, double lo, double hi, bool before) {
  const double res = time_resolution(hi, hi - lo);
  double ghi = g(hi);
  double glo = g(lo);
  int side = 0;  // which end the last iteration replaced: −1 lo, +1 hi
  bool lo_moved = false;
  // Bracket widths one and two iterations back.
  double width1 = std::numeric_limits<double>::infinity(), width2 = width1;
  for (int it = 0; it < 200 && hi - lo > res; ++it) {
    const double width = hi - lo;
    double t = 0.5 * (lo + hi);
    const bool stalled = width > 0.5 * width2;
    const bool secant_ok =
        !stalled && std::isfinite(glo) && std::isfinite(ghi) && glo != 0.0 && ghi != 0.0 && (glo < 0.0) != (ghi < 0.0);
    if (secant_ok) {
      t = hi - ghi * (hi - lo) / (ghi - glo);
      const double margin = 0.5 * res;
      t = std::clamp(t, lo + margin, hi - margin);
    }
    const double gt = g(t);
    if ((gt >= 0.0) == before) {
      if (side == -1) {  // lo replaced again: scale the retained g(hi)
        const double m = 1.0 - gt / glo;
        ghi *= m > 0.0 ? m : 0.5;
      }
      lo = t;
      glo = gt;
      lo_moved = true;
      side = -1;
    } else {
      if (side == +1) {
        const double m = 1.0 - gt / ghi;
        glo *= m > 0.0 ? m : 0.5;
      }
      hi = t;
      ghi = gt;
      side = +1;
    }
    width2 = width1;
    width1 = width;
  }
  return {lo, hi, lo_moved};
}

}  // namespace hybrid::engine
