#include "hybridsim/paper_run.hpp"
#include "hybridsim/json_text.hpp"

#include "hybridsim/atomic_output.hpp"

namespace hybridsim::paper {

PaperRun::PaperRun(const std::filesystem::path& out, bool quick, std::ostream& log)
    : s(settings_for(quick)), rep(out, log) {}

void PaperRun::add_figure(const Figure& f) { numbers["figures"][f.id] = rep.figure_json(f); }

void PaperRun::write_files() {
  numbers["run"] = {
      {"quick", s.quick}, {"h", s.h}, {"sample_every", s.every}, {"horizon", s.T}, {"seconds", rep.elapsed()}};
  // Both written first, then renamed into place together.
  PendingOutput numbers_file((rep.dir() / "numbers.json").string());
  numbers_file.stream() << json_text(numbers) << "\n";
  PendingOutput report_file((rep.dir() / "report.md").string());
  report_file.stream() << md().str();
  publish_together({&numbers_file, &report_file});
}

const std::vector<hybrid::Vec<3>>& coulomb_initial_conditions() {
  static const std::vector<hybrid::Vec<3>> x0{
      {2.0, 0.0, 0.0}, {-1.5, 0.3, 0.0}, {1.0, 2.5, 0.0}, {0.5, 0.2, 0.8}, {-0.5, -1.2, -0.3}};
  return x0;
}

const std::vector<double>& stribeck_sigma0() {
  static const std::vector<double> sigma0{1.0, -1.0, 2.0, 0.5, -1.5};
  return sigma0;
}

hybrid::Vec<3> stribeck_initial_state(double sigma0, const hybrid::models::FrictionPidParameters& pa) {
  const double k_a = pa.kp / pa.ki;
  return {sigma0, k_a * sigma0, 0.0};
}

}  // namespace hybridsim::paper
