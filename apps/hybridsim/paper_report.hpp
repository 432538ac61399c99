#pragma once
// The bookkeeping of `hybridsim paper`: the output folder, progress lines,
// figures (CSV written by the caller, PNG drawn by the plot script),
// report.md and the provenance of every number (model, solver, step).
// Header-only: one translation unit (paper_command.cpp) uses it.
#include <chrono>
#include <functional>
#include <utility>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hybrid/arc_operations.hpp"
#include "hybrid/hybrid_arc.hpp"
#include "hybrid/models/friction_pid.hpp"
#include "hybridsim/plot_command.hpp"

namespace hybridsim::paper {

namespace fs = std::filesystem;
using nlohmann::json;

inline json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// |x|_A of (19) on the first three components (σ, φ, v), F_s = 1 (Table 1).
inline double dist_A(std::span<const double> x) { return hybrid::models::distance_to_attractor(x[0], x[1], x[2], 1.0); }

inline std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}
inline std::string fmt_vec(std::span<const double> x, int digits = 4) {
  std::string s = "(";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + fmt(x[i], digits);
  return s + ")";
}
inline std::string fmt_json_vec(const json& x, int digits = 4) {
  if (!x.is_array()) return "—";
  std::vector<double> v;
  for (const auto& e : x) v.push_back(e.is_number() ? e.get<double>() : NAN);
  return fmt_vec(v, digits);
}

// One figure of the paper: its id (fig07, ...), caption, where the arcs come
// from, the initial conditions (one per CSV of the same kind), and the PNGs.
struct Figure {
  Figure(std::string id_, std::string caption_, std::string model_, std::string solver_,
         std::vector<std::vector<double>> ics, std::vector<std::string> components)
      : id(std::move(id_)), caption(std::move(caption_)), model(std::move(model_)), solver(std::move(solver_)),
        initial_conditions(std::move(ics)), initial_condition_components(std::move(components)) {}
  std::string id, caption;
  std::string model, solver;  // e.g. "pid-coulomb", "Moreau prox, h = 1e-4"
  std::vector<std::vector<double>> initial_conditions;
  std::vector<std::string> initial_condition_components;
  std::vector<std::string> csv;   // absolute paths, in the order drawn
  std::vector<std::string> pngs;  // relative to the output folder
};

class Report {
 public:
  Report(fs::path dir, std::ostream& log) : dir_(std::move(dir)), log_(log), start_(std::chrono::steady_clock::now()) {
    fs::create_directories(dir_ / "csv");
    fs::create_directories(dir_ / "figures");
  }
  const fs::path& dir() const { return dir_; }
  std::string csv_path(const std::string& name) const { return (dir_ / "csv" / name).string(); }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void progress(const std::string& what) {
    log_ << "[paper " << fmt(elapsed(), 3) << " s] " << what << std::endl;
  }
  // Writes `arc` as csv/NAME and records it in the figure.
  void add_arc(Figure& f, const hybrid::HybridArc& arc, const std::string& name) {
    const std::string path = csv_path(name);
    arc.write_csv(path);
    f.csv.push_back(path);
  }
  // Draws figures/<id>_<suffix>.png from `files` (all of f.csv when empty)
  // and links it in report.md.
  void draw(Figure& f, const std::string& kind, const std::string& components, const std::string& suffix,
            const std::string& what, std::vector<std::string> files = {}) {
    const std::string rel = "figures/" + f.id + "_" + suffix + ".png";
    std::vector<std::string> args{"--kind", kind, "--out", (dir_ / rel).string()};
    if (!components.empty()) {
      args.push_back("--components");
      args.push_back(components);
    }
    if (files.empty()) files = f.csv;
    args.insert(args.end(), files.begin(), files.end());
    const int rc = run_plot_script(args, log_);  // the script prints the file it wrote
    if (rc != 0) throw std::runtime_error("plot script failed for " + rel);
    md_ << "![" << f.id << ": " << what << "](" << rel << ")\n\n";
    f.pngs.push_back(rel);
  }
  // The figure's heading, caption, provenance and initial conditions.
  void open_figure(const Figure& f) {
    md_ << "### " << f.id << "\n\n" << f.caption << "\n\nModel `" << f.model << "`, " << f.solver << ". Initial conditions ("
        << join(f.initial_condition_components) << "):";
    for (std::size_t k = 0; k < f.initial_conditions.size(); ++k) {
      md_ << (k ? "; " : " ") << (k + 1) << ": " << fmt_vec(f.initial_conditions[k]);
    }
    md_ << ".\n\n";
  }
  // The figure's entry in numbers.json["figures"].
  json figure_json(const Figure& f) const {
    json csv = json::array();
    for (const auto& c : f.csv) csv.push_back(fs::relative(c, dir_).string());
    return {{"caption", f.caption},         {"model", f.model}, {"solver", f.solver},
            {"initial_conditions", f.initial_conditions}, {"components", f.initial_condition_components},
            {"csv", csv},                   {"png", f.pngs}};
  }
  std::ostringstream& md() { return md_; }

  static std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
    return s;
  }

 private:
  fs::path dir_;
  std::ostream& log_;
  std::chrono::steady_clock::time_point start_;
  std::ostringstream md_;
};

// A derived arc: y = f(x) at every sample (same t, j), e.g. V along a solution.
inline hybrid::HybridArc derived(const hybrid::HybridArc& arc, std::vector<std::string> names,
                                 const std::function<void(std::span<const double>, std::span<double>)>& f) {
  const int n = static_cast<int>(names.size());
  return hybrid::transform(arc, n, std::move(names), f);
}

// Least-squares slope of log V against t over the samples with V > floor
// and t >= t_from (the "fitted decay rate": V ≈ C e^{slope t}); NaN with
// fewer than 3 such samples. t_from/t_to: the window actually fitted.
struct LogFit {
  double slope = NAN, t_from = NAN, t_to = NAN;
  long samples = 0;
};
inline LogFit fit_log_decay(const hybrid::HybridArc& arc, const std::function<double(std::span<const double>)>& V,
                            double t_from, double floor) {
  double st = 0, sl = 0, stt = 0, stl = 0;
  LogFit fit;
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const double t = arc.t(k);
    if (t < t_from) continue;
    const double v = V(arc.x(k));
    if (!(v > floor)) continue;
    const double l = std::log(v);
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
    if (fit.samples++ == 0) fit.t_from = t;  // samples are in time order
    fit.t_to = t;
  }
  const double n = static_cast<double>(fit.samples);
  if (fit.samples >= 3) fit.slope = (n * stl - st * sl) / (n * stt - st * st);
  return fit;
}

}  // namespace hybridsim::paper
