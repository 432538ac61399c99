#include "hybridsim/arc_command.hpp"
#include "hybridsim/json_text.hpp"

#include <algorithm>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hybrid/arc_operations.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/verification/arc_distance.hpp"
#include "hybridsim/atomic_output.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/publish_record.hpp"
#include "hybridsim/strict_options.hpp"

namespace hybridsim {

namespace {

hybrid::JumpPolicy policy_from(const std::string& p) {
  using hybrid::JumpPolicy;
  if (p == "before") return JumpPolicy::before;
  if (p == "after") return JumpPolicy::after;
  if (p == "mean") return JumpPolicy::mean;
  if (p == "nan") return JumpPolicy::nan;
  return JumpPolicy::both;
}

void emit(const hybrid::HybridArc& arc, const std::string& path, std::ostream& out) {
  if (path.empty() || path == "-") {
    arc.write_csv(out);
  } else {
    write_file_atomically(path, [&arc](std::ostream& os) { arc.write_csv(os); });
  }
}

}  // namespace

// read_csv checks the format; a solution file must also lie on a hybrid time
// domain: finite, nondecreasing t and nondecreasing j (else stats and
// closeness would be computed on nonsense, e.g. negative flow lengths).
hybrid::HybridArc read_solution_csv(const std::string& path, const InputLimits& limits) {
  recover_before_reading(path);
  check_input_file(path, limits);
  std::ifstream in(path);
  if (!in) throw hybrid::InvalidArgument("cannot open '" + path + "' for reading");  // (read_csv(path)'s message)
  auto arc = hybrid::HybridArc::read_csv(in, path, csv_read_limits(limits));
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const std::string where = path + ": sample " + std::to_string(k + 1) + ": ";
    if (!std::isfinite(arc.t(k))) throw hybrid::InvalidArgument(where + "t is not finite");
    if (arc.j(k) < 0) throw hybrid::InvalidArgument(where + "j = " + std::to_string(arc.j(k)) + " is negative");
    if (k == 0) continue;
    if (arc.t(k) < arc.t(k - 1) || arc.j(k) < arc.j(k - 1)) {
      std::ostringstream os;
      os.precision(17);
      os << where << "(t, j) = (" << arc.t(k) << ", " << arc.j(k) << ") goes back from (" << arc.t(k - 1) << ", "
         << arc.j(k - 1) << "): not a hybrid time domain";
      throw hybrid::InvalidArgument(os.str());
    }
  }
  return arc;
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The grid t0 + k·dt (k = 0..n) and the arc on it, checked against the
// memory budget before either is allocated: the grid's n + 1 times, and n + 1
// samples plus two per jump (the policy `both`) in the resampled arc.
hybrid::HybridArc resampled(const ArcArguments& a) {
  const auto arc = read_solution_csv(a.input, a.limits);
  if (!(a.dt > 0.0)) throw hybrid::InvalidArgument("--dt must be > 0");
  const double t0 = arc.t(0), t1 = arc.end_time().t;
  const double intervals = std::floor((t1 - t0) / a.dt * (1.0 + 1e-12));
  std::ostringstream what;
  what << "arc resample --dt " << a.dt << " on [" << t0 << ", " << t1 << "]";
  const double samples = intervals + 1.0 + 2.0 * static_cast<double>(arc.jump_count());
  check_memory_budget(what.str(), samples, arc_sample_bytes(arc.dim()) + 8.0, a.memory_budget);
  const long n = static_cast<long>(intervals);
  std::vector<double> grid;
  grid.reserve(static_cast<std::size_t>(n) + 1);
  for (long k = 0; k <= n; ++k) grid.push_back(std::min(t0 + k * a.dt, t1));
  return hybrid::interpolate_on_grid(arc, grid, policy_from(a.policy));
}

}  // namespace

std::string arc_word_problem(const std::vector<std::string>& args) {
  static const char* const arc_names[] = {"resample", "restrict", "select", "stats", "closeness"};
  const bool known =
      args.size() > 1 && std::find(std::begin(arc_names), std::end(arc_names), args[1]) != std::end(arc_names);
  if (args.size() > 1 && (known || args[1].rfind('-', 0) == 0)) return {};
  return (args.size() == 1 ? std::string("arc needs a command") : "unknown arc command '" + args[1] + "'") +
         " (arc commands: resample, restrict, select, stats, closeness)";
}

ArcCommands add_arc_commands(CLI::App& app, ArcArguments& a) {
  auto* arc = app.add_subcommand("arc", "operations on solution CSV files (t,j,<components>)");
  arc->require_subcommand(1);
  ArcCommands c;
  c.resample = arc->add_subcommand("resample", "interpolate onto a uniform time grid");
  add_path_option(*c.resample, "file", a.input, "solution CSV")->required();
  add_value_option(*c.resample, "--dt", a.dt, "grid spacing")->required();
  c.resample->add_option("--policy", a.policy, "value at a jump instant: before, after, both, mean, nan")
      ->check(CLI::IsMember({"before", "after", "both", "mean", "nan"}));
  add_path_option(*c.resample, "--out", a.out, "output CSV (default: stdout)");
  add_memory_budget_option(*c.resample, a.memory_budget);
  c.restrict = arc->add_subcommand("restrict", "keep a t-range and/or a j-range");
  add_path_option(*c.restrict, "file", a.input, "solution CSV")->required();
  add_pair_option(*c.restrict, "--t", a.t_range, "T0,T1");
  add_pair_option(*c.restrict, "--j", a.j_range, "J0,J1");
  add_path_option(*c.restrict, "--out", a.out, "output CSV (default: stdout)");
  c.select = arc->add_subcommand("select", "keep some components");
  add_path_option(*c.select, "file", a.input, "solution CSV")->required();
  c.select->add_option("--components", a.components, "names, comma separated")->delimiter(',')->required();
  add_path_option(*c.select, "--out", a.out, "output CSV (default: stdout)");
  c.stats = arc->add_subcommand("stats", "jumps, flow lengths, total flow time, shortest flow interval (JSON)");
  add_path_option(*c.stats, "file", a.input, "solution CSV")->required();
  c.closeness = arc->add_subcommand("closeness", "(tau, eps)-closeness and graph distance of two solutions (JSON)");
  add_path_option(*c.closeness, "file", a.input, "first solution CSV")->required();
  add_path_option(*c.closeness, "other", a.other, "second solution CSV")->required();
  add_value_option(*c.closeness, "--tau", a.tau, "hybrid-time window t + j <= tau (default: everything)");
  for (CLI::App* command : {c.resample, c.restrict, c.select, c.stats, c.closeness}) {
    add_input_limit_options(*command, a.limits);
  }
  return c;
}

bool run_arc_command(const ArcCommands& c, const ArcArguments& a, std::ostream& out) {
  if (!c.resample) return false;
  refuse_overwriting_inputs({{"--out", a.out}}, {a.input});  // (the CSV is read before it is written, still: a typo)
  if (c.resample->parsed()) {
    emit(resampled(a), a.out, out);
    return true;
  }
  if (c.restrict->parsed()) {
    auto arc = read_solution_csv(a.input, a.limits);
    if (!a.t_range.empty()) arc = hybrid::restrict_t(arc, a.t_range[0], a.t_range[1]);
    if (!a.j_range.empty()) {
      arc = hybrid::restrict_j(arc, static_cast<long>(a.j_range[0]), static_cast<long>(a.j_range[1]));
    }
    emit(arc, a.out, out);
    return true;
  }
  if (c.select->parsed()) {
    const auto arc = read_solution_csv(a.input, a.limits);
    emit(hybrid::select_components(arc, a.components), a.out, out);
    return true;
  }
  if (c.stats->parsed()) {
    const auto arc = read_solution_csv(a.input, a.limits);
    nlohmann::json j;
    j["samples"] = arc.size();
    j["jumps"] = arc.jump_count();
    j["jump_times"] = arc.jump_times();
    j["flow_lengths"] = hybrid::flow_lengths(arc);
    j["total_flow_time"] = hybrid::total_flow_time(arc);
    j["shortest_flow_interval"] = number_or_null(hybrid::shortest_flow_interval(arc));
    // An arc that never flows (one point; a burst of jumps at t0) is a
    // hybrid time domain too: it has no positive flow interval (null).
    const bool flows = hybrid::total_flow_time(arc) > 0.0;
    j["shortest_positive_flow_interval"] =
        flows ? number_or_null(hybrid::shortest_flow_interval(arc, true)) : nlohmann::json(nullptr);
    out << json_text(j) << "\n";
    return true;
  }
  if (c.closeness->parsed()) {
    const auto a1 = read_solution_csv(a.input, a.limits);
    const auto a2 = read_solution_csv(a.other, a.limits);
    const auto rep = hybrid::verification::tau_epsilon_closeness(a1, a2, a.tau);
    nlohmann::json j;
    j["tau"] = a.tau;
    j["epsilon"] = number_or_null(rep.epsilon);
    j["epsilon_per_j"] = rep.epsilon_per_j;
    j["jumps_compared"] = rep.jumps_compared;
    j["reason"] = rep.reason;
    j["graph_sup_distance"] = number_or_null(hybrid::verification::graph_sup_distance(a1, a2));
    out << json_text(j) << "\n";
    return true;
  }
  return false;
}

}  // namespace hybridsim
