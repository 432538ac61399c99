// Distances between hybrid arcs: (τ, ε)-closeness and the graph distance.
//
// Both reduce to one primitive, the directed sup distance between polylines
// in (t, x) space with the norm N(Δt, Δx) = max(|Δt|, ‖Δx‖₂):
//
//     D(P → Q) = sup_{p ∈ P} min_{q ∈ Q} N(p − q).
//
// For closeness, P is the flow interval j of one arc (cut at t ≤ τ − j) and
// Q the whole flow interval j of the other; for the graph distance, P and Q
// are the whole graphs. The infimum ε is the max of D over both directions
// and all j: a point at distance d needs ε > d (strict <, and the min over Q
// is attained because Q is compact), so the set of valid ε is (max D, ∞) and
// its infimum max D is not attained.
//
// What is exact and what is not:
//  1. Point to flow step (distance_to_step): exact, closed form. Along the
//     step, max(|Δt|, ‖Δx‖) is convex in the step parameter; its minimum is
//     at an end, at the minimizer of |Δt| alone, at the minimizer of ‖Δx‖
//     alone, or where |Δt| = ‖Δx‖ (a quadratic). Every candidate is
//     evaluated and the smallest kept, so the minimum is found up to
//     rounding. Vertex-to-vertex distances use the sample differences
//     directly (no rounding beyond that of t − s and x − y).
//  2. Pruning of far target steps (Target::nearest, Target::overlapping):
//     exact. A step whose time range is more than R from t is farther than R
//     in N, whatever the states; one whose bounding box in x is R or more
//     from x is not nearer than R either.
//  3. Sup over a source flow step (refine_step): f(μ) = min_k g_k(μ), g_k
//     the distance to target step k, is NOT convex; its sup may lie inside
//     the step (where two g_k cross). Each g_k is convex in μ, so on [μa, μb]
//     g_k ≤ max(g_k(μa), g_k(μb)) and sup f ≤ U = min_k max(g_k(μa), g_k(μb)),
//     a rigorous bound. Branch and bound halves [μa, μb] until U is within
//     tolerance(best) of the best value found, or after kMaxDepth halvings.
//     So the reported value is an attained distance (never above the true
//     sup beyond rounding) and the true sup exceeds it by at most
//     max(kRelativeTolerance · ε, kRoundingUlps · eps · coordinate scale).
//     When the sup sits at a sample (the common case: ends of flow
//     intervals) no refinement happens and the value is exact as in 1.
// Rounding: an interior candidate of 1 is computed from state differences of
// the size of the coordinates, so its absolute error is a few ulps of the
// coordinates' magnitude, not of ε: for ε ≪ |x| the relative accuracy of an
// interior supremum is about eps·|x|/ε.
//
// Cost: every source sample is matched by a sweep over the target (a cursor
// that only moves forward in time) plus a scan of the target steps within a
// time window of ±(its distance); the box test of 2 keeps most of that scan
// to a few compares per step. Branch and bound runs only on steps whose bound
// exceeds the best value so far (rare: the supremum is usually at a sample).
// Overall O((n + m) · w), w the target samples in such a window. No
// allocation per sample: buffers live in a Workspace reused across flow
// intervals.
#include "hybrid/verification/arc_distance.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid::verification {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kRelativeTolerance = 1e-13;
constexpr double kRoundingUlps = 8.0;
// 2^-60 of a step is below double resolution: deeper halving cannot help.
constexpr int kMaxDepth = 60;

// One piece of a polyline: a flow step between samples i0 and i1 = i0 + 1,
// or a lone sample (i1 == i0) that touches no flow step, e.g. the state at
// a j between two jumps at the same instant.
struct Segment {
  std::size_t i0;
  std::size_t i1;
};

double state_distance(const double* x, const double* y, int dim) {
  double sum = 0.0;
  for (int i = 0; i < dim; ++i) {
    const double d = x[i] - y[i];
    sum += d * d;
  }
  return std::sqrt(sum);
}

double point_distance(double t, const double* x, double s, const double* y, int dim) {
  return std::max(std::abs(t - s), state_distance(x, y, dim));
}

// min over λ ∈ [0, 1] of N((t, x) − (s(λ), y(λ))), s(λ) = s0 + λ(s1 − s0),
// y(λ) = y0 + λ(y1 − y0). In the time offset u = s − t, the state offset is
// Δx(u) = w + u v with w = y(t) − x (y extrapolated to time t) and v the
// step's velocity; see the file comment, item 1.
double distance_to_step(double t, const double* x, double s0, const double* y0, double s1, const double* y1, int dim) {
  double best = std::min(point_distance(t, x, s0, y0, dim), point_distance(t, x, s1, y1, dim));
  const double ds = s1 - s0;
  if (!(ds > 0.0)) return best;  // a repeated sample: the ends are all there is
  const double lambda_at_t = (t - s0) / ds;
  double ww = 0.0, wv = 0.0, vv = 0.0;
  for (int i = 0; i < dim; ++i) {
    const double e = y1[i] - y0[i];
    const double w = (y0[i] - x[i]) + lambda_at_t * e;
    const double v = e / ds;
    ww += w * w;
    wv += w * v;
    vv += v * v;
  }
  // The ends were evaluated exactly above; only interior candidates remain.
  // Both parts of the distance come from λ (u only proposes it), so every
  // value kept is the distance to an actual point of the step.
  const auto consider = [&](double u) {
    const double lambda = lambda_at_t + u / ds;
    if (!(lambda > 0.0 && lambda < 1.0)) return;
    double sum = 0.0;
    for (int i = 0; i < dim; ++i) {
      const double d = (y0[i] - x[i]) + lambda * (y1[i] - y0[i]);
      sum += d * d;
    }
    const double dt = (s0 - t) + lambda * ds;
    best = std::min(best, std::max(std::abs(dt), std::sqrt(sum)));
  };
  consider(0.0);                     // minimizer of |Δt|
  if (vv > 0.0) consider(-wv / vv);  // minimizer of ‖Δx‖
  // |u| = ‖w + u v‖  ⇔  (1 − ‖v‖²) u² − 2 (w·v) u − ‖w‖² = 0. The leading
  // coefficient vanishes for slope-1 steps (x = t + c: common in tests), so
  // use the cancellation-free pair q / a and −‖w‖² / q of the roots.
  const double speed = std::sqrt(vv);
  const double a = (1.0 - speed) * (1.0 + speed);
  const double discriminant = wv * wv + a * ww;
  if (discriminant >= 0.0) {
    const double q = wv + std::copysign(std::sqrt(discriminant), wv);
    if (a != 0.0) consider(q / a);
    if (q != 0.0) consider(-ww / q);
  }
  return best;
}

struct Nearest {
  double distance;
  std::size_t segment;
};

// The polyline matched against. Its segments are in sample order, so both
// their start and their end times are nondecreasing: that is what makes the
// cursor and the time windows below valid.
class Target {
 public:
  Target(const HybridArc& arc, std::span<const Segment> segments) : arc_(arc), segments_(segments) {}

  std::size_t size() const { return segments_.size(); }
  double start(std::size_t k) const { return arc_.t(segments_[k].i0); }
  double end(std::size_t k) const { return arc_.t(segments_[k].i1); }

  double distance(std::size_t k, double t, const double* x) const {
    const Segment& s = segments_[k];
    const int dim = arc_.dim();
    if (s.i0 == s.i1) return point_distance(t, x, arc_.t(s.i0), arc_.x(s.i0).data(), dim);
    return distance_to_step(t, x, arc_.t(s.i0), arc_.x(s.i0).data(), arc_.t(s.i1), arc_.x(s.i1).data(), dim);
  }

  // True when segment k cannot be nearer than `bound`: the state part of
  // its distance is at least the Euclidean distance from x to the segment's
  // bounding box. A few compares per component, no sqrt: it skips most full
  // evaluations when the time window holds many steps (ε ≫ step size).
  bool box_not_nearer(std::size_t k, const double* x, double bound) const {
    const Segment& s = segments_[k];
    const double* y0 = arc_.x(s.i0).data();
    const double* y1 = arc_.x(s.i1).data();
    double sum = 0.0;
    for (int i = 0; i < arc_.dim(); ++i) {
      const double lo = std::min(y0[i], y1[i]);
      const double hi = std::max(y0[i], y1[i]);
      const double gap = x[i] < lo ? lo - x[i] : (x[i] > hi ? x[i] - hi : 0.0);
      sum += gap * gap;
    }
    return sum >= bound * bound;
  }

  // Exact nearest segment to (t, x). Calls must come with nondecreasing t:
  // `cursor` (the first segment ending at or after t) then only moves forward.
  Nearest nearest(double t, const double* x, std::size_t& cursor) const {
    const std::size_t n = size();
    while (cursor + 1 < n && end(cursor) < t) ++cursor;
    Nearest best{distance(cursor, t, x), cursor};
    const auto consider = [&](std::size_t k) {
      if (box_not_nearer(k, x, best.distance)) return;
      const double d = distance(k, t, x);
      if (d < best.distance) best = {d, k};
    };
    // Leftwards the end times decrease: once a step ends more than the best
    // distance before t, so do all earlier ones. Rightwards likewise.
    for (std::size_t k = cursor; k-- > 0;) {
      if (end(k) < t - best.distance) break;
      consider(k);
    }
    for (std::size_t k = cursor + 1; k < n; ++k) {
      if (start(k) > t + best.distance) break;
      consider(k);
    }
    return best;
  }

  // [first, last): the segments whose time range meets [t_lo, t_hi].
  std::pair<std::size_t, std::size_t> overlapping(double t_lo, double t_hi) const {
    const auto begin = segments_.begin();
    const auto first =
        std::partition_point(begin, segments_.end(), [&](const Segment& s) { return arc_.t(s.i1) < t_lo; });
    const auto last =
        std::partition_point(first, segments_.end(), [&](const Segment& s) { return arc_.t(s.i0) <= t_hi; });
    return {static_cast<std::size_t>(first - begin), static_cast<std::size_t>(last - begin)};
  }

 private:
  const HybridArc& arc_;
  std::span<const Segment> segments_;
};

struct Node {
  double mu_a, mu_b;
  std::size_t row_a, row_b;  // offsets into Workspace::rows
  int depth;
};

// Buffers reused across steps and flow intervals.
struct Workspace {
  explicit Workspace(int dim) : cut_state(static_cast<std::size_t>(dim)), inner_state(static_cast<std::size_t>(dim)) {}
  std::vector<double> cut_state;    // source state at t = τ − j inside a step
  std::vector<double> inner_state;  // a source point inside a step
  std::vector<double> rows;         // per evaluated point: distance to each candidate, then their min
  std::vector<Node> stack;
  std::vector<Segment> source_segments, target_segments;
};

// A source flow step (t0, x0) → (t1, x1), t1 > t0, or a lone sample (t1 == t0).
struct Step {
  double t0;
  const double* x0;
  double t1;
  const double* x1;
};

double rounding_level(const Step& step, int dim) {
  double scale = std::max(std::abs(step.t0), std::abs(step.t1));
  for (int i = 0; i < dim; ++i) scale = std::max({scale, std::abs(step.x0[i]), std::abs(step.x1[i])});
  return kRoundingUlps * DBL_EPSILON * scale;
}

// Distances from the step's point at μ to the candidate targets [first, last),
// then their min, appended to ws.rows; returns the row's offset.
std::size_t append_row(const Target& target, std::size_t first, std::size_t last, const Step& step, double mu, int dim,
                       Workspace& ws) {
  const double t = mu == 1.0 ? step.t1 : step.t0 + mu * (step.t1 - step.t0);
  const double* x = step.x0;
  if (mu == 1.0) {
    x = step.x1;
  } else if (mu != 0.0) {
    for (int i = 0; i < dim; ++i) ws.inner_state[i] = (1.0 - mu) * step.x0[i] + mu * step.x1[i];
    x = ws.inner_state.data();
  }
  const std::size_t offset = ws.rows.size();
  double nearest = kInfinity;
  for (std::size_t k = first; k < last; ++k) {
    const double d = target.distance(k, t, x);
    ws.rows.push_back(d);
    nearest = std::min(nearest, d);
  }
  ws.rows.push_back(nearest);
  return offset;
}

// Raises best to the sup over the step of the distance to target, given the
// nearest targets n0, n1 of its ends (already counted in best). Item 3 of the
// file comment.
void refine_step(const Step& step, const Nearest& n0, const Nearest& n1, const Target& target, int dim, Workspace& ws,
                 double& best) {
  const double noise = rounding_level(step, dim);
  const auto settled = [&](double upper) { return upper <= best + std::max(kRelativeTolerance * best, noise); };
  // The two end-nearest targets alone bound the whole step (convexity).
  const double upper = std::min(std::max(n0.distance, target.distance(n0.segment, step.t1, step.x1)),
                                std::max(target.distance(n1.segment, step.t0, step.x0), n1.distance));
  if (settled(upper)) return;
  // Targets farther than `upper` in time cannot be nearest anywhere on the step.
  const auto [first, last] = target.overlapping(step.t0 - upper, step.t1 + upper);
  const std::size_t width = last - first;
  ws.rows.clear();
  ws.stack.clear();
  ws.stack.push_back({0.0, 1.0, append_row(target, first, last, step, 0.0, dim, ws),
                      append_row(target, first, last, step, 1.0, dim, ws), 0});
  while (!ws.stack.empty()) {
    const Node node = ws.stack.back();
    ws.stack.pop_back();
    double bound = kInfinity;
    for (std::size_t k = 0; k < width; ++k) {
      bound = std::min(bound, std::max(ws.rows[node.row_a + k], ws.rows[node.row_b + k]));
    }
    if (settled(bound) || node.depth >= kMaxDepth) continue;
    const double mu = 0.5 * (node.mu_a + node.mu_b);
    const std::size_t row = append_row(target, first, last, step, mu, dim, ws);
    best = std::max(best, ws.rows[row + width]);
    ws.stack.push_back({node.mu_a, mu, node.row_a, row, node.depth + 1});
    ws.stack.push_back({mu, node.mu_b, row, node.row_b, node.depth + 1});
  }
}

// Raises best to D(source → target), the source restricted to t ≤ t_cut.
void raise_to_directed_sup(const HybridArc& source, std::span<const Segment> source_segments, double t_cut,
                           const Target& target, Workspace& ws, double& best) {
  const int dim = source.dim();
  std::size_t cursor = 0;
  bool reuse = false;  // the previous step's end is this step's start
  Nearest previous{0.0, 0};
  std::size_t previous_end = 0;
  for (const Segment& seg : source_segments) {
    Step step{source.t(seg.i0), source.x(seg.i0).data(), source.t(seg.i1), source.x(seg.i1).data()};
    if (step.t0 > t_cut) break;
    const bool cut = step.t1 > t_cut;
    if (cut) {  // the window ends inside this step: a new end at t_cut
      const double w = (t_cut - step.t0) / (step.t1 - step.t0);
      for (int i = 0; i < dim; ++i) ws.cut_state[i] = (1.0 - w) * step.x0[i] + w * step.x1[i];
      step.t1 = t_cut;
      step.x1 = ws.cut_state.data();
    }
    const Nearest n0 = reuse && previous_end == seg.i0 ? previous : target.nearest(step.t0, step.x0, cursor);
    const Nearest n1 = seg.i1 == seg.i0 ? n0 : target.nearest(step.t1, step.x1, cursor);
    best = std::max({best, n0.distance, n1.distance});
    if (step.t1 > step.t0) refine_step(step, n0, n1, target, dim, ws, best);
    if (cut) break;  // nothing of the source lies beyond t_cut
    previous = n1;
    previous_end = seg.i1;
    reuse = true;
  }
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// t nondecreasing and everything finite; with check_j, j nondecreasing in
// steps of 0 or 1 (a step may raise t and j together, as a resampled arc does).
void validate(const HybridArc& arc, const char* name, bool check_j) {
  const std::string what = std::string("arc ") + name;
  if (arc.empty()) throw InvalidArgument(what + " is empty");
  for (std::size_t k = 0; k < arc.size(); ++k) {
    bool finite = std::isfinite(arc.t(k));
    for (const double v : arc.x(k)) finite = finite && std::isfinite(v);
    if (!finite) throw InvalidArgument(what + ": sample " + std::to_string(k) + " is not finite");
    if (k == 0) continue;
    if (arc.t(k) < arc.t(k - 1)) {
      throw InvalidArgument(what + ": t decreases at sample " + std::to_string(k) + " (" + number(arc.t(k - 1)) +
                            " -> " + number(arc.t(k)) + ")");
    }
    const long dj = arc.j(k) - arc.j(k - 1);
    if (check_j && (dj < 0 || dj > 1)) {
      throw InvalidArgument(what + ": j steps by " + std::to_string(dj) + " at sample " + std::to_string(k));
    }
  }
}

void require_same_dim(const HybridArc& a, const HybridArc& b) {
  if (a.dim() != b.dim()) {
    throw InvalidArgument("the arcs have different dimensions: " + std::to_string(a.dim()) + " and " +
                          std::to_string(b.dim()));
  }
}

// Samples [first, last] of one j.
struct Piece {
  std::size_t first;
  std::size_t last;
};

// pieces[i] holds j = arc.j(0) + i (j is contiguous after validate).
std::vector<Piece> pieces_by_j(const HybridArc& arc) {
  std::vector<Piece> pieces{{0, 0}};
  for (std::size_t k = 1; k < arc.size(); ++k) {
    if (arc.j(k) != arc.j(k - 1)) pieces.push_back({k, k});
    pieces.back().last = k;
  }
  return pieces;
}

void piece_segments(const Piece& p, std::vector<Segment>& out) {
  out.clear();
  if (p.first == p.last) out.push_back({p.first, p.first});
  for (std::size_t k = p.first; k < p.last; ++k) out.push_back({k, k + 1});
}

// The largest j whose flow interval has a point with t + j ≤ τ (j0 − 1 if
// none). t_begin(j) + j increases strictly with j, so the window's j's are
// j0 .. that value.
long last_j_in_window(const HybridArc& arc, const std::vector<Piece>& pieces, double tau) {
  const long j0 = arc.j(0);
  long last = j0 - 1;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const long j = j0 + static_cast<long>(i);
    if (arc.t(pieces[i].first) > tau - static_cast<double>(j)) break;
    last = j;
  }
  return last;
}

ClosenessReport infinite(std::string reason) {
  ClosenessReport r;
  r.epsilon = kInfinity;
  r.reason = std::move(reason);
  return r;
}

// Flow steps and lone samples of the whole arc, ignoring j: a step is a flow
// step iff t increases (a jump keeps t, so it contributes its two end points
// but no segment).
void graph_segments(const HybridArc& arc, std::vector<Segment>& out) {
  out.clear();
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const bool flows_in = k > 0 && arc.t(k) > arc.t(k - 1);
    const bool flows_out = k + 1 < arc.size() && arc.t(k + 1) > arc.t(k);
    if (flows_out) {
      out.push_back({k, k + 1});
    } else if (!flows_in) {
      out.push_back({k, k});
    }
  }
}

}  // namespace

ClosenessReport tau_epsilon_closeness(const HybridArc& a, const HybridArc& b, double tau) {
  if (std::isnan(tau)) throw InvalidArgument("tau_epsilon_closeness: tau is NaN");
  validate(a, "a", true);
  validate(b, "b", true);
  require_same_dim(a, b);
  const long j0 = a.j(0);
  if (b.j(0) != j0) {
    return infinite("initial jump indices differ: a starts at j = " + std::to_string(j0) +
                    ", b at j = " + std::to_string(b.j(0)) + " (closeness matches points of equal j)");
  }
  const std::vector<Piece> pieces_a = pieces_by_j(a);
  const std::vector<Piece> pieces_b = pieces_by_j(b);
  const long window_a = last_j_in_window(a, pieces_a, tau);
  const long window_b = last_j_in_window(b, pieces_b, tau);
  const long last_a = j0 + static_cast<long>(pieces_a.size()) - 1;
  const long last_b = j0 + static_cast<long>(pieces_b.size()) - 1;
  // A point (t, j) in one arc's window needs some (s, j) anywhere in the
  // other arc's domain; without that j no ε will do.
  const auto differ = [&](const char* p, long window_p, const char* q, long last_q) {
    return infinite(std::string("jump counts differ: arc ") + p + " has " + std::to_string(window_p - j0) +
                    " jumps with t + j <= tau = " + number(tau) + ", arc " + q + " has " + std::to_string(last_q - j0) +
                    " in its whole domain");
  };
  if (window_a > last_b) return differ("a", window_a, "b", last_b);
  if (window_b > last_a) return differ("b", window_b, "a", last_a);

  ClosenessReport report;
  const long window_end = std::max(window_a, window_b);
  report.jumps_compared = std::max(window_end - j0, 0L);
  Workspace ws(a.dim());
  // One direction at flow interval j: points of `from` in the window against
  // the whole flow interval j of `to`.
  const auto raise = [&](const HybridArc& from, const Piece& from_piece, const HybridArc& to, const Piece& to_piece,
                         long j, double& eps_j) {
    piece_segments(from_piece, ws.source_segments);
    piece_segments(to_piece, ws.target_segments);
    raise_to_directed_sup(from, ws.source_segments, tau - static_cast<double>(j), Target(to, ws.target_segments), ws,
                          eps_j);
  };
  for (long j = j0; j <= window_end; ++j) {
    const std::size_t i = static_cast<std::size_t>(j - j0);
    double eps_j = 0.0;
    if (j <= window_a) raise(a, pieces_a[i], b, pieces_b[i], j, eps_j);
    if (j <= window_b) raise(b, pieces_b[i], a, pieces_a[i], j, eps_j);
    report.epsilon_per_j.push_back(eps_j);
    report.epsilon = std::max(report.epsilon, eps_j);
  }
  return report;
}

double graph_sup_distance(const HybridArc& a, const HybridArc& b) {
  validate(a, "a", false);
  validate(b, "b", false);
  require_same_dim(a, b);
  Workspace ws(a.dim());
  graph_segments(a, ws.source_segments);
  graph_segments(b, ws.target_segments);
  double distance = 0.0;
  raise_to_directed_sup(a, ws.source_segments, kInfinity, Target(b, ws.target_segments), ws, distance);
  raise_to_directed_sup(b, ws.target_segments, kInfinity, Target(a, ws.source_segments), ws, distance);
  return distance;
}

}  // namespace hybrid::verification
