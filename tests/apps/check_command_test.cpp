// `hybridsim check`: the paper's certificates from the command line. The
// verdicts are the paper's: (27) and (47) hold on their automata (Props. 2,
// 4), (37) fails in the stick band F_inf < |phi| < F_s (Fig. 19), (25)
// fails along the Stribeck plant (hunting).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hybridsim/run_command.hpp"

namespace {

struct Result {
  int status;
  nlohmann::json json;
  std::string err;
};

Result check(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int status = hybridsim::hybridsim_main(args, out, err);
  Result r{status, nullptr, err.str()};
  if (status <= 1) r.json = nlohmann::json::parse(out.str());
  return r;
}

TEST(CheckCommand, VerdictsOfThePaper) {
  const auto holds = check({"check", "hdelta-coulomb", "--lyapunov", "Vbar27", "--samples", "5000"});
  ASSERT_EQ(holds.status, 0) << holds.err;
  for (const char* key : {"flow_max", "jump_max", "flow_counterexample", "jump_counterexample", "samples", "verdict"}) {
    EXPECT_TRUE(holds.json.contains(key)) << key;
  }
  EXPECT_EQ(holds.json["verdict"], "holds");
  EXPECT_EQ(check({"check", "hdelta-reset-stribeck", "--lyapunov", "Ve47", "--samples", "5000"}).status, 0);

  const auto band = check({"check", "hdelta-stribeck-limit", "--lyapunov", "Vinf37", "--samples", "5000"});
  ASSERT_EQ(band.status, 1) << band.err;
  EXPECT_EQ(band.json["verdict"], "fails");
  const auto& x = band.json["flow_counterexample"];
  const double phi = std::abs(x[1].get<double>());
  EXPECT_EQ(x[2].get<double>(), 0.0);  // in stick (v = 0)
  EXPECT_GT(phi, 1.0 / 3.0);           // F_inf < |phi| < F_s
  EXPECT_LT(phi, 1.0);

  EXPECT_EQ(check({"check", "pid-stribeck", "--lyapunov", "V25", "--samples", "5000"}).status, 1);
  EXPECT_EQ(check({"check", "reset-pid-coulomb", "--lyapunov", "V25", "--samples", "5000"}).status, 0);
}

TEST(CheckCommand, BadInputIsStatus2) {
  EXPECT_EQ(check({"check", "pid-coulomb", "--lyapunov", "Vbar27"}).status, 2);  // not stated for that model
  EXPECT_EQ(check({"check", "pid-coulomb", "--lyapunov", "V99"}).status, 2);
  EXPECT_EQ(check({"check", "pid-coulomb", "--lyapunov", "V25", "--samples", "0"}).status, 2);
}

}  // namespace

namespace {

// (35a) on C_stick of (33): v = 0, q = 0, so ⟨∇V̂, f⟩ = 2 σ φ̂ and the
// relative violation is 2σφ̂ / (1 + |2σφ̂|), largest at a corner of the box
// (σ = φ̂ = ±3 with σφ̂ > 0): 18/19. The samples come close; the search from
// them reaches the corner within its final step (1e-9 of the box width),
// and holds the mode (q, a) and the stick's v = 0 fixed.
TEST(CheckCommand, TheRefinedCounterexampleOfVhatOnCStickIsTheBoxCorner) {
  const auto r = check({"check", "hdelta-reset-coulomb-shifted", "--lyapunov", "Vhat35", "--samples", "5000"});
  ASSERT_EQ(r.status, 1) << r.err;
  const auto& f = r.json["flow_refined"];
  ASSERT_TRUE(f.is_object()) << r.json.dump();
  EXPECT_NEAR(f["value"].get<double>(), 18.0 / 19.0, 1e-8);
  EXPECT_GE(f["value"].get<double>(), r.json["flow_max"].get<double>());
  EXPECT_EQ(f["mode"]["q"], 0.0);
  EXPECT_EQ(f["mode"]["v"], 0.0);
  EXPECT_NEAR(std::abs(f["state"][0].get<double>()), 3.0, 1e-7);
  EXPECT_NEAR(std::abs(f["state"][1].get<double>()), 3.0, 1e-7);
  bool v_active = false;
  for (const auto& a : f["active_atoms"]) v_active |= a == "v <= 0";
  EXPECT_TRUE(v_active) << f.dump();
  // --no-refine: the samples alone.
  const auto plain =
      check({"check", "hdelta-reset-coulomb-shifted", "--lyapunov", "Vhat35", "--samples", "5000", "--no-refine"});
  EXPECT_FALSE(plain.json.contains("flow_refined"));
  EXPECT_EQ(plain.json["flow_max"], r.json["flow_max"]);
}

}  // namespace

namespace {

// --along: the certificate along solutions, each step's rise against the
// data's own error. Prop. 1 (V (25) along (17), Moreau) and Prop. 2 (Vbar
// (27) along (23), CVODE) hold; with Stribeck friction the PID loop hunts
// and V (25) rises while it slips (Section 3.2): fails. Initial states other
// than the paper's.
TEST(CheckCommand, AlongSolutionsHoldWhereThePaperProvesAndFailWhereItHunts) {
  const auto coulomb = check({"check", "pid-coulomb", "--lyapunov", "V25", "--along", "1.2,-2,0.5", "--along",
                              "0.4,1.7,0", "--tspan", "0,10"});
  ASSERT_EQ(coulomb.status, 0) << coulomb.err;
  EXPECT_EQ(coulomb.json["verdict"], "holds");
  EXPECT_EQ(coulomb.json["flow_steps"], 20000);  // 2 × 10/1e-3 Moreau steps
  EXPECT_EQ(coulomb.json["solver"]["name"], "moreau");
  const auto hunting =
      check({"check", "pid-stribeck", "--lyapunov", "V25", "--along", "1.2,-2,0.5", "--tspan", "0,10"});
  ASSERT_EQ(hunting.status, 1) << hunting.err;
  EXPECT_EQ(hunting.json["verdict"], "fails");
  EXPECT_GT(hunting.json["flow_worst_excess"].get<double>(), 1e-6);
  EXPECT_GT(hunting.json["flow_where"]["rise"].get<double>(), hunting.json["flow_where"]["allowance"].get<double>());
  const auto automaton =
      check({"check", "hdelta-coulomb", "--lyapunov", "Vbar27", "--along", "1.3,0.4,0.7,1,0", "--rtol", "1e-8"});
  ASSERT_EQ(automaton.status, 0) << automaton.err;
  EXPECT_EQ(automaton.json["solver"]["name"], "cvode");
  EXPECT_GT(automaton.json["jump_steps"].get<long>(), 0);
  // An initial state of the wrong size is bad input.
  EXPECT_EQ(check({"check", "pid-coulomb", "--lyapunov", "V25", "--along", "1,2"}).status, 2);
}

}  // namespace
