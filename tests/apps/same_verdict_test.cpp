// The same value is accepted or refused identically by the command line,
// a TOML run file and a JSON run file (issue 17, item 2). Table-driven: each
// row is one option and one value, fed through all three; the expected
// verdict comes from the option's documented range (run_option_schema.hpp's
// `type`, the library's validate()). Before: --theta 0.2 with cvode ran
// (the Moreau options were not checked) while the file refused
// solver.theta = 0.2; --seed 2^63 ran while the file refused it; the
// parameters of a file were checked one by one in the file's order (TOML:
// in alphabetical order), so one set of gains was refused in JSON and
// accepted in TOML.
//
// A value is written as a literal that means the same number in all three
// (decimal or exponent form, no hexadecimal, no inf: JSON has no inf). One
// difference stays, TOML's own rule: an integer literal beyond 64 bits is a
// TOML syntax error, so 2^64 as a *number* (for a double option) is refused
// in TOML and accepted elsewhere; a row of this table never uses one.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::hybridsim;
using hybrid::test_support::write_file;

struct Row {
  const char* name;
  std::string model;
  std::string flag;      // "--rtol"
  std::string table;     // "solver"; "" = the top level
  std::string key;       // "rtol"
  std::string literal;   // the value in all three: "1e-6", "true", "\"prox\""
  bool accepted;         // from the documented range
  std::string cli = {};  // the command line's words for the value, when not `flag literal`
  bool moreau = false;   // --solver moreau / [solver] name = "moreau"
};

std::ostream& operator<<(std::ostream& os, const Row& r) { return os << r.name; }

// Short runs: TSPAN [0, 0.01].
CliRun on_command_line(const Row& r) {
  std::vector<std::string> w{"run", r.model, "--tspan", "0,0.01"};
  if (r.moreau) w.insert(w.end(), {"--solver", "moreau"});
  if (r.cli.empty()) {
    w.insert(w.end(), {r.flag, r.literal});
  } else {
    w.push_back(r.cli);
  }
  return hybridsim(w);
}

// The file's tables and their (key, literal) entries; "" is the top level.
std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> tables_of(const Row& r) {
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> t{
      {"", {{"model", "\"" + r.model + "\""}}}, {"horizon", {{"t", "0.01"}}}};
  if (r.moreau) t.push_back({"solver", {{"name", "\"moreau\""}}});
  auto it = std::find_if(t.begin(), t.end(), [&](const auto& e) { return e.first == r.table; });
  if (it == t.end()) it = t.insert(t.end(), {r.table, {}});
  it->second.emplace_back(r.key, r.literal);
  return t;
}

// The literal is written as it is (a parsed and re-dumped number could
// differ, and 1e400 does not parse).
CliRun in_toml(const Row& r) {
  std::string text;
  for (const auto& [table, entries] : tables_of(r)) {
    if (!table.empty()) text += "[" + table + "]\n";
    for (const auto& [key, literal] : entries) text += key + " = " + literal + "\n";
  }
  const std::string file = std::string("verdict_") + r.name + ".toml";
  write_file(file, text);
  return hybridsim({"run", "--config", file});
}

CliRun in_json(const Row& r) {
  std::string text = "{";
  bool first = true;
  auto member = [&](const std::string& key, const std::string& value) {
    text += (first ? "\"" : ", \"") + key + "\": " + value;
    first = false;
  };
  for (const auto& [table, entries] : tables_of(r)) {
    if (table.empty()) {
      for (const auto& [key, literal] : entries) member(key, literal);
      continue;
    }
    std::string inner;
    for (const auto& [key, literal] : entries) inner += (inner.empty() ? "\"" : ", \"") + key + "\": " + literal;
    member(table, "{" + inner + "}");
  }
  text += "}";
  const std::string file = std::string("verdict_") + r.name + ".json";
  write_file(file, text);
  return hybridsim({"run", "--config", file});
}

std::vector<Row> rows() {
  const std::string bb = "bouncing_ball", pid = "pid-coulomb";
  return {
      // [solver], the flow integrators: "number in (0, 1)", "number > 0", ...
      {"RtolInside", bb, "--rtol", "solver", "rtol", "1e-6", true},
      {"RtolZero", bb, "--rtol", "solver", "rtol", "0", false},
      {"RtolOne", bb, "--rtol", "solver", "rtol", "1", false},
      {"AtolNegative", bb, "--atol", "solver", "atol", "-1e-9", false},
      {"MaxStepLargestDouble", bb, "--max-step", "solver", "max_step", "1.7976931348623157e308", true},
      {"MaxStepBeyondTheLargestDouble", bb, "--max-step", "solver", "max_step", "1e400", false},
      {"InteriorSamplesZero", bb, "--interior-samples", "solver", "interior_samples", "0", true},
      {"InteriorSamplesNegative", bb, "--interior-samples", "solver", "interior_samples", "-1", false},
      {"InteriorSamplesBeyondInt", bb, "--interior-samples", "solver", "interior_samples", "2147483648", false},
      {"InteriorSamplesNotAnInteger", bb, "--interior-samples", "solver", "interior_samples", "1.5", false},
      {"SetToleranceZero", bb, "--set-tolerance", "solver", "set_tolerance", "0", true},
      {"SetToleranceSubnormal", bb, "--set-tolerance", "solver", "set_tolerance", "4.9e-324", true},
      {"SetToleranceNegative", bb, "--set-tolerance", "solver", "set_tolerance", "-1", false},
      {"JumpProbabilityAboveOne", bb, "--jump-probability", "solver", "jump_probability", "1.5", false},
      {"SeedLargest", bb, "--seed", "solver", "seed", "9223372036854775807", true},
      {"SeedNegative", bb, "--seed", "solver", "seed", "-1", false},
      {"SeedBeyondInt64", bb, "--seed", "solver", "seed", "9223372036854775808", false},
      {"ZenoJumpsZero", bb, "--zeno-jumps", "solver", "zeno_jumps", "0", false},
      {"ZenoFlowTimeNegative", bb, "--zeno-flow-time", "solver", "zeno_flow_time", "-0.5", false},
      {"OutputStepTooFine", bb, "--output-step", "solver", "output_step", "1e-12", false},  // > 1e7 samples
      {"MethodAdams", bb, "--method", "solver", "method", "\"adams\"", true, "--method=adams"},
      {"MethodUnknown", bb, "--method", "solver", "method", "\"rk4\"", false, "--method=rk4"},
      // Moreau's options, also with cvode (checked whether or not the back end uses them).
      {"ThetaBelowHalfWithCvode", bb, "--theta", "solver", "theta", "0.2", false},
      {"DtNegativeWithCvode", bb, "--dt", "solver", "h", "-0.001", false},
      {"SampleEveryZeroWithCvode", bb, "--sample-every", "solver", "sample_every", "0", false},
      {"DtNotDividingTheSpan", pid, "--dt", "solver", "h", "0.003", true, {}, true},
      // 0.01 / 1e-300 = 1e298 steps: more than a long counts.
      {"DtStepCountOverflows", pid, "--dt", "solver", "h", "1e-300", false, {}, true},
      // [explore]
      {"ExploreTrue", "branching_reset", "--explore", "explore", "enabled", "true", true, "--explore=true"},
      {"ExploreFalse", bb, "--explore", "explore", "enabled", "false", true, "--explore=false"},
      {"MaxSolutionsZero", bb, "--max-solutions", "explore", "max_solutions", "0", false},
      // the top level and [output]
      {"ThreadsNegative", bb, "--threads", "", "threads", "-1", false},
      {"ThreadsZero", bb, "--threads", "", "threads", "0", true},
      {"SettleThresholdZero", bb, "--settle-threshold", "output", "settle_threshold", "0", false},
      {"SettleThresholdSmall", bb, "--settle-threshold", "output", "settle_threshold", "1e-9", true},
      {"SummaryEmptyPath", bb, "--summary", "output", "summary", "\"\"", false, "--summary="},
      {"CsvEmptyPath", bb, "--out", "output", "csv", "\"\"", false, "--out="},
      {"DirEmptyPath", bb, "--out-dir", "output", "dir", "\"\"", false, "--out-dir="},
  };
}

class SameVerdict : public ::testing::TestWithParam<Row> {};

TEST_P(SameVerdict, CommandLineTomlAndJsonAgree) {
  const Row& r = GetParam();
  const CliRun cli = on_command_line(r), toml = in_toml(r), json = in_json(r);
  EXPECT_EQ(cli.status == 0, toml.status == 0) << "CLI: " << cli.err << "TOML: " << toml.err;
  EXPECT_EQ(cli.status == 0, json.status == 0) << "CLI: " << cli.err << "JSON: " << json.err;
  EXPECT_EQ(cli.status == 0, r.accepted) << cli.err;
  for (const CliRun* run : {&cli, &toml, &json}) {
    EXPECT_TRUE(run->status == 0 || run->status == 2) << run->err;
    if (run->status == 2) {
      EXPECT_EQ(run->err.rfind("hybridsim: error: ", 0), 0u) << run->err;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, SameVerdict, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return std::string(info.param.name); });

// The model's validation sees all parameters at once: kp = 0.5 alone fails
// kp kd > ki with the default ki = 4 and kd = 6.4 (3.2 < 4), with ki = 1 it
// holds (3.2 > 1). Every order, every form: accepted, with the same values.
TEST(SameVerdictParameters, AllParametersBeforeTheValidationInEveryOrder) {
  const std::vector<std::vector<std::pair<std::string, std::string>>> orders = {{{"kp", "0.5"}, {"ki", "1"}},
                                                                                {{"ki", "1"}, {"kp", "0.5"}}};
  int k = 0;
  for (const auto& order : orders) {
    std::vector<std::string> w{"run", "pid-coulomb", "--solver", "moreau", "--tspan", "0,0.01"};
    std::string toml = "model = \"pid-coulomb\"\n[horizon]\nt = 0.01\n[solver]\nname = \"moreau\"\n[parameters]\n";
    std::string json =
        "{\"model\": \"pid-coulomb\", \"horizon\": {\"t\": 0.01}, \"solver\": {\"name\": \"moreau\"}, "
        "\"parameters\": {";
    for (std::size_t i = 0; i < order.size(); ++i) {
      w.insert(w.end(), {"--param", order[i].first + "=" + order[i].second});
      toml += order[i].first + " = " + order[i].second + "\n";
      json += (i ? ", \"" : "\"") + order[i].first + "\": " + order[i].second;
    }
    json += "}}";
    const std::string stem = "verdict_params_" + std::to_string(k++);
    write_file(stem + ".toml", toml);
    write_file(stem + ".json", json);
    for (const auto& args : {w, std::vector<std::string>{"run", "--config", stem + ".toml"},
                             std::vector<std::string>{"run", "--config", stem + ".json"}}) {
      std::vector<std::string> with_summary = args;
      with_summary.insert(with_summary.end(), {"--summary", stem + ".summary.json"});
      const CliRun r = hybridsim(with_summary);
      ASSERT_EQ(r.status, 0) << args.back() << ": " << r.err;
      std::ifstream f(stem + ".summary.json");
      const auto s = nlohmann::json::parse(f);
      EXPECT_EQ(s["parameters"]["kp"], 0.5);
      EXPECT_EQ(s["parameters"]["ki"], 1.0);
    }
  }
  // kd = 0.5 fails kp kd > ki (1.5 < 4) whatever else is given with it.
  const CliRun bad = hybridsim({"run", "pid-coulomb", "--solver", "moreau", "--param", "kd=0.5", "--param", "kp=3"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("kp kd > ki fails"), std::string::npos) << bad.err;
}

// A name given twice is refused everywhere: a file's duplicate key by its
// parser, the command line's by --param.
TEST(SameVerdictParameters, ANameGivenTwiceIsRefusedEverywhere) {
  const CliRun cli = hybridsim({"run", "bouncing_ball", "--param", "gravity=9", "--param", "gravity=8"});
  EXPECT_EQ(cli.status, 2);
  EXPECT_NE(cli.err.find("--param: gravity is given twice (gravity=9, then gravity=8)"), std::string::npos) << cli.err;
  write_file("verdict_dup.toml", "model = \"bouncing_ball\"\n[parameters]\ngravity = 9\ngravity = 8\n");
  write_file("verdict_dup.json", "{\"model\": \"bouncing_ball\", \"parameters\": {\"gravity\": 9, \"gravity\": 8}}");
  EXPECT_EQ(hybridsim({"run", "--config", "verdict_dup.toml"}).status, 2);
  EXPECT_EQ(hybridsim({"run", "--config", "verdict_dup.json"}).status, 2);
  // A file's parameter and the command line's of the same name: an
  // override (docs/config.md), not a duplicate.
  write_file("verdict_override.toml", "model = \"bouncing_ball\"\n[horizon]\nt = 0.01\n[parameters]\ngravity = 9\n");
  EXPECT_EQ(hybridsim({"run", "--config", "verdict_override.toml", "--param", "gravity=8"}).status, 0);
}

}  // namespace
