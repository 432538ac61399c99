#include "hybridsim/paper_shifted_representation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "hybrid/arc_operations.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/verification/arc_distance.hpp"
#include "hybrid/verification/representation_check.hpp"
#include "hybridsim/paper_arc_measures.hpp"
#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;
namespace hv = hybrid::verification;

// (30)'s state (σ, φ, v, τ) in the coordinates (33a): a = sign v in slip,
// else the direction of the next slip (sign φ if |φ| > F_s, else sign σ);
// q = sign v; τ = 2δ (free in the representation, as in Lemma 3).
hybrid::Vec<6> shifted_state(std::span<const double> x, const hm::FrictionPidParameters& p) {
  const double a = x[2] != 0.0 ? sgn(x[2]) : (std::abs(x[1]) > p.Fs ? sgn(x[1]) : (x[0] != 0.0 ? sgn(x[0]) : 1.0));
  return {x[0], x[1] - a * p.Fs, x[2], sgn(x[2]), 2.0 * p.delta, a};
}

// (τ, ε)-closeness ε as a number, or a string saying why it is infinite.
json closeness_json(const hv::ClosenessReport& c) {
  if (std::isfinite(c.epsilon)) return c.epsilon;
  return "infinite: " + c.reason;
}

// The sample of the (30) solution (identity jumps dropped) where attempt 0
// or 1 starts: after the jumps at t = 0, or right after the first reset with
// t > 0 (none: no second attempt).
std::optional<std::size_t> start_sample(const hybrid::HybridArc& inc, int attempt) {
  std::size_t k0 = 0;
  if (attempt == 0) {
    while (k0 + 1 < inc.size() && inc.t(k0 + 1) == inc.t(0)) ++k0;
    return k0;
  }
  std::size_t k = 0;
  while (k + 1 < inc.size() && !(inc.t(k) > 0.0 && inc.is_jump(k))) ++k;
  if (k + 1 >= inc.size()) return std::nullopt;
  return k + 1;
}

// (33) from the (30) state at t0 (after its jumps there), compared with
// `inc` from sample k0 over [t0, t0 + window].
struct Attempt {
  ShiftedRun run;
  hv::ClosenessReport close;
};
Attempt attempt_from(const hybrid::HybridArc& rst, const hybrid::HybridArc& inc, std::size_t k0, double t0, double T,
                     double window, const hm::FrictionPidParameters& p) {
  const std::vector<std::string> names{"sigma", "phi", "v"};
  const auto unshift = [&](std::span<const double> xa, std::span<double> xi) {
    xi[0] = xa[0];
    xi[1] = xa[1] + xa[5] * p.Fs;
    xi[2] = xa[2];
  };
  std::vector<double> xs(rst.dim());
  const Eigen::VectorXd x = rst.at(t0, rst.J(t0));  // after the jumps at t0
  for (int c = 0; c < rst.dim(); ++c) xs[c] = x[c];
  Attempt a;
  ShiftedRun& run = a.run;
  run.t0 = t0;
  run.x0 = shifted_state(xs, p);
  run.hat =
      hybrid::simulate(hm::HdeltaResetCoulombShifted{p}, run.x0, hybrid::Horizon{.t0 = t0, .t = T}, automaton_options())
          .arc;
  const hybrid::HybridArc proj = hv::project_arc(run.hat, unshift, names);
  const hybrid::HybridArc incw = tail_from(inc, k0);
  a.close = hv::tau_epsilon_closeness(proj, incw, t0 + window);
  const hybrid::HybridArc pw = hybrid::restrict_t(proj, t0, t0 + window),
                          iw = hybrid::restrict_t(incw, t0, t0 + window);
  run.row = {{"inclusion", "reset-pid-coulomb"},
             {"automaton", "hdelta-reset-coulomb-shifted"},
             {"automaton_solver", kCvode},
             {"x0_inclusion", xs},
             {"start_time", t0},
             {"x0_automaton", to_std(run.x0)},
             {"window", {t0, t0 + window}},
             {"resets_inclusion", iw.jump_count()},
             {"resets_automaton", pw.jump_count()},
             {"sup_distance", hv::sup_distance_at_samples(pw, iw)},
             {"tau_eps", closeness_json(a.close)}};
  return a;
}

}  // namespace

ShiftedRun shifted_representation(const hybrid::HybridArc& rst, double T, double window,
                                  const hm::FrictionPidParameters& p) {
  const auto identity3 = [](std::span<const double> xa, std::span<double> xi) {
    for (int c = 0; c < 3; ++c) xi[c] = xa[c];
  };
  const hybrid::HybridArc inc =
      hv::project_arc(rst, identity3, {"sigma", "phi", "v"});  // identity jumps (phi = 0 resets) dropped
  ShiftedRun best;
  std::string why;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const std::optional<std::size_t> k0 = start_sample(inc, attempt);
    if (!k0) break;
    const double t0 = attempt == 0 ? 0.0 : inc.t(*k0);
    Attempt a = attempt_from(rst, inc, *k0, t0, T, window, p);
    if (!why.empty()) a.run.row["why_restarted"] = why;
    best = std::move(a.run);
    const auto& close = a.close;
    if (std::isfinite(close.epsilon) && close.epsilon < 0.05) break;
    why = "from t = " + fmt(t0) + " the (33) solution does not follow (30) (" +
          (std::isfinite(close.epsilon) ? "eps = " + fmt(close.epsilon) : close.reason) + ")";
  }
  return best;
}

void conjecture1_table(PaperRun& run, const json& rows) {
  auto& md = run.md();
  md << "Conjecture 1's first step, (33) as a representation of (30): the Fig. 16 solutions mapped back (phi = phihat "
        "+ a Fs, "
        "identity jumps dropped) against the Fig. 13 solutions ("
     << run.s.moreau() << ") over a window of length " << std::min(20.0, run.s.T)
     << " from the start time (sup distance over the window; (tau, eps) with tau = end of the window):\n\n"
     << "| start t | (30) state | (33) state | resets (30) | resets (33) | sup distance | (tau, eps) eps "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    md << "| " << json_num(r["start_time"]) << " | " << fmt_json_vec(r["x0_inclusion"]) << " | "
       << fmt_json_vec(r["x0_automaton"]) << " | " << r["resets_inclusion"].dump() << " | "
       << r["resets_automaton"].dump() << " | " << json_num(r["sup_distance"]) << " | " << json_num(r["tau_eps"])
       << " |\n";
  }
  for (const auto& r : rows) {
    if (r.contains("why_restarted")) {
      md << "\n- " << fmt_json_vec(r["x0_inclusion"]) << ": restarted, " << r["why_restarted"].get<std::string>()
         << ".";
    }
  }
  md << "\n";
}

}  // namespace hybridsim::paper
