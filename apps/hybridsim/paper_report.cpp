#include "hybridsim/paper_report.hpp"

#include <system_error>
#include <utility>

#include "hybrid/errors.hpp"
#include "hybridsim/atomic_output.hpp"
#include "hybridsim/paper_format.hpp"
#include "hybridsim/plot_script.hpp"

namespace hybridsim::paper {

namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

Figure::Figure(std::string id_, std::string caption_, std::string model_, std::string solver_,
               std::vector<std::vector<double>> ics, std::vector<std::string> components)
    : id(std::move(id_)),
      caption(std::move(caption_)),
      model(std::move(model_)),
      solver(std::move(solver_)),
      initial_conditions(std::move(ics)),
      initial_condition_components(std::move(components)) {}

Report::Report(fs::path dir, std::ostream& log)
    : dir_(std::move(dir)), log_(log), start_(std::chrono::steady_clock::now()) {
  for (const fs::path& sub : {dir_ / "csv", dir_ / "figures"}) {
    std::error_code ec;
    fs::create_directories(sub, ec);
    if (ec) throw hybrid::InvalidArgument("paper --out: cannot create '" + sub.string() + "': " + ec.message());
  }
}

std::string Report::csv_path(const std::string& name) const { return (dir_ / "csv" / name).string(); }

double Report::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Report::progress(const std::string& what) {
  log_ << "[paper " << fmt(elapsed(), 3) << " s] " << what << std::endl;
}

void Report::add_arc(Figure& f, const hybrid::HybridArc& arc, const std::string& name) {
  const std::string path = csv_path(name);
  write_file_atomically(path, [&arc](std::ostream& os) { arc.write_csv(os); });
  f.csv.push_back(path);
}

void Report::draw(Figure& f, const std::string& kind, const std::string& components, const std::string& suffix,
                  const std::string& what, std::vector<std::string> files) {
  const std::string rel = "figures/" + f.id + "_" + suffix + ".png";
  std::vector<std::string> args{"--kind", kind};
  if (!components.empty()) {
    args.push_back("--components");
    args.push_back(components);
  }
  if (files.empty()) files = f.csv;
  args.insert(args.end(), files.begin(), files.end());
  const std::string png = (dir_ / rel).string();
  draw_figure(args, png);
  log_ << png << "\n";  // (what the script printed when it wrote the figure itself)
  md_ << "![" << f.id << ": " << what << "](" << rel << ")\n\n";
  f.pngs.push_back(rel);
}

void Report::open_figure(const Figure& f) {
  md_ << "### " << f.id << "\n\n"
      << f.caption << "\n\nModel `" << f.model << "`, " << f.solver << ". Initial conditions ("
      << join(f.initial_condition_components) << "):";
  for (std::size_t k = 0; k < f.initial_conditions.size(); ++k) {
    md_ << (k ? "; " : " ") << (k + 1) << ": " << fmt_vec(f.initial_conditions[k]);
  }
  md_ << ".\n\n";
}

json Report::figure_json(const Figure& f) const {
  json csv = json::array();
  for (const auto& c : f.csv) csv.push_back(fs::relative(c, dir_).string());
  return {{"caption", f.caption},
          {"model", f.model},
          {"solver", f.solver},
          {"initial_conditions", f.initial_conditions},
          {"components", f.initial_condition_components},
          {"csv", csv},
          {"png", f.pngs}};
}

}  // namespace hybridsim::paper
