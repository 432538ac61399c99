#pragma once
// `hybridsim paper --out DIR [--quick]`: the paper's figures (CSV + PNG via
// the plot script), DIR/numbers.json and DIR/report.md.
#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace hybridsim {

struct PaperArguments {
  std::string out;
  bool quick = false;
};

CLI::App* add_paper_command(CLI::App& app, PaperArguments& a);
int run_paper(const PaperArguments& a, std::ostream& out);

}  // namespace hybridsim
