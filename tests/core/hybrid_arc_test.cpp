// HybridArc queries on a hand-built arc whose domain is known:
// [0, 1] × {0} ∪ [1, 1] × {1} ∪ [1, 3] × {2}, x = t on j = 0, x = 10 + t after.
#include <gtest/gtest.h>

#include <sstream>

#include "hybrid/errors.hpp"
#include "hybrid/hybrid_arc.hpp"

namespace hybrid {
namespace {

HybridArc sample_arc() {
  HybridArc a(1, {"x"});
  const double rows[][3] = {{0, 0, 0}, {0.5, 0, 0.5}, {1, 0, 1}, {1, 1, 5}, {1, 2, 11}, {2, 2, 12}, {3, 2, 13}};
  for (const auto& r : rows) a.push_back(r[0], static_cast<long>(r[1]), &r[2]);
  return a;
}

TEST(HybridArc, JumpsAndFlowIntervals) {
  const HybridArc a = sample_arc();
  EXPECT_EQ(a.jump_count(), 2);
  EXPECT_EQ(a.jump_times(), (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(a.jump_sample_indices(), (std::vector<std::size_t>{2, 3}));
  const auto iv = a.flow_intervals();
  ASSERT_EQ(iv.size(), 3u);
  EXPECT_EQ(iv[0].t_begin, 0.0);
  EXPECT_EQ(iv[0].t_end, 1.0);
  EXPECT_EQ(iv[1].length(), 0.0);
  EXPECT_EQ(iv[2].t_end, 3.0);
  EXPECT_THROW(a.flow_interval(3), InvalidArgument);
}

TEST(HybridArc, InterpolationAndJ) {
  const HybridArc a = sample_arc();
  EXPECT_DOUBLE_EQ(a.at(0.25, 0)[0], 0.25);
  EXPECT_DOUBLE_EQ(a.at(2.5, 2)[0], 12.5);
  EXPECT_DOUBLE_EQ(a.at(1.0, 1)[0], 5.0);
  EXPECT_THROW(a.at(2.0, 0), InvalidArgument);  // (2, 0) is not in the domain
  EXPECT_EQ(a.J(0.5), 0);
  EXPECT_EQ(a.J(1.0), 2);
  EXPECT_EQ(a.J(3.0), 2);
  EXPECT_THROW(a.J(3.5), InvalidArgument);
}

TEST(HybridArc, EvaluateAlongTheArc) {
  const HybridArc a = sample_arc();
  const auto v = a.evaluate([](std::span<const double> x) { return 2.0 * x[0]; });
  ASSERT_EQ(v.size(), a.size());
  EXPECT_EQ(v[4], 22.0);
}

TEST(HybridArc, CsvHasHeaderAndRepeatsTheTimeOfAJump) {
  const HybridArc a = sample_arc();
  std::ostringstream os;
  a.write_csv(os);
  std::istringstream is(os.str());
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "t,j,x");
  std::vector<std::string> rows;
  while (std::getline(is, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), a.size());
  EXPECT_EQ(rows[2], "1,0,1");
  EXPECT_EQ(rows[3], "1,1,5");
}

TEST(HybridArc, CsvRoundTripsAndBadFilesNameTheLine) {
  const HybridArc a = sample_arc();
  std::stringstream ss;
  a.write_csv(ss);
  const HybridArc b = HybridArc::read_csv(ss);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(b.t(k), a.t(k));
    EXPECT_EQ(b.j(k), a.j(k));
    EXPECT_EQ(b.x(k)[0], a.x(k)[0]);  // max_digits10: exact round trip
  }
  std::istringstream bad("t,j,x\n0,0,1\n0.5,0,abc\n");
  try {
    HybridArc::read_csv(bad, "bad.csv");
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
  }
  std::istringstream no_header("0,0,1\n");
  EXPECT_THROW(HybridArc::read_csv(no_header), InvalidArgument);
}

TEST(HybridArc, RejectsBadConstruction) {
  EXPECT_THROW(HybridArc(0, {}), InvalidArgument);
  EXPECT_THROW(HybridArc(2, {"a"}), InvalidArgument);
  EXPECT_EQ(HybridArc(2, {}).component_names(), (std::vector<std::string>{"x1", "x2"}));
}

}  // namespace
}  // namespace hybrid
