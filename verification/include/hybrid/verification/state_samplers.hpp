#pragma once
// Seeded samples of states for the certificate checks (lyapunov_check.hpp):
//
//  - sample_in_set: uniform in a box, kept when in a StateSet (rejection);
//  - the same with a projector, for thin sets: the projector sets the
//    components an equality atom fixes (v = 0, q = 0, σ = 0) and draws the
//    discrete ones from their finite sets (q ∈ {−1, 1}, a = ±1, b = ±1)
//    before the membership test, so that samples satisfy the equalities
//    exactly instead of never;
//  - samples_from_arcs: the states visited by simulated solutions.
//
// Reproducible everywhere: the random source is std::mt19937_64 (whose output
// sequence the standard fixes) with the uniform built from its top 53 bits,
// (rng() >> 11)·2⁻⁵³, instead of std::uniform_real_distribution (whose
// algorithm differs between standard libraries). Same seed, same samples.
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/state_set.hpp"

namespace hybrid::verification {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform on [0, 1): (rng() >> 11)·2⁻⁵³.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // lo + (hi − lo)·uniform(): exactly lo when lo == hi.
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform on {0, …, n − 1} (n ≥ 1).
  int index(int n);

 private:
  std::mt19937_64 engine_;
};

// States of dimension dim, stored contiguously (sample k is
// x[k·dim .. k·dim + dim)).
struct StateSamples {
  int dim = 0;
  std::vector<double> x{};
  long attempts = 0;     // candidates drawn (sample_in_set) or arc samples read (samples_from_arcs)
  std::string source{};  // where they come from, for reports

  std::size_t size() const { return dim > 0 ? x.size() / static_cast<std::size_t>(dim) : 0; }
  std::span<const double> operator[](std::size_t k) const {
    return {x.data() + k * static_cast<std::size_t>(dim), static_cast<std::size_t>(dim)};
  }
};

// A box [lo_i, hi_i] per component; lo_i == hi_i fixes component i.
struct Box {
  std::vector<double> lo{}, hi{};
};

// Sets components of a candidate drawn in the box, before the membership
// test. May draw from `rng` (the sampler's own source, so the result stays
// reproducible).
using Projector = std::function<void(std::span<double> x, Random& rng)>;

// x[component] = value.
Projector fix(int component, double value);
// x[component] = one of `values`, uniformly (e.g. q ∈ {−1, 1}).
Projector choose(int component, std::vector<double> values);
// x[component] := |x[component]| · sign(Π_k x[k] over `by`): puts a sample
// in the orthant a sign constraint asks for (e.g. q v ≥ 0: fold(v, {q});
// b q σ ≥ 0: fold(σ, {b, q})). Uniform samples of a box symmetric in that
// component stay uniform on the set (the fold is measure preserving 2-to-1
// onto the half-box). A zero product sets the component to 0.
Projector fold(int component, std::vector<int> by);
// The projectors in order.
Projector all_of(std::vector<Projector> projectors);

// The thin parts of `set` within `box`, read from its formula: a component
// bound x_i ≥ c or x_i ≤ c that is half of an equality (equal_to), or whose
// c is the box's edge on its side (x_i ≥ hi_i: only x_i = hi_i is left),
// has the value c as a candidate of component i. The projector sets each
// such component to one of its candidates (uniformly) with probability ½
// and leaves the box's draw otherwise, so a set like {τ = T} or {v = 0 ∧ …}
// gets samples without a projector written for it, and the rest of the set
// keeps its own. Components in `skip` (drawn from declared values), fixed by
// the box (lo_i = hi_i), negated bounds (strict: no thin part), product
// bounds and general atoms are left alone. Empty when there is no candidate.
Projector thin_parts_of(const StateSet& set, const Box& box, const std::vector<int>& skip = {});
// The candidates themselves, per component (empty: none).
std::vector<std::vector<double>> thin_values_of(const StateSet& set, const Box& box, const std::vector<int>& skip = {});

struct SamplerOptions {
  long count = 100000;  // samples wanted
  std::uint64_t seed = 1;
  // Cap on candidates drawn; 0 means 1000·count.
  long max_attempts = 0;
  // Membership: every atom g ≥ 0 relaxed to g ≥ −membership_tolerance (0: exact).
  double membership_tolerance = 0.0;
  // When the cap is reached with fewer than count samples: throw (false) or
  // return what was accepted (true; `size()` says how many). With no sample
  // accepted at all it always throws.
  bool allow_fewer = false;
};

// `options.count` states uniform in box ∩ set (after the projector). Throws
// InvalidArgument for a box whose sides do not match, or lo > hi, or when the
// cap is reached with no sample accepted (acceptance rate 0: a thin set needs
// a projector) or with too few (unless allow_fewer); the message gives the
// set, the attempts and the acceptance count.
StateSamples sample_in_set(const StateSet& set, const Box& box, const SamplerOptions& options,
                           const Projector& projector = {});

// The samples of the arcs that lie in `filter` (inflated by `tolerance`),
// every `stride`-th sample of each arc (the last one always). Throws
// InvalidArgument for arcs of different dimensions or stride < 1.
StateSamples samples_from_arcs(std::span<const HybridArc> arcs, const StateSet& filter = StateSet::everything(),
                               double tolerance = 1e-9, long stride = 1);

}  // namespace hybrid::verification
