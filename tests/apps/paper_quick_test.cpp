// `hybridsim paper --quick`: every figure the report links exists and every
// number in numbers.json is finite (a null would mean "not computed").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "hybridsim/run_command.hpp"

namespace {

void expect_finite(const nlohmann::json& v, const std::string& path) {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) expect_finite(x, path + "." + k);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) expect_finite(v[i], path + "[" + std::to_string(i) + "]");
  } else if (v.is_number()) {
    EXPECT_TRUE(std::isfinite(v.get<double>())) << path;
  } else {
    EXPECT_FALSE(v.is_null()) << path << " is null";
  }
}

TEST(PaperQuick, WritesEveryFigureAndFiniteNumbers) {
  namespace fs = std::filesystem;
  fs::remove_all("paper_quick");
  std::ostringstream out, err;
  ASSERT_EQ(hybridsim::hybridsim_main({"paper", "--out", "paper_quick", "--quick"}, out, err), 0) << err.str() << out.str();
  std::ifstream nf("paper_quick/numbers.json");
  const auto numbers = nlohmann::json::parse(nf);
  for (const char* key : {"eigenvalues_A", "settling_time_coulomb", "resets_30", "decay_rate_log_distA_30",
                          "hunting_pid_stribeck", "distA_39_48", "moreau_orders_pid_coulomb", "representation_lemma3"}) {
    EXPECT_TRUE(numbers.contains(key)) << key;
  }
  expect_finite(numbers, "numbers");
  // Table 2 (a): -6.01, -0.19 ± 0.79i (NOTES.md "Checked identities").
  double min_re = 0.0;
  for (const auto& e : numbers["eigenvalues_A"]["a"]) min_re = std::min(min_re, e["re"].get<double>());
  EXPECT_NEAR(min_re, -6.01, 0.01);
  std::ifstream rf("paper_quick/report.md");
  const std::string report((std::istreambuf_iterator<char>(rf)), std::istreambuf_iterator<char>());
  const std::regex image(R"(\]\((figures/[^)]+)\))");
  int figures = 0;
  for (std::sregex_iterator it(report.begin(), report.end(), image), end; it != end; ++it, ++figures) {
    const fs::path f = fs::path("paper_quick") / (*it)[1].str();
    EXPECT_TRUE(fs::exists(f) && fs::file_size(f) > 1000) << f;
  }
  EXPECT_GE(figures, 10);
}

}  // namespace
