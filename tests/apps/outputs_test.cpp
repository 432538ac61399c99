// Issue 17, items 1 and 5: every output is published whole (atomic_output),
// and hybridsim reads what hybridsim writes. The expected values come from
// the models' definitions (empty_sets: x0 is in neither C nor D, so the
// solution is the single point x0) and from the files just written.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybrid/hybrid_arc.hpp"
#include "hybridsim/atomic_output.hpp"
#include "hybridsim_in_process.hpp"

namespace {

namespace fs = std::filesystem;
using hybrid::test_support::CliRun;
using hybrid::test_support::file_bytes;
using hybrid::test_support::hybridsim;

// A fresh folder per test (CTest runs the tests as parallel processes).
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path("outputs_test") / (name + "." + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> names_in(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool one_error_line(const CliRun& r) {
  return r.err.rfind("hybridsim: error: ", 0) == 0 && std::count(r.err.begin(), r.err.end(), '\n') == 1;
}

TEST(AtomicOutput, PublishedFileHasTheBytesWrittenAndNoTemporaryRemains) {
  const fs::path d = fresh_dir("publish");
  const std::string target = (d / "x.txt").string();
  hybridsim::write_file_atomically(target, [](std::ostream& os) { os << "one\n"; });
  hybridsim::write_file_atomically(target, [](std::ostream& os) { os << "two\n"; });
  EXPECT_EQ(file_bytes(target), "two\n");
  EXPECT_EQ(names_in(d), std::vector<std::string>{"x.txt"});
}

TEST(AtomicOutput, UnpublishedFileLeavesThePreviousOneAndNoTemporary) {
  const fs::path d = fresh_dir("unpublished");
  const std::string target = (d / "x.txt").string();
  hybridsim::write_file_atomically(target, [](std::ostream& os) { os << "previous\n"; });
  for (const bool named : {false, true}) {
    hybridsim::PendingOutput f(target, named);
    f.stream() << "never published\n";
  }  // destroyed without publish_together: as after an error in between
  EXPECT_EQ(file_bytes(target), "previous\n");
  EXPECT_EQ(names_in(d), std::vector<std::string>{"x.txt"});
}

TEST(AtomicOutput, FullDeviceIsAnErrorNamingThePath) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    hybridsim::write_file_atomically("/dev/full", [](std::ostream& os) { os << "x\n"; });
    FAIL() << "writing /dev/full did not throw";
  } catch (const hybrid::InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '/dev/full': No space left on device");
  }
}

TEST(AtomicOutput, ReadOnlyFileIsNotReplaced) {
  if (geteuid() == 0) GTEST_SKIP() << "root ignores file modes";
  const fs::path d = fresh_dir("readonly");
  const std::string target = (d / "x.txt").string();
  hybridsim::write_file_atomically(target, [](std::ostream& os) { os << "kept\n"; });
  fs::permissions(target, fs::perms::owner_read);
  EXPECT_THROW(hybridsim::PendingOutput{target}, hybrid::InvalidArgument);
  EXPECT_EQ(file_bytes(target), "kept\n");
}

// empty_sets from x = 0: outside C and D, the solution is one point, its
// only flow interval has length 0, and it never flows (no positive one).
TEST(ReadsWhatItWrites, OnePointSolutionOfEmptySets) {
  const fs::path d = fresh_dir("one_point");
  const std::string csv = (d / "e.csv").string();
  ASSERT_EQ(hybridsim({"run", "empty_sets", "--out", csv}).status, 0);
  const CliRun r = hybridsim({"arc", "stats", csv});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"], 1);
  EXPECT_EQ(j["jumps"], 0);
  EXPECT_EQ(j["total_flow_time"], 0.0);  // exact: T - t0 with T = t0
  EXPECT_TRUE(j["shortest_positive_flow_interval"].is_null());
}

// Every solution --explore writes, and what arc writes from them, is read
// back by arc stats with the sample count it was written with.
TEST(ReadsWhatItWrites, ExploredSolutionsAndArcOutputs) {
  const fs::path d = fresh_dir("explore");
  const std::string base = (d / "ex.csv").string();
  ASSERT_EQ(hybridsim({"run", "branching_reset", "--explore", "--out", base}).status, 0);
  int read = 0;
  for (int k = 0; fs::exists((d / ("ex." + std::to_string(k) + ".csv"))); ++k, ++read) {
    const std::string csv = (d / ("ex." + std::to_string(k) + ".csv")).string();
    const CliRun r = hybridsim({"arc", "stats", csv});
    ASSERT_EQ(r.status, 0) << csv << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["samples"], hybrid::HybridArc::read_csv(csv).size());
    const std::string restricted = (d / ("r." + std::to_string(k) + ".csv")).string();
    ASSERT_EQ(hybridsim({"arc", "restrict", csv, "--j", "0,1", "--out", restricted}).status, 0);
    EXPECT_EQ(hybridsim({"arc", "stats", restricted}).status, 0) << restricted;
  }
  EXPECT_GE(read, 2) << "branching_reset has several maximal solutions";
}

// A jump at t0 straight into a state outside C and D: two samples at one
// instant, a zero-length flow interval on each side of the jump.
TEST(ReadsWhatItWrites, ArcThatNeverFlowsHasNoPositiveFlowInterval) {
  const fs::path d = fresh_dir("never_flows");
  const std::string csv = (d / "j.csv").string();
  hybridsim::write_file_atomically(csv, [](std::ostream& os) { os << "t,j,x\n0,0,1\n0,1,0\n"; });
  const CliRun r = hybridsim({"arc", "stats", csv});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["jumps"], 1);
  EXPECT_EQ(j["shortest_flow_interval"], 0.0);
  EXPECT_TRUE(j["shortest_positive_flow_interval"].is_null());
}

// The same samples with CRLF as with LF line endings (compared exactly:
// the same decimal text gives the same doubles).
TEST(ReadsWhatItWrites, WindowsLineEndings) {
  std::istringstream lf("t,j,x\n0,0,1.5\n1,0,2.5\n1,1,0\n"), crlf("t,j,x\r\n0,0,1.5\r\n1,0,2.5\r\n1,1,0\r\n");
  const auto a = hybrid::HybridArc::read_csv(lf), b = hybrid::HybridArc::read_csv(crlf);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(b.component_names(), std::vector<std::string>{"x"});
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.t(k), b.t(k));
    EXPECT_EQ(a.j(k), b.j(k));
    EXPECT_EQ(a.x(k)[0], b.x(k)[0]);
  }
}

TEST(PlotAndPaperErrors, FailingInterpreterIsOneErrorLine) {
  const fs::path d = fresh_dir("plot_false");
  const std::string csv = (d / "b.csv").string();
  ASSERT_EQ(hybridsim({"run", "bouncing_ball", "--tspan", "0,1", "--out", csv}).status, 0);
  const char* previous = std::getenv("HYBRID_PYTHON");
  const std::string saved = previous ? previous : "";
  setenv("HYBRID_PYTHON", "/bin/false", 1);
  const CliRun r = hybridsim({"plot", csv, "--out", (d / "b.png").string()});
  previous ? setenv("HYBRID_PYTHON", saved.c_str(), 1) : unsetenv("HYBRID_PYTHON");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r)) << r.err;
  EXPECT_NE(r.err.find("/bin/false exited with status 1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "b.png"));
  EXPECT_EQ(names_in(d), std::vector<std::string>{"b.csv"}) << "no temporary left";
}

TEST(PlotAndPaperErrors, PaperIntoDevFullIsOneErrorLine) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const CliRun r = hybridsim({"paper", "--quick", "--out", "/dev/full"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_error_line(r)) << r.err;
  EXPECT_NE(r.err.find("paper --out: cannot create '/dev/full/csv'"), std::string::npos) << r.err;
}

}  // namespace
