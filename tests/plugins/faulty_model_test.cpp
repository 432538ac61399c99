// Faults contained, through a plugin and the command line
// (faulty_model_plugin.cpp: x' = 1 from x0 = 0, so x = t until the first
// jump, and the part named by `where` throws once t >= throw_at or x >=
// throw_x). A solution whose model throws ends with model_error and the
// exception's message, its CSV holds the samples before the throw and the
// run exits 0; other x0 of the same invocation complete. The expected last
// time: the step that threw started before the throw time and was at most
// --max-step long (the reasoning of tests/solvers/model_fault_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybridsim_in_process.hpp"

namespace {

using hybrid::test_support::CliRun;

// hybridsim with the faulty plugin loaded (once per process: a plugin
// stays loaded, and loading it again would be a name clash).
CliRun faulty(std::vector<std::string> args) {
  static bool loaded = false;
  if (!loaded) args.insert(args.begin(), {"--plugin", FAULTY_MODEL_PLUGIN});
  loaded = true;
  return hybrid::test_support::hybridsim(args);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

constexpr const char* kNonStandard = "the model threw a non-standard exception";

TEST(FaultyPlugin, ThrowingFlowEndsWithModelErrorAndWritesTheSolutionSoFar) {
  for (const char* solver : {"cvode", "odeint"}) {
    for (const std::string kind : {"std", "int", "invalid_argument"}) {
      SCOPED_TRACE(std::string(solver) + ", kind " + kind);
      const auto r =
          faulty({"run",           "test-faulty", "--param",     "where=flow", "--param",   "kind=" + kind, "--param",
                  "throw_at=2.55", "--param",     "jump_at=100", "--tspan",    "0,10",      "--max-step",   "0.1",
                  "--solver",      solver,        "--out",       "faulty.csv", "--summary", "faulty.json"});
      ASSERT_EQ(r.status, 0) << r.err;  // the run completed: the model failed, as with solver_failure
      const std::string message = kind == "int"                ? kNonStandard
                                  : kind == "invalid_argument" ? "test-faulty: the flow map threw InvalidArgument"
                                                               : "test-faulty: the flow map threw";
      EXPECT_TRUE(has(r.out, "termination  model_error (" + message + ")")) << r.out;
      const auto summary = hybrid::test_support::file_bytes("faulty.json");
      EXPECT_TRUE(has(summary, "\"termination\": \"model_error\"")) << summary;
      const auto arc = hybrid::HybridArc::read_csv("faulty.csv");
      ASSERT_GE(arc.size(), 2u);
      const double last = arc.t(arc.size() - 1);
      EXPECT_LT(last, 2.55);
      EXPECT_GE(last, 2.55 - 0.1);
    }
  }
}

TEST(FaultyPlugin, ThrowingJumpMapKeepsThePointBeforeTheJump) {
  // Jumps at t = 1, 2 succeed; the one at t = 3 (>= throw_at = 2.5) throws:
  // the CSV ends at (3, 2) with x = 1 (1e-9: event location, ~1e-13).
  const auto r = faulty({"run", "test-faulty", "--param", "where=jump", "--param", "throw_at=2.5", "--tspan", "0,10",
                         "--out", "faulty.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "termination  model_error (test-faulty: the jump map threw)")) << r.out;
  const auto arc = hybrid::HybridArc::read_csv("faulty.csv");
  EXPECT_EQ(arc.j(arc.size() - 1), 2);
  EXPECT_NEAR(arc.t(arc.size() - 1), 3.0, 1e-9);
  EXPECT_NEAR(arc.x(arc.size() - 1)[0], 1.0, 1e-9);
}

TEST(FaultyPlugin, OneThrowingStateDoesNotStopTheOthers) {
  // x0 = 5 is past throw_x = 4: its flow throws at once (x0 alone); from 0
  // and 0.5 x stays below 4 on [0, 3] and the solutions reach t = 3.
  for (const char* kind : {"std", "int"}) {
    const auto r =
        faulty({"run",       "test-faulty", "--param", "where=flow", "--param",   std::string("kind=") + kind,
                "--param",   "throw_x=4",   "--param", "jump_at=10", "--tspan",   "0,3",
                "--x0",      "0",           "--x0",    "5",          "--x0",      "0.5",
                "--threads", "2",           "--out",   "faulty.csv", "--summary", "faulty.json"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(has(r.out, "  0: t_reached")) << r.out;
    EXPECT_TRUE(has(r.out, "  1: model_error, 0 jumps, ends at (t, j) = (0, 0)")) << r.out;
    EXPECT_TRUE(has(r.out, "  2: t_reached")) << r.out;
    EXPECT_EQ(hybrid::HybridArc::read_csv("faulty.1.csv").size(), 1u);
    EXPECT_TRUE(has(hybrid::test_support::file_bytes("faulty.json"), "\"termination\": \"model_error\""));
  }
}

TEST(FaultyPlugin, MoreauKeepsTheStepsBeforeTheThrow) {
  // The prox step evaluates f at x_k, τ_k = k dt: step 256 = ⌈2.555 / 0.01⌉
  // throws, so the last sample is x_256 at t = 2.56.
  const auto r = faulty({"run", "test-faulty-relay", "--solver", "moreau", "--param", "kind=int", "--param",
                         "throw_at=2.555", "--dt", "0.01", "--tspan", "0,5", "--out", "faulty.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, std::string("termination  model_error (") + kNonStandard + ")")) << r.out;
  const auto arc = hybrid::HybridArc::read_csv("faulty.csv");
  ASSERT_EQ(arc.size(), 257u);
  EXPECT_DOUBLE_EQ(arc.t(256), 2.56);  // the CSV's 17 digits of 256 * 0.01
}

TEST(FaultyPlugin, InitialStateCheckRefusalStaysBadInputAndItsFaultIsAModelError) {
  const auto refused = faulty({"run", "test-faulty", "--param", "where=check", "--param", "kind=invalid_argument",
                               "--param", "throw_x=1", "--x0", "2"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_TRUE(has(refused.err, "test-faulty: the initial-state check threw InvalidArgument")) << refused.err;
  const auto broken = faulty({"run", "test-faulty", "--param", "where=check", "--param", "kind=std", "--param",
                              "throw_x=1", "--x0", "2", "--out", "faulty.csv"});
  ASSERT_EQ(broken.status, 0) << broken.err;
  EXPECT_TRUE(has(broken.out, "termination  model_error (test-faulty: the initial-state check threw)")) << broken.out;
  EXPECT_EQ(hybrid::HybridArc::read_csv("faulty.csv").size(), 1u);
}

TEST(FaultyPlugin, ThrowingSetEndsWithModelError) {
  // C's atom throws once x >= 2.55; x = t (no jump below jump_at = 100).
  const auto r =
      faulty({"run", "test-faulty", "--param", "where=set", "--param", "kind=bad_alloc", "--param", "throw_x=2.55",
              "--param", "jump_at=100", "--tspan", "0,10", "--max-step", "0.1", "--out", "faulty.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "termination  model_error (std::bad_alloc)")) << r.out;
  const auto arc = hybrid::HybridArc::read_csv("faulty.csv");
  EXPECT_LT(arc.t(arc.size() - 1), 2.55);
  EXPECT_GE(arc.t(arc.size() - 1), 2.55 - 0.1);
}

TEST(FaultyPlugin, CheckWithAThrowingCertificateReportsTheSample) {
  // V throws at samples with x >= 0.5 of the box [0, 2]: verdict model_error,
  // exit 1 (not a passing check), the sample it threw at as counterexample.
  const auto r = faulty({"check", "test-faulty", "--lyapunov", "Vfaulty", "--param", "where=certificate", "--param",
                         "throw_x=0.5", "--samples", "100"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(has(r.out, "\"verdict\": \"model_error\"")) << r.out;
  EXPECT_TRUE(has(r.out, "\"model_error\": \"test-faulty: the certificate threw\"")) << r.out;
}

TEST(FaultyPlugin, ACheckWhoseJumpConditionComparesNothingIsUndecided) {
  // test-no-successor's G is empty on all of D: the flow condition holds
  // (V = x², <grad V, f> = -2x <= 0 on [0, 2]), the jump condition has no
  // successor to compare: verdict undecided, exit 3 (neither 0 nor 1).
  const auto r = faulty({"check", "test-no-successor", "--lyapunov", "Vnosucc", "--samples", "200"});
  EXPECT_EQ(r.status, 3) << r.err << r.out;
  EXPECT_TRUE(has(r.out, "\"verdict\": \"undecided\"")) << r.out;
  EXPECT_TRUE(has(r.out, "\"jump_samples\": 0")) << r.out;
  EXPECT_TRUE(has(r.out, "200 samples without a successor")) << r.out;
}

}  // namespace
