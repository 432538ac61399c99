// Strict input (issue 17, item 2), classes of bad values over every option
// of every command: the options are enumerated from the program's own
// CLI11 tree (command_table()), so an option added later is covered, or the
// test says it has no class. Each bad value must end with exit status 2,
// one line "hybridsim: error: ...", nothing on stdout: never an exception
// through main (exit 134: `--progress=abc` reached std::stoll) and never a
// silent wrong value (`--seed 18446744073709551616` wrapped around).
//
// The classes (what is bad comes from the option's type): text where a
// number is due, the empty value, a finite text beyond the largest double
// (1e400), an integer beyond 64 bits (2^64), a non-integer for an integer,
// NaN, a value for a flag other than true/false, a flag given twice, an
// empty path.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/command_table.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::hybridsim;
using hybrid::test_support::write_file;

// One option of one (sub)command, as CLI11 holds it.
struct OptionUnderTest {
  std::vector<std::string> command;  // {"run"}, {"arc", "resample"}
  std::string name;                  // "--rtol", or a positional's name ("model")
  bool positional = false;
  bool flag = false;
  std::string type;  // CLI11's type name: FLOAT, INT, UINT, TEXT, TEXT:{a,b}
  int expected = 1;  // values per occurrence (2: "A,B")
};

void collect(const CLI::App& app, std::vector<std::string> path, std::vector<OptionUnderTest>& out) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_name() == "--help" || o->get_name() == "--plugin") continue;  // (--plugin: plugin_test.cpp)
    out.push_back({path, o->get_name(), o->get_positional(), o->get_items_expected_max() == 0, o->get_type_name(),
                   o->get_expected_min()});
  }
  for (const CLI::App* sub : app.get_subcommands({})) {
    std::vector<std::string> p = path;
    p.push_back(sub->get_name());
    collect(*sub, p, out);
  }
}

std::vector<OptionUnderTest> every_option() {
  static const std::vector<std::string> no_args;
  std::ostringstream sink;
  const hybridsim::CommandContext context{no_args, sink, sink};
  CLI::App app{"hybridsim"};
  std::vector<hybridsim::Command> commands;
  for (const auto& spec : hybridsim::command_table()) commands.push_back(spec.add(app, context));
  std::vector<OptionUnderTest> out;
  collect(app, {}, out);
  return out;
}

// Valid words for each command's required arguments, by option name, so
// that the option under test is the only problem (it replaces its own).
using BaseArgs = std::vector<std::pair<std::string, std::vector<std::string>>>;
BaseArgs base_args(const std::vector<std::string>& command) {
  const std::string c = command.empty() ? "" : command[0] + (command.size() > 1 ? " " + command[1] : "");
  static const std::map<std::string, BaseArgs> table = {
      {"describe", {{"model", {"bouncing_ball"}}}},
      {"run", {{"model", {"bouncing_ball"}}, {"--tspan", {"--tspan", "0,0.01"}}}},
      {"check",
       {{"model", {"hdelta-coulomb"}}, {"--lyapunov", {"--lyapunov", "Vbar27"}}, {"--samples", {"--samples", "10"}}}},
      {"compare",
       {{"--inclusion", {"--inclusion", "pid-coulomb"}},
        {"--automaton", {"--automaton", "hdelta-coulomb"}},
        {"--x0", {"--x0", "2,0,0"}},
        {"--tspan", {"--tspan", "0,0.01"}}}},
      {"plot", {{"files", {"strict_ok.csv"}}, {"--out", {"--out", "strict_plot.png"}}}},
      {"paper", {{"--out", {"--out", "strict_paper"}}}},
      {"arc resample", {{"file", {"strict_ok.csv"}}, {"--dt", {"--dt", "0.5"}}}},
      {"arc restrict", {{"file", {"strict_ok.csv"}}}},
      {"arc select", {{"file", {"strict_ok.csv"}}, {"--components", {"--components", "x"}}}},
      {"arc stats", {{"file", {"strict_ok.csv"}}}},
      {"arc closeness", {{"file", {"strict_ok.csv"}}, {"other", {"strict_ok.csv"}}}},
  };
  const auto it = table.find(c);
  return it == table.end() ? BaseArgs{} : it->second;
}

// The words: the command, its valid arguments but the one under test, then
// `bad` (the option's words with the bad value).
std::vector<std::string> words(const OptionUnderTest& o, const std::vector<std::string>& bad) {
  std::vector<std::string> w = o.command;
  for (const auto& [name, args] : base_args(o.command)) {
    if (name != o.name) w.insert(w.end(), args.begin(), args.end());
  }
  w.insert(w.end(), bad.begin(), bad.end());
  return w;
}

// Paths: an empty name is refused (it would be the current folder, or no file).
const std::set<std::string> kPathOptions = {"--config", "--out-dir", "--out", "--summary", "file", "other", "files"};
// Texts whose empty value is a legitimate value.
const std::set<std::string> kEmptyTextAllowed = {"--title"};

struct BadValue {
  std::string label;              // the class
  std::vector<std::string> args;  // the option's words
};

std::vector<BadValue> bad_values(const OptionUnderTest& o) {
  auto value = [&](const std::string& v) -> std::vector<std::string> {
    if (o.positional) return {v};
    return {o.name, v};
  };
  if (o.flag) {
    return {{"flag value", {o.name + "=abc"}},
            {"flag value", {o.name + "=1"}},
            {"flag value", {o.name + "=99999999999999999999"}},
            {"twice", {o.name, o.name}}};
  }
  if (o.expected == 2) {  // "A,B", both numbers
    return {{"text", value("abc,1")},        {"empty", value("1,")},  {"overflow", value("1e400,1")},
            {"overflow", value("0,-1e400")}, {"NaN", value("nan,1")}, {"text", value("1")}};
  }
  if (o.type == "FLOAT") {
    return {{"text", value("abc")},        {"empty", value("")},   {"overflow", value("1e400")},
            {"overflow", value("-1e400")}, {"text", value("1,2")}, {"NaN", value("nan")}};
  }
  if (o.type == "INT" || o.type == "UINT") {
    return {{"text", value("abc")},
            {"empty", value("")},
            {"overflow", value("1e400")},
            {"overflow", value("18446744073709551616")},
            {"overflow", value("-18446744073709551616")},
            {"not an integer", value("1.5")},
            {"not an integer", value("inf")}};
  }
  if (o.type.rfind("TEXT:{", 0) == 0) return {{"text", value("abc")}, {"empty", value("")}};
  if (kPathOptions.count(o.name)) return {{"empty path", value("")}};
  if (kEmptyTextAllowed.count(o.name)) return {};
  return {{"empty", value("")}};
}

class StrictInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { write_file("strict_ok.csv", "t,j,x\n0,0,1\n1,0,2\n1,1,0\n2,1,1\n"); }
};

TEST_F(StrictInput, EveryOptionOfEveryCommandRefusesEveryBadClassWithOneLine) {
  const auto options = every_option();
  // Every command has options (list has only --help): the enumeration works.
  ASSERT_GT(options.size(), 60u);
  std::map<std::string, int> tried, handled;
  for (const auto& o : options) {
    const auto values = bad_values(o);
    if (values.empty()) continue;
    for (const auto& bad : values) {
      const auto w = words(o, bad.args);
      std::string shown = "hybridsim";
      for (const auto& x : w) shown += " '" + x + "'";
      const CliRun r = hybridsim(w);
      ++tried[bad.label];
      const bool ok = r.status == 2 && std::count(r.err.begin(), r.err.end(), '\n') == 1 &&
                      r.err.rfind("hybridsim: error: ", 0) == 0 && r.out.empty();
      if (ok) ++handled[bad.label];
      EXPECT_TRUE(ok) << shown << " [" << bad.label << "]\nstatus " << r.status << "\nstderr: " << r.err
                      << "\nstdout: " << r.out.substr(0, 200);
    }
  }
  std::string counts;
  for (const auto& [label, n] : tried)
    counts += label + " " + std::to_string(handled[label]) + "/" + std::to_string(n) + "; ";
  RecordProperty("handled_of_tried", counts);
  std::cout << "handled/tried per class: " << counts << "\n";
}

// The old escape: the value of --progress went through std::stoll.
TEST_F(StrictInput, ProgressFlagsTakeNoValue) {
  for (const char* bad : {"--progress=abc", "--no-progress=abc", "--no-progress=99999999999999999999",
                          "--progress=99999999999999999999"}) {
    const CliRun r = hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", bad});
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("progress"), std::string::npos) << r.err;
  }
  const CliRun both = hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", "--progress", "--no-progress"});
  EXPECT_EQ(both.status, 2) << "--progress with --no-progress has no meaning: " << both.err;
}

// What the values are once accepted: the parser does not round a seed or
// widen an integer's range.
TEST_F(StrictInput, TheLargestValuesThatFitAreAccepted) {
  EXPECT_EQ(hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", "--seed", "9223372036854775807"}).status, 0);
  const CliRun over = hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", "--seed", "9223372036854775808"});
  EXPECT_EQ(over.status, 2);
  EXPECT_NE(over.err.find("must be an integer from 0 to 9223372036854775807"), std::string::npos) << over.err;
  EXPECT_EQ(hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", "--zeno-jumps", "9223372036854775807"}).status, 0);
  // The largest double and a subnormal are numbers (TOML and JSON read them too).
  EXPECT_EQ(hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", "--max-step", "1.7976931348623157e308"}).status, 0);
  EXPECT_EQ(hybridsim({"run", "bouncing_ball", "--tspan", "0,0.01", "--set-tolerance", "4.9e-324"}).status, 0);
  EXPECT_EQ(hybridsim({"run", "bouncing_ball", "--explore=false", "--tspan", "0,0.01"}).status, 0);
}

}  // namespace
