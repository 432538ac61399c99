#include "hybridsim/plot_command.hpp"

#include <filesystem>

#include "hybrid/errors.hpp"
#include "hybridsim/arc_command.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/plot_script.hpp"
#include "hybridsim/strict_options.hpp"

namespace hybridsim {

CLI::App* add_plot_command(CLI::App& app, PlotArguments& a) {
  auto* c = app.add_subcommand("plot", "HyEQ-style plots of solution CSV files (matplotlib)");
  c->add_option("files", a.files, "solution CSV files")->required()->each([](const std::string& file) {
    option_path(file, "plot: files");
  });
  c->add_option("--kind", a.kind, "t, j, 3d, phase or logdist")
      ->check(CLI::IsMember({"t", "j", "3d", "phase", "logdist"}));
  add_path_option(*c, "--out", a.out, "figure file (.png or .svg)")->required();
  add_value_option(*c, "--components", a.components, "components, comma separated (phase: two)")
      ->check(CLI::Validator(
          [](std::string& text) { return text.empty() ? std::string("an empty list of components") : std::string(); },
          ""));
  add_value_option(*c, "--title", a.title, "figure title");
  add_input_limit_options(*c, a.limits);
  return c;
}

int run_plot(const PlotArguments& a, std::ostream& out) {
  if (a.out.empty()) throw hybrid::InvalidArgument("plot: --out: an empty file name");
  // The CSVs are checked as `arc` reads them (the same messages), before
  // the script starts; the figure must not replace one of them.
  for (const auto& f : a.files) {
    if (!std::filesystem::exists(f)) throw hybrid::InvalidArgument("plot: no such file '" + f + "'");
    read_solution_csv(f, a.limits);
  }
  refuse_overwriting_inputs({{"--out", a.out}}, a.files);
  std::vector<std::string> args{"--kind", a.kind};
  if (!a.components.empty()) args.insert(args.end(), {"--components", a.components});
  if (!a.title.empty()) args.insert(args.end(), {"--title", a.title});
  args.insert(args.end(), a.files.begin(), a.files.end());
  draw_figure(args, a.out);
  out << a.out << "\n";  // (what the script printed when it wrote the figure itself)
  return 0;
}

}  // namespace hybridsim
