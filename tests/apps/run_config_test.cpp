// hybridsim run --config FILE (docs/config.md): a TOML file and a JSON file
// that say the same as a command line give byte-identical output files;
// options on the command line override the file; every malformed file ends
// with exit status 2 and one line naming the file, the line and the key.
// Malformed files are also cases of bad_input_catalogue_test.cpp.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/run_command.hpp"
#include "hybridsim/run_config.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;
using hybrid::test_support::file_bytes;
using hybrid::test_support::hybridsim;
using hybrid::test_support::write_file;

void remove_files(const std::vector<std::string>& paths) {
  for (const auto& p : paths) std::remove(p.c_str());
}

// Every option of `run` that changes the solution, not at its default.
const std::vector<std::string> kBallCommandLine = {"run",
                                                   "bouncing_ball",
                                                   "--param",
                                                   "restitution=0.7",
                                                   "--param",
                                                   "gravity=9.5",
                                                   "--x0",
                                                   "height=2.25",
                                                   "--tspan",
                                                   "0.5,6",
                                                   "--jspan",
                                                   "0,12",
                                                   "--rtol",
                                                   "1e-9",
                                                   "--atol",
                                                   "1e-11",
                                                   "--max-step",
                                                   "0.05",
                                                   "--method",
                                                   "adams",
                                                   "--interior-samples",
                                                   "2",
                                                   "--priority",
                                                   "flow"};

const char* kBallToml = R"(# the same run as kBallCommandLine
model = "bouncing_ball"
x0 = { height = 2.25 }

[parameters]
restitution = 0.7
gravity = 9.5

[horizon]
t0 = 0.5
t = 6
j = 12

[solver]
name = "cvode"
rtol = 1e-9
atol = 1e-11
max_step = 0.05
method = "adams"
interior_samples = 2
priority = "flow"
)";

const char* kBallJson = R"({
  "model": "bouncing_ball",
  "x0": {"height": 2.25},
  "parameters": {"restitution": 0.7, "gravity": 9.5},
  "horizon": {"t0": 0.5, "t": 6, "j": 12},
  "solver": {"name": "cvode", "rtol": 1e-9, "atol": 1e-11, "max_step": 0.05, "method": "adams",
             "interior_samples": 2, "priority": "flow"}
}
)";

// The summary names its own solver; everything else must agree exactly.
void expect_same_files(const std::string& a, const std::string& b) {
  const std::string x = file_bytes(a), y = file_bytes(b);
  ASSERT_GT(x.size(), 100u) << a << " is suspiciously small";
  EXPECT_TRUE(x == y) << a << " and " << b << " differ";
}

TEST(RunConfig, TomlAndJsonGiveTheCommandLinesFilesByteForByte) {
  remove_files({"cfg_cli.csv", "cfg_cli.json", "cfg_toml.csv", "cfg_toml.json", "cfg_json.csv", "cfg_json.json"});
  write_file("cfg_ball.toml", kBallToml);
  write_file("cfg_ball.json", kBallJson);
  auto cli = kBallCommandLine;
  cli.insert(cli.end(), {"--out", "cfg_cli.csv", "--summary", "cfg_cli.json"});
  const CliRun a = hybridsim(cli);
  ASSERT_EQ(a.status, 0) << a.err;
  const CliRun b =
      hybridsim({"run", "--config", "cfg_ball.toml", "--out", "cfg_toml.csv", "--summary", "cfg_toml.json"});
  ASSERT_EQ(b.status, 0) << b.err;
  const CliRun c =
      hybridsim({"run", "--config", "cfg_ball.json", "--out", "cfg_json.csv", "--summary", "cfg_json.json"});
  ASSERT_EQ(c.status, 0) << c.err;
  expect_same_files("cfg_cli.csv", "cfg_toml.csv");
  expect_same_files("cfg_cli.csv", "cfg_json.csv");
  expect_same_files("cfg_cli.json", "cfg_toml.json");
  expect_same_files("cfg_cli.json", "cfg_json.json");
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.out, c.out);
  // And the run is not the default one: the file's values were used.
  const auto j = nlohmann::json::parse(file_bytes("cfg_toml.json"));
  EXPECT_EQ(j["parameters"]["restitution"], 0.7);
  EXPECT_EQ(j["j_end"], 12);
}

TEST(RunConfig, MoreauOptionsFromTheFile) {
  remove_files({"cfg_m_cli.csv", "cfg_m_file.csv"});
  write_file("cfg_moreau.toml", R"(model = "pid-coulomb"
x0 = [1.5, 0, 0]
horizon = { t = 2 }
[solver]
name = "moreau"
h = 2e-3
variant = "theta"
theta = 0.75
sample_every = 3
[output]
csv = "cfg_m_file.csv"
)");
  ASSERT_EQ(hybridsim({"run", "pid-coulomb", "--x0", "1.5,0,0", "--tspan", "0,2", "--solver", "moreau", "--dt", "2e-3",
                       "--moreau-variant", "theta", "--theta", "0.75", "--sample-every", "3", "--out", "cfg_m_cli.csv"})
                .status,
            0);
  const CliRun r = hybridsim({"run", "--config", "cfg_moreau.toml"});
  ASSERT_EQ(r.status, 0) << r.err;
  expect_same_files("cfg_m_cli.csv", "cfg_m_file.csv");
}

TEST(RunConfig, CommandLineOptionsOverrideTheFile) {
  remove_files({"cfg_ov.json", "cfg_ov_ref.json", "cfg_never_written.json"});
  write_file("cfg_override.toml", R"(model = "bouncing_ball"
x0 = [3, 0]
[parameters]
restitution = 0.5
gravity = 9.0
[horizon]
t = 10
j = 4
[output]
summary = "cfg_never_written.json"
)");
  // --param adds to the file's parameters (gravity stays 9, restitution
  // becomes 0.6), --jspan and --summary replace the file's values, the
  // untouched x0 and t come from the file.
  const CliRun r = hybridsim({"run", "--config", "cfg_override.toml", "--param", "restitution=0.6", "--jspan", "0,2",
                              "--summary", "cfg_ov.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::ifstream("cfg_never_written.json").good());
  const auto j = nlohmann::json::parse(file_bytes("cfg_ov.json"));
  EXPECT_EQ(j["parameters"]["restitution"], 0.6);
  EXPECT_EQ(j["parameters"]["gravity"], 9.0);
  EXPECT_EQ(j["jumps"], 2);
  ASSERT_EQ(hybridsim({"run", "bouncing_ball", "--x0", "3,0", "--param", "restitution=0.6", "--param", "gravity=9",
                       "--jspan", "0,2", "--summary", "cfg_ov_ref.json"})
                .status,
            0);
  EXPECT_EQ(file_bytes("cfg_ov.json"), file_bytes("cfg_ov_ref.json"));
  // The model on the command line replaces the file's.
  const CliRun other =
      hybridsim({"run", "--config", "cfg_override.toml", "constant_flow", "--x0", "0", "--param", "restitution=0.6"});
  EXPECT_EQ(other.status, 2) << "constant_flow has no restitution: " << other.out;
  EXPECT_NE(other.err.find("constant-flow"), std::string::npos) << other.err;  // the alias's catalogue name
}

TEST(RunConfig, RepeatedX0OnTheCommandLineReplacesTheFilesList) {
  write_file("cfg_list.toml", R"(model = "bouncing_ball"
x0 = [[1, 0], [2, 0], [3, 0]]
horizon = { j = 2 }
)");
  const CliRun file = hybridsim({"run", "--config", "cfg_list.toml", "--no-progress"});
  ASSERT_EQ(file.status, 0) << file.err;
  EXPECT_NE(file.out.find("solutions    3"), std::string::npos) << file.out;
  const CliRun cli = hybridsim({"run", "--config", "cfg_list.toml", "--x0", "1,0", "--x0", "2,0", "--no-progress"});
  ASSERT_EQ(cli.status, 0) << cli.err;
  EXPECT_NE(cli.out.find("solutions    2"), std::string::npos) << cli.out;
}

TEST(RunConfig, OutputFolderIsCreatedAndHoldsTheFiles) {
  std::remove("cfg_outdir/solution.csv");
  std::remove("cfg_outdir/summary.json");
  write_file("cfg_outdir.json", R"({"model": "bouncing_ball", "horizon": {"j": 1}, "output": {"dir": "cfg_outdir"}})");
  const CliRun r = hybridsim({"run", "--config", "cfg_outdir.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::ifstream("cfg_outdir/solution.csv").good());
  EXPECT_TRUE(std::ifstream("cfg_outdir/summary.json").good());
}

// ----- malformed files: exit status 2, one line, the file, the line, the key -----

struct Malformed {
  const char* name;
  const char* file;
  std::string text;
  std::string mentions;  // besides the file name and line
};

std::ostream& operator<<(std::ostream& os, const Malformed& m) { return os << m.file; }

class MalformedConfig : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedConfig, ExitStatus2AndOneLineWithFileLineAndKey) {
  const Malformed& m = GetParam();
  write_file(m.file, m.text);
  const CliRun r = hybridsim({"run", "--config", m.file});
  RecordProperty("message", r.err);
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_EQ(r.err.rfind("hybridsim: error: " + std::string(m.file) + ":", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(m.mentions), std::string::npos) << "expected: " << m.mentions << "\ngot: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedConfig,
    ::testing::Values(
        Malformed{"TomlSyntax", "cfg_bad_syntax.toml", "model = \"bouncing_ball\"\n[solver]\nrtol = = 1\n",
                  "cfg_bad_syntax.toml:3:8: TOML syntax error"},
        Malformed{"JsonSyntax", "cfg_bad_syntax.json",
                  "{\n  \"model\": \"bouncing_ball\",\n  \"solver\": {\"rtol\": 1,}\n}\n",
                  "cfg_bad_syntax.json:3:24: JSON syntax error"},
        Malformed{"JsonSyntaxMissingComma", "cfg_bad_comma.json",
                  "{\n  \"model\": \"bouncing_ball\"\n  \"x0\": [1, 0]\n}\n", "cfg_bad_comma.json:3:"},
        Malformed{"TomlUnknownKey", "cfg_bad_key.toml", "model = \"bouncing_ball\"\n\n[solver]\nrtoll = 1e-6\n",
                  "cfg_bad_key.toml:4:1: unknown key 'solver.rtoll' (did you mean 'solver.rtol'?"},
        Malformed{"JsonUnknownKey", "cfg_bad_key.json",
                  "{\n  \"model\": \"bouncing_ball\",\n  \"horizon\": {\n    \"T\": 3\n  }\n}\n",
                  "cfg_bad_key.json:4:5: unknown key 'horizon.T'"},
        Malformed{"TopLevelKeyInTheWrongTable", "cfg_bad_place.toml", "model = \"bouncing_ball\"\nrtol = 1e-6\n",
                  "cfg_bad_place.toml:2:1: unknown key 'rtol' (it belongs in [solver]"},
        Malformed{"TomlWrongType", "cfg_bad_type.toml", "model = \"bouncing_ball\"\n\n[horizon]\nt = \"ten\"\n",
                  "cfg_bad_type.toml:4:1: horizon.t must be a number, got string"},
        Malformed{"JsonWrongType", "cfg_bad_type.json",
                  "{\n  \"model\": \"bouncing_ball\",\n  \"explore\": {\"enabled\": 1}\n}\n",
                  "cfg_bad_type.json:3:15: explore.enabled must be true or false, got integer"},
        Malformed{"IntegerExpected", "cfg_bad_int.toml", "model = \"bouncing_ball\"\nhorizon.j = 2.5\n",
                  "cfg_bad_int.toml:2:9: horizon.j must be an integer, got float"},
        Malformed{"TomlBadValue", "cfg_bad_value.toml", "model = \"bouncing_ball\"\n[solver]\nrtol = 0\n",
                  "cfg_bad_value.toml:3:1: solver.rtol: rtol = 0 is invalid: must be a finite number > 0"},
        Malformed{"JsonBadValue", "cfg_bad_value.json", "{\"model\": \"pid-coulomb\",\n \"solver\": {\"theta\": 2}}",
                  "cfg_bad_value.json:2:13: solver.theta: theta = 2 is invalid: must be in [0.5, 1]"},
        Malformed{"BadChoice", "cfg_bad_choice.toml", "model = \"bouncing_ball\"\nsolver = { name = \"euler\" }\n",
                  "cfg_bad_choice.toml:2:12: solver.name: 'euler' is not one of cvode, odeint, moreau"},
        Malformed{"ReversedHorizon", "cfg_bad_span.toml", "model = \"bouncing_ball\"\n[horizon]\nt0 = 5\nt = 1\n",
                  "cfg_bad_span.toml:4:1: horizon.t: tspan [5, 1] is reversed"},
        Malformed{"BadParameter", "cfg_bad_param.toml", "model = \"bouncing_ball\"\n[parameters]\nrestitution = 1.5\n",
                  "cfg_bad_param.toml:3:1: parameters.restitution: restitution = 1.500000 is invalid"},
        Malformed{"UnknownParameter", "cfg_bad_param2.json",
                  "{\"model\": \"bouncing_ball\", \"parameters\": {\"mass\": 1}}",
                  "cfg_bad_param2.json:1:43: parameters.mass: model bouncing-ball has no parameter 'mass'"},
        Malformed{"X0WrongLength", "cfg_bad_x0.toml", "model = \"bouncing_ball\"\nx0 = [[1, 0], [1, 0, 3]]\n",
                  "cfg_bad_x0.toml:2:15: x0[1]: the model has 2 components, got 3 values"},
        Malformed{"X0NaN", "cfg_bad_x0nan.toml", "model = \"bouncing_ball\"\nx0 = [1, nan]\n",
                  "cfg_bad_x0nan.toml:2:10: x0[1]: component velocity: NaN is not allowed"},
        Malformed{"X0UnknownComponent", "cfg_bad_x0name.toml",
                  "model = \"bouncing_ball\"\n[[x0]]\nheight = 1\n[[x0]]\nspeed = 2\n",
                  "cfg_bad_x0name.toml:5:1: x0[1]: unknown component 'speed'"},
        Malformed{"X0OutsideXi", "cfg_bad_xi.toml", "model = \"hdelta-coulomb\"\nx0 = [2, 0, 0, 0.5, 0]\n",
                  "cfg_bad_xi.toml:2:1: x0: initial state"},
        Malformed{"MissingModel", "cfg_bad_nomodel.toml", "[solver]\nrtol = 1e-6\n",
                  "cfg_bad_nomodel.toml:1:1: missing key 'model'"},
        Malformed{"UnknownModel", "cfg_bad_model.json", "{\n  \"model\": \"no_such_model\"\n}\n",
                  "cfg_bad_model.json:2:3: model: unknown model 'no_such_model'"},
        Malformed{"DuplicateJsonKey", "cfg_bad_dup.json",
                  "{\"model\": \"bouncing_ball\",\n \"model\": \"bouncing_ball\"}",
                  "cfg_bad_dup.json:2:2: duplicate key 'model'"},
        Malformed{"NotATable", "cfg_bad_root.json", "[1, 2]", "cfg_bad_root.json:1:1: the file must hold a table"},
        Malformed{"OutputUnwritable", "cfg_bad_out.toml",
                  "model = \"bouncing_ball\"\n[output]\ncsv = \"/nonexistent/x.csv\"\n",
                  "cfg_bad_out.toml:3:1: output.csv: cannot write '/nonexistent/x.csv'"},
        Malformed{"ControlCharacterInKeyStaysOneLine", "cfg_bad_ctrl.json",
                  "{\"model\": \"bouncing_ball\", \"a\\nb\": 1}", "unknown key 'a\\nb'"}),
    [](const ::testing::TestParamInfo<Malformed>& info) { return std::string(info.param.name); });

TEST(RunConfigFile, ExtensionMissingFileAndDirectory) {
  write_file("cfg_run.yaml", "model: bouncing_ball\n");
  CliRun r = hybridsim({"run", "--config", "cfg_run.yaml"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'cfg_run.yaml' must end in .toml or .json"), std::string::npos) << r.err;
  r = hybridsim({"run", "--config", "cfg_no_such_file.toml"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot open 'cfg_no_such_file.toml'"), std::string::npos) << r.err;
  r = hybridsim({"run"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("run needs a model"), std::string::npos) << r.err;
}

// The parser from C++ (what the fuzzer calls): same messages, no files.
TEST(RunConfigParse, TextToArgumentsInTheCommandLinesForm) {
  const auto a = hybridsim::parse_run_config(kBallToml, hybridsim::ConfigFormat::toml, "ball.toml");
  EXPECT_EQ(a.model, "bouncing_ball");
  EXPECT_EQ(a.tspan, "0.5,6");
  EXPECT_EQ(a.jspan, "0,12");
  ASSERT_EQ(a.x0.size(), 1u);
  EXPECT_EQ(a.x0[0], "height=2.25");
  EXPECT_EQ(a.simulation.method, hybrid::FlowMethod::adams);
  EXPECT_DOUBLE_EQ(a.simulation.rtol, 1e-9);
  // A value that is not exact in decimal survives the trip through text.
  const auto b = hybridsim::parse_run_config(R"({"model": "bouncing_ball", "x0": [0.1, 0.30000000000000004]})",
                                             hybridsim::ConfigFormat::json, "x.json");
  EXPECT_EQ(b.x0[0], "0.10000000000000001,0.30000000000000004");
}

}  // namespace
