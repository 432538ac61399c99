#pragma once
// The bookkeeping of `hybridsim paper`: the output folder, progress lines,
// figures (CSV written by the caller, PNG drawn by the plot script),
// report.md and the provenance of every figure (model, solver, initial
// conditions).
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"

namespace hybridsim::paper {

namespace fs = std::filesystem;
using nlohmann::json;

// One figure of the paper: its id (fig07, ...), caption, where the arcs come
// from, the initial conditions (one per CSV of the same kind), and the PNGs.
struct Figure {
  Figure(std::string id_, std::string caption_, std::string model_, std::string solver_,
         std::vector<std::vector<double>> ics, std::vector<std::string> components);
  std::string id, caption;
  std::string model, solver;  // e.g. "pid-coulomb", "Moreau prox, h = 1e-4"
  std::vector<std::vector<double>> initial_conditions;
  std::vector<std::string> initial_condition_components;
  std::vector<std::string> csv;   // absolute paths, in the order drawn
  std::vector<std::string> pngs;  // relative to the output folder
};

class Report {
 public:
  // Creates DIR/csv and DIR/figures; the clock of the progress lines starts here.
  Report(fs::path dir, std::ostream& log);
  const fs::path& dir() const { return dir_; }
  std::string csv_path(const std::string& name) const;
  double elapsed() const;
  // "[paper 12.3 s] what" on the log.
  void progress(const std::string& what);
  // Writes `arc` as csv/NAME and records it in the figure.
  void add_arc(Figure& f, const hybrid::HybridArc& arc, const std::string& name);
  // Draws figures/<id>_<suffix>.png from `files` (all of f.csv when empty)
  // and links it in report.md.
  void draw(Figure& f, const std::string& kind, const std::string& components, const std::string& suffix,
            const std::string& what, std::vector<std::string> files = {});
  // The figure's heading, caption, provenance and initial conditions.
  void open_figure(const Figure& f);
  // The figure's entry in numbers.json["figures"] (CSV paths relative to the folder).
  json figure_json(const Figure& f) const;
  std::ostringstream& md() { return md_; }

 private:
  fs::path dir_;
  std::ostream& log_;
  std::chrono::steady_clock::time_point start_;
  std::ostringstream md_;
};

}  // namespace hybridsim::paper
