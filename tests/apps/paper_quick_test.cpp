// `hybridsim paper --quick`: every figure of the paper's list has its PNGs
// and CSVs, report.md links only existing figures, every key of
// numbers.json is there, every number is finite (a null would mean "not
// computed"), every verdict is "holds" or "fails". Also the measures behind
// the decay rates and inter-reset times, on closed-form arcs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <span>
#include <sstream>

#include "hybridsim/paper_arc_measures.hpp"
#include "hybridsim/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void expect_finite(const json& v, const std::string& path, const std::string& key = "") {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) expect_finite(x, path + "." + k, k);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) expect_finite(v[i], path + "[" + std::to_string(i) + "]", key);
  } else if (v.is_number()) {
    EXPECT_TRUE(std::isfinite(v.get<double>())) << path;
  } else if (key == "verdict") {
    ASSERT_TRUE(v.is_string()) << path;
    EXPECT_TRUE(v == "holds" || v == "fails") << path << " = " << v.dump();  // never undecided or error
  } else {
    EXPECT_FALSE(v.is_null()) << path << " is null";
  }
}

bool is_finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

void EveryKeyPresentAndEveryNumberFinite(const json& numbers_, [[maybe_unused]] const std::string& report_) {
  for (const char* key :
       {"eigenvalues_A", "settling_time_coulomb", "resets_30", "resets_30_fig13", "decay_rate_log_distA_30",
        "decay_rate_log_V", "hunting_pid_stribeck", "distA_39_48", "resets_gains_bc", "moreau_orders_pid_coulomb",
        "lyapunov_checks", "lyapunov_along_solutions", "representation", "figures", "run"}) {
    EXPECT_TRUE(numbers_.contains(key)) << key;
  }
  expect_finite(numbers_, "numbers");
  // Table 2 (a): -6.01, -0.19 ± 0.79i (docs/paper_notes.md "Checked identities").
  double min_re = 0.0;
  for (const auto& e : numbers_["eigenvalues_A"]["a"]) min_re = std::min(min_re, e["re"].get<double>());
  EXPECT_NEAR(min_re, -6.01, 0.01);
  for (const char* g : {"a", "b", "c"}) EXPECT_EQ(numbers_["eigenvalues_A"][g].size(), 3u) << g;
}

void EveryFigureOfThePaperHasItsFiles(const json& numbers_, [[maybe_unused]] const std::string& report_) {
  for (const char* id : {"fig04", "fig05", "fig07", "fig08", "fig10", "fig12", "fig13", "fig14", "fig16", "fig19",
                         "fig20", "fig21", "fig24", "fig29", "fig30", "fig31", "fig32"}) {
    ASSERT_TRUE(numbers_["figures"].contains(id)) << id;
    const auto& f = numbers_["figures"][id];
    EXPECT_FALSE(f["png"].empty()) << id;
    for (const auto& p : f["png"]) {
      const fs::path png = fs::path("paper_quick") / p.get<std::string>();
      EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 1000) << png;
      EXPECT_NE(report_.find("(" + p.get<std::string>() + ")"), std::string::npos) << p << " not linked in report.md";
    }
    EXPECT_FALSE(f["csv"].empty()) << id;
    for (const auto& c : f["csv"]) EXPECT_TRUE(fs::exists(fs::path("paper_quick") / c.get<std::string>())) << c;
    // Five initial conditions per figure (Fig. 12: two pairs).
    EXPECT_EQ(f["initial_conditions"].size(), std::string(id) == "fig12" ? 2u : 5u) << id;
    EXPECT_FALSE(f["model"].get<std::string>().empty()) << id;
    EXPECT_FALSE(f["solver"].get<std::string>().empty()) << id;
  }
  const std::regex image(R"(\]\((figures/[^)]+)\))");
  int linked = 0;
  for (std::sregex_iterator it(report_.begin(), report_.end(), image), end; it != end; ++it, ++linked) {
    const fs::path f = fs::path("paper_quick") / (*it)[1].str();
    EXPECT_TRUE(fs::exists(f) && fs::file_size(f) > 1000) << f;
  }
  EXPECT_GE(linked, 30);
}

void EveryCertificateOfCheckIsReported(const json& numbers_, [[maybe_unused]] const std::string& report_) {
  const auto& checks = numbers_["lyapunov_checks"];
  std::set<std::string> certificates;
  for (const auto& c : checks) {
    certificates.insert(c["certificate"].get<std::string>());
    EXPECT_TRUE(is_finite_number(c["flow_worst"])) << c.dump();
    EXPECT_TRUE(c["flow_counterexample"].is_array()) << c.dump();
    EXPECT_GT(c["flow_samples"].get<long>(), 0) << c.dump();
    EXPECT_TRUE(c.contains("seed") && c.contains("samples_per_set")) << c.dump();
    if (c["jump_samples"].get<long>() > 0) EXPECT_TRUE(is_finite_number(c["jump_worst"])) << c.dump();
    for (const char* k : {"paper_statement", "paper_expects", "agrees_with_paper"}) EXPECT_TRUE(c.contains(k)) << k;
  }
  EXPECT_EQ(certificates, (std::set<std::string>{"V25", "Vbar27", "Vhat35", "Vinf37", "Ve47"}));
  // Every verdict is the one the analysis implies, the failing ones too
  // (written out here, not read from the program's own expectations):
  //  - Props. 1-4 prove the conditions on their sets: V (25) on (17), (30);
  //    Vbar (27) on (23); Vbar_e (47) on (44);
  //  - with Stribeck friction V (25) rises while slipping (the loops hunt,
  //    Sections 3.2, 6.2), so its flow condition fails;
  //  - Vhat (35) on C_stick: <grad Vhat, f> = 2 sigma phihat > 0 where sigma
  //    phihat > 0, against (35a) (docs/paper_notes.md);
  //  - Vbar_inf (37) fails when sticking with |phi| in (Finf, Fs) (Section 6.1).
  const std::map<std::string, std::string> sampled_verdict{{"V25/pid-coulomb", "holds"},
                                                           {"V25/reset-pid-coulomb", "holds"},
                                                           {"V25/pid-stribeck", "fails"},
                                                           {"V25/reset-pid-coulomb-stribeck", "fails"},
                                                           {"Vbar27/hdelta-coulomb", "holds"},
                                                           {"Vhat35/hdelta-reset-coulomb-shifted", "fails"},
                                                           {"Vinf37/hdelta-stribeck-limit", "fails"},
                                                           {"Ve47/hdelta-reset-stribeck", "holds"}};
  EXPECT_EQ(checks.size(), sampled_verdict.size());
  for (const auto& c : checks) {
    const std::string name = c["certificate"].get<std::string>() + "/" + c["model"].get<std::string>();
    ASSERT_TRUE(sampled_verdict.count(name)) << name;
    EXPECT_EQ(c["verdict"], sampled_verdict.at(name)) << c.dump();
    EXPECT_EQ(c["analysis_expects"], sampled_verdict.at(name)) << c.dump();
    if (name == "Vinf37/hdelta-stribeck-limit") {
      EXPECT_TRUE(c["counterexample_in_stated_exception"].get<bool>()) << c.dump();
    }
    // The proof on the whole box: the same verdicts where the data are
    // piecewise affine (proved for Props. 1-4; a counterexample of the flow
    // condition for Vhat (35) and Vbar_inf (37)); the Stribeck loops'
    // nonlinear flow is not declared, so no proof is offered there.
    const std::string proof = sampled_verdict.at(name) == "holds" ? "proved"
                              : name.find("stribeck") != std::string::npos && name.rfind("V25", 0) == 0
                                  ? "not available"
                                  : "fails";
    ASSERT_TRUE(c.contains("proof")) << name;
    EXPECT_EQ(c["proof"]["result"], proof) << c["proof"].dump();
    if (proof == "fails") EXPECT_TRUE(c["proof"]["flow"].contains("counterexample")) << c["proof"].dump();
    // The certificate searched by SDP for the model: found and proved for
    // (23) and (44) (Props. 2, 4), none for (23)+(36) (it hunts: Section
    // 6.1); the other models declare no search.
    const std::map<std::string, std::string> synthesised{
        {"hdelta-coulomb", "found"}, {"hdelta-reset-stribeck", "found"}, {"hdelta-stribeck-limit", "infeasible"}};
    const std::string model = c["model"].get<std::string>();
    ASSERT_TRUE(c.contains("synthesis")) << name;
    EXPECT_EQ(c["synthesis"]["result"], synthesised.count(model) ? synthesised.at(model) : "not available")
        << c["synthesis"].dump();
    if (c["synthesis"]["result"] == "found") EXPECT_TRUE(c["synthesis"]["proved"].get<bool>());
    // On (23) the least certificate's slip block is P (25b) / c: the
    // Lyapunov equation's unique solution (to the SDP's accuracy, 1e-9
    // relative; 1e-6 allowed).
    if (model == "hdelta-coulomb") EXPECT_LT(c["synthesis"]["c_times_P_minus_P25"].get<double>(), 1e-6);
  }
  // Along the figures' solutions, beyond the data's own error: the same
  // statements, and the negative control V (25) along the hunting PID (17)
  // with Stribeck friction (Fig. 8) fails; Vhat (35) holds along fig16's
  // solutions (sign sigma = a after a reset, so sigma phihat <= 0 there);
  // Vbar (27) rises along (44) (Section 6.5).
  const std::map<std::string, std::string> along_verdict{
      {"V25/fig10", "holds"},    {"V25/fig10 (theta)", "holds"}, {"V25/fig08", "fails"},    {"Vbar27/fig10", "holds"},
      {"V25/fig14", "holds"},    {"Vhat35/fig16", "holds"},      {"Vinf37/fig19", "fails"}, {"Vinf37/fig20", "fails"},
      {"Vbar27/fig24", "fails"}, {"Ve47/fig24", "holds"}};
  EXPECT_EQ(numbers_["lyapunov_along_solutions"].size(), along_verdict.size());
  for (const auto& c : numbers_["lyapunov_along_solutions"]) {
    const std::string name = c["certificate"].get<std::string>() + "/" + c["figure"].get<std::string>();
    ASSERT_TRUE(along_verdict.count(name)) << name;
    EXPECT_EQ(c["verdict"], along_verdict.at(name)) << c.dump();
    EXPECT_GT(c["flow_steps"].get<long>(), 0) << c.dump();
    EXPECT_TRUE(c.contains("flow_worst_excess")) << c.dump();
    EXPECT_FALSE(c["allowance"].get<std::string>().empty()) << c.dump();
  }
  EXPECT_NE(report_.find("## Lyapunov checks on samples"), std::string::npos);
  EXPECT_NE(report_.find("| Ve47 | hdelta-reset-stribeck |"), std::string::npos);
}

void EveryRepresentationDistanceIsReported(const json& numbers_, [[maybe_unused]] const std::string& report_) {
  const auto& r = numbers_["representation"];
  for (const char* lemma : {"lemma3", "lemma7"}) {
    ASSERT_GE(r[lemma].size(), 5u) << lemma;
    for (const auto& e : r[lemma]) {
      EXPECT_TRUE(is_finite_number(e["sup_distance"])) << e.dump();
      EXPECT_TRUE(is_finite_number(e["tau_eps"])) << e.dump();
      EXPECT_GT(e["complete_solutions"].get<long>(), 0) << e.dump();
      for (const char* k : {"h", "moreau_variant", "cvode_rtol", "cvode_atol", "inclusion", "automaton"}) {
        EXPECT_TRUE(e.contains(k)) << k;
      }
      // Lemmas 3 and 7 are exact: what is left is the O(h) time-stepping error.
      EXPECT_LT(e["tau_eps"].get<double>(), 50.0 * e["h"].get<double>()) << e.dump();
    }
  }
  EXPECT_EQ(r["lemma3"][0]["inclusion"], "pid-coulomb");
  EXPECT_EQ(r["lemma3"][0]["automaton"], "hdelta-coulomb");
  EXPECT_EQ(r["lemma7"][0]["inclusion"], "reset-pid-stribeck");
  EXPECT_EQ(r["lemma7"][0]["automaton"], "hdelta-reset-stribeck");
  ASSERT_EQ(r["conjecture1_33_vs_30"].size(), 5u);
  for (const auto& e : r["conjecture1_33_vs_30"]) EXPECT_TRUE(is_finite_number(e["tau_eps"])) << e.dump();
}

void ResetsAndFitsCarryTheirProvenance(const json& numbers_, [[maybe_unused]] const std::string& report_) {
  for (const auto& e : numbers_["resets_30_fig13"]) {
    for (const char* k : {"model", "solver", "h", "count", "inter_reset_times"}) EXPECT_TRUE(e.contains(k)) << k;
  }
  for (const auto& e : numbers_["decay_rate_log_V"]) {
    // Fig. 14: log V decreases (linearly, Conjecture 1); Fig. 16: the same for log Vhat.
    EXPECT_LT(e["V25_along_30"]["rate_per_unit_time"].get<double>(), 0.0) << e.dump();
    EXPECT_LT(e["Vhat35_along_33"]["rate_per_unit_time"].get<double>(), 0.0) << e.dump();
  }
  for (const char* g : {"b", "c"}) EXPECT_EQ(numbers_["resets_gains_bc"][g]["runs"].size(), 5u) << g;
}

// The measures behind numbers.json's fitted decay rates and inter-reset
// times, on arcs whose answers are known in closed form.
TEST(PaperMeasures, FitLogDecayRecoversTheRateOfAnExponentialInItsWindow) {
  // V = 3 e^{-0.5 t} at t = 0, 0.1, ..., 10, and V = 0 (below the floor) from
  // t = 8 on: the fit uses t in [2, 7.9] and ln V is exactly linear there.
  hybrid::HybridArc arc(1, {"V"});
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k, v = t < 7.95 ? 3.0 * std::exp(-0.5 * t) : 0.0;
    arc.push_back(t, 0, &v);
  }
  const auto V = [](std::span<const double> x) { return x[0]; };
  const hybridsim::paper::LogFit fit = hybridsim::paper::fit_log_decay(arc, V, 2.0 - 1e-9, 1e-14);
  EXPECT_NEAR(fit.slope, -0.5, 1e-12);
  EXPECT_NEAR(fit.t_from, 2.0, 1e-12);
  EXPECT_NEAR(fit.t_to, 7.9, 1e-12);
  EXPECT_EQ(fit.samples, 60);
  // Fewer than three samples above the floor: no rate (null in numbers.json).
  EXPECT_TRUE(std::isnan(hybridsim::paper::fit_log_decay(arc, V, 7.85, 1e-14).slope));
}

TEST(PaperMeasures, InterResetTimesAreTheGapsAndThePlotArcIsNeverEmpty) {
  EXPECT_EQ(hybridsim::paper::inter_reset_json({1.0, 1.5, 3.0}), json::parse("[0.5, 1.5]"));
  const hybrid::HybridArc gaps = hybridsim::paper::inter_reset_arc({1.0, 1.5, 3.0});
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps.t(1), 3.0);
  EXPECT_EQ(gaps.x(1)[0], 1.5);
  // One reset or none: one sample at (0, 0), since the plot script needs one.
  const hybrid::HybridArc none = hybridsim::paper::inter_reset_arc({2.0});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none.t(0), 0.0);
  EXPECT_EQ(none.x(0)[0], 0.0);
}

// One test, one run: gtest_discover_tests runs each TEST in its own process
// (and in parallel), so several TESTs would each regenerate the folder.
TEST(PaperQuick, WritesEveryFigureEveryKeyAndFiniteNumbers) {
  fs::remove_all("paper_quick");
  std::ostringstream out, err;
  ASSERT_EQ(hybridsim::hybridsim_main({"paper", "--out", "paper_quick", "--quick"}, out, err), 0)
      << err.str() << out.str();
  std::ifstream nf("paper_quick/numbers.json");
  ASSERT_TRUE(nf.good());
  const json numbers = json::parse(nf);
  std::ifstream rf("paper_quick/report.md");
  const std::string report((std::istreambuf_iterator<char>(rf)), std::istreambuf_iterator<char>());
  {
    SCOPED_TRACE("EveryKeyPresentAndEveryNumberFinite");
    EveryKeyPresentAndEveryNumberFinite(numbers, report);
  }
  {
    SCOPED_TRACE("EveryFigureOfThePaperHasItsFiles");
    EveryFigureOfThePaperHasItsFiles(numbers, report);
  }
  {
    SCOPED_TRACE("EveryCertificateOfCheckIsReported");
    EveryCertificateOfCheckIsReported(numbers, report);
  }
  {
    SCOPED_TRACE("EveryRepresentationDistanceIsReported");
    EveryRepresentationDistanceIsReported(numbers, report);
  }
  {
    SCOPED_TRACE("ResetsAndFitsCarryTheirProvenance");
    ResetsAndFitsCarryTheirProvenance(numbers, report);
  }
}

}  // namespace
